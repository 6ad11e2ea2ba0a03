//! The structural check of a scene file against its JSON Schema ([`super::schema`]): every unknown field (with
//! the nearest known one), missing field, wrong type, value out of its static range or unknown name, all at
//! once and each at its line and column, in the words [`super::limits::FIELD_RANGES`] and the schema's
//! descriptions use. What the schema cannot say (a range that depends on another field, a convex polygon, a
//! body clear of its lines) is [`super::validate`]'s.

use std::cell::OnceCell;
use std::ops::Range;
use std::sync::OnceLock;

use jsonschema::error::ValidationErrorKind;
use jsonschema::paths::LocationSegment;
use serde_json::Value;

use super::limits::field_range;
use super::schema::{pointers, scene_schema};

/// One structural error: field, what was expected, what was found, and where (a byte span of the text).
pub struct StructuralError {
    pub field: String,
    pub expected: String,
    pub found: String,
    pub span: Option<Range<usize>>,
    /// A field the schema does not know (every one of a table is one kind of error, see [`super::errors::kind`]).
    pub unknown: bool,
}

fn schema() -> &'static Value {
    static SCHEMA: OnceLock<Value> = OnceLock::new();
    SCHEMA.get_or_init(scene_schema)
}

fn validator() -> &'static jsonschema::Validator {
    static VALIDATOR: OnceLock<jsonschema::Validator> = OnceLock::new();
    VALIDATOR.get_or_init(|| jsonschema::validator_for(schema()).expect("the scene schema compiles"))
}

/// A segment of a field's path.
#[derive(Clone, Debug, PartialEq)]
enum Segment {
    Key(String),
    Index(usize),
}

/// `body.shape.points[1][0]`.
fn field_name(path: &[Segment]) -> String {
    let mut s = String::new();
    for p in path {
        match p {
            Segment::Key(k) if s.is_empty() => s.push_str(k),
            Segment::Key(k) => {
                s.push('.');
                s.push_str(k);
            }
            Segment::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// The schema nodes of the field at `path` (an index steps into the array's `items`).
fn schema_nodes(path: &[Segment]) -> Vec<&'static Value> {
    let s = schema();
    let mut at = vec![String::new()];
    for seg in path {
        at = at
            .into_iter()
            .flat_map(|p| match seg {
                Segment::Key(k) => pointers(s, p, &[k.as_str()]),
                // With no field left, `pointers` resolves the node's `$ref`: then into its items.
                Segment::Index(_) => pointers(s, p, &[])
                    .into_iter()
                    .map(|q| format!("{q}/items"))
                    .filter(|q| s.pointer(q).is_some())
                    .collect(),
            })
            .collect();
    }
    at.iter().flat_map(|p| pointers(s, p.clone(), &[])).filter_map(|p| s.pointer(&p)).collect()
}

/// What a schema type is, in words.
fn type_words(node: Option<&Value>) -> String {
    let t = node.and_then(|n| n.get("type")).and_then(Value::as_str).unwrap_or("");
    match t {
        "number" => "a number (f64)".into(),
        "integer" => "a whole number >= 0".into(),
        "string" => match node.and_then(|n| n.get("enum")).and_then(Value::as_array) {
            Some(names) => one_of(names.iter().filter_map(Value::as_str)),
            None => "a string".into(),
        },
        "boolean" => "true or false".into(),
        "array" => match (node.and_then(|n| n.get("minItems")), node.and_then(|n| n.get("maxItems"))) {
            (Some(a), Some(b)) if a == b => format!("an array of {a} numbers"),
            _ => "an array".into(),
        },
        "object" => "a table (`[name]` or `{ key = value, ... }`), with named fields".into(),
        _ => "a value of the documented kind".into(),
    }
}

fn one_of<'a>(names: impl Iterator<Item = &'a str>) -> String {
    format!("one of {}", names.map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", "))
}

/// The known name nearest to `typo`, if it is near enough to be what was meant (as Cargo suggests: a few edits,
/// relative to the name's length).
pub fn nearest<'a>(typo: &str, known: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (typo.chars().count() / 3).max(1);
    known
        .map(|k| (strsim::damerau_levenshtein(typo, k), k))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

/// Every structural error of `text` (valid TOML, read as `table`), in the order of the file.
pub fn errors(text: &str, table: &toml::Table) -> Vec<StructuralError> {
    let instance = serde_json::to_value(table).unwrap_or(Value::Null);
    // A valid scene (every run's) needs no spans: the second parse, for them, only on an error.
    if validator().is_valid(&instance) {
        return Vec::new();
    }
    let doc = toml_edit::Document::parse(text).ok();
    let spans = |path: &[Segment], key: bool| doc.as_ref().and_then(|d| span_of(d.as_table(), path, key));
    let mut out = Vec::new();
    collect(validator(), &instance, &[], &mut out, &spans, text);
    out.sort_by_key(|e| e.span.as_ref().map_or(usize::MAX, |s| s.start));
    out.dedup_by(|a, b| a.field == b.field && a.expected == b.expected);
    out
}

type Spans<'a> = dyn Fn(&[Segment], bool) -> Option<Range<usize>> + 'a;

