//! The scene file's JSON Schema (draft 2020-12), generated from the serde types of `scene::file` (their doc
//! comments are the descriptions, their serde defaults the defaults) with the static ranges of
//! [`super::limits::field_ranges`] as `minimum` / `maximum` and, in words, in each field's description. Editors
//! that speak JSON Schema for TOML (taplo: VS Code's Even Better TOML, Zed, Helix) complete and check a scene
//! against it; `reference/scene.schema.json` is this schema, committed (a test keeps the two equal).

use schemars::generate::SchemaSettings;
use serde_json::{json, Value};

use super::file::SceneFile;
use super::limits::field_ranges;
use crate::engine_settings::OwnSettings;

/// The schema's `$id`: where the repository keeps it.
pub const SCHEMA_ID: &str = "https://github.com/impact-xcheck/impact-xcheck/reference/scene.schema.json";

/// The scene file's JSON Schema.
pub fn scene_schema() -> Value {
    let schema = SchemaSettings::draft2020_12().into_generator().into_root_schema_for::<SceneFile>();
    let mut v = schema.to_value();
    drop_null(&mut v);
    if let Some(root) = v.as_object_mut() {
        root.insert("$id".into(), json!(SCHEMA_ID));
        root.insert("title".into(), json!("impact-xcheck scene"));
    }
    // Each engine setting says why its default is what it is (its field table's reason).
    for (_, f) in OwnSettings::all_fields() {
        let segments: Vec<&str> = f.path.split('.').collect();
        for ptr in pointers(&v, String::new(), &segments) {
            let node = v.pointer_mut(&ptr).and_then(Value::as_object_mut).expect("a pointer found in the schema");
            let description = node.get("description").and_then(Value::as_str).unwrap_or("").to_string();
            node.insert("description".into(), json!(format!("{description} Its default: {}.", f.why).trim()));
        }
    }
    for r in field_ranges() {
        let segments: Vec<&str> = r.field.split('.').collect();
        for ptr in pointers(&v, String::new(), &segments) {
            let node = v.pointer_mut(&ptr).and_then(Value::as_object_mut).expect("a pointer found in the schema");
            let expected = format!("Expected: {}.", r.expected());
            let description = node.get("description").and_then(Value::as_str).unwrap_or("").to_string();
            node.insert("description".into(), json!(format!("{description} {expected}").trim()));
            // A range applies to an array's numbers (`half_extents`), or to its arrays' (`points`).
            let mut target = ptr.clone();
            while v.pointer(&target).and_then(|n| n.get("type")) == Some(&json!("array")) {
                target.push_str("/items");
            }
            let numbers = v.pointer_mut(&target).and_then(Value::as_object_mut).expect("items");
            numbers.remove("minimum");
            numbers.remove("exclusiveMinimum");
            if r.min.is_finite() {
                let key = if r.min_open { "exclusiveMinimum" } else { "minimum" };
                numbers.insert(key.into(), number(r.min));
            }
            if r.max.is_finite() {
                numbers.insert("maximum".into(), number(r.max));
            }
        }
    }
    v
}

/// The schema as the committed file holds it: pretty JSON and a final newline.
pub fn scene_schema_text() -> String {
    serde_json::to_string_pretty(&scene_schema()).expect("a schema serializes") + "\n"
}

/// The scene-format reference's table of every field (docs/scene-format.md, "Every field"), from the schema:
/// field, type, default, what is expected, and what it is.
pub fn fields_markdown() -> String {
    let s = scene_schema();
    let mut rows = vec!["| field | type | default | description |".to_string(), "|---|---|---|---|".to_string()];
    walk(&s, &s, "", &mut rows);
    rows.join("\n") + "\n"
}

/// Adds a row for each property below `node` (named `prefix.`), through `$ref`, arrays and the shape's kinds.
fn walk(root: &Value, node: &Value, prefix: &str, rows: &mut Vec<String>) {
    let node = resolve(root, node);
    if let Some(Value::Array(variants)) = node.get("oneOf") {
        for v in variants {
            walk(root, v, prefix, rows);
        }
        return;
    }
    let Some(props) = node.get("properties").and_then(Value::as_object) else { return };
    let required: Vec<&str> =
        node.get("required").and_then(Value::as_array).into_iter().flatten().filter_map(Value::as_str).collect();
    for (name, p) in props {
        let field = format!("{prefix}{name}");
        let target = resolve(root, p);
        let kind = type_name(root, p);
        let default = match (p.get("default"), required.contains(&name.as_str())) {
            (Some(Value::Object(_)), _) => "its fields'".into(),
            (Some(d), _) => format!("`{}`", d.to_string().replace('|', "\\|")),
            (None, true) => "required".into(),
            (None, false) => "none".into(),
        };
        let description = p
            .get("description")
            .or_else(|| target.get("description"))
            .and_then(Value::as_str)
            .unwrap_or("")
            .replace('\n', " ")
            .replace('|', "\\|");
        let constant = p.get("const").or_else(|| p.get("enum").filter(|_| name == "kind"));
        let row_kind = match constant {
            Some(c) if name == "kind" => {
                format!("`{}`", c.as_str().or_else(|| c.get(0).and_then(Value::as_str)).unwrap_or(""))
            }
            _ => kind,
        };
        rows.push(format!("| `{field}` | {row_kind} | {default} | {description} |"));
        let inner =
            if target.get("type") == Some(&json!("array")) { target.get("items").unwrap_or(target) } else { target };
        if inner.get("properties").is_some() || inner.get("oneOf").is_some() || inner.get("$ref").is_some() {
            let sep = if target.get("type") == Some(&json!("array")) { "[]." } else { "." };
            walk(root, inner, &format!("{field}{sep}"), rows);
        }
    }
}

