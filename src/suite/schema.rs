//! `xcheck schema [-o FILE] [--fields]`: the scene file's JSON Schema, or the table of every field, printed or
//! written to a file that holds nothing else.

use std::path::{Path, PathBuf};

use crate::scene::schema;
use crate::Error;

/// What `xcheck schema` was asked for.
#[derive(Clone, Debug, Default)]
pub struct SchemaSettings {
    /// The file to write (`None`: standard output).
    pub out: Option<PathBuf>,
    /// The Markdown table of every field instead of the JSON Schema.
    pub fields: bool,
}

/// What `xcheck schema` produced.
#[derive(Clone, Debug)]
pub enum SchemaOutcome {
    /// The text, for standard output.
    Printed(String),
    /// The file written.
    Written(PathBuf),
}

/// The schema (or the field table) as text, or written to `-o FILE`. The file is refused (exit 2, nothing
/// written) when it is a folder, a symbolic link, a device or a FIFO, or when it holds something other than
/// what this command writes (a scene, a gate file, another program's file): only a new path, an empty file or
/// an earlier output of `xcheck schema` of the same kind is replaced.
pub fn schema(settings: &SchemaSettings) -> Result<SchemaOutcome, Error> {
    let text = if settings.fields { schema::fields_markdown() } else { schema::scene_schema_text() };
    let Some(out) = &settings.out else { return Ok(SchemaOutcome::Printed(text)) };
    super::check_output("-o", out, &[])?;
    let kind = if settings.fields {
        "field table (an earlier output of `xcheck schema --fields`)"
    } else {
        "JSON Schema (an earlier output of `xcheck schema`)"
    };
    if let Some(held) = held_other_than_ours(out, settings.fields) {
        return Err(Error::Input(format!(
            "-o {}: holds {held} that are not a {kind}: refusing to replace it (remove it first, or choose \
             another path)",
            out.display()
        )));
    }
    crate::files::write_atomic(out, text.as_bytes()).map_err(Error::write(out))?;
    Ok(SchemaOutcome::Written(out.clone()))
}

/// How many bytes an existing file at `path` holds, when it is not empty and not what this command writes: a
/// JSON Schema (an object with `type` and `properties`), or with `fields` the field table (its header line).
fn held_other_than_ours(path: &Path, fields: bool) -> Option<String> {
    let bytes = std::fs::metadata(path).ok()?.len();
    // The schema is about 60 kB: a file too large to be read as one is not one.
    let Ok(text) = crate::files::read_text(path, crate::files::MAX_SCENE_BYTES) else {
        return Some(format!("{bytes} bytes"));
    };
    let ours = text.trim().is_empty()
        || if fields {
            text.lines().next() == schema::fields_markdown().lines().next()
        } else {
            serde_json::from_str::<serde_json::Value>(&text)
                .is_ok_and(|v| v.get("type").is_some() && v.get("properties").is_some_and(|p| p.is_object()))
        };
    (!ours).then(|| format!("{bytes} bytes"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression (issue 29): `schema -o` replaced a scene file, wrote through a symbolic link and replaced a
    /// device with a regular file. It replaces only its own earlier outputs.
    #[test]
    fn schema_replaces_only_its_own_earlier_output() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("scene.schema.json");
        let settings = |out: &Path, fields| SchemaSettings { out: Some(out.to_path_buf()), fields };
        // New, then again over itself; the table likewise.
        for _ in 0..2 {
            assert!(matches!(schema(&settings(&out, false)), Ok(SchemaOutcome::Written(_))));
        }
        let table = dir.path().join("fields.md");
        std::fs::write(&table, "").unwrap();
        for _ in 0..2 {
            schema(&settings(&table, true)).unwrap();
        }
        let written = std::fs::read_to_string(&out).unwrap();
        let scene = dir.path().join("disk.toml");
        let scene_text = "name = \"disk\"\n[body]\nmass = 1.0\n";
        std::fs::write(&scene, scene_text).unwrap();
        let link = dir.path().join("link.json");
        std::os::unix::fs::symlink(&out, &link).unwrap();
        let cases: [(&Path, bool, &str); 6] = [
            (&scene, false, "holds 32 bytes that are not a JSON Schema (an earlier output of `xcheck schema`)"),
            (&table, false, "that are not a JSON Schema"),
            (&out, true, "that are not a field table (an earlier output of `xcheck schema --fields`)"),
            (&link, false, "is a symbolic link"),
            (Path::new("/dev/null"), false, "is a special file"),
            (dir.path(), false, "is a folder"),
        ];
        for (path, fields, expected) in cases {
            let e = schema(&settings(path, fields)).unwrap_err();
            println!("{e}");
            assert_eq!(e.exit_code(), 2);
            assert!(e.to_string().contains(expected), "{e}");
        }
        assert_eq!(std::fs::read_to_string(&scene).unwrap(), scene_text, "the scene is as it was");
        assert_eq!(std::fs::read_to_string(&out).unwrap(), written);
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    }
}
