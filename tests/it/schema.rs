//! Issue 25: the scene format has one source. The committed JSON Schema and the reference's table of fields are
//! what the code generates; every scene names the schema and passes taplo (the toolkit behind editors'
//! completion); `xcheck validate` reports every error at its line with the schema's words; `xcheck new` writes
//! scenes that validate and run, and overwrites nothing.

use std::path::{Path, PathBuf};
use std::process::Command;

use impact_xcheck::scene::limits::field_range;
use impact_xcheck::scene::schema::{fields_markdown, pointers, scene_schema, scene_schema_text};
use impact_xcheck::Scene;

use crate::common::{root, xcheck};

/// taplo, as tests/setup.sh installs it.
fn taplo() -> PathBuf {
    let t = root().join("target/taplo/node_modules/.bin/taplo");
    assert!(t.is_file(), "taplo is missing: run the test set-up `bash tests/setup.sh` (npm install @taplo/cli)");
    t
}

/// `taplo check` of `files` (against `schema` if given, else each file's `#:schema` directive): exit code, and
/// the lines (1-based) it reports errors at.
fn taplo_check(files: &[PathBuf], schema: Option<&Path>) -> (i32, Vec<usize>, String) {
    let mut cmd = Command::new(taplo());
    cmd.arg("check").arg("--no-auto-config").arg("--colors").arg("never");
    if let Some(s) = schema {
        cmd.arg("--schema").arg(format!("file://{}", s.display()));
    }
    let out = cmd.args(files).output().unwrap();
    let text = String::from_utf8_lossy(&out.stderr).into_owned() + &String::from_utf8_lossy(&out.stdout);
    let lines = text
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix("┌─ "))
        .filter_map(|l| l.rsplit(':').nth(1).and_then(|n| n.parse().ok()))
        .collect();
    (out.status.code().unwrap_or(-1), lines, text)
}

/// The text between the line starting with `open` and the line `close` in `text`.
fn section<'a>(text: &'a str, open: &str, close: &str) -> &'a str {
    let start = text.find(open).unwrap_or_else(|| panic!("no {open}"));
    let start = start + text[start..].find('\n').unwrap() + 1;
    let end = start + text[start..].find(close).unwrap_or_else(|| panic!("no {close}"));
    &text[start..end]
}

#[test]
fn the_committed_schema_is_the_generated_one() {
    let committed = std::fs::read_to_string(root().join("reference/scene.schema.json")).unwrap();
    let generated = scene_schema_text();
    assert!(
        committed == generated,
        "reference/scene.schema.json differs from the schema the scene types give: run `xcheck schema -o \
         reference/scene.schema.json` and commit it"
    );
    let s = scene_schema();
    assert_eq!(s["$schema"], "https://json-schema.org/draft/2020-12/schema");
    // Ranges from scene/limits.rs, as minimum / maximum: e.g. the mass.
    let mass = &s.pointer(&pointers(&s, String::new(), &["body", "mass"])[0]).unwrap().clone();
    println!("body.mass: {mass}");
    assert_eq!((mass["minimum"].as_f64(), mass["maximum"].as_f64()), (Some(1e-9), Some(1e9)));
}

#[test]
fn the_scene_format_reference_is_generated_from_the_schema() {
    let doc = std::fs::read_to_string(root().join("docs/scene-format.md")).unwrap();
    let table = section(&doc, "<!-- fields:", "<!-- /fields -->");
    assert!(
        table == fields_markdown(),
        "docs/scene-format.md's table of fields differs from `xcheck schema --fields`: paste its output"
    );
    // Every field of the schema is in the table.
    for field in ["body.mass", "contact.restitution", "engine.box2d.contact_hertz", "obstacles[].motion.frequency"] {
        assert!(table.contains(&format!("| `{field}` |")), "{field}");
    }
    let starting = section(&doc, "<!-- starting-scene:", "<!-- /starting-scene -->");
    let expected = format!(
        "```toml\n{}```\n",
        impact_xcheck::scene::template::starting_scene("my-scene", "../reference/scene.schema.json")
    );
    assert!(starting == expected, "docs/scene-format.md's starting scene differs from `xcheck new my-scene`");
}

