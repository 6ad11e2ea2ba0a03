//! A scene's errors: each at its place in the file, and at most [`MAX_SHOWN_PER_KIND`] of one kind kept.
//!
//! A file of other people's can hold 80,000 errors (as many unknown tables): placing each one by scanning the
//! text from its start made `validate` quadratic (85 s for a 709 KB file), so the line starts are found once
//! and each error placed by a binary search; and the errors of one kind past the first hundred are counted,
//! not kept, so that the output says what there is to say in a bounded number of lines.

use std::cell::OnceCell;
use std::collections::HashMap;
use std::fmt;
use std::ops::{Deref, Range};
use std::path::{Path, PathBuf};

/// A scene that failed to load.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneError {
    /// The scene file (empty for scenes built in code).
    pub file: PathBuf,
    /// Dotted path of the offending field, or `(file)` / `(syntax)`.
    pub field: String,
    /// What was expected there.
    pub expected: String,
    /// What was found (may be empty).
    pub found: String,
    /// Line and column in the file, where known.
    pub location: Option<(usize, usize)>,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some((line, col)) = self.location {
            write!(f, ":{line}:{col}")?;
        }
        write!(f, ": field `{}`: expected {}", self.field, self.expected)?;
        if !self.found.is_empty() {
            write!(f, ", found {}", self.found)?;
        }
        Ok(())
    }
}

impl std::error::Error for SceneError {}

/// Most errors of one kind a check keeps (the rest are counted in [`SceneErrors::omitted`]): the first hundred
/// unknown tables of a file say all that 80,000 would, in a readable and bounded output.
pub const MAX_SHOWN_PER_KIND: usize = 100;

/// Errors of one kind that were found but not kept.
#[derive(Clone, Debug, PartialEq)]
pub struct Omitted {
    /// The kind, in words that follow "N more": `unknown fields at the top level`, `errors of field
    /// obstacles[].motion.frequency`.
    pub kind: String,
    /// How many were left out.
    pub count: usize,
}

/// Every error a check found: the first [`MAX_SHOWN_PER_KIND`] of each kind, in the order of the file, and how
/// many more of each kind there were. Derefs to the errors kept.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneErrors {
    /// The errors kept, in the order of the file (at least one).
    pub errors: Vec<SceneError>,
    /// The kinds with more errors than were kept, in the order they first occur.
    pub omitted: Vec<Omitted>,
}

impl SceneErrors {
    /// Every error found, kept or not.
    pub fn total(&self) -> usize {
        self.errors.len() + self.omitted.iter().map(|o| o.count).sum::<usize>()
    }

    /// The first error of the file.
    pub fn first(mut self) -> SceneError {
        self.errors.swap_remove(0)
    }
}

impl Deref for SceneErrors {
    type Target = [SceneError];
    fn deref(&self) -> &[SceneError] {
        &self.errors
    }
}

impl<'a> IntoIterator for &'a SceneErrors {
    type Item = &'a SceneError;
    type IntoIter = std::slice::Iter<'a, SceneError>;
    fn into_iter(self) -> Self::IntoIter {
        self.errors.iter()
    }
}

impl From<SceneError> for SceneErrors {
    fn from(e: SceneError) -> Self {
        SceneErrors { errors: vec![e], omitted: Vec::new() }
    }
}

/// A field's name with its array indices left out: `obstacles[3].motion.phase` -> `obstacles[].motion.phase`.
pub(super) fn field_pattern(field: &str) -> String {
    let mut out = String::with_capacity(field.len());
    let mut in_index = false;
    for c in field.chars() {
        match c {
            '[' => {
                in_index = true;
                out.push('[');
            }
            ']' => {
                in_index = false;
                out.push(']');
            }
            _ if in_index => {}
            c => out.push(c),
        }
    }
    out
}

