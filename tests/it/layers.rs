//! The layer order of src/lib.rs holds: no module uses one of a layer above its own, or a sibling of its layer.
//!
//! The scanner reads the source as tokens, with comments, strings and character literals blanked: every
//! `crate::x` path, every member of a grouped `crate::{a, b::c}` import (over several lines too), and every
//! `super::` path that leaves its top-level module (`super::super::x` from src/a/b.rs is `crate::x`). Test code is
//! left out item by item: a `#[cfg(test)]` item (a test module, a test helper), and the file of a
//! `#[cfg(test)] mod x;`; the code after such an item is read.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use super::common::root;

/// The layer table of lib.rs: module -> layer.
fn layers() -> BTreeMap<String, usize> {
    let lib = std::fs::read_to_string(root().join("src/lib.rs")).unwrap();
    let (begin, end) = ("<!-- layers:begin -->", "<!-- layers:end -->");
    let block = &lib[lib.find(begin).expect("lib.rs has the layer table")..lib.find(end).unwrap()];
    let mut out = BTreeMap::new();
    for line in block.lines().map(|l| l.trim_start_matches("//!").trim()) {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let Some(layer) = cells.get(1).and_then(|c| c.parse::<usize>().ok()) else { continue };
        for m in cells[2].split(',') {
            out.insert(m.trim().trim_matches('`').to_string(), layer);
        }
    }
    out
}

/// The names lib.rs re-exports at the crate's root (`pub use error::Error;`): name -> the module it is from, so
/// that `crate::Error` counts as a use of `error`.
fn root_reexports() -> BTreeMap<String, String> {
    let lib = std::fs::read_to_string(root().join("src/lib.rs")).unwrap();
    let mut out = BTreeMap::new();
    for line in lib.lines().filter_map(|l| l.strip_prefix("pub use ")) {
        let line = line.trim_end_matches(';');
        let Some((module, names)) = line.split_once("::") else { continue };
        for name in names.trim_matches(|c| c == '{' || c == '}').split(',') {
            let name = name.trim().rsplit("::").next().unwrap().to_string();
            out.insert(name, module.to_string());
        }
    }
    out
}

/// A token of the blanked source: an identifier (keywords too) or one punctuation character (`::` is two `:`),
/// with its line number (from 1).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Token<'a> {
    Ident(&'a str, usize),
    Punct(char, usize),
}

impl Token<'_> {
    fn is(&self, c: char) -> bool {
        matches!(self, Token::Punct(p, _) if *p == c)
    }
    fn ident(&self) -> Option<&str> {
        match self {
            Token::Ident(s, _) => Some(s),
            Token::Punct(..) => None,
        }
    }
}

