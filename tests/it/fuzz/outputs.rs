//! Outputs that must not be replaced (issue 29): `schema -o` replaced devices and FIFOs with regular files,
//! wrote through symbolic links and overwrote scene files; `run` and `sweep` overwrote their own input scene when
//! it sat at one of their output paths. Every command that writes, with every kind of path it should refuse
//! (an input at one of its output paths, a FIFO, a device, a link, a folder): exit 2 at once, and nothing in the
//! work folder changes, special files included. A few controls show the same set-up accepted where the command
//! writes nothing at that path.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use super::xcheck_bounded;

/// Every entry under `dir` (not following links): a regular file by its bytes, anything else by its kind.
fn state(dir: &Path) -> BTreeMap<PathBuf, String> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            let t = std::fs::symlink_metadata(&p).unwrap().file_type();
            let what = if t.is_symlink() {
                format!("link to {}", std::fs::read_link(&p).unwrap().display())
            } else if t.is_dir() {
                stack.push(p.clone());
                "folder".into()
            } else if t.is_file() {
                let bytes = std::fs::read(&p).unwrap();
                format!("file of {} bytes, crc {:08x}", bytes.len(), crc32fast::hash(&bytes))
            } else {
                "special file".into()
            };
            out.insert(p.strip_prefix(dir).unwrap().to_path_buf(), what);
        }
    }
    out
}

/// Runs `args` in `w`: refused with exit 2, the message containing `expected`, within 10 s (a FIFO opened for
/// writing would block), nothing under `w` changed and `/dev/null` still a device.
fn refused(w: &Path, args: &[&str], expected: &str) {
    let before = state(w);
    let start = Instant::now();
    let (code, err) = xcheck_bounded(w, args);
    let took = start.elapsed();
    println!("xcheck {}: exit {code:?} in {took:.1?}: {}", args.join(" "), err.trim());
    assert_eq!(code, Some(2), "xcheck {}: {err}", args.join(" "));
    assert!(err.contains(expected), "xcheck {}: expected {expected:?} in: {err}", args.join(" "));
    assert!(took < Duration::from_secs(10), "xcheck {} took {took:?}", args.join(" "));
    assert_eq!(state(w), before, "xcheck {} changed the work folder", args.join(" "));
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device());
}

fn copy(from: &Path, to: &Path) {
    std::fs::create_dir_all(to.parent().unwrap()).unwrap();
    std::fs::copy(from, to).unwrap();
}

fn fifo(p: &Path) {
    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
    assert!(Command::new("mkfifo").arg(p).status().unwrap().success());
}

fn link(target: &str, p: &Path) {
    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
    std::os::unix::fs::symlink(target, p).unwrap();
}

