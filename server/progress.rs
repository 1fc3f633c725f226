//! Progress of long CLI work (`train`, `distill`, `eval`) on stderr: a bar with rate and ETA on a
//! terminal (indicatif), a plain line every few seconds otherwise (CI logs, `nohup`, pipes),
//! nothing with `--quiet`.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

/// How often a plain line is written when stderr is not a terminal.
const PLAIN_EVERY: Duration = Duration::from_secs(10);

/// Where progress goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// A bar, redrawn in place.
    Bar,
    /// A line every `PLAIN_EVERY`, and at the end.
    Lines,
    /// Nothing.
    Quiet,
}

impl Mode {
    /// The bar on a terminal, lines otherwise; nothing when `quiet`.
    pub fn detect(quiet: bool) -> Mode {
        if quiet {
            Mode::Quiet
        } else if std::io::stderr().is_terminal() {
            Mode::Bar
        } else {
            Mode::Lines
        }
    }
}

/// One long task's progress: `total` units (steps, plans, epochs) named `unit`.
pub struct Progress {
    mode: Mode,
    label: String,
    unit: &'static str,
    total: u64,
    bar: Option<ProgressBar>,
    started: Instant,
    last_line: Instant,
    every: Duration,
    /// Lines written (for tests).
    pub lines: Vec<String>,
    echo: bool,
}

impl Progress {
    pub fn new(mode: Mode, label: impl Into<String>, total: u64, unit: &'static str) -> Progress {
        let label = label.into();
        let bar = (mode == Mode::Bar).then(|| {
            let b = ProgressBar::new(total);
            b.set_style(
                ProgressStyle::with_template(&format!(
                    "{label} {{bar:30}} {{pos}}/{{len}} {unit} {{per_sec}} {{msg}} [{{elapsed_precise}}, eta {{eta}}]"
                ))
                .expect("a valid template"),
            );
            b
        });
        let now = Instant::now();
        Progress {
            mode,
            label,
            unit,
            total,
            bar,
            started: now,
            last_line: now,
            every: PLAIN_EVERY,
            lines: Vec::new(),
            echo: true,
        }
    }

    /// The same, keeping its lines in `lines` instead of writing them, a line at most every
    /// `every` (tests).
    pub fn captured(
        mode: Mode,
        label: &str,
        total: u64,
        unit: &'static str,
        every: Duration,
    ) -> Progress {
        Progress {
            echo: false,
            every,
            ..Progress::new(mode, label, total, unit)
        }
    }

    /// `pos` units done; `msg` says how it goes (built only when it is shown).
    pub fn update(&mut self, pos: u64, msg: impl FnOnce() -> String) {
        match self.mode {
            Mode::Quiet => {}
            Mode::Bar => {
                if let Some(b) = &self.bar {
                    b.set_position(pos);
                    b.set_message(msg());
                }
            }
            Mode::Lines => {
                let now = Instant::now();
                if now - self.last_line >= self.every || pos >= self.total {
                    self.last_line = now;
                    let line = self.line(pos, &msg());
                    self.emit(line);
                }
            }
        }
    }

    /// A plain progress line: position, share, rate, ETA and the message.
    pub fn line(&self, pos: u64, msg: &str) -> String {
        let secs = self.started.elapsed().as_secs_f64().max(1e-9);
        let rate = pos as f64 / secs;
        let eta = if rate > 0.0 && pos < self.total {
            format!(", eta {:.0} s", (self.total - pos) as f64 / rate)
        } else {
            String::new()
        };
        let share = 100.0 * pos as f64 / self.total.max(1) as f64;
        let msg = if msg.is_empty() {
            String::new()
        } else {
            format!(", {msg}")
        };
        format!(
            "{}: {pos}/{} {} ({share:.0} %), {rate:.0} {}/s, {secs:.0} s{eta}{msg}",
            self.label, self.total, self.unit, self.unit
        )
    }

    /// A step of the work that is not counted (an evaluation, writing the card), said at once.
    pub fn phase(&mut self, what: &str) {
        match self.mode {
            Mode::Quiet => {}
            Mode::Bar => {
                if let Some(b) = &self.bar {
                    b.println(format!("{}: {what}", self.label));
                }
            }
            Mode::Lines => {
                let line = format!("{}: {what}", self.label);
                self.emit(line);
            }
        }
    }

    /// Ends the bar (cleared; the caller prints its summary).
    pub fn finish(&mut self) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
    }

    fn emit(&mut self, line: String) {
        if self.echo {
            eprintln!("{line}");
        }
        self.lines.push(line);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_lines_say_position_rate_and_eta_and_the_last_is_always_written() {
        // every update is due (no interval): one line each, ending with the total
        let mut p = Progress::captured(Mode::Lines, "train q", 4, "steps", Duration::ZERO);
        for k in 1..=4 {
            p.update(k, || format!("return {k}"));
        }
        assert_eq!(p.lines.len(), 4);
        assert!(
            p.lines[0].starts_with("train q: 1/4 steps (25 %), "),
            "{}",
            p.lines[0]
        );
        assert!(
            p.lines[0].contains("steps/s") && p.lines[0].contains("eta"),
            "{}",
            p.lines[0]
        );
        assert!(p.lines[0].ends_with("return 1"), "{}", p.lines[0]);
        assert!(
            p.lines[3].starts_with("train q: 4/4 steps (100 %)"),
            "{}",
            p.lines[3]
        );
        assert!(!p.lines[3].contains("eta"), "{}", p.lines[3]);
        // with the interval not yet passed, only the final position is written
        let mut q = Progress::captured(Mode::Lines, "eval", 3, "plans", Duration::from_secs(3600));
        for k in 1..=3 {
            q.update(k, String::new);
        }
        assert_eq!(q.lines.len(), 1);
        assert!(
            q.lines[0].starts_with("eval: 3/3 plans (100 %)"),
            "{}",
            q.lines[0]
        );
        q.phase("writing the card");
        assert_eq!(q.lines[1], "eval: writing the card");
        // quiet writes nothing
        let mut z = Progress::captured(Mode::Quiet, "eval", 3, "plans", Duration::ZERO);
        z.update(3, String::new);
        z.phase("x");
        assert!(z.lines.is_empty());
    }
}
