//! The report as one self-contained HTML page: a table of contents, an anchor per section,
//! every picture inline (SVG) or as a data URI, and a style sheet that reads in a narrow
//! window and prints. No element refers to a file beside the page.

use std::fmt::Write as _;

use base64::Engine as _;

use super::markdown::{Block, Document, Picture, Section};

/// `&`, `<`, `>` and `"` escaped for HTML text and attribute values.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Markdown (with tables) to HTML; each table wrapped so that it scrolls sideways in a
/// narrow window instead of widening the page.
pub fn markdown_to_html(md: &str) -> String {
    let mut html = String::new();
    let parser = pulldown_cmark::Parser::new_ext(md, pulldown_cmark::Options::ENABLE_TABLES);
    pulldown_cmark::html::push_html(&mut html, parser);
    html.replace("<table>", "<div class=\"table-wrap\"><table>")
        .replace("</table>", "</table></div>")
}

const STYLE: &str = "\
:root { color-scheme: light; }
body { font-family: system-ui, -apple-system, 'Segoe UI', sans-serif; line-height: 1.45;
  max-width: 75rem; margin: 0 auto; padding: 0 1rem 3rem; color: #222; background: #fff; }
h1 { margin-top: 1.2em; }
h2 { margin-top: 2em; border-bottom: 1px solid #ddd; padding-bottom: 0.2em; }
p, li { overflow-wrap: anywhere; }
nav.toc { background: #f6f6f6; border: 1px solid #ddd; padding: 0.5em 1.2em; margin: 1em 0; }
nav.toc ol { padding-left: 1.4em; margin: 0.3em 0; }
.table-wrap { overflow-x: auto; margin: 1em 0; }
table { border-collapse: collapse; font-size: 0.9rem; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.55em; text-align: left; vertical-align: top; }
th { background: #eee; }
.gallery { display: grid; grid-template-columns: repeat(auto-fill, minmax(min(100%, 28rem), 1fr));
  gap: 1rem; }
figure { margin: 1.2em 0; break-inside: avoid; page-break-inside: avoid; }
figure svg, figure img { display: block; width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { font-style: italic; margin-top: 0.4em; font-size: 0.95rem; }
footer { margin-top: 3em; color: #555; font-size: 0.9rem; }
@media (max-width: 40rem) { body { padding: 0 0.5rem 2rem; font-size: 0.95rem; }
  table { font-size: 0.8rem; } }
@media print { body { max-width: none; padding: 0; font-size: 10pt; }
  nav.toc { break-after: page; } a { color: inherit; text-decoration: none; }
  .table-wrap { overflow: visible; } table { font-size: 8pt; }
  h2, h3 { break-after: avoid; } .gallery { display: block; } }
";

fn picture_html(out: &mut String, p: &Picture) {
    let _ = writeln!(out, "<figure id=\"{}\">", escape(&p.id));
    if p.inline {
        let svg = p.svg.trim_start();
        // Without its XML declaration, so that it can stand inside the page.
        let svg = if svg.starts_with("<?xml") {
            svg.split_once("?>")
                .map_or(svg, |(_, rest)| rest.trim_start())
        } else {
            svg
        };
        out.push_str(svg.trim_end());
        out.push('\n');
    } else {
        let data = base64::engine::general_purpose::STANDARD.encode(p.svg.as_bytes());
        let _ = writeln!(
            out,
            "<img src=\"data:image/svg+xml;base64,{data}\" alt=\"{}\">",
            escape(&p.caption)
        );
    }
    let _ = writeln!(
        out,
        "<figcaption>{}</figcaption>\n</figure>",
        escape(&p.caption)
    );
}

fn section_html(out: &mut String, s: &Section, depth: usize) {
    let id = s.anchor();
    let _ = writeln!(
        out,
        "<section id=\"{}\">\n<h{depth}>{}</h{depth}>",
        escape(&id),
        escape(&s.title)
    );
    for b in &s.blocks {
        match b {
            Block::Text(t) => out.push_str(&markdown_to_html(t)),
            Block::Pictures(ps) => {
                // Charts side by side; the Appendix C figures (inline) one per row, at a
                // size where their labels read.
                let gallery = ps.len() > 1 && ps.iter().all(|p| !p.inline);
                if gallery {
                    out.push_str("<div class=\"gallery\">\n");
                }
                for p in ps {
                    picture_html(out, p);
                }
                if gallery {
                    out.push_str("</div>\n");
                }
            }
        }
    }
    for t in &s.subsections {
        section_html(out, t, depth + 1);
    }
    out.push_str("</section>\n");
}

/// The id of the provenance block.
pub const PROVENANCE_ID: &str = "provenance";

/// The whole page.
pub fn page(doc: &Document) -> String {
    let mut out = String::new();
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n<header>\n<h1>{}</h1>\n",
        escape(&doc.title),
        escape(&doc.title)
    );
    out.push_str(&markdown_to_html(&doc.intro));
    out.push_str(
        "</header>\n<nav class=\"toc\" aria-label=\"Contents\">\n<strong>Contents</strong>\n<ol>\n",
    );
    for s in &doc.sections {
        let _ = write!(
            out,
            "<li><a href=\"#{}\">{}</a>",
            escape(&s.anchor()),
            escape(&s.title)
        );
        if !s.subsections.is_empty() {
            out.push_str("\n<ol>\n");
            for t in &s.subsections {
                let _ = writeln!(
                    out,
                    "<li><a href=\"#{}\">{}</a></li>",
                    escape(&t.anchor()),
                    escape(&t.title)
                );
            }
            out.push_str("</ol>\n");
        }
        out.push_str("</li>\n");
    }
    if !doc.provenance.is_empty() {
        let _ = writeln!(out, "<li><a href=\"#{PROVENANCE_ID}\">Provenance</a></li>");
    }
    out.push_str("</ol>\n</nav>\n<main>\n");
    for s in &doc.sections {
        section_html(&mut out, s, 2);
    }
    out.push_str("</main>\n");
    if !doc.provenance.is_empty() {
        let _ = writeln!(
            out,
            "<footer id=\"{PROVENANCE_ID}\">\n<h2>Provenance</h2>\n<p>Measured on the machine \
             that ran this; not results, and not the same from run to run.</p>"
        );
        out.push_str(&markdown_to_html(&doc.provenance.join("\n")));
        out.push_str("</footer>\n");
    }
    out.push_str("</body>\n</html>\n");
    out
}
