//! Plane charts for the game of kind (`dogfight capture-region`): a classified grid drawn as
//! coloured cells, curves (barrier, jump and fold surfaces, paths) and marks, with axes, ticks,
//! a legend and caption lines. SVG written by hand, deterministic, every element tagged with
//! a `class` (`cell`, `line <label>`, `mark`, `axis x`, `legend`) for tests.

use std::fmt::Write as _;

use super::labels::{fit, text_width, wrap};
use crate::markup::escape as esc;

const WIDTH: f64 = 960.0;
const HEIGHT: f64 = 720.0;
const FONT: &str = "DejaVu Sans Mono, monospace";
const LEFT: f64 = 90.0;
const RIGHT: f64 = 230.0;
const TOP: f64 = 50.0;
const BOTTOM: f64 = 110.0;

/// A classified grid: `codes[j * nx + i]` is the class of cell (x_i, y_j); cells are centred
/// on the grid values, which span the chart's ranges.
#[derive(Debug, Clone, PartialEq)]
pub struct Cells {
    /// Columns (x).
    pub nx: usize,
    /// Rows (y).
    pub ny: usize,
    /// Class codes, x fastest.
    pub codes: Vec<u8>,
    /// (code, fill colour, legend label) for each code drawn.
    pub palette: Vec<(u8, String, String)>,
    /// Codes listed in the legend even where no cell has them (the bins of a colour
    /// scale); the other codes are listed only where some cell has them.
    pub keep: Vec<u8>,
    /// The cells' outer edges `[x0, x1, y0, y1]` in data units, where they cover only part
    /// of the chart (None: the chart's ranges).
    pub extent: Option<[f64; 4]>,
}

/// A polyline.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Points (x, y) in data units; non-finite points break the line.
    pub points: Vec<(f64, f64)>,
    /// Stroke colour.
    pub color: String,
    /// Legend label (also the element's class; empty: not in the legend).
    pub label: String,
    /// Dashed stroke.
    pub dashed: bool,
    /// Stroke width, px.
    pub width: f64,
}

/// A labelled point.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// x, data units.
    pub x: f64,
    /// y, data units.
    pub y: f64,
    /// Text beside it.
    pub label: String,
    /// Colour.
    pub color: String,
}

/// A chart.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// x axis label.
    pub x_label: String,
    /// y axis label.
    pub y_label: String,
    /// x range (min < max).
    pub x_range: (f64, f64),
    /// y range (min < max).
    pub y_range: (f64, f64),
    /// The classified grid, if any.
    pub cells: Option<Cells>,
    /// Curves.
    pub lines: Vec<Line>,
    /// Points.
    pub marks: Vec<Mark>,
    /// Caption lines under the plot.
    pub notes: Vec<String>,
}

/// Ticks at 1, 2 or 5 times a power of ten, 4..10 of them.
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    if !(span > 0.0 && span.is_finite()) {
        return vec![lo];
    }
    let raw = span / 6.0;
    let p = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| span / s <= 8.0)
        .unwrap_or(10.0 * p);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

fn fmt_tick(v: f64) -> String {
    if v == 0.0 {
        "0".to_string()
    } else if v.abs() >= 1e5 || v.abs() < 1e-2 {
        format!("{v:.1e}")
    } else if v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.2}")
    }
}