#[test]
fn every_scene_names_the_schema_and_passes_taplo() {
    let mut files: Vec<PathBuf> = Vec::new();
    for dir in ["reference/scenes", "tests/regressions"] {
        let mut found: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
            .unwrap()
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        found.sort();
        files.extend(found);
    }
    let schema = root().join("reference/scene.schema.json").canonicalize().unwrap();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let first = text.lines().next().unwrap_or("");
        let rel = first.strip_prefix("#:schema ").unwrap_or_else(|| panic!("{}: no #:schema directive", f.display()));
        let target = f.parent().unwrap().join(rel).canonicalize().unwrap();
        assert_eq!(target, schema, "{}: the directive names {rel}", f.display());
    }
    let (code, _, text) = taplo_check(&files, None);
    println!("taplo check of {} scenes: exit {code}\n{text}", files.len());
    assert_eq!(code, 0, "every scene valid against the schema");
}

/// Broken scenes that the schema can tell: each refused by taplo and by `validate`, at the same lines, and for
/// a ranged field with the schema's own words (its description says what `validate` expects).
#[test]
fn validate_and_the_schema_refuse_the_same_scenes_with_the_same_words() {
    let base = std::fs::read_to_string(root().join("reference/scenes/disk-oblique-slip.toml")).unwrap();
    let r = |from: &str, to: &str| {
        assert!(base.contains(from), "{from}");
        base.replacen(from, to, 1)
    };
    let cases = [
        ("mass below its range", r("mass = 2.0", "mass = -1.0")),
        ("a misspelt field", r("restitution = 0.5", "restitutoin = 0.5\nrestitution = 0.5")),
        ("an unknown law", r("law = \"poisson\"", "law = \"poison\"")),
        ("a radius of the wrong type", r("radius = 0.5", "radius = \"big\"")),
        ("three numbers for a point", r("point = [0.0, 0.0]", "point = [0.0, 0.0, 1.0]")),
        ("an absurd angle", r("[body]\n", "[body]\nangle = 1e300\n")),
        ("zero solver iterations", base.clone() + "\n[engine.rapier2d]\nsolver_iterations = 0\n"),
        ("a Box2D damping ratio beyond its range", base.clone() + "\n[engine.box2d]\ndamping_ratio = 1e9\n"),
        ("a restitution above 1", r("restitution = 0.5", "restitution = 1.5")),
    ];
    let dir = tempfile::tempdir().unwrap();
    let schema = root().join("reference/scene.schema.json").canonicalize().unwrap();
    let s = scene_schema();
    for (what, text) in cases {
        let file = dir.path().join("broken.toml");
        std::fs::write(&file, &text).unwrap();
        let errors = Scene::check(&text, &file).expect_err(what);
        let (code, lines, taplo_text) = taplo_check(std::slice::from_ref(&file), Some(&schema));
        println!("{what}:");
        for e in &errors {
            println!("  xcheck: {e}");
        }
        println!("  taplo:  exit {code}, errors at lines {lines:?}");
        assert_ne!(code, 0, "{what}: taplo accepted it\n{taplo_text}");
        for e in &errors {
            let (line, _) = e.location.unwrap_or_else(|| panic!("{what}: no line for {e}"));
            assert!(lines.contains(&line), "{what}: taplo reports nothing at line {line} ({e})\n{taplo_text}");
            // A value out of its range (a value of the wrong type is told its type, an array of the wrong length
            // its length).
            let shape_error = e.expected.starts_with("a number") || e.expected.starts_with("an array");
            if let Some(range) = field_range(&e.field).filter(|_| !shape_error) {
                let keys: Vec<String> = e.field.split('.').map(|k| k.split('[').next().unwrap().to_string()).collect();
                let keys: Vec<&str> = keys.iter().map(String::as_str).collect();
                for p in pointers(&s, String::new(), &keys) {
                    let d = s.pointer(&p).unwrap()["description"].as_str().unwrap_or("");
                    assert!(d.contains(&e.expected), "{what}: the schema says {d:?}, validate {:?}", e.expected);
                }
                assert_eq!(e.expected, range.expected());
            }
        }
    }
}

