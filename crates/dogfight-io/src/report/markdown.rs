//! Markdown building blocks of the report: [`Table`], number formats, and the document
//! model ([`Document`], [`Section`], [`Block`]) that both the Markdown and the HTML renderer
//! ([`super::html`]) walk.

use std::fmt::Write as _;

/// A Markdown table: a header row and rows of cells, rendered with `|` separators.
///
/// ```
/// use dogfight_io::report::markdown::Table;
/// let mut t = Table::new(["run", "capture"]);
/// t.row([1.to_string(), "9.96 s".to_string()]);
/// assert_eq!(t.render(), "| run | capture |\n|---|---|\n| 1 | 9.96 s |\n");
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these column headings.
    pub fn new<S: Into<String>>(header: impl IntoIterator<Item = S>) -> Self {
        Table {
            header: header.into_iter().map(Into::into).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row (as many cells as headings).
    pub fn row<S: Into<String>>(&mut self, cells: impl IntoIterator<Item = S>) -> &mut Self {
        let row: Vec<String> = cells.into_iter().map(Into::into).collect();
        debug_assert_eq!(row.len(), self.header.len(), "cells of {row:?}");
        self.rows.push(row);
        self
    }

    /// The table as Markdown (pipes in cells escaped).
    pub fn render(&self) -> String {
        let cell = |s: &String| s.replace('|', "\\|");
        let mut out = String::new();
        let line = |out: &mut String, cells: &[String]| {
            let _ = writeln!(
                out,
                "| {} |",
                cells.iter().map(cell).collect::<Vec<_>>().join(" | ")
            );
        };
        line(&mut out, &self.header);
        let _ = writeln!(out, "|{}", "---|".repeat(self.header.len()));
        for r in &self.rows {
            line(&mut out, r);
        }
        out
    }
}

/// `x` with `digits` decimals, or `none`.
pub fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("none".to_string(), |x| format!("{x:.digits$}"))
}

/// A capture time: `9.96 s` or `no capture`.
pub fn capture(v: Option<f64>) -> String {
    v.map_or("no capture".to_string(), |x| format!("{x:.2} s"))
}

/// Items joined as English: `a`, `a and b`, `a, b and c`; `none` when empty.
pub fn and_list<S: AsRef<str>>(items: &[S]) -> String {
    match items {
        [] => "none".to_string(),
        [a] => a.as_ref().to_string(),
        [init @ .., last] => format!(
            "{} and {}",
            init.iter()
                .map(|s| s.as_ref())
                .collect::<Vec<_>>()
                .join(", "),
            last.as_ref()
        ),
    }
}

/// `Run 1`, `Runs 1 and 4`, `Runs 1, 2 and 4`.
pub fn runs(list: &[usize]) -> String {
    let names: Vec<String> = list.iter().map(|r| r.to_string()).collect();
    match list.len() {
        0 => "no run".to_string(),
        1 => format!("Run {}", names[0]),
        _ => format!("Runs {}", and_list(&names)),
    }
}

/// A picture of the report: SVG text, the file it is written to (relative to the report),
/// and its caption.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Picture {
    /// Anchor id in the HTML page.
    pub id: String,
    /// The file, relative to the report's directory (SVG; a PNG beside it when rendered).
    pub file: String,
    /// Caption.
    pub caption: String,
    /// The SVG text.
    pub svg: String,
    /// Inline the SVG in the HTML page (no element ids in it); otherwise a data URI.
    pub inline: bool,
}

/// A part of a section.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Block {
    /// Markdown text.
    Text(String),
    /// Pictures side by side where the page is wide enough.
    Pictures(Vec<Picture>),
}

/// A section of the report (a second-level heading) with its subsections (third level).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Section {
    /// Its heading.
    pub title: String,
    /// Its content.
    pub blocks: Vec<Block>,
    /// Its subsections.
    pub subsections: Vec<Section>,
}

impl Section {
    /// An empty section.
    pub fn new(title: impl Into<String>) -> Self {
        Section {
            title: title.into(),
            blocks: Vec::new(),
            subsections: Vec::new(),
        }
    }