fn collect(
    validator: &jsonschema::Validator,
    instance: &Value,
    prefix: &[Segment],
    out: &mut Vec<StructuralError>,
    spans: &Spans<'_>,
    text: &str,
) {
    for e in validator.iter_errors(instance) {
        let mut path = prefix.to_vec();
        path.extend(e.instance_path().iter().map(|s| match s {
            LocationSegment::Property(p) => Segment::Key(p.to_string()),
            LocationSegment::Index(i) => Segment::Index(i),
        }));
        let field = field_name(&path);
        let source = || {
            spans(&path, false)
                .and_then(|s| text.get(s))
                .map(|s| s.lines().next().unwrap_or("").trim().to_string())
                .unwrap_or_else(|| e.instance().to_string())
        };
        let node = schema_nodes(&path).into_iter().next();
        let ranged = || field_range(&field).map(|r| r.expected());
        let push = |out: &mut Vec<StructuralError>, field: String, expected: String, found: String, span| {
            out.push(StructuralError { field, expected, found, span, unknown: false })
        };
        match e.kind() {
            ValidationErrorKind::AdditionalProperties { unexpected } => {
                let known: Vec<&str> = schema_nodes(&path)
                    .into_iter()
                    .filter_map(|n| n.get("properties").and_then(Value::as_object))
                    .flat_map(|p| p.keys().map(String::as_str))
                    .collect();
                let expected = one_of(known.iter().copied());
                for u in unexpected {
                    let mut at = path.clone();
                    at.push(Segment::Key(u.clone()));
                    let hint =
                        nearest(u, known.iter().copied()).map_or(String::new(), |k| format!(", did you mean `{k}`?"));
                    let found = format!("unknown field `{u}`{hint}");
                    let (field, span) = (field_name(&at), spans(&at, true));
                    out.push(StructuralError { field, expected: expected.clone(), found, span, unknown: true });
                }
            }
            ValidationErrorKind::Required { property } => {
                let mut at = path.clone();
                at.push(Segment::Key(property.as_str().unwrap_or("").to_string()));
                push(out, field_name(&at), "this required field".into(), "nothing".into(), spans(&path, true));
            }
            ValidationErrorKind::Type { .. } => {
                // NaN and infinities are TOML floats but not JSON numbers: they arrive here as null.
                let expected = if e.instance().is_null() {
                    ranged().unwrap_or_else(|| "a finite number".into())
                } else {
                    type_words(node)
                };
                push(out, field.clone(), expected, source(), spans(&path, false));
            }
            ValidationErrorKind::Minimum { limit }
            | ValidationErrorKind::Maximum { limit }
            | ValidationErrorKind::ExclusiveMinimum { limit }
            | ValidationErrorKind::ExclusiveMaximum { limit } => {
                let expected = ranged().unwrap_or_else(|| format!("a value within {limit}"));
                push(out, field.clone(), expected, source(), spans(&path, false));
            }
            ValidationErrorKind::Enum { options } => {
                let names: Vec<&str> = options.as_array().into_iter().flatten().filter_map(Value::as_str).collect();
                let given = e.instance().as_str().unwrap_or("");
                let hint =
                    nearest(given, names.iter().copied()).map_or(String::new(), |k| format!(", did you mean `{k}`?"));
                let found = format!("unknown name {}{hint}", source());
                push(out, field.clone(), one_of(names.iter().copied()), found, spans(&path, false));
            }
            ValidationErrorKind::MinItems { limit } | ValidationErrorKind::MaxItems { limit } => {
                let n = e.instance().as_array().map_or(0, Vec::len);
                let fixed = node.is_some_and(|n| n.get("minItems").is_some() && n.get("minItems") == n.get("maxItems"));
                let (expected, found) = match (fixed, e.kind()) {
                    (true, _) => (type_words(node), format!("{n} numbers")),
                    (false, ValidationErrorKind::MinItems { .. }) => {
                        (format!("at least {limit} entries (one `[[{field}]]` table each)"), n.to_string())
                    }
                    (false, _) => (format!("at most {limit} entries"), n.to_string()),
                };
                push(out, field.clone(), expected, found, spans(&path, false));
            }
            ValidationErrorKind::OneOfNotValid { .. } => {
                shape(instance_at(instance, prefix, &path), &path, out, spans, text)
            }
            _ => push(out, field.clone(), e.to_string(), source(), spans(&path, false)),
        }
    }
}

/// The value at `path` of the document whose part at `prefix` is `instance`.
fn instance_at<'a>(instance: &'a Value, prefix: &[Segment], path: &[Segment]) -> &'a Value {
    path[prefix.len()..].iter().fold(instance, |v, s| match s {
        Segment::Key(k) => &v[k.as_str()],
        Segment::Index(i) => &v[*i],
    })
}

