//! Escaping text for XML, SVG and HTML: the one escaper of the workspace (figures, charts and
//! the report page).

/// `s` made safe as XML/HTML text or as a double- or single-quoted attribute value: `&`, `<`,
/// `>`, `"` and `'` become entities, and control characters (which XML 1.0 forbids, tabs and
/// line breaks included, since figures draw one line per element) become spaces.
///
/// ```
/// use dogfight_io::markup::escape;
/// assert_eq!(escape(r#"<a href="x">Tom & Jerry's</a>"#),
///            "&lt;a href=&quot;x&quot;&gt;Tom &amp; Jerry&apos;s&lt;/a&gt;");
/// assert_eq!(escape("line\nbreak\u{7}"), "line break ");
/// ```
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if c.is_control() => out.push(' '),
            c => out.push(c),
        }
    }
    out
}