/// The source with comments (line, block, nested block), string literals (plain, byte, raw) and character
/// literals replaced by spaces; newlines stay, so a position keeps its line. Lifetimes (`'a`) stay.
fn blank_non_code(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let blank = |out: &mut String, s: &[char]| out.extend(s.iter().map(|&ch| if ch == '\n' { '\n' } else { ' ' }));
    let ident_char = |ch: char| ch.is_alphanumeric() || ch == '_';
    let mut i = 0;
    while i < c.len() {
        let at = |k: usize| c.get(k).copied().unwrap_or('\0');
        let start = i;
        if at(i) == '/' && at(i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if at(i) == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            while i < c.len() {
                if at(i) == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if at(i) == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if at(i) == 'r'
            && (at(i + 1) == '"' || at(i + 1) == '#')
            && (i == 0 || !ident_char(c[i - 1]) || c[i - 1] == 'b')
        {
            // A raw string r"..." or r#"..."#: it ends at the quote followed by as many hashes.
            let mut j = i + 1;
            let mut hashes = 0;
            while at(j) == '#' {
                hashes += 1;
                j += 1;
            }
            if at(j) != '"' {
                out.push(c[i]);
                i += 1;
                continue;
            }
            j += 1;
            while j < c.len() && !(c[j] == '"' && (1..=hashes).all(|h| at(j + h) == '#')) {
                j += 1;
            }
            i = (j + 1 + hashes).min(c.len());
        } else if at(i) == '"' {
            i += 1;
            while i < c.len() && c[i] != '"' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i = (i + 1).min(c.len());
        } else if at(i) == '\'' && (at(i + 1) == '\\' || at(i + 2) == '\'') {
            // A character literal ('x', '\n', '\u{..}'); a lifetime ('a) has no closing quote after one character.
            i += 2;
            while i < c.len() && c[i] != '\'' {
                i += 1;
            }
            i = (i + 1).min(c.len());
        } else {
            out.push(c[i]);
            i += 1;
            continue;
        }
        blank(&mut out, &c[start..i.min(c.len())]);
    }
    out
}

/// The tokens of blanked source.
fn tokens(code: &str) -> Vec<Token<'_>> {
    let mut out = Vec::new();
    let mut line = 1;
    let mut chars = code.char_indices().peekable();
    while let Some((i, ch)) = chars.next() {
        if ch == '\n' {
            line += 1;
        } else if ch.is_alphanumeric() || ch == '_' {
            let mut end = i + ch.len_utf8();
            while let Some(&(j, next)) = chars.peek() {
                if !(next.is_alphanumeric() || next == '_') {
                    break;
                }
                end = j + next.len_utf8();
                chars.next();
            }
            out.push(Token::Ident(&code[i..end], line));
        } else if !ch.is_whitespace() {
            out.push(Token::Punct(ch, line));
        }
    }
    out
}

/// The index just past the bracketed group that opens at `open` (`(`, `[` or `{`), counting every kind of bracket.
fn past_group(t: &[Token], open: usize) -> usize {
    let mut depth = 0i32;
    for (k, tok) in t.iter().enumerate().skip(open) {
        if tok.is('(') || tok.is('[') || tok.is('{') {
            depth += 1;
        } else if tok.is(')') || tok.is(']') || tok.is('}') {
            depth -= 1;
            if depth == 0 {
                return k + 1;
            }
        }
    }
    t.len()
}

/// Whether the attribute at `at` (`#` `[` ...) is `#[cfg(test)]`.
fn is_cfg_test(t: &[Token], at: usize) -> bool {
    let want = ["#", "[", "cfg", "(", "test", ")", "]"];
    want.iter().enumerate().all(|(k, w)| match t.get(at + k) {
        Some(Token::Ident(s, _)) => s == w,
        Some(Token::Punct(p, _)) => w.len() == 1 && w.starts_with(*p),
        None => false,
    })
}

/// The index just past the item that starts at `at` (after its attributes): its `;` or its braced body,
/// whichever closes it at depth 0.
fn past_item(t: &[Token], mut at: usize) -> usize {
    while at < t.len() {
        if t[at].is(';') {
            return at + 1;
        }
        if t[at].is('{') {
            return past_group(t, at);
        }
        at = if t[at].is('(') || t[at].is('[') { past_group(t, at) } else { at + 1 };
    }
    t.len()
}

/// A path to a top-level module: (line, the module or root item it names).
type Use = (usize, String);

/// What a source file uses of the crate's top-level modules, and the modules it declares as test-only.
#[derive(Debug, Default, PartialEq)]
struct Scan {
    /// `(line, first segment)` of each path out of the file's own top-level module: `crate::x`, each member of
    /// `crate::{x, y}`, `super::...::x` that reaches the crate's root.
    uses: Vec<Use>,
    /// `x` of each `#[cfg(test)] mod x;`: a file that is test code as a whole.
    test_modules: Vec<String>,
}

/// Scans the source `text` of the module at `module_path` (src/a/b.rs is `["a", "b"]`, src/a/mod.rs `["a"]`).
fn scan(module_path: &[&str], text: &str) -> Scan {
    let code = blank_non_code(text);
    let all = tokens(&code);
    let mut out = Scan::default();
    // The code without test items; a test module declared as a file is noted.
    let mut t = Vec::with_capacity(all.len());
    let mut i = 0;
    while i < all.len() {
        if all[i].is('#') && all.get(i + 1).is_some_and(|n| n.is('!')) && is_cfg_test(&all[i + 1..], 0) {
            return out; // #![cfg(test)]: the whole file is test code
        }
        if !is_cfg_test(&all, i) {
            t.push(all[i]);
            i += 1;
            continue;
        }
        let mut at = i + 7;
        while all.get(at).is_some_and(|a| a.is('#')) {
            at = past_group(&all, at + 1);
        }
        let end = past_item(&all, at);
        let item = &all[at..end];
        if let Some(m) = item.iter().position(|x| x.ident() == Some("mod")) {
            if item.last().is_some_and(|x| x.is(';')) {
                if let Some(name) = item.get(m + 1).and_then(Token::ident) {
                    out.test_modules.push(name.to_string());
                }
            }
        }
        i = end;
    }
    // Inline `mod x { ... }` blocks add to the module path: (brace depth their body opens at, name).
    let mut inline: Vec<(usize, &str)> = Vec::new();
    let mut depth = 0;
    let mut k = 0;
    while k < t.len() {
        let tok = t[k];
        if tok.is('{') {
            depth += 1;
            if k >= 2 && t[k - 2].ident() == Some("mod") {
                inline.push((depth, t[k - 1].ident().unwrap_or("")));
            }
        } else if tok.is('}') {
            if inline.last().is_some_and(|&(d, _)| d == depth) {
                inline.pop();
            }
            depth -= 1;
        }
        let path_sep = |j: usize| t.get(j).is_some_and(|a| a.is(':')) && t.get(j + 1).is_some_and(|a| a.is(':'));
        let after_sep = k >= 2 && path_sep(k - 2);
        let after_dollar = k >= 1 && t[k - 1].is('$');
        // Where a path reaching the crate's root continues: `crate::` or enough `super::` to leave the module.
        let mut from_root = None;
        if tok.ident() == Some("crate") && !after_dollar && !after_sep && path_sep(k + 1) {
            from_root = Some(k + 3);
        } else if tok.ident() == Some("super") && !after_sep && path_sep(k + 1) {
            let mut ups = 0;
            let mut j = k;
            while t.get(j).and_then(Token::ident) == Some("super") && path_sep(j + 1) {
                ups += 1;
                j += 3;
            }
            if ups == module_path.len() + inline.len() {
                from_root = Some(j);
            }
            // `super` once more in the same run is not a new path.
            k = j.saturating_sub(1);
        }
        if let Some(j) = from_root {
            root_members(&t, j, &mut out.uses);
        }
        k += 1;
    }
    out
}

/// The first segments of the path (or group of paths) starting at `j`, just after `crate::`.
fn root_members(t: &[Token], j: usize, uses: &mut Vec<Use>) {
    match t.get(j) {
        Some(Token::Ident(name, line)) if *name != "self" => uses.push((*line, name.to_string())),
        Some(open) if open.is('{') => {
            // Each member of the group, at the group's own depth: the token after `{` or a `,`.
            let end = past_group(t, j);
            let mut at = j + 1;
            while at < end - 1 {
                root_members(t, at, uses);
                // Past this member: to the next `,` at this depth.
                while at < end - 1 && !t[at].is(',') {
                    at = if t[at].is('{') { past_group(t, at) } else { at + 1 };
                }
                at += 1;
            }
        }
        _ => {}
    }
}

/// The module path of a source file under src/ (`engine/box2d/world.rs` -> `engine, box2d, world`,
/// `scene/mod.rs` -> `scene`, `lib.rs` -> nothing).
fn module_path(rel: &str) -> Vec<String> {
    let rel = rel.trim_end_matches(".rs");
    let mut out: Vec<String> = rel.split('/').map(str::to_string).collect();
    if out.last().is_some_and(|l| l == "mod" || l == "lib") {
        out.pop();
    }
    out
}

/// Every `(file, line number, used module)` of the library's code outside tests.
fn uses(src: &Path) -> Vec<(String, usize, String)> {
    let mut files = Vec::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(dir).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                files.push(p.strip_prefix(src).unwrap().display().to_string());
            }
        }
    }
    files.sort();
    let mut scans = BTreeMap::new();
    for rel in &files {
        if rel == "main.rs" {
            continue; // the binary: a crate of its own, using the library from outside
        }
        let path = module_path(rel);
        let path: Vec<&str> = path.iter().map(String::as_str).collect();
        scans.insert(rel.clone(), scan(&path, &std::fs::read_to_string(src.join(rel)).unwrap()));
    }
    // The files of `#[cfg(test)] mod x;` are test code.
    let mut test_files = BTreeSet::new(); // module paths, src/-relative, without .rs
    for (rel, s) in &scans {
        let dir = match rel.rsplit_once('/') {
            Some((d, "mod.rs")) => format!("{d}/"),
            Some((d, f)) => format!("{d}/{}/", f.trim_end_matches(".rs")),
            None if rel == "lib.rs" => String::new(),
            None => format!("{}/", rel.trim_end_matches(".rs")),
        };
        for m in &s.test_modules {
            test_files.insert(format!("{dir}{m}"));
        }
    }
    let mut out = Vec::new();
    for (rel, s) in scans {
        // src/a/x.rs, or anything under src/a/x/, of a `#[cfg(test)] mod x;` in src/a/mod.rs or src/a.rs.
        if test_files.iter().any(|t| rel == format!("{t}.rs") || rel.starts_with(&format!("{t}/"))) {
            continue;
        }
        for (line, m) in s.uses {
            out.push((format!("src/{rel}"), line, m));
        }
    }
    out
}