/// Issue 29, items 5 and 8: `schema -o`, `run`, `sweep` and `merge` refuse, before writing anything, an output
/// path that is one of their inputs, a device, a FIFO, a symbolic link or a folder.
#[test]
fn outputs_never_replace_inputs_links_devices_or_fifos() {
    let root = crate::common::root();
    let work = tempfile::tempdir().unwrap();
    let w = work.path();
    let scene = w.join("disk.toml");
    copy(&root.join("reference/scenes/bouncing-disk.toml"), &scene);
    copy(&root.join("reference/agreement.toml"), &w.join("agreement.toml"));
    std::fs::write(w.join("victim.txt"), "a file a link points at\n").unwrap();
    std::fs::write(w.join("grid.toml"), "repeats = 1\nengines = [\"rapier2d\"]\n[engine]\ndt = [0.002]\npolygon_vertices = [16]\n[engine.rapier2d]\nsolver_iterations = [4]\nprecision = [\"f64\"]\nccd = [false]\n[analytic]\nclosed_form = true\n").unwrap();
    let (code, err) =
        xcheck_bounded(w, &["sweep", "disk.toml", "--grid", "grid.toml", "--out", "shards", "--shard", "1/1"]);
    assert_eq!(code, Some(0), "{err}");
    let shard = w.join("shards/sweep.shard-1-of-1.csv");
    fifo(&w.join("fifo.json"));
    link("victim.txt", &w.join("link.json"));
    link("nowhere.json", &w.join("dangling.json"));
    std::fs::create_dir_all(w.join("folder.json")).unwrap();

    // schema -o: special files, links, folders and other programs' files (a scene, a gate file, a grid).
    let kinds = [
        ("fifo.json", "is a special file"),
        ("/dev/null", "is a special file"),
        ("link.json", "is a symbolic link"),
        ("dangling.json", "is a symbolic link"),
        ("folder.json", "is a folder"),
        ("disk.toml", "not a JSON Schema"),
        ("agreement.toml", "not a JSON Schema"),
        ("grid.toml", "not a JSON Schema"),
    ];
    for (path, expected) in kinds {
        refused(w, &["schema", "-o", path], expected);
        refused(w, &["schema", "--fields", "-o", path], expected.replace("JSON Schema", "field table").as_str());
    }
    // Its own earlier output is replaced; the other kind of output is not.
    for _ in 0..2 {
        let (code, err) = xcheck_bounded(w, &["schema", "-o", "scene.schema.json"]);
        assert_eq!(code, Some(0), "{err}");
    }
    refused(w, &["schema", "--fields", "-o", "scene.schema.json"], "not a field table");

    // run: the scene, or a gate file, at each kind of output path; special files there.
    let run = |scene: &'static str| vec!["run", scene, "--out", "out", "--analytic-only"];
    for at in [
        "out/bouncing-disk/summary.json",
        "out/bouncing-disk/run.mcap",
        "out/bouncing-disk/index.html",
        "out/index.html",
    ] {
        copy(&scene, &w.join(at));
        refused(w, &run(at), "is also an input of this run");
        std::fs::remove_file(w.join(at)).unwrap();
    }
    copy(&scene, &w.join("out/bouncing-disk/motion.png"));
    refused(w, &run("out/bouncing-disk/motion.png"), "in a folder where the run writes *.svg, *.png, *.json files");
    let gate_at = "out/bouncing-disk/summary.json";
    copy(&w.join("agreement.toml"), &w.join(gate_at));
    refused(w, &["run", "disk.toml", "--out", "out", "--agreement", gate_at], "is also an input of this run");
    std::fs::remove_file(w.join(gate_at)).unwrap();
    for (make, expected) in [(0, "is a special file"), (1, "is a symbolic link"), (2, "is a symbolic link")] {
        for at in ["out/bouncing-disk/summary.json", "out/bouncing-disk/energy.svg", "out/index.html"] {
            match make {
                0 => fifo(&w.join(at)),
                1 => link("../../victim.txt", &w.join(at)),
                _ => link("/dev/null", &w.join(at)),
            }
            refused(w, &run("disk.toml"), expected);
            std::fs::remove_file(w.join(at)).unwrap();
        }
    }
    // Control: without pages no figure is written, so a scene among the figures' names is no output's.
    let (code, err) = xcheck_bounded(
        w,
        &["run", "out/bouncing-disk/motion.png", "--out", "out", "--analytic-only", "--no-report", "--no-log"],
    );
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(std::fs::read(w.join("out/bouncing-disk/motion.png")).unwrap(), std::fs::read(&scene).unwrap());

    // sweep: a scene named sweep.csv (or a shard's name) in its output folder, a grid among its figures.
    let sweep = |scene: &'static str, grid: &'static str| vec!["sweep", scene, "--grid", grid, "--out", "sw"];
    copy(&scene, &w.join("sw/sweep.csv"));
    refused(w, &sweep("sw/sweep.csv", "grid.toml"), "is also an input of this run");
    std::fs::remove_file(w.join("sw/sweep.csv")).unwrap();
    copy(&scene, &w.join("sw/sweep.shard-1-of-2.csv"));
    let mut sharded = sweep("sw/sweep.shard-1-of-2.csv", "grid.toml");
    sharded.extend(["--shard", "1/2"]);
    refused(w, &sharded, "is also an input of this run");
    std::fs::remove_file(w.join("sw/sweep.shard-1-of-2.csv")).unwrap();
    copy(&w.join("grid.toml"), &w.join("sw/grid.svg"));
    refused(w, &sweep("disk.toml", "sw/grid.svg"), "in a folder where the run writes");
    for (make, expected) in [(0, "is a special file"), (1, "is a symbolic link")] {
        for at in ["sw/sweep.csv", "sw/impact_time.svg"] {
            match make {
                0 => fifo(&w.join(at)),
                _ => link("../victim.txt", &w.join(at)),
            }
            refused(w, &sweep("disk.toml", "grid.toml"), expected);
            std::fs::remove_file(w.join(at)).unwrap();
        }
    }

    // merge: -o special files and links, and a shard among the figures it writes beside its table.
    for (out, expected) in
        [("fifo.json", "is a special file"), ("/dev/null", "is a special file"), ("link.json", "is a symbolic link")]
    {
        refused(w, &["merge", "-o", out, shard.to_str().unwrap()], expected);
    }
    copy(&shard, &w.join("m/shard.json"));
    refused(w, &["merge", "-o", "m/merged.csv", "m/shard.json"], "in a folder where the run writes");

    // The special files and links are what they were; the victim is untouched.
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::symlink_metadata(w.join("fifo.json")).unwrap().file_type().is_fifo());
    assert_eq!(std::fs::read_link(w.join("link.json")).unwrap(), Path::new("victim.txt"));
    assert_eq!(std::fs::read_to_string(w.join("victim.txt")).unwrap(), "a file a link points at\n");
}