fn resolve<'a>(root: &'a Value, node: &'a Value) -> &'a Value {
    match node.get("$ref").and_then(Value::as_str) {
        Some(r) => root.pointer(r.trim_start_matches('#')).map_or(node, |n| resolve(root, n)),
        None => node,
    }
}

/// A schema type in words for the table.
fn type_name(root: &Value, node: &Value) -> String {
    let n = resolve(root, node);
    if let Some(Value::Array(names)) = n.get("enum") {
        return names.iter().filter_map(Value::as_str).map(|s| format!("`{s}`")).collect::<Vec<_>>().join(" \\| ");
    }
    if let Some(Value::Array(variants)) = n.get("oneOf") {
        // A unit enum with documented values: a `const` per variant.
        let names: Vec<&str> = variants.iter().filter_map(|v| v.get("const").and_then(Value::as_str)).collect();
        if names.len() == variants.len() {
            return names.iter().map(|s| format!("`{s}`")).collect::<Vec<_>>().join(" \\| ");
        }
        return "table (by `kind`)".into();
    }
    match n.get("type").and_then(Value::as_str) {
        Some("array") => match n.get("items") {
            Some(items) if n.get("minItems").is_some() && n.get("minItems") == n.get("maxItems") => {
                format!("{} {}s", n["minItems"], type_name(root, items))
            }
            Some(items) => format!("array of {}", type_name(root, items)),
            None => "array".into(),
        },
        Some("object") => "table".into(),
        Some("integer") => "integer".into(),
        Some(t) => t.to_string(),
        None => "value".into(),
    }
}

/// `x` as JSON: whole numbers as integers (an integer field's bound stays an integer).
fn number(x: f64) -> Value {
    if x.fract() == 0.0 && x.abs() < 9e15 {
        json!(x as i64)
    } else {
        json!(x)
    }
}

/// TOML has no null: an optional field is one that may be left out, so `null` goes from every type list and
/// `anyOf`.
fn drop_null(v: &mut Value) {
    match v {
        Value::Object(m) => {
            if let Some(Value::Array(types)) = m.get_mut("type") {
                types.retain(|t| t != "null");
                if types.len() == 1 {
                    let only = types[0].clone();
                    m.insert("type".into(), only);
                }
            }
            if let Some(Value::Array(any)) = m.get_mut("anyOf") {
                any.retain(|s| s != &json!({"type": "null"}));
                if any.len() == 1 {
                    let only = any.remove(0);
                    m.remove("anyOf");
                    if let Value::Object(o) = only {
                        for (k, x) in o {
                            m.entry(k).or_insert(x);
                        }
                    }
                }
            }
            m.values_mut().for_each(drop_null);
        }
        Value::Array(a) => a.iter_mut().for_each(drop_null),
        _ => {}
    }
}

/// JSON pointers of the schema nodes of field `segments` below the node at `at` (through `$ref`, the variants of
/// `oneOf` / `anyOf` and the items of arrays): one per variant that has the field.
pub fn pointers(schema: &Value, at: String, segments: &[&str]) -> Vec<String> {
    let Some(node) = schema.pointer(&at) else { return Vec::new() };
    if let Some(r) = node.get("$ref").and_then(Value::as_str) {
        if node.get("properties").is_none() {
            return pointers(schema, r.trim_start_matches('#').to_string(), segments);
        }
    }
    let Some((first, rest)) = segments.split_first() else { return vec![at] };
    let mut out = Vec::new();
    for key in ["oneOf", "anyOf", "allOf"] {
        if let Some(Value::Array(variants)) = node.get(key) {
            for i in 0..variants.len() {
                out.extend(pointers(schema, format!("{at}/{key}/{i}"), segments));
            }
        }
    }
    if node.get("properties").and_then(|p| p.get(*first)).is_some() {
        out.extend(pointers(schema, format!("{at}/properties/{first}"), rest));
    } else if node.get("items").is_some() {
        out.extend(pointers(schema, format!("{at}/items"), segments));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_static_range_is_in_the_schema_with_its_words() {
        let s = scene_schema();
        for r in field_ranges() {
            let segments: Vec<&str> = r.field.split('.').collect();
            let found = pointers(&s, String::new(), &segments);
            println!("{} -> {found:?}", r.field);
            assert!(!found.is_empty(), "{} is not in the schema", r.field);
            for p in found {
                let d = s.pointer(&p).unwrap()["description"].as_str().unwrap();
                assert!(d.contains(&r.expected()), "{}: {d}", r.field);
            }
        }
    }
}