/// The top-level module a source file belongs to (`src/present/words.rs` -> `present`).
fn module_of(file: &str) -> String {
    let rel = file.strip_prefix("src/").unwrap();
    rel.split('/').next().unwrap().trim_end_matches(".rs").to_string()
}

#[test]
fn no_import_runs_back_up_the_layers() {
    let layers = layers();
    let reexports = root_reexports();
    println!("layers: {layers:?}\nre-exported at the root: {reexports:?}");
    assert!(layers.len() >= 15, "the table names every top-level module");
    assert!(reexports.get("Error").is_some_and(|m| m == "error"), "lib.rs re-exports the error type");
    let found = uses(&root().join("src"));
    let mut bad = Vec::new();
    let mut edges = BTreeSet::new();
    for (file, line, used) in &found {
        let from = module_of(file);
        let used = reexports.get(used).unwrap_or(used);
        if from == "lib" || &from == used {
            continue;
        }
        let (Some(a), Some(b)) = (layers.get(&from), layers.get(used)) else {
            bad.push(format!("{file}:{line}: `{from}` or `{used}` is not in lib.rs's layer table"));
            continue;
        };
        edges.insert((from.clone(), used.clone()));
        if b >= a {
            bad.push(format!("{file}:{line}: `{from}` (layer {a}) uses `{used}` (layer {b})"));
        }
    }
    println!("{} paths to the crate's modules, {} module edges: {edges:?}", found.len(), edges.len());
    assert!(found.len() > 200, "the scan found the source's crate:: paths");
    assert!(bad.is_empty(), "imports against the layer order:\n{}", bad.join("\n"));
}