/// The kind of the error at `field`: every unknown field of one table (whatever its name) is one kind, every
/// other error one kind per field (array indices aside).
pub(super) fn kind(field: &str, unknown: bool) -> String {
    if unknown {
        match field.rsplit_once('.') {
            Some((table, _)) => format!("unknown fields in `{}`", field_pattern(table)),
            None => "unknown fields at the top level".to_string(),
        }
    } else {
        format!("errors of field `{}`", field_pattern(field))
    }
}

/// The first [`MAX_SHOWN_PER_KIND`] items of each kind (`kind` of each item), in the order given, and the count
/// of the others per kind. One pass, one hash lookup per item.
pub(super) fn bounded<T>(items: impl IntoIterator<Item = T>, kind: impl Fn(&T) -> String) -> (Vec<T>, Vec<Omitted>) {
    // Per kind: how many so far, and where its entry in `omitted` is once it has one.
    let mut seen: HashMap<String, (usize, Option<usize>)> = HashMap::new();
    let mut kept = Vec::new();
    let mut omitted: Vec<Omitted> = Vec::new();
    for item in items {
        let k = kind(&item);
        let (n, at) = seen.entry(k.clone()).or_insert((0, None));
        *n += 1;
        if *n <= MAX_SHOWN_PER_KIND {
            kept.push(item);
        } else {
            let i = *at.get_or_insert_with(|| {
                omitted.push(Omitted { kind: k, count: 0 });
                omitted.len() - 1
            });
            omitted[i].count += 1;
        }
    }
    (kept, omitted)
}

/// Where a scene's errors are: its file and text, and the text's line starts (found on the first error, then
/// each error's line by a binary search).
pub(super) struct Place<'a> {
    path: &'a Path,
    text: &'a str,
    line_starts: OnceCell<Vec<usize>>,
}

impl<'a> Place<'a> {
    /// The errors of `text`, read from `path`.
    pub fn new(path: &'a Path, text: &'a str) -> Self {
        Place { path, text, line_starts: OnceCell::new() }
    }

    /// The scene file.
    pub fn path(&self) -> &'a Path {
        self.path
    }

    /// The error `(field, expected, found)` at byte span `span` (its start) of the text.
    pub fn error(&self, (field, expected, found): (String, String, String), span: Option<Range<usize>>) -> SceneError {
        let location = span.map(|s| self.line_and_column(s.start));
        SceneError { file: self.path.to_path_buf(), field, expected, found, location }
    }

    /// Line and column (1-based; the column in bytes) of byte `offset`.
    fn line_and_column(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let starts = self
            .line_starts
            .get_or_init(|| std::iter::once(0).chain(self.text.match_indices('\n').map(|(i, _)| i + 1)).collect());
        // The last line starting at or before the offset.
        let line = starts.partition_point(|&s| s <= offset);
        (line, offset - starts[line - 1] + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_columns_are_those_of_a_scan_from_the_start() {
        let text = "a = 1\r\n\n[b]\nc = \"x\"\nlast";
        let place = Place::new(Path::new("t.toml"), text);
        for offset in 0..=text.len() + 3 {
            let before = &text[..offset.min(text.len())];
            let scan = (before.matches('\n').count() + 1, before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1);
            assert_eq!(place.line_and_column(offset), scan, "offset {offset}");
        }
    }

    #[test]
    fn at_most_a_hundred_of_a_kind_are_kept_and_the_rest_counted() {
        let items: Vec<(String, bool)> = (0..250)
            .map(|i| (format!("t{i}"), true))
            .chain((0..3).map(|i| (format!("obstacles[{i}].motion.phase"), false)))
            .collect();
        let (kept, omitted) = bounded(items, |(f, unknown)| kind(f, *unknown));
        println!("kept {}, omitted {omitted:?}", kept.len());
        assert_eq!(kept.len(), MAX_SHOWN_PER_KIND + 3);
        assert_eq!(omitted, vec![Omitted { kind: "unknown fields at the top level".into(), count: 150 }]);
        assert_eq!(kind("obstacles[12].colour", true), "unknown fields in `obstacles[]`");
        assert_eq!(kind("body.shape.points[3][1]", false), "errors of field `body.shape.points[][]`");
    }
}
