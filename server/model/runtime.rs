//! ONNX Runtime, loaded at run time from `libonnxruntime.so` (ort's `load-dynamic`), once per process.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use ort::environment::Environment;

/// Whether models can run in this process.
#[derive(Clone)]
pub enum Runtime {
    Ready(Environment),
    /// Why not, in words fit for an operator.
    Unavailable(String),
}

impl std::fmt::Debug for Runtime {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Runtime::Ready(_) => f.write_str("Runtime::Ready"),
            Runtime::Unavailable(r) => write!(f, "Runtime::Unavailable({r})"),
        }
    }
}

impl Runtime {
    pub fn is_ready(&self) -> bool {
        matches!(self, Runtime::Ready(_))
    }

    pub fn unavailable_reason(&self) -> Option<&str> {
        match self {
            Runtime::Ready(_) => None,
            Runtime::Unavailable(r) => Some(r),
        }
    }
}

static GLOBAL: OnceLock<Result<Environment, String>> = OnceLock::new();

/// Where the setup script puts the library, relative to the project root.
pub const DEFAULT_DYLIB: &str = ".ort/libonnxruntime.so";

/// The library path: `explicit`, else `ORT_DYLIB_PATH`, else `.ort/libonnxruntime.so` under the
/// current directory.
pub fn resolve_dylib(explicit: Option<&Path>) -> PathBuf {
    if let Some(p) = explicit {
        return p.to_path_buf();
    }
    match std::env::var_os("ORT_DYLIB_PATH") {
        Some(p) if !p.is_empty() => PathBuf::from(p),
        _ => PathBuf::from(DEFAULT_DYLIB),
    }
}

/// Loads ONNX Runtime from `dylib` (first call wins for the whole process; ort allows one
/// environment per process) and reports whether it is usable.
pub fn init(dylib: &Path) -> Runtime {
    let res = GLOBAL.get_or_init(|| {
        if !dylib.exists() {
            return Err(format!("{} does not exist", dylib.display()));
        }
        let builder = ort::init_from(dylib).map_err(|e| e.to_string())?;
        builder
            .with_name("hplsv")
            .with_telemetry(false)
            .build()
            .map_err(|e| e.to_string())
    });
    match res {
        Ok(env) => Runtime::Ready(env.clone()),
        Err(e) => Runtime::Unavailable(e.clone()),
    }
}