#[test]
fn every_top_level_module_has_a_layer() {
    let layers = layers();
    let lib = std::fs::read_to_string(root().join("src/lib.rs")).unwrap();
    for line in lib.lines().filter(|l| l.starts_with("pub mod ") || l.starts_with("mod ")) {
        let m = line.trim_start_matches("pub ").trim_start_matches("mod ").trim_end_matches(';');
        assert!(layers.contains_key(m), "module `{m}` has no layer in lib.rs's table");
    }
}

/// The old scanner, line by line: `crate::X` on lines before the file's first `#[cfg(test)]`, skipping lines
/// that begin with `//`. Kept here only to show each blind spot it had.
fn old_scan(text: &str) -> Vec<Use> {
    let code = text.split("#[cfg(test)]").next().unwrap();
    let mut out = Vec::new();
    for (n, line) in code.lines().enumerate() {
        let line = line.trim_start();
        if line.starts_with("//") {
            continue;
        }
        let line = line.split(" // ").next().unwrap();
        for (i, _) in line.match_indices("crate::") {
            let m: String = line[i + 7..].chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            if !m.is_empty() && !line[..i].ends_with('$') {
                out.push((n + 1, m));
            }
        }
    }
    out
}

/// Both scanners on one snippet of src/a/b.rs: prints them, returns (old, new).
fn both(text: &str) -> (Vec<Use>, Vec<Use>) {
    let (old, new) = (old_scan(text), scan(&["a", "b"], text).uses);
    println!("source:\n{text}\nold scanner: {old:?}\nnew scanner: {new:?}");
    (old, new)
}

