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

/// Checks that writing `path` (a file or a folder this program fills) inside the output folder `root` stays
/// inside it: `path` and, for a folder, each entry in it is not a symbolic link that leads out of `root` (a
/// link `OUT/<scene> -> elsewhere` made a run write elsewhere). Links that stay inside are followed as usual.
pub fn check_confined(root: &Path, path: &Path) -> Result<(), String> {
    let Some(root) = resolved(root) else { return Ok(()) };
    let leads_out = |p: &Path| {
        let link = std::fs::symlink_metadata(p).is_ok_and(|m| m.file_type().is_symlink());
        // A dangling link leads nowhere we can check: refused too.
        link.then(|| p.canonicalize().ok().filter(|target| target.starts_with(&root)))
            .is_some_and(|inside| inside.is_none())
    };
    let refuse = |p: &Path| {
        let target = std::fs::read_link(p).map_or("?".into(), |t| t.display().to_string());
        Err(format!(
            "{} is a symbolic link to {target}, outside the output folder {}: refusing to write through it \
             (remove the link or choose another --out)",
            p.display(),
            root.display()
        ))
    };
    if leads_out(path) {
        return refuse(path);
    }
    if path.is_dir() {
        for entry in std::fs::read_dir(path).map_err(|e| format!("{}: {e}", path.display()))?.flatten() {
            if leads_out(&entry.path()) {
                return refuse(&entry.path());
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression (issue 24): an existing link `OUT/<scene> -> elsewhere` made a run write there.
    #[test]
    fn links_that_lead_out_of_the_output_folder_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let (out, elsewhere) = (dir.path().join("out"), dir.path().join("elsewhere"));
        std::fs::create_dir_all(out.join("inside")).unwrap();
        std::fs::create_dir_all(&elsewhere).unwrap();
        std::os::unix::fs::symlink(&elsewhere, out.join("scene")).unwrap();
        std::os::unix::fs::symlink(out.join("inside"), out.join("alias")).unwrap();
        std::fs::create_dir_all(out.join("other")).unwrap();
        std::os::unix::fs::symlink(elsewhere.join("summary.json"), out.join("other/summary.json")).unwrap();
        let r = check_confined(&out, &out.join("scene"));
        println!("{r:?}");
        assert!(r.unwrap_err().contains("outside the output folder"));
        assert!(check_confined(&out, &out.join("other")).is_err(), "a dangling link out of the folder");
        assert!(check_confined(&out, &out.join("alias")).is_ok(), "a link inside --out is followed");
        assert!(check_confined(&out, &out.join("new")).is_ok(), "a folder not made yet");
    }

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
