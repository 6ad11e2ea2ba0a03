//! Rules the source keeps as the maintainers of rapier and Box2D keep theirs: no function longer than
//! [`MAX_FUNCTION_LINES`] lines in src/ (a longer one is split into named steps, each a concept).
//!
//! The source is rustfmt-formatted, so a function's body ends at the first line after its signature that is its
//! own indentation and a closing brace: that is what is counted, from the `fn` line to that brace, both included
//! (doc comments and attributes above it are not).

use std::path::{Path, PathBuf};

/// The longest a function may be, in lines.
const MAX_FUNCTION_LINES: usize = 150;

/// A function of the source: where it starts, its name and its length in lines.
#[derive(Debug)]
struct Function {
    file: PathBuf,
    line: usize,
    name: String,
    lines: usize,
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The name of the function a line declares (`pub(crate) const fn name<T>(...`), if it declares one.
fn declared(line: &str) -> Option<String> {
    let mut words = line.split_whitespace().peekable();
    while let Some(w) = words.next() {
        match w {
            "pub" | "const" | "async" | "unsafe" | "extern" | "default" => {}
            w if w.starts_with("pub(") || w.starts_with('"') => {}
            "fn" => {
                let name: String = words.next()?.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                return (!name.is_empty()).then_some(name);
            }
            _ => return None,
        }
    }
    None
}

/// Every function with a body in `text`, with its length.
fn functions(file: &Path, text: &str) -> Vec<Function> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let Some(name) = declared(line) else { continue };
        let indent = &line[..line.len() - line.trim_start().len()];
        // The signature runs to the first line ending in `{` (a body) or `;` (a declaration without one).
        let Some(open) = (i..lines.len()).find(|&k| {
            let t = lines[k].trim_end();
            t.ends_with('{') || t.ends_with(';') || t.ends_with('}')
        }) else {
            continue;
        };
        let t = lines[open].trim_end();
        if t.ends_with(';') {
            continue;
        }
        let end = if t.ends_with('}') && open == i {
            i // a one-line function
        } else {
            let close = format!("{indent}}}");
            match (open + 1..lines.len()).find(|&k| lines[k].trim_end() == close) {
                Some(k) => k,
                None => panic!("{}:{}: fn {name}: no closing brace at its indentation", file.display(), i + 1),
            }
        };
        out.push(Function { file: file.to_path_buf(), line: i + 1, name, lines: end - i + 1 });
    }
    out
}

/// No function in src/ is longer than [`MAX_FUNCTION_LINES`]: the longest are printed, and any over it named.
#[test]
fn no_function_is_longer_than_150_lines() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    rust_files(&root.join("src"), &mut files);
    files.sort();
    let mut all: Vec<Function> = files
        .iter()
        .flat_map(|f| functions(f.strip_prefix(root).unwrap(), &std::fs::read_to_string(f).unwrap()))
        .collect();
    all.sort_by_key(|f| std::cmp::Reverse(f.lines));
    println!("{} functions in {} files; the longest:", all.len(), files.len());
    for f in all.iter().take(10) {
        println!("  {:4} lines  {}:{} fn {}", f.lines, f.file.display(), f.line, f.name);
    }
    assert!(all.len() > 1000, "the scan finds the source's functions ({})", all.len());
    let over: Vec<String> = all
        .iter()
        .filter(|f| f.lines > MAX_FUNCTION_LINES)
        .map(|f| format!("{}:{} fn {} ({} lines)", f.file.display(), f.line, f.name, f.lines))
        .collect();
    assert!(over.is_empty(), "functions over {MAX_FUNCTION_LINES} lines (split them into named steps): {over:#?}");
}

/// The counter counts what it says: a function's lines from `fn` to its brace, and none of a declaration.
#[test]
fn function_lengths_are_counted_from_fn_to_its_closing_brace() {
    let text =
        "/// Doc.\npub(crate) fn a(\n    x: u8,\n) -> u8 {\n    x\n}\n\nfn b() {}\n\ntrait T {\n    fn c(&self);\n    \
                fn d(&self) {\n        if true {\n        }\n    }\n}\n";
    let found: Vec<(String, usize, usize)> =
        functions(Path::new("t.rs"), text).into_iter().map(|f| (f.name, f.line, f.lines)).collect();
    println!("{found:?}");
    assert_eq!(found, [("a".to_string(), 2, 5), ("b".to_string(), 8, 1), ("d".to_string(), 12, 4)]);
}