fn at(line: usize, m: &str) -> Use {
    (line, m.to_string())
}

#[test]
fn scanner_reads_grouped_imports_over_several_lines() {
    let (old, new) = both("use crate::{\n    model::Side,\n    trace::{Note, Termination},\n    self,\n};\n");
    assert!(old.is_empty(), "the old scanner saw no module in a group");
    assert_eq!(new, vec![at(2, "model"), at(3, "trace")]);
    let (old, new) = both("use crate::{present::number, report::{figure, plot}};");
    assert!(old.is_empty());
    assert_eq!(new, vec![at(1, "present"), at(1, "report")]);
}

#[test]
fn scanner_follows_super_paths_out_of_the_top_level_module() {
    // From src/a/b.rs, `super::` is `crate::a` (its own module), `super::super::` the crate's root.
    let (old, new) =
        both("use super::super::report::Figure;\nuse super::sibling;\nuse super::super::{gate, sides::x};");
    assert!(old.is_empty(), "the old scanner read no super:: path");
    assert_eq!(new, vec![at(1, "report"), at(3, "gate"), at(3, "sides")]);
    // In an inline module one more `super` is needed to leave the file's module.
    let (_, new) =
        both("mod inner {\n    use super::super::x;\n    use super::super::super::gate::y;\n}\nuse super::super::z;");
    assert_eq!(new, vec![at(3, "gate"), at(5, "z")]);
    // From a mod.rs (src/a/mod.rs is `a`) one `super` reaches the root.
    assert_eq!(scan(&["a"], "use super::gate::Verdict;").uses, vec![at(1, "gate")]);
}

#[test]
fn scanner_reads_the_code_after_a_test_item() {
    let text = "use crate::model::Side;\n#[cfg(test)]\n#[allow(dead_code)]\npub(super) fn helper() -> crate::report::X { todo!() }\n\nuse crate::gate::Verdict;\n#[cfg(test)]\nmod tests {\n    use crate::suite::Anything;\n}\nfn after() { crate::sides::run(); }\n";
    let (old, new) = both(text);
    assert_eq!(old, vec![at(1, "model")], "the old scanner stopped at the first #[cfg(test)]");
    assert_eq!(new, vec![at(1, "model"), at(6, "gate"), at(11, "sides")], "test items skipped, the rest read");
    let s = scan(&["a"], "#[cfg(test)]\npub(crate) mod testing;\nuse crate::trace::Note;");
    assert_eq!(s.test_modules, vec!["testing".to_string()], "a test module in a file of its own is noted");
    assert_eq!(s.uses, vec![at(3, "trace")]);
}

#[test]
fn scanner_ignores_comments_strings_macro_paths_and_visibility() {
    let text = "// use crate::a;\n/* crate::b /* nested crate::c */ */ let s = \"crate::d\";\nlet r = r#\"crate::e \"# ;\nlet c = '\"'; fn f<'a>(x: &'a str) {}\n$crate::model::x; pub(crate) fn g() {} pub(super) fn h() {}\nlet t = crate::present::number(1.0); // crate::f\n";
    let (_, new) = both(text);
    assert_eq!(new, vec![at(6, "present")]);
}