#[test]
fn validate_reports_every_error_of_a_file_with_its_place() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "name = \"bad\"\nduration = 1.0\n[body]\nmass = -1.0\ninertia = 0.125\nposition = [0.0, 1.0]\n\
         velocty = [1.0, 0.0]\nshape = { kind = \"circle\", radius = \"big\" }\n[[obstacles]]\nname = \"floor\"\n\
         kind = \"line\"\npoint = [0.0, 0.0, 1.0]\ndirection = [1.0, 0.0]\n[contact]\nlaw = \"newtn\"\n\
         friction = \"coulomb\"\nrestitutoin = 0.5\nmu = 0.3\n",
    )
    .unwrap();
    let good = root().join("reference/scenes/bouncing-disk.toml");
    let out = xcheck(&["validate", good.to_str().unwrap(), bad.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert_eq!(out.status.code(), Some(2));
    assert!(text.contains(&format!("ok: {}", good.display())), "{text}");
    for expected in [
        ":4:8: field `body.mass`: expected a value in [1e-9, 1e9] kg, found -1.0",
        ":7:1: field `body.velocty`",
        "found unknown field `velocty`, did you mean `velocity`?",
        ":8:37: field `body.shape.radius`: expected a number (f64), found \"big\"",
        ":12:9: field `obstacles[0].point`: expected an array of 2 numbers, found 3 numbers",
        "field `contact.restitution`: expected this required field",
        ":15:7: field `contact.law`: expected one of `newton`, `poisson`, `stronge`",
        "did you mean `newton`?",
        "found unknown field `restitutoin`, did you mean `restitution`?",
        "2 scene files: 1 with 7 errors",
    ] {
        assert!(text.contains(expected), "missing {expected:?} in\n{text}");
    }
    // For tools: the same as JSON.
    let out = xcheck(&["validate", bad.to_str().unwrap(), "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(v[0]["ok"], false);
    assert_eq!(v[0]["errors"].as_array().unwrap().len(), 7);
    assert_eq!((v[0]["errors"][0]["line"].as_u64(), v[0]["errors"][0]["field"].as_str()), (Some(4), Some("body.mass")));
    // Checks across fields: the first of each section (here the contact law and the engine's step count).
    let base = std::fs::read_to_string(root().join("reference/scenes/disk-oblique-slip.toml")).unwrap();
    assert!(base.contains("mu = 0.1\n"));
    let two = dir.path().join("two.toml");
    std::fs::write(&two, base.replacen("mu = 0.1\n", "", 1) + "\n[engine]\ndt = 0.1\n").unwrap();
    let out = xcheck(&["validate", two.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert_eq!(out.status.code(), Some(2));
    assert!(text.contains("field `engine.dt`") && text.contains("field `contact.mu`"), "{text}");
    assert!(text.contains("1 scene file: 1 with 2 errors"), "{text}");
    // Each at its place: the step where it is written, the missing coefficient at its table.
    let errors = Scene::check(&std::fs::read_to_string(&two).unwrap(), &two).unwrap_err();
    assert!(errors.iter().all(|e| e.location.is_some()), "{errors:?}");
    // The reference folder (the default) is valid.
    let out = xcheck(&["validate"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("23 scene files: all valid"));
}

#[test]
fn new_writes_a_scene_that_validates_and_runs_and_never_overwrites() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    let out = xcheck(&["new", "my-disk", "--dir", d]);
    assert_eq!(out.status.code(), Some(0));
    let scene = dir.path().join("my-disk.toml");
    let text = std::fs::read_to_string(&scene).unwrap();
    // Outside a checkout the schema is written beside the scene, so that the directive leads somewhere.
    assert!(text.starts_with("#:schema ./scene.schema.json\n"), "{text}");
    assert_eq!(std::fs::read_to_string(dir.path().join("scene.schema.json")).unwrap(), scene_schema_text());
    assert!(xcheck(&["validate", scene.to_str().unwrap()]).status.success());
    let (code, _, taplo_text) = taplo_check(std::slice::from_ref(&scene), None);
    assert_eq!(code, 0, "{taplo_text}");
    let run_out = dir.path().join("out");
    let run = xcheck(&["run", scene.to_str().unwrap(), "--out", run_out.to_str().unwrap(), "--no-report"]);
    assert!(run.status.success());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run_out.join("my-disk/summary.json")).unwrap()).unwrap();
    assert!(!summary["analytic"]["impacts"].as_array().unwrap().is_empty(), "the starting scene has impacts");
    assert_eq!(summary["engines"].as_array().unwrap().len(), impact_xcheck::engine::built().len());
    // Never overwrites.
    std::fs::write(&scene, "edited").unwrap();
    let again = xcheck(&["new", "my-disk", "--dir", d]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("refusing to overwrite"));
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), "edited");
    // A copy of a reference scene under a new name, its comments kept.
    let copy = xcheck(&["new", "my-bounce", "--from", "reference/scenes/bouncing-disk.toml", "--dir", d]);
    assert_eq!(copy.status.code(), Some(0));
    let text = std::fs::read_to_string(dir.path().join("my-bounce.toml")).unwrap();
    println!("{text}");
    assert!(text.starts_with("#:schema ./scene.schema.json\n") && text.contains("name = \"my-bounce\""));
    assert!(text.contains("# A disk dropped from rest onto a floor") && text.matches("#:schema").count() == 1);
    assert!(Scene::load(&dir.path().join("my-bounce.toml")).is_ok());
    // A name that is not a scene name.
    assert_eq!(xcheck(&["new", "../escape", "--dir", d]).status.code(), Some(2));
    // Inside a checkout the directive leads to the committed schema, and no copy of it is written.
    let inside = tempfile::tempdir_in(root().join("target")).unwrap();
    let out = xcheck(&["new", "here", "--dir", inside.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let text = std::fs::read_to_string(inside.path().join("here.toml")).unwrap();
    assert!(text.starts_with("#:schema ../../reference/scene.schema.json\n"), "{text}");
    assert!(!inside.path().join("scene.schema.json").exists());
}

/// Issue 29: `new --from` dropped every line starting `#:schema`, one inside a multi-line string too (the copy
/// then lost a line of its description). Only a first-line directive is replaced; a CRLF source gives a CRLF copy.
#[test]
fn new_from_replaces_only_a_first_line_directive() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(root().join("reference/scenes/bouncing-disk.toml")).unwrap();
    let line = base.lines().find(|l| l.starts_with("description = ")).unwrap();
    let text = base.replacen(line, "description = \"\"\"\n#:schema is a line of this text\nDisk dropped.\"\"\"", 1);
    for (name, source) in [("lf", text.clone()), ("crlf", text.replace('\n', "\r\n"))] {
        let from = dir.path().join(format!("source-{name}.toml"));
        std::fs::write(&from, &source).unwrap();
        let d = dir.path().join("out");
        let out = xcheck(&["new", name, "--from", from.to_str().unwrap(), "--dir", d.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        let copy = std::fs::read_to_string(d.join(format!("{name}.toml"))).unwrap();
        println!("{name}:\n{copy}");
        let end = if name == "crlf" { "\r\n" } else { "\n" };
        assert!(copy.starts_with(&format!("#:schema ./scene.schema.json{end}")), "{copy}");
        assert_eq!(copy.matches("#:schema").count(), 2, "the directive, and the string's line");
        assert_eq!(copy.matches('\n').count(), copy.matches(end).count(), "one kind of line end");
        let scene = Scene::load(&d.join(format!("{name}.toml"))).unwrap();
        assert_eq!(scene.description, "#:schema is a line of this text\nDisk dropped.");
    }
}

/// A scene in the former `[engine]` layout (rapier2d's settings and `ccd` directly under `[engine]`) still
/// validates and runs, with a note per former key naming the field that replaced it; the new layout has none.
#[test]
fn the_former_engine_layout_loads_with_a_note_per_key() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(root().join("reference/scenes/bouncing-disk.toml")).unwrap();
    let old = dir.path().join("old.toml");
    std::fs::write(&old, base.clone() + "\n[engine]\nprecision = \"f32\"\nccd = true\n").unwrap();
    let out = xcheck(&["validate", old.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(out.status.success(), "{text}");
    assert!(text.contains("`engine.precision` is deprecated: write `engine.rapier2d.precision`"), "{text}");
    assert!(text.contains("`engine.ccd` is deprecated: write `engine.rapier2d.ccd` and `engine.box2d.ccd`"), "{text}");
    let new = dir.path().join("new.toml");
    std::fs::write(&new, base + "\n[engine.rapier2d]\nprecision = \"f32\"\nccd = true\n\n[engine.box2d]\nccd = true\n")
        .unwrap();
    let out = xcheck(&["validate", new.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(out.status.success() && !text.contains("note:"), "{text}");
    let (a, b) = (Scene::load(&old).unwrap(), Scene::load(&new).unwrap());
    assert_eq!(a.engine.own, b.engine.own, "the two layouts give one scene");
}
