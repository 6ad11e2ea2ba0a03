//! The HTML page helper: one style and one frame for every page (scene pages, the suite index, `diff`),
//! tables that fold their long tails, a number cell. Pages are self-contained (inline CSS, no script, no
//! external font or file) and well-formed XML, so that any XML parser can check them.

use std::fmt::Write;

use super::number::sig;
pub use super::text::xml as esc;

const STYLE: &str = "body{font-family:sans-serif;max-width:1180px;margin:2em auto;padding:0 1em;color:#222}\
table{border-collapse:collapse;margin:.5em 0 1.5em;font-size:.8em}td,th{border:1px solid #ccc;padding:.2em .4em;\
text-align:right}th{background:#f2f2f2}td.l,th.l{text-align:left}figure{margin:1.5em 0}figcaption{font-size:.85em;\
color:#555}img{max-width:100%;height:auto;border:1px solid #eee}.pass{color:#1a7f37}.fail{color:#c00;font-weight:bold}\
li{margin:.4em 0}code{background:#f6f6f6}.metric{color:#666;font-size:.85em;white-space:nowrap}\
td.w{text-align:left;max-width:16em;white-space:normal;overflow-wrap:anywhere}summary{cursor:pointer;color:#555}\
caption{caption-side:top;text-align:left;font-size:.9em;color:#555;padding:.2em 0}";

/// Verdict colours: green agrees, amber known deviation, blue improved (a stale record), red regressed or new.
const VERDICT_STYLE: &str = ".agrees{color:#1a7f37}.known{color:#9a6700;font-weight:bold}.improved{color:#0550ae;\
font-weight:bold}.bad{color:#c00;font-weight:bold}td.agrees,td.known,td.improved,td.bad{white-space:nowrap}\
p.verdict{font-size:1.1em;padding:.4em .6em;border-left:4px solid currentColor}\
table.findings td:first-child{width:45%}table.findings td{vertical-align:top}";

/// A whole page around `body`, with the shared style.
pub fn page(title: &str, body: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>{}</title>\n<style>{STYLE}{VERDICT_STYLE}</style>\n</head>\n<body>\n{body}</body>\n</html>\n",
        esc(title)
    )
}

/// A table cell's number: 5 significant digits ([`sig`]), `-` for NaN (no value).
pub fn cell(x: f64) -> String {
    if x.is_nan() {
        "-".into()
    } else {
        sig(x, 5)
    }
}

/// [`cell`] of a value that may be absent.
pub fn cell_opt(x: Option<f64>) -> String {
    x.map_or("-".into(), cell)
}

/// Rows of a table beyond which the rest are folded into a `<details>` element.
pub const ROWS_SHOWN: usize = 40;

/// A table of `rows` under `header` (one `<tr>` each): the first [`ROWS_SHOWN`] shown, "N of M shown" said, the
/// rest one click away in a `<details>` element (no script).
pub fn folded_table(header: &str, rows: &[String]) -> String {
    let shown = rows.len().min(ROWS_SHOWN);
    let mut s = String::from("<table>\n");
    if rows.len() > shown {
        let _ = writeln!(
            s,
            "<caption>{shown} of {} rows shown; the other {} below.</caption>",
            rows.len(),
            rows.len() - shown
        );
    }
    s.push_str(header);
    rows[..shown].iter().for_each(|r| s.push_str(r));
    s.push_str("</table>\n");
    if rows.len() > shown {
        let _ = writeln!(
            s,
            "<details><summary>the other {} rows</summary>\n<table>\n{header}{}</table>\n</details>",
            rows.len() - shown,
            rows[shown..].concat()
        );
    }
    s
}
