//! The `hplsv` binary: parse the command line and hand over to the library.

use clap::Parser;

fn main() {
    let cli = hplsv::cli::Cli::parse();
    if let Err(msg) = hplsv::cli::run(cli) {
        eprintln!("hplsv: {msg}");
        std::process::exit(2);
    }
}