/// A shape (the one `oneOf` of the schema, tagged by `kind`): checked against the variant its `kind` names, so
/// that the errors are that variant's fields, not "matches none of the shapes".
fn shape(instance: &Value, path: &[Segment], out: &mut Vec<StructuralError>, spans: &Spans<'_>, text: &str) {
    let field = field_name(path);
    let Some(node) = schema_nodes(path).into_iter().next() else { return };
    let variants = node.get("oneOf").and_then(Value::as_array).cloned().unwrap_or_default();
    let kind_of = |v: &Value| {
        let k = &v["properties"]["kind"];
        k.get("const").or_else(|| k.get("enum").and_then(|e| e.get(0))).and_then(Value::as_str).map(str::to_string)
    };
    let kinds: Vec<String> = variants.iter().filter_map(kind_of).collect();
    let mut at = path.to_vec();
    at.push(Segment::Key("kind".into()));
    let Some(kind) = instance.get("kind").and_then(Value::as_str) else {
        let found = if instance.is_object() { "nothing".into() } else { instance.to_string() };
        let expected = format!("a `kind`: {}", one_of(kinds.iter().map(String::as_str)));
        out.push(StructuralError { field: field_name(&at), expected, found, span: spans(path, true), unknown: false });
        return;
    };
    let Some(variant) = variants.iter().find(|v| kind_of(v).as_deref() == Some(kind)) else {
        let hint =
            nearest(kind, kinds.iter().map(String::as_str)).map_or(String::new(), |k| format!(", did you mean `{k}`?"));
        out.push(StructuralError {
            field: field_name(&at),
            expected: one_of(kinds.iter().map(String::as_str)),
            found: format!("unknown kind `{kind}`{hint}"),
            span: spans(&at, false),
            unknown: false,
        });
        return;
    };
    let mut alone = variant.clone();
    alone["$defs"] = schema()["$defs"].clone();
    match jsonschema::validator_for(&alone) {
        Ok(v) => collect(&v, instance, path, out, spans, text),
        Err(e) => out.push(StructuralError {
            field,
            expected: e.to_string(),
            found: String::new(),
            span: None,
            unknown: false,
        }),
    }
}

/// The places of fields in a scene text, its TOML document parsed once (on the first lookup).
pub struct FieldSpans<'a> {
    text: &'a str,
    doc: OnceCell<Option<toml_edit::Document<&'a str>>>,
}

impl<'a> FieldSpans<'a> {
    /// The fields of `text`.
    pub fn new(text: &'a str) -> Self {
        FieldSpans { text, doc: OnceCell::new() }
    }

    /// The byte span of field `field` (as errors name it: `obstacles[1].motion.frequency`): where it is written,
    /// or else where the nearest table around it is (a missing field is missing from its table).
    pub fn span(&self, field: &str) -> Option<Range<usize>> {
        let mut path = Vec::new();
        for part in field.split('.') {
            let (key, indices) = part.split_once('[').map_or((part, ""), |(k, rest)| (k, rest));
            path.push(Segment::Key(key.to_string()));
            for i in indices.split('[').filter(|s| !s.is_empty()) {
                path.push(Segment::Index(i.trim_end_matches(']').parse().ok()?));
            }
        }
        let doc = self.doc.get_or_init(|| toml_edit::Document::parse(self.text).ok()).as_ref()?;
        (1..=path.len()).rev().find_map(|n| span_of(doc.as_table(), &path[..n], n < path.len()))
    }
}

/// The byte span of the value (or, with `key`, the key) at `path` in a parsed document.
fn span_of(root: &toml_edit::Table, path: &[Segment], key: bool) -> Option<Range<usize>> {
    use toml_edit::{Item, Value as T};
    /// A place in the document: a table's item, or a value inside an inline table or array.
    #[derive(Clone, Copy)]
    enum Node<'a> {
        Table(&'a toml_edit::Table),
        Item(&'a Item),
        Value(&'a T),
    }
    let mut node = Node::Table(root);
    let mut key_span: Option<Range<usize>> = None;
    for seg in path {
        let next = match (seg, node) {
            (Segment::Key(k), Node::Table(t) | Node::Item(Item::Table(t))) => {
                let (kk, it) = t.get_key_value(k)?;
                key_span = kk.span();
                Node::Item(it)
            }
            (Segment::Key(k), Node::Item(Item::Value(T::InlineTable(t))) | Node::Value(T::InlineTable(t))) => {
                let (kk, it) = t.get_key_value(k)?;
                key_span = kk.span();
                Node::Item(it)
            }
            (Segment::Index(i), Node::Item(Item::ArrayOfTables(a))) => Node::Table(a.get(*i)?),
            (Segment::Index(i), Node::Item(Item::Value(T::Array(a))) | Node::Value(T::Array(a))) => {
                Node::Value(a.get(*i)?)
            }
            _ => return None,
        };
        node = next;
    }
    let own = match node {
        Node::Table(t) => t.span(),
        Node::Item(Item::Value(v)) | Node::Value(v) => v.span(),
        Node::Item(i) => i.span(),
    };
    if key {
        key_span.or(own)
    } else {
        own.or(key_span)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_known_name_is_suggested_only_when_near() {
        let known = ["restitution", "friction", "law", "mu"];
        assert_eq!(nearest("restitutoin", known.iter().copied()), Some("restitution"));
        assert_eq!(nearest("frction", known.iter().copied()), Some("friction"));
        assert_eq!(nearest("gravity", known.iter().copied()), None);
    }
}
