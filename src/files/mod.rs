//! Files: inputs read as regular files of bounded size, every output written atomically (to a temporary file
//! beside it, then renamed), output paths checked against the inputs before anything is written, and the
//! clean-up of an interrupted run's temporary files, JSON without negative zeros. Imports nothing of the crate.

mod atomic;
mod input;
mod json;
mod output;

pub use atomic::{write_atomic, AtomicFile, ReproducibleOutputs};
pub use input::{read_text, MAX_SCENE_BYTES, MAX_TABLE_BYTES};
pub use json::{to_json, to_json_pretty};
pub use output::{check_confined, check_output, Outputs, Refused};

use std::path::Path;

/// What marks this program's temporary files: `.NAME.xcheck-tmp-PID-N`. A name of its own, so that clean-up
/// never takes another program's `*.tmp*` for one (it removed a user's `.draft.tmp424242`).
const TEMPORARY_TAG: &str = ".xcheck-tmp-";

/// Whether `file_name` is one of this program's temporary files (`.NAME.xcheck-tmp-PID-N`), and the process id
/// it names.
fn temporary_pid(file_name: &str) -> Option<u32> {
    let rest = file_name.strip_prefix('.')?;
    let (name, tail) = rest.rsplit_once(TEMPORARY_TAG)?;
    let (pid, n) = tail.split_once('-')?;
    (!name.is_empty() && n.bytes().all(|b| b.is_ascii_digit()) && !n.is_empty()).then_some(())?;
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
        assert_eq!(temporary_pid(".summary.json.xcheck-tmp-123-0"), Some(123));
        assert_eq!(temporary_pid(".run.mcap.xcheck-tmp-77-3"), Some(77));
        // Other programs' temporary files, and ours without their counter, are not ours to remove.
        for other in
            ["summary.json", ".hidden", ".draft.tmp424242", ".index.html.tmp0", ".x.xcheck-tmp-5", ".x.xcheck-tmp-5-a"]
        {
            assert_eq!(temporary_pid(other), None, "{other}");
        }
        let dir = tempfile::tempdir().unwrap();
        // pid 0 never names a user process; our own pid is alive.
        std::fs::write(dir.path().join(".index.html.xcheck-tmp-0-0"), "half").unwrap();
        let mine = format!(".index.html.xcheck-tmp-{}-0", std::process::id());
        std::fs::write(dir.path().join(&mine), "in progress").unwrap();
        std::fs::write(dir.path().join(".draft.tmp424242"), "a user's").unwrap();
        std::fs::write(dir.path().join("index.html"), "kept").unwrap();
        assert_eq!(remove_orphans(dir.path()), 1);
        for kept in [mine.as_str(), ".draft.tmp424242", "index.html"] {
            assert!(dir.path().join(kept).exists(), "{kept}");
        }
    }
}
