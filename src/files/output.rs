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

/// Everything a command is going to write, known before it writes anything: files at paths fixed in advance,
/// and folders it fills with files it names as it goes (a scene's figures), by their extensions. Checked once,
/// against the command's inputs, by [`Outputs::check`].
#[derive(Clone, Debug, Default)]
pub struct Outputs {
    files: Vec<PathBuf>,
    folders: Vec<(PathBuf, &'static [&'static str])>,
}

/// What [`Outputs::check`] refused: the output path and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Refused {
    /// The output that may not be written.
    pub path: PathBuf,
    /// What it is, and what was expected.
    pub why: String,
}

impl Outputs {
    /// A file the command writes.
    pub fn file(&mut self, path: PathBuf) -> &mut Self {
        self.files.push(path);
        self
    }

    /// A folder the command writes files into whose names it chooses as it goes, each ending in one of
    /// `extensions` (`"svg"`).
    pub fn folder(&mut self, dir: PathBuf, extensions: &'static [&'static str]) -> &mut Self {
        self.folders.push((dir, extensions));
        self
    }

    /// Checks, before anything is written, that no output replaces what it should not: each file is a regular
    /// file or a new path and none of `inputs` ([`check_output`]); in each folder, no input and no existing
    /// symbolic link, device or FIFO has a name the command may write (one of the folder's extensions).
    pub fn check(&self, inputs: &[&Path]) -> Result<(), Refused> {
        for file in &self.files {
            check_output(file, inputs).map_err(|why| Refused { path: file.clone(), why })?;
        }
        for (dir, extensions) in &self.folders {
            let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir.as_path() };
            let writes = |p: &Path| p.extension().is_some_and(|x| extensions.iter().any(|e| x == *e));
            let pattern = extensions.iter().map(|e| format!("*.{e}")).collect::<Vec<_>>().join(", ");
            // A folder that does not exist yet holds no input and no link.
            let Some(folder) = resolved(&dir.join("x")).and_then(|p| p.parent().map(Path::to_path_buf)) else {
                continue;
            };
            for input in inputs.iter().filter(|i| writes(i)) {
                let Some(i) = resolved(input) else { continue };
                if i.parent() == Some(folder.as_path()) {
                    return Err(Refused {
                        path: dir.join(i.file_name().unwrap_or_default()),
                        why: format!(
                            "is also an input of this run ({}), in a folder where the run writes {pattern} files; \
                             choose another output folder or move the input",
                            input.display()
                        ),
                    });
                }
            }
            let Ok(entries) = std::fs::read_dir(dir) else { continue };
            for entry in entries.flatten().filter(|e| writes(&e.path())) {
                check_output(&entry.path(), &[]).map_err(|why| Refused { path: entry.path(), why })?;
            }
        }
        Ok(())
    }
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
    use std::process::Command;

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

    /// Regression (issue 29): `run` and `sweep` overwrote an input scene sitting at one of their output paths.
    /// Files are checked by path; a folder the command fills by the extensions it writes there.
    #[test]
    fn a_commands_outputs_are_checked_against_its_inputs_at_once() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        std::fs::create_dir_all(out.join("disk")).unwrap();
        let at_summary = out.join("disk/summary.json");
        let as_figure = out.join("disk/motion.svg");
        let beside = out.join("disk/notes.toml");
        for f in [&at_summary, &as_figure, &beside] {
            std::fs::write(f, "name = \"disk\"").unwrap();
        }
        let mut outputs = Outputs::default();
        outputs
            .file(out.join("disk/summary.json"))
            .file(out.join("index.html"))
            .folder(out.join("disk"), &["svg", "png"]);
        let refused = |inputs: &[&Path]| outputs.check(inputs).map_err(|r| format!("{}: {}", r.path.display(), r.why));
        let cases: [(&Path, bool); 3] = [(&at_summary, false), (&as_figure, false), (&beside, true)];
        for (input, ok) in cases {
            let r = refused(&[input]);
            println!("input {} -> {r:?}", input.display());
            assert_eq!(r.is_ok(), ok, "{}", input.display());
        }
        // Spelled through a link to the folder, the input is still there.
        std::os::unix::fs::symlink(out.join("disk"), dir.path().join("alias")).unwrap();
        assert!(refused(&[&dir.path().join("alias/motion.svg")]).is_err());
        // A link or a FIFO where the folder's figures go is refused too; a file of another kind is not looked at.
        std::fs::remove_file(&as_figure).unwrap();
        std::os::unix::fs::symlink("/etc/hostname", out.join("disk/energy.png")).unwrap();
        let r = refused(&[]).unwrap_err();
        println!("{r}");
        assert!(r.contains("energy.png: is a symbolic link"), "{r}");
        std::fs::remove_file(out.join("disk/energy.png")).unwrap();
        assert!(Command::new("mkfifo").arg(out.join("disk/energy.png")).status().unwrap().success());
        assert!(refused(&[]).unwrap_err().contains("special file"));
        std::fs::remove_file(out.join("disk/energy.png")).unwrap();
        std::os::unix::fs::symlink("/etc/hostname", out.join("disk/energy.txt")).unwrap();
        assert!(refused(&[]).is_ok(), "a link the command never writes to");
        // A folder not made yet holds nothing.
        assert!(Outputs::default().folder(dir.path().join("new/deeper"), &["svg"]).check(&[&beside]).is_ok());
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
