//! `xcheck new NAME [--from SCENE]`: a scene file to start from, that validates and runs, written where it
//! overwrites nothing.

use std::path::{Component, Path, PathBuf};

use crate::scene::{limits, schema, template, Scene};
use crate::Error;

/// What `xcheck new` was asked for.
#[derive(Clone, Debug)]
pub struct NewSettings {
    /// The scene's name: its file is `NAME.toml`.
    pub name: String,
    /// A scene to copy (under the new name) instead of the starting one.
    pub from: Option<PathBuf>,
    /// The folder to write into.
    pub dir: PathBuf,
}

/// Where the schema is kept in a checkout of this project.
const SCHEMA_IN_CHECKOUT: &str = "reference/scene.schema.json";

/// Writes `DIR/NAME.toml` (and, outside a checkout, `DIR/scene.schema.json` for the editor); returns the files
/// written. Refuses a name that is not a scene name and a file that exists.
pub fn new_scene(s: &NewSettings) -> Result<Vec<PathBuf>, Error> {
    limits::check_name(&s.name).map_err(|(_, expected, found)| Error::Flag { flag: "NAME", expected, found })?;
    std::fs::create_dir_all(&s.dir).map_err(Error::write(&s.dir))?;
    let path = s.dir.join(format!("{}.toml", s.name));
    if std::fs::symlink_metadata(&path).is_ok() {
        return Err(Error::Input(format!(
            "{} exists: refusing to overwrite it (choose another name or --dir)",
            path.display()
        )));
    }
    let mut written = Vec::new();
    let directive_path = match find_checkout_schema(&s.dir) {
        Some(rel) => rel,
        None => {
            let local = s.dir.join("scene.schema.json");
            if std::fs::symlink_metadata(&local).is_err() {
                crate::files::write_atomic(&local, schema::scene_schema_text().as_bytes())
                    .map_err(Error::write(&local))?;
                written.push(local);
            }
            "./scene.schema.json".to_string()
        }
    };
    let text = match &s.from {
        None => template::starting_scene(&s.name, &directive_path),
        Some(from) => copy_of(from, &s.name, &directive_path)?,
    };
    // What is written validates (the copy of a valid scene, or the starting scene).
    Scene::parse(&text, &path)?;
    crate::files::write_atomic(&path, text.as_bytes()).map_err(Error::write(&path))?;
    written.insert(0, path);
    Ok(written)
}

/// The scene `from` (validated first) under `name`, its comments kept, with the schema directive on top.
fn copy_of(from: &Path, name: &str, directive_path: &str) -> Result<String, Error> {
    Scene::load(from)?;
    let text = crate::files::read_text(from, crate::files::MAX_SCENE_BYTES)
        .map_err(|e| Error::InputFile { path: from.to_path_buf(), message: e.to_string() })?;
    let mut doc: toml_edit::DocumentMut = text
        .parse()
        .map_err(|e: toml_edit::TomlError| Error::InputFile { path: from.to_path_buf(), message: e.to_string() })?;
    let decor = doc.get("name").and_then(|i| i.as_value()).map(|v| v.decor().clone());
    let mut value = toml_edit::Value::from(name);
    if let Some(d) = decor {
        *value.decor_mut() = d;
    }
    // In place, so that the key keeps the comments above it.
    match doc.get_mut("name") {
        Some(item) => *item = toml_edit::Item::Value(value),
        None => {
            doc.insert("name", toml_edit::Item::Value(value));
        }
    }
    let text = doc.to_string();
    Ok(with_directive(&text, &template::schema_directive(directive_path)))
}

/// `text` with `directive` as its first line: in place of the directive it starts with, if it does (a line of
/// a multi-line string that reads like one is the string's, and stays). A text with CRLF line ends (the
/// source's, of which toml_edit keeps only some) is written with CRLF throughout.
fn with_directive(text: &str, directive: &str) -> String {
    let body = match text.split_once('\n') {
        Some((first, rest)) if first.starts_with("#:schema") => rest,
        None if text.starts_with("#:schema") => "",
        _ => text,
    };
    let lf = format!("{directive}\n{}", body.replace("\r\n", "\n"));
    if text.contains("\r\n") {
        lf.replace('\n', "\r\n")
    } else {
        lf
    }
}

/// The path from `dir` to the schema of the checkout `dir` lies in, if it lies in one.
fn find_checkout_schema(dir: &Path) -> Option<String> {
    let dir = dir.canonicalize().ok()?;
    let root = dir.ancestors().find(|a| a.join(SCHEMA_IN_CHECKOUT).is_file())?;
    let below = dir.strip_prefix(root).ok()?;
    let ups = below.components().filter(|c| matches!(c, Component::Normal(_))).count();
    let mut rel = String::new();
    for _ in 0..ups {
        rel.push_str("../");
    }
    if rel.is_empty() {
        rel.push_str("./");
    }
    Some(format!("{rel}{SCHEMA_IN_CHECKOUT}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression (issue 29): every line starting `#:schema` was dropped, one inside a multi-line string too.
    #[test]
    fn only_a_first_line_directive_is_replaced() {
        let text = "#:schema ../old.json\nname = \"a\"\ndescription = \"\"\"\n#:schema not a directive\n\"\"\"\n";
        let out = with_directive(text, "#:schema ./scene.schema.json");
        println!("{out}");
        assert_eq!(out, text.replacen("../old.json", "./scene.schema.json", 1));
        let plain = "name = \"a\"\r\ndescription = \"\"\"\r\n#:schema kept\r\n\"\"\"\n";
        let crlf = "name = \"a\"\r\ndescription = \"\"\"\r\n#:schema kept\r\n\"\"\"\r\n";
        assert_eq!(with_directive(plain, "#:schema s.json"), format!("#:schema s.json\r\n{crlf}"));
    }
}
