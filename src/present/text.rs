//! Text from other people's files made safe for where it is shown.

/// `s` with control characters (escape sequences, newlines) shown as `\u{..}`: names and findings come from
/// scene and gate files and must reach no terminal, table or document raw.
pub fn printable(s: &str) -> String {
    s.chars().map(|c| if c.is_control() { c.escape_unicode().to_string() } else { c.to_string() }).collect()
}

/// `s` escaped for XML and HTML text and attribute values: the five markup characters as entities, control
/// characters (which XML 1.0 does not allow) as [`printable`] shows them.
pub fn xml(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if c.is_control() => out.push_str(&c.escape_unicode().to_string()),
            c => out.push(c),
        }
    }
    out
}

/// `s` for a Markdown table cell: [`printable`], with the cell separator escaped.
pub fn markdown_cell(s: &str) -> String {
    printable(s).replace('|', "\\|")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_never_pass_raw() {
        let hostile = "a\u{1b}[31m<b>&\"'\n|";
        println!("{} / {} / {}", printable(hostile), xml(hostile), markdown_cell(hostile));
        for out in [printable(hostile), xml(hostile), markdown_cell(hostile)] {
            assert!(!out.chars().any(char::is_control), "{out:?}");
        }
        assert_eq!(xml("<a href=\"x\">'&'</a>"), "&lt;a href=&quot;x&quot;&gt;&apos;&amp;&apos;&lt;/a&gt;");
        assert!(roxmltree::Document::parse(&format!("<p a=\"{}\">{}</p>", xml(hostile), xml(hostile))).is_ok());
    }
}