    /// Appends Markdown text (a paragraph, a list or a table).
    pub fn text(&mut self, s: impl Into<String>) -> &mut Self {
        self.blocks.push(Block::Text(s.into()));
        self
    }

    /// Appends pictures (shown side by side where the page is wide enough).
    pub fn pictures(&mut self, p: Vec<Picture>) -> &mut Self {
        if !p.is_empty() {
            self.blocks.push(Block::Pictures(p));
        }
        self
    }

    /// The anchor of the heading: GitHub's rule (lower case, spaces to `-`, punctuation
    /// other than `-` and `_` dropped), so that links work in report.md on GitHub and in
    /// index.html alike.
    pub fn anchor(&self) -> String {
        anchor(&self.title)
    }
}

/// GitHub's heading anchor of `title` ([`Section::anchor`]).
pub fn anchor(title: &str) -> String {
    title
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The report: a title, an introduction, sections, and a provenance block of measurements
/// of the machine (timings), kept apart so that the rest is the same from run to run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Document {
    /// The title.
    pub title: String,
    /// Text under the title.
    pub intro: String,
    /// The sections.
    pub sections: Vec<Section>,
    /// Lines of measured (machine-dependent) numbers.
    pub provenance: Vec<String>,
}

/// The line that opens the provenance block of report.md.
pub const PROVENANCE_BEGIN: &str = "<!-- provenance: measured on this machine; not results -->";
/// The line that closes it.
pub const PROVENANCE_END: &str = "<!-- end of provenance -->";

impl Document {
    /// Every section and subsection with its depth (2 or 3).
    pub fn headings(&self) -> Vec<(usize, &Section)> {
        let mut out = Vec::new();
        for s in &self.sections {
            out.push((2, s));
            for t in &s.subsections {
                out.push((3, t));
            }
        }
        out
    }

    /// The document as Markdown: title, introduction, a table of contents, the sections
    /// (pictures as image links to their files), then the provenance block.
    pub fn to_markdown(&self) -> String {
        let mut out = format!("# {}\n\n{}\n\n", self.title, self.intro.trim_end());
        out.push_str("Contents:\n\n");
        for (depth, s) in self.headings() {
            let indent = if depth == 3 { "  " } else { "" };
            let _ = writeln!(out, "{indent}- [{}](#{})", s.title, s.anchor());
        }
        if !self.provenance.is_empty() {
            let _ = writeln!(out, "- [Provenance](#provenance)");
        }
        out.push('\n');
        for s in &self.sections {
            section_markdown(&mut out, s, 2);
        }
        if !self.provenance.is_empty() {
            let _ = writeln!(
                out,
                "{PROVENANCE_BEGIN}\n\n## Provenance\n\nMeasured on the machine that ran this; \
                 not results, and not the same from run to run.\n"
            );
            for l in &self.provenance {
                let _ = writeln!(out, "{l}");
            }
            let _ = writeln!(out, "\n{PROVENANCE_END}");
        }
        out
    }
}

fn section_markdown(out: &mut String, s: &Section, depth: usize) {
    let _ = writeln!(out, "{} {}\n", "#".repeat(depth), s.title);
    for b in &s.blocks {
        match b {
            Block::Text(t) => {
                let _ = writeln!(out, "{}\n", t.trim_end());
            }
            Block::Pictures(ps) => {
                for p in ps {
                    let _ = writeln!(out, "![{}]({})\n", p.caption, p.file);
                }
            }
        }
    }
    for t in &s.subsections {
        section_markdown(out, t, depth + 1);
    }
}

/// report.md without its provenance block (what must not change between runs).
pub fn without_provenance(md: &str) -> String {
    match (md.find(PROVENANCE_BEGIN), md.find(PROVENANCE_END)) {
        (Some(a), Some(b)) if b > a => format!("{}{}", &md[..a], &md[b + PROVENANCE_END.len()..]),
        _ => md.to_string(),
    }
}
