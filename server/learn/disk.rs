//! The models directory's bytes as the disk budget counts them, and the temporary files of
//! atomic writes, which it does not.

/// Whether a file is a temporary one of an atomic write (`.NAME.tmp-PID…`, `.ID.tmp`): not
/// counted against the disk budget, and collected at start-up when its writer is gone.
pub fn is_temporary_file(name: &str) -> bool {
    name.starts_with('.') && (name.contains(".tmp-") || name.ends_with(".tmp"))
}

/// Bytes of the files in `dir` and one level below (the models and the job records), but
/// temporary files.
pub(super) fn dir_bytes(dir: &std::path::Path) -> u64 {
    let mut total = 0;
    if let Ok(rd) = std::fs::read_dir(dir) {
        for e in rd.flatten() {
            if is_temporary_file(&e.file_name().to_string_lossy()) {
                continue;
            }
            match e.metadata() {
                Ok(m) if m.is_dir() => total += dir_bytes_flat(&e.path()),
                Ok(m) => total += m.len(),
                Err(_) => {}
            }
        }
    }
    total
}

pub(super) fn dir_bytes_flat(dir: &std::path::Path) -> u64 {
    std::fs::read_dir(dir)
        .map(|rd| {
            rd.flatten()
                .filter(|e| !is_temporary_file(&e.file_name().to_string_lossy()))
                .filter_map(|e| e.metadata().ok())
                .filter(|m| m.is_file())
                .map(|m| m.len())
                .sum()
        })
        .unwrap_or(0)
}
