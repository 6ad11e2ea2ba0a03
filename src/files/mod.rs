//! Files: every output written atomically (to a temporary file beside it, then renamed), output folders that
//! and the clean-up of an interrupted run's temporary files. Imports nothing of the crate.

mod atomic;

pub use atomic::{write_atomic, AtomicFile, ReproducibleOutputs};

use std::path::Path;

/// Whether `file_name` is one of this program's temporary files (`.NAME.tmpPID`, `.NAME.tmpPID-N`,
/// `.NAME.tmpPID.png`), and the process id it names.
fn temporary_pid(file_name: &str) -> Option<u32> {
    let rest = file_name.strip_prefix('.')?;
    let (_, tail) = rest.rsplit_once(".tmp")?;
    let tail = tail.strip_suffix(".png").unwrap_or(tail);
    let pid = tail.split('-').next()?;
    pid.parse().ok()
}

/// Removes temporary files left in `dir` by a run that was killed (their process is gone); returns how many.
/// A file of a process that still runs (another `xcheck` writing into the same folder) is left alone.
pub fn remove_orphans(dir: &Path) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else { return 0 };
    let alive = |pid: u32| pid == std::process::id() || Path::new(&format!("/proc/{pid}")).exists();
    let mut removed = 0;
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if let Some(pid) = temporary_pid(&name) {
            if !alive(pid) && e.file_type().is_ok_and(|t| t.is_file()) && std::fs::remove_file(e.path()).is_ok() {
                removed += 1;
            }
        }
    }
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orphaned_temporary_files_are_recognised_and_removed() {
        assert_eq!(temporary_pid(".summary.json.tmp123"), Some(123));
        assert_eq!(temporary_pid(".run.mcap.tmp77-3"), Some(77));
        assert_eq!(temporary_pid(".figure.tmp9.png"), Some(9));
        assert_eq!(temporary_pid("summary.json"), None);
        assert_eq!(temporary_pid(".hidden"), None);
        let dir = tempfile::tempdir().unwrap();
        // pid 0 never names a user process; our own pid is alive.
        std::fs::write(dir.path().join(".index.html.tmp0"), "half").unwrap();
        let mine = format!(".index.html.tmp{}", std::process::id());
        std::fs::write(dir.path().join(&mine), "in progress").unwrap();
        std::fs::write(dir.path().join("index.html"), "kept").unwrap();
        assert_eq!(remove_orphans(dir.path()), 1);
        assert!(dir.path().join(&mine).exists() && dir.path().join("index.html").exists());
    }
}