/// A legend entry's text at (`x`, `ly`), wrapped to the page's right edge in up to three
/// balanced lines; moves `ly` past it.
fn legend_text(x: f64, ly: &mut f64, label: &str) -> String {
    let mut out = String::new();
    for (k, l) in fit(label, WIDTH - 4.0 - x, &[12.0], 3).1.iter().enumerate() {
        if k > 0 {
            *ly += 14.0;
        }
        let _ = write!(out, r#"<text x="{x}" y="{}">{}</text>"#, *ly, esc(l));
    }
    *ly += 20.0;
    out
}

/// The notes wrapped to `width` px, at the largest of 11, 10 and 9 px whose lines (pitch
/// 1.27 em) fit in `height` px; at 9 px, those that fit, the last ending in an ellipsis.
fn notes_fitted(notes: &[String], width: f64, height: f64) -> (f64, Vec<String>) {
    let room = |size: f64| (height / (1.27 * size)).floor() as usize + 1;
    let wrapped =
        |size: f64| -> Vec<String> { notes.iter().flat_map(|n| wrap(n, size, width, 2)).collect() };
    for size in [11.0, 10.0] {
        let lines = wrapped(size);
        if lines.len() <= room(size) {
            return (size, lines);
        }
    }
    let mut lines = wrapped(9.0);
    if lines.len() > room(9.0) {
        lines.truncate(room(9.0));
        if let Some(last) = lines.last_mut() {
            let keep = ((width / text_width("x", 9.0)) as usize).saturating_sub(1);
            *last = last.chars().take(keep).collect::<String>() + "\u{2026}";
        }
    }
    (9.0, lines)
}

/// The chart as SVG text (960 x 720).
pub fn render_chart_svg(c: &Chart) -> String {
    let (x0, x1) = c.x_range;
    let (y0, y1) = c.y_range;
    let pw = WIDTH - LEFT - RIGHT;
    let ph = HEIGHT - TOP - BOTTOM;
    let sx = |x: f64| LEFT + (x - x0) / (x1 - x0) * pw;
    let sy = |y: f64| TOP + ph - (y - y0) / (y1 - y0) * ph;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="{FONT}" font-size="12">"#
    );
    let _ = writeln!(
        s,
        r#"<rect x="0" y="0" width="{WIDTH}" height="{HEIGHT}" fill="white"/>"#
    );
    let _ = writeln!(
        s,
        r#"<defs><clipPath id="plot"><rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}"/></clipPath></defs>"#
    );
    // The title above the plot: one line at 14 px where it fits, else two, set smaller if
    // need be.
    let (size, lines) = fit(&c.title, WIDTH - 24.0, &[14.0, 13.0, 12.0, 11.0], 2);
    for (k, l) in lines.iter().enumerate() {
        let y = if lines.len() == 1 {
            30.0
        } else {
            22.0 + 18.0 * k as f64
        };
        let _ = writeln!(
            s,
            r#"<text class="title" x="12" y="{y}" font-size="{size}">{}</text>"#,
            esc(l)
        );
    }
    if let Some(cells) = &c.cells {
        let (nx, ny) = (cells.nx.max(1), cells.ny.max(1));
        let [ex0, ex1, ey0, ey1] = cells.extent.unwrap_or([x0, x1, y0, y1]);
        let (left, bottom) = (sx(ex0), sy(ey0));
        let cw = (sx(ex1) - left) / nx as f64;
        let ch = (bottom - sy(ey1)) / ny as f64;
        let _ = writeln!(s, r#"<g class="cells" clip-path="url(#plot)">"#);
        for j in 0..ny {
            // run-length encode each row to keep the file small
            let mut i = 0;
            while i < nx {
                let code = cells.codes.get(j * nx + i).copied().unwrap_or(255);
                let mut k = i + 1;
                while k < nx && cells.codes.get(j * nx + k).copied() == Some(code) {
                    k += 1;
                }
                if let Some((_, color, _)) = cells.palette.iter().find(|p| p.0 == code) {
                    let _ = writeln!(
                        s,
                        r#"<rect class="cell c{code}" x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="{color}"/>"#,
                        left + i as f64 * cw,
                        bottom - (j + 1) as f64 * ch,
                        (k - i) as f64 * cw + 0.3,
                        ch + 0.3
                    );
                }
                i = k;
            }
        }
        let _ = writeln!(s, "</g>");
    }
    // axes and ticks
    let _ = writeln!(
        s,
        r##"<rect class="frame" x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}" fill="none" stroke="#333"/>"##
    );
    for t in ticks(x0, x1) {
        let x = sx(t);
        let _ = writeln!(
            s,
            r##"<g class="axis x"><line x1="{x:.2}" y1="{}" x2="{x:.2}" y2="{}" stroke="#333"/><text x="{x:.2}" y="{}" text-anchor="middle">{}</text></g>"##,
            TOP + ph,
            TOP + ph + 5.0,
            TOP + ph + 18.0,
            fmt_tick(t)
        );
    }
    for t in ticks(y0, y1) {
        let y = sy(t);
        let _ = writeln!(
            s,
            r##"<g class="axis y"><line x1="{}" y1="{y:.2}" x2="{LEFT}" y2="{y:.2}" stroke="#333"/><text x="{}" y="{:.2}" text-anchor="end">{}</text></g>"##,
            LEFT - 5.0,
            LEFT - 8.0,
            y + 4.0,
            fmt_tick(t)
        );
    }
    // Axis labels, each on one line within the plot's side (smaller, or cut, if too long).
    let (xs, xl) = fit(&c.x_label, pw + LEFT, &[12.0, 11.0, 10.0], 1);
    let _ = writeln!(
        s,
        r#"<text class="label x" x="{}" y="{}" text-anchor="middle" font-size="{xs}">{}</text>"#,
        LEFT + pw / 2.0,
        TOP + ph + 38.0,
        esc(&xl[0])
    );
    let (ys, yl) = fit(&c.y_label, ph, &[12.0, 11.0, 10.0], 1);
    let _ = writeln!(
        s,
        r#"<text class="label y" x="20" y="{}" text-anchor="middle" font-size="{ys}" transform="rotate(-90 20 {})">{}</text>"#,
        TOP + ph / 2.0,
        TOP + ph / 2.0,
        esc(&yl[0])
    );
    // lines
    let _ = writeln!(s, r#"<g clip-path="url(#plot)">"#);
    for l in &c.lines {
        let mut d = String::new();
        let mut pen = false;
        for &(x, y) in &l.points {
            if !(x.is_finite() && y.is_finite()) {
                pen = false;
                continue;
            }
            let (px, py) = (sx(x).clamp(-1e4, 1e4), sy(y).clamp(-1e4, 1e4));
            let _ = write!(d, "{}{px:.2},{py:.2} ", if pen { "L" } else { "M" });
            pen = true;
        }
        if d.is_empty() {
            continue;
        }
        let dash = if l.dashed {
            r#" stroke-dasharray="6,4""#
        } else {
            ""
        };
        let _ = writeln!(
            s,
            r#"<path class="line {}" d="{}" fill="none" stroke="{}" stroke-width="{}"{dash}/>"#,
            esc(&l.label),
            d.trim_end(),
            l.color,
            l.width
        );
    }
    for m in &c.marks {
        if !(m.x.is_finite() && m.y.is_finite()) {
            continue;
        }
        let (x, y) = (sx(m.x), sy(m.y));
        // The label up and to the right of the point, or on the other side of it where it
        // would leave the plot (which clips it).
        let w = text_width(&m.label, 11.0);
        let (tx, anchor) = if x + 6.0 + w > LEFT + pw {
            (x - 6.0, "end")
        } else {
            (x + 6.0, "start")
        };
        let ty = if y - 6.0 - 11.0 < TOP {
            y + 16.0
        } else {
            y - 6.0
        };
        let _ = writeln!(
            s,
            r#"<g class="mark"><circle cx="{x:.2}" cy="{y:.2}" r="4" fill="{}"/><text x="{tx:.2}" y="{ty:.2}" font-size="11" text-anchor="{anchor}">{}</text></g>"#,
            m.color,
            esc(&m.label)
        );
    }
    let _ = writeln!(s, "</g>");
    // legend
    let lx = WIDTH - RIGHT + 15.0;
    let mut ly = TOP + 10.0;
    let _ = writeln!(s, r#"<g class="legend">"#);
    if let Some(cells) = &c.cells {
        for (code, color, label) in &cells.palette {
            if !cells.codes.contains(code) && !cells.keep.contains(code) {
                continue;
            }
            let _ = writeln!(
                s,
                r##"<rect x="{lx}" y="{}" width="14" height="14" fill="{color}" stroke="#333"/>{}"##,
                ly - 11.0,
                legend_text(lx + 20.0, &mut ly, label)
            );
        }
    }
    for l in c.lines.iter().filter(|l| !l.label.is_empty()) {
        let dash = if l.dashed {
            r#" stroke-dasharray="6,4""#
        } else {
            ""
        };
        let _ = writeln!(
            s,
            r#"<line x1="{lx}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="{}"{dash}/>{}"#,
            ly - 4.0,
            lx + 14.0,
            ly - 4.0,
            l.color,
            l.width,
            legend_text(lx + 20.0, &mut ly, &l.label)
        );
    }
    let _ = writeln!(s, "</g>");
    // Caption lines under the plot, wrapped to the page; smaller type where they would run
    // off its bottom, cut (with an ellipsis) where even that is not enough.
    let first = TOP + ph + 60.0;
    let (size, lines) = notes_fitted(&c.notes, WIDTH - LEFT - 8.0, HEIGHT - 4.0 - first);
    for (k, n) in lines.iter().enumerate() {
        let _ = writeln!(
            s,
            r#"<text class="note" x="{LEFT}" y="{:.2}" font-size="{size}">{}</text>"#,
            first + 1.27 * size * k as f64,
            esc(n)
        );
    }
    s.push_str("</svg>\n");
    s
}
