//! Output paths checked before anything is written: an output is a regular file (or does not exist yet) and is
//! none of the run's inputs, so that `--junit reference/deviations.toml` or `merge a.csv -o a.csv` is refused
//! instead of overwriting what it reads, and a device, FIFO, folder or symbolic link is not replaced by a
//! regular file.

use std::path::{Path, PathBuf};

/// The path `p` resolves to: its folder made canonical (symbolic links, `..`) and its file name kept, so that a
/// file that does not exist yet compares too. `None` when its folder does not exist either.
fn resolved(p: &Path) -> Option<PathBuf> {
    if let Ok(c) = p.canonicalize() {
        return Some(c);
    }
    let name = p.file_name()?;
    let parent = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    Some(parent.canonicalize().ok()?.join(name))
}

/// Checks that `output` may be written: it is not a special file, a folder or a symbolic link, and it is
/// none of `inputs`. The error says what the path is and what was expected.
pub fn check_output(output: &Path, inputs: &[&Path]) -> Result<(), String> {
    if let Ok(m) = std::fs::symlink_metadata(output) {
        let t = m.file_type();
        let kind = if t.is_symlink() {
            Some("a symbolic link (give the path it points to)")
        } else if t.is_dir() {
            Some("a folder")
        } else if !t.is_file() {
            Some("a special file (device, FIFO or socket)")
        } else {
            None
        };
        if let Some(kind) = kind {
            return Err(format!("is {kind}; expected a regular file or a new path"));
        }
    }
    let Some(out) = resolved(output) else { return Ok(()) };
    for input in inputs {
        if resolved(input).is_some_and(|i| i == out) {
            return Err(format!("is also an input of this run ({}); choose another path", input.display()));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_that_are_inputs_or_not_regular_files_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("scene.toml");
        std::fs::write(&input, "name = \"s\"").unwrap();
        let other = dir.path().join("report.md");
        // The same file under another spelling is still the input.
        let spelled = dir.path().join(".").join("scene.toml");
        let link = dir.path().join("link.md");
        std::os::unix::fs::symlink(&other, &link).unwrap();
        let cases: [(&Path, bool); 5] =
            [(&other, true), (&input, false), (&spelled, false), (dir.path(), false), (&link, false)];
        for (out, ok) in cases {
            let r = check_output(out, &[&input]);
            println!("{} -> {r:?}", out.display());
            assert_eq!(r.is_ok(), ok, "{}", out.display());
        }
        assert!(check_output(Path::new("/dev/null"), &[]).unwrap_err().contains("special file"));
        assert_eq!(std::fs::read_to_string(&input).unwrap(), "name = \"s\"");
    }
}
