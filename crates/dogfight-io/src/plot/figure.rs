//! The figure's layout (box, axes, drop lines, labels, legend, caption) and its SVG.
//!
//! The page is 960 x 720 px: a header band with XMAX..ZMIN (y < 64), the plot on the left,
//! the label block and legend in a panel on the right, the caption at the bottom (wrapped to
//! two lines, or set smaller, where it is too long for one). Every text element is measured
//! in the figures' font and kept on the page. The module docs of
//! [`crate::plot`] say how the geometry is chosen.

use std::fmt::Write as _;

pub use super::project::{Bounds, MIN_RANGE_FRACTION};
pub use super::track::{ending, Ending};

use super::labels::{self, label_at, outward, Placer};
use super::project::{corner, View};
use super::svg::{self, dash_attr, end_marker, fmt_fixed, line, px, FONT};
use super::track::Track;
use super::{PlotOptions, Space, Trajectory, Who};
use crate::markup::escape;

/// Page width, px.
pub const WIDTH: u32 = 960;
/// Page height, px.
pub const HEIGHT: u32 = 720;
/// Height of the header band (the extents), px.
pub const HEADER_HEIGHT: u32 = 64;

/// The plot region (left, top, right, bottom) and the margin kept inside it for labels.
const PLOT: [f64; 4] = [20.0, 72.0, 720.0, 664.0];
const PLOT_MARGIN: [f64; 2] = [92.0, 40.0];
/// The right-hand panel (label block and legend).
const PANEL: [f64; 4] = [736.0, 72.0, 944.0, 664.0];
/// The caption band: its baselines, one line or two, and the width it may fill.
const CAPTION_ONE_LINE: f64 = 702.0;
const CAPTION_LAST_LINE: f64 = 712.0;
const CAPTION_WIDTH: f64 = 928.0;
/// Caption sizes tried, largest first (px), and the most lines it may take.
const CAPTION_SIZES: [f64; 4] = [18.0, 16.0, 14.0, 12.0];
const CAPTION_LINES: usize = 2;
/// The label block's and legend's type size and line pitch, px.
const PANEL_SIZE: f64 = 12.0;
const PANEL_PITCH: f64 = 19.0;
/// Height the legend needs below the label block, px (its title, colours and seven items
/// take 197).
const LEGEND_HEIGHT: f64 = 230.0;
/// Points of a polyline closer than this to the last kept one are dropped, px.
const DECIMATE_PX: f64 = 0.5;
/// Most drop lines per aircraft (the interval is widened beyond).
const MAX_DROPS: f64 = 5000.0;

fn colour(who: Who) -> &'static str {
    crate::style::colour(who.player())
}

fn dash(who: Who) -> &'static str {
    match who {
        Who::Pursuer => "",
        Who::Evader => crate::style::EVADER_DASH,
    }
}

/// The caption computed from the trajectory: "Capture takes 10.1 secs", or "No capture:
/// 60.0 secs, final range 14622 ft".
pub fn default_caption(traj: &Trajectory, capture_radius: f64) -> String {
    let e = ending(traj, capture_radius);
    let span = e.t_end - traj.t()[0];
    if e.captured {
        format!("Capture takes {} secs", fmt_fixed(span, 1))
    } else {
        format!(
            "No capture: {} secs, final range {} ft",
            fmt_fixed(span, 1),
            fmt_fixed(e.range, 0)
        )
    }
}

/// One drawn series in world coordinates.
struct Series {
    who: Who,
    curve: Vec<[f64; 3]>,
    drops: Vec<[f64; 3]>,
}

/// A figure laid out: what [`Figure::to_svg`] writes.
pub struct Figure {
    space: Space,
    captured: bool,
    caption: String,
    block: Vec<String>,
    data: Bounds,
    bounds: Bounds,
    view: View,
    series: Vec<Series>,
    origin: bool,
    drop_times: Vec<f64>,
    t_start: f64,
    t_end: f64,
}

impl Figure {
    /// Lays out the figure of `traj` with `opts`. Never fails: options that
    /// [`PlotOptions::validate`] rejects fall back to their defaults.
    pub fn new(traj: &Trajectory, opts: &PlotOptions) -> Figure {
        let d = PlotOptions::default();
        let az = finite_or(opts.azimuth_deg, d.azimuth_deg);
        let el = finite_or(opts.elevation_deg, d.elevation_deg).clamp(-90.0, 90.0);
        let radius = positive_or(opts.capture_radius, d.capture_radius);
        let end = ending(traj, radius);
        let t_start = traj.t()[0];
        let span = end.t_end - t_start;
        let interval = positive_or(opts.drop_interval, d.drop_interval).max(span / MAX_DROPS);
        let n_drops = ((span / interval) * (1.0 + 1e-9)).floor() as usize + 1;
        let drop_times: Vec<f64> = (0..n_drops)
            .map(|k| (t_start + k as f64 * interval).min(end.t_end))
            .collect();

        let tracks: Vec<(Who, Track)> = match opts.space {
            Space::Real => Who::BOTH
                .iter()
                .map(|&w| (w, Track::real(traj, w)))
                .collect(),
            Space::Relative => vec![(Who::Evader, Track::relative(traj))],
        };
        let series: Vec<Series> = tracks
            .iter()
            .map(|(who, tr)| Series {
                who: *who,
                curve: tr.curve(end.t_end),
                drops: drop_times.iter().map(|&t| tr.at(t)).collect(),
            })
            .collect();
        let origin = opts.space == Space::Relative;
        let mut data = Bounds::empty();
        for s in &series {
            s.curve.iter().chain(&s.drops).for_each(|p| data.add(*p));
        }
        if origin {
            data.add([0.0; 3]);
        }
        let bounds = data.padded();
        let fit = [
            PLOT[0] + PLOT_MARGIN[0],
            PLOT[1] + PLOT_MARGIN[1],
            PLOT[2] - PLOT_MARGIN[0],
            PLOT[3] - PLOT_MARGIN[1],
        ];
        let view = View::new(&bounds, opts.axes, az, el, fit);

        let caption = match &opts.title {
            Some(t) if !t.trim().is_empty() => t.clone(),
            _ => default_caption(traj, radius),
        };
        let mut block = vec![match opts.space {
            Space::Real => "REAL SPACE".to_string(),
            Space::Relative => "RELATIVE SPACE".to_string(),
        }];
        if origin {
            block.push("(evader - pursuer)".into());
        }
        let model = opts
            .labels
            .iter()
            .find(|(k, _)| k.trim().eq_ignore_ascii_case("model"))
            .map(|(_, v)| v.as_str())
            .or(traj.model());
        if let Some(m) = model {
            block.push(format!("MODEL {m}"));
        }
        for (k, v) in &opts.labels {
            if !k.trim().eq_ignore_ascii_case("model") {
                block.push(format!("{} = {}", k.trim(), v.trim()));
            }
        }
        block.push(format!("{} CSV", traj.kind().name().to_uppercase()));
        block.push(format!(
            "T {} TO {} SECS",
            fmt_fixed(t_start, 2),
            fmt_fixed(end.t_end, 2)
        ));
        block.push(format!(
            "AZ {}  EL {} DEG",
            fmt_fixed(az, 1),
            fmt_fixed(el, 1)
        ));
        Figure {
            space: opts.space,
            captured: end.captured,
            caption,
            block,
            data,
            bounds,
            view,
            series,
            origin,
            drop_times,
            t_start,
            t_end: end.t_end,
        }
    }

    /// Extents of what is drawn (the printed XMAX..ZMIN).
    pub fn data_bounds(&self) -> Bounds {
        self.data
    }

    /// The box drawn: the data's extents, widened where degenerate.
    pub fn box_bounds(&self) -> Bounds {
        self.bounds
    }

    /// The axes (0 = x, 1 = y, 2 = z) whose drawn range was widened beyond the data's (their
    /// end values are starred, and the header says why).
    pub fn widened_axes(&self) -> Vec<usize> {
        self.bounds.widened_from(&self.data)
    }

    /// Where a point (ft) lands on the page (px, y down).
    pub fn project(&self, p: [f64; 3]) -> [f64; 2] {
        self.view.project(p)
    }

    /// The caption.
    pub fn caption(&self) -> &str {
        &self.caption
    }

    /// The caption as set on the page: its type size (px) and its lines.
    pub fn caption_lines(&self) -> (f64, Vec<String>) {
        labels::fit(&self.caption, CAPTION_WIDTH, &CAPTION_SIZES, CAPTION_LINES)
    }

    /// Lines of the label block.
    pub fn label_block(&self) -> &[String] {
        &self.block
    }

    /// Times of the drop lines, s.
    pub fn drop_times(&self) -> &[f64] {
        &self.drop_times
    }

    /// Whether the figure ends in capture.
    pub fn captured(&self) -> bool {
        self.captured
    }

    /// First and last time drawn, s.
    pub fn time_range(&self) -> [f64; 2] {
        [self.t_start, self.t_end]
    }

    /// The SVG text.
    pub fn to_svg(&self) -> String {
        let mut s = String::with_capacity(64 * 1024);
        let w = &mut s;
        let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let _ = writeln!(
            w,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="{FONT}" font-size="12">"#
        );
        let _ = writeln!(w, "<title>{}</title>", escape(&self.caption));
        let _ = writeln!(
            w,
            r##"<rect class="background" x="0" y="0" width="{WIDTH}" height="{HEIGHT}" fill="#ffffff"/>"##
        );
        self.write_header(w);
        self.write_box(w);
        for s in &self.series {
            self.write_ground(w, s);
        }
        for s in &self.series {
            self.write_drops(w, s);
        }
        let pursuer = colour(Who::Pursuer);
        if self.origin {
            let o = self.view.project([0.0; 3]);
            let f = self.view.project([0.0, 0.0, self.bounds.min[2]]);
            let attrs = format!(r#" stroke="{pursuer}" stroke-width="0.8" stroke-opacity="0.6""#);
            let _ = writeln!(w, "{}", line("origin-drop pursuer", o, f, &attrs));
        }
        for s in &self.series {
            self.write_path(w, s);
        }
        for s in &self.series {
            self.write_markers(w, s);
        }
        if self.origin {
            let o = self.view.project([0.0; 3]);
            let _ = writeln!(
                w,
                r#"<circle class="origin pursuer" cx="{}" cy="{}" r="5.5" fill="{pursuer}" stroke="{pursuer}" stroke-width="1"/>"#,
                px(o[0]),
                px(o[1])
            );
        }
        self.write_panel(w);
        let (size, lines) = self.caption_lines();
        let n = lines.len();
        for (i, l) in lines.iter().enumerate() {
            let y = if n == 1 {
                CAPTION_ONE_LINE
            } else {
                CAPTION_LAST_LINE - 1.2 * size * (n - 1 - i) as f64
            };
            let attrs = format!(
                r##" text-anchor="middle" font-size="{}" fill="#000000""##,
                fmt_fixed(size, 0)
            );
            let _ = writeln!(
                w,
                "{}",
                svg::text("caption", 0.5 * f64::from(WIDTH), y, &attrs, l)
            );
        }
        let _ = writeln!(w, "</svg>");
        s
    }

    fn write_header(&self, w: &mut String) {
        let _ = writeln!(w, r##"<g class="header" font-size="15" fill="#000000">"##);
        for (i, axis) in ["X", "Y", "Z"].iter().enumerate() {
            let x = 24 + 240 * i;
            for (row, (tag, v)) in [("MAX", self.data.max[i]), ("MIN", self.data.min[i])]
                .iter()
                .enumerate()
            {
                let _ = writeln!(
                    w,
                    r#"<text class="extent {}{}" x="{x}" y="{}">{axis}{tag} {}</text>"#,
                    axis.to_lowercase(),
                    tag.to_lowercase(),
                    26 + 22 * row,
                    fmt_fixed(*v, 1)
                );
            }
        }
        // Units, and why an axis's ends may differ from the extents above.
        let x = PANEL[0] + 8.0;
        let mut notes = vec![("extent-note", "EXTENTS OF THE DATA, FT".to_string())];
        let widened = self.widened_axes();
        if !widened.is_empty() {
            let names: Vec<&str> = widened.iter().map(|&i| ["X", "Y", "Z"][i]).collect();
            let pct = fmt_fixed(100.0 * MIN_RANGE_FRACTION, 0);
            notes.push((
                "widened-note",
                format!("* {} AXIS ENDS WIDENED", names.join(", ")),
            ));
            notes.push(("widened-note", format!("  TO {pct}% OF LONGEST AXIS")));
        }
        for (k, (class, text)) in notes.iter().enumerate() {
            let y = 24.0 + 16.0 * k as f64;
            let _ = writeln!(w, "{}", svg::text(class, x, y, r#" font-size="12""#, text));
        }
        let _ = writeln!(w, "</g>");
    }

    fn write_box(&self, w: &mut String) {
        let b = &self.bounds;
        let t = self.view.toward;
        let floor = |x: bool, y: bool| self.view.project(corner(b, x, y, false));
        let _ = writeln!(
            w,
            r##"<g class="box" stroke="#b4b4b4" stroke-width="0.8" fill="none">"##
        );
        for (a, c) in [
            ((false, false), (true, false)),
            ((true, false), (true, true)),
            ((true, true), (false, true)),
            ((false, true), (false, false)),
        ] {
            let _ = writeln!(w, "{}", line("floor", floor(a.0, a.1), floor(c.0, c.1), ""));
        }
        let _ = writeln!(w, "</g>");
        // The rest of the box, fainter: the four uprights and the top.
        let _ = writeln!(
            w,
            r##"<g class="box" stroke="#d2d2d2" stroke-width="0.7" stroke-dasharray="3 3" fill="none">"##
        );
        let quad = [(false, false), (true, false), (true, true), (false, true)];
        for (k, &(x, y)) in quad.iter().enumerate() {
            let (nx, ny) = quad[(k + 1) % 4];
            for (class, a, c) in [
                ("upright", corner(b, x, y, false), corner(b, x, y, true)),
                ("top", corner(b, x, y, true), corner(b, nx, ny, true)),
            ] {
                let (p, q) = (self.view.project(a), self.view.project(c));
                let _ = writeln!(w, "{}", line(class, p, q, ""));
            }
        }
        let _ = writeln!(w, "</g>");

        // X along the floor edge nearer the viewer in y, Y along the one nearer in x, Z up
        // from the floor corner furthest left on the page.
        let y_near = t[1] >= 0.0;
        let x_near = t[0] >= 0.0;
        let z_at = [(false, false), (true, false), (false, true), (true, true)]
            .into_iter()
            .min_by(|a, c| floor(a.0, a.1)[0].total_cmp(&floor(c.0, c.1)[0]))
            .unwrap_or((false, false));
        let axes: [(&str, usize, [f64; 3], [f64; 3]); 3] = [
            (
                "x",
                0,
                corner(b, false, y_near, false),
                corner(b, true, y_near, false),
            ),
            (
                "y",
                1,
                corner(b, x_near, false, false),
                corner(b, x_near, true, false),
            ),
            (
                "z",
                2,
                corner(b, z_at.0, z_at.1, false),
                corner(b, z_at.0, z_at.1, true),
            ),
        ];
        let mid = self.view.project(std::array::from_fn(|i| {
            0.5 * (self.bounds.min[i] + self.bounds.max[i])
        }));
        let _ = writeln!(
            w,
            r##"<g class="axes" stroke="#000000" stroke-width="1.3" fill="none">"##
        );
        for (name, _, a, c) in &axes {
            let (p, q) = (self.view.project(*a), self.view.project(*c));
            let _ = writeln!(w, "{}", line(&format!("axis {name}"), p, q, ""));
        }
        let _ = writeln!(w, "</g>");
        let _ = writeln!(w, r##"<g class="axis-labels" fill="#000000">"##);
        // Values first, then names; each label moved further out from its axis until it
        // overlaps none placed before it (short axes of a nearly vertical or planar path
        // crowd their labels together), and kept on the page left of the panel.
        let widened = self.widened_axes();
        let mut placer = Placer::new([
            4.0,
            f64::from(HEADER_HEIGHT) + 2.0,
            PANEL[0] - 4.0,
            PLOT[3] + 2.0,
        ]);
        let mut out = Vec::new();
        for (name, i, a, c) in &axes {
            let (p, q) = (self.view.project(*a), self.view.project(*c));
            let n = outward(p, q, mid);
            // Along an axis that runs across the page each value reads inward from its end,
            // so that two axes meeting at a corner keep their labels apart.
            let across = (q[0] - p[0]).abs() > 0.3 * (q[0] - p[0]).hypot(q[1] - p[1]);
            let left = if p[0] <= q[0] { "min" } else { "max" };
            let star = if widened.contains(i) { "*" } else { "" };
            for (end, pt, v) in [("min", p, b.min[*i]), ("max", q, b.max[*i])] {
                let text = format!("{}{star}", fmt_fixed(v, 1));
                let (x, y, mut anchor) = label_at(pt, n, 12.0);
                if across {
                    anchor = if end == left { "start" } else { "end" };
                }
                let at = placer.place([x, y], n, anchor, &text, 12.0);
                let attrs = format!(r#" text-anchor="{anchor}""#);
                out.push(svg::text(
                    &format!("axis-value {name} {end}"),
                    at[0],
                    at[1],
                    &attrs,
                    &text,
                ));
            }
        }
        for (name, _, a, c) in &axes {
            let (p, q) = (self.view.project(*a), self.view.project(*c));
            let n = outward(p, q, mid);
            let m = [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])];
            let text = format!("{} (ft)", name.to_uppercase());
            let (x, y, anchor) = label_at(m, n, 16.0);
            let at = placer.place([x, y], n, anchor, &text, 14.0);
            let attrs = format!(r#" text-anchor="{anchor}" font-size="14""#);
            out.push(svg::text(
                &format!("axis-name {name}"),
                at[0],
                at[1],
                &attrs,
                &text,
            ));
        }
        for l in out {
            let _ = writeln!(w, "{l}");
        }
        let _ = writeln!(w, "</g>");
    }

    fn write_ground(&self, w: &mut String, s: &Series) {
        let z = self.bounds.min[2];
        let pts = self.points(s.curve.iter().map(|p| [p[0], p[1], z]));
        let dash = dash_attr(dash(s.who), "stroke-dasharray");
        let _ = writeln!(
            w,
            r#"<polyline class="ground {}" points="{pts}" fill="none" stroke="{}" stroke-width="1" stroke-opacity="0.55"{dash}/>"#,
            s.who.name(),
            colour(s.who)
        );
    }

    fn write_drops(&self, w: &mut String, s: &Series) {
        let z = self.bounds.min[2];
        let _ = writeln!(
            w,
            r#"<g class="drops {}" stroke="{}" stroke-width="0.7" stroke-opacity="0.5">"#,
            s.who.name(),
            colour(s.who)
        );
        let class = format!("drop {}", s.who.name());
        for p in &s.drops {
            let a = self.view.project(*p);
            let c = self.view.project([p[0], p[1], z]);
            let _ = writeln!(w, "{}", line(&class, a, c, ""));
        }
        let _ = writeln!(w, "</g>");
    }

    fn write_path(&self, w: &mut String, s: &Series) {
        let pts = self.points(s.curve.iter().copied());
        let dash = dash_attr(dash(s.who), "stroke-dasharray");
        let _ = writeln!(
            w,
            r#"<polyline class="path {}" points="{pts}" fill="none" stroke="{}" stroke-width="2.2" stroke-linejoin="round"{dash}/>"#,
            s.who.name(),
            colour(s.who)
        );
    }

    fn write_markers(&self, w: &mut String, s: &Series) {
        let c = colour(s.who);
        let p = self.view.project(s.curve[0]);
        let _ = writeln!(
            w,
            r##"<circle class="start {}" cx="{}" cy="{}" r="5" fill="#ffffff" stroke="{c}" stroke-width="2"/>"##,
            s.who.name(),
            px(p[0]),
            px(p[1])
        );
        let q = self.view.project(s.curve[s.curve.len() - 1]);
        let _ = writeln!(w, "{}", end_marker(self.captured, s.who.name(), q, c));
    }

    /// The label block as drawn: each line wrapped to the panel, and no more lines than
    /// leave room for the legend (the last then says how many were left out).
    pub fn panel_lines(&self) -> Vec<String> {
        let width = PANEL[2] - PANEL[0] - 24.0;
        let wrapped: Vec<Vec<String>> = self
            .block
            .iter()
            .map(|l| labels::wrap(l, PANEL_SIZE, width, 2))
            .collect();
        let room = ((PANEL[3] - PANEL[1] - 24.0 - LEGEND_HEIGHT) / PANEL_PITCH).floor() as usize;
        let total: usize = wrapped.iter().map(Vec::len).sum();
        if total <= room {
            return wrapped.concat();
        }
        let mut out = Vec::new();
        for (k, lines) in wrapped.iter().enumerate() {
            if out.len() + lines.len() > room - 1 {
                out.push(format!("... {} MORE LINES", self.block.len() - k));
                break;
            }
            out.extend(lines.iter().cloned());
        }
        out
    }

    fn write_panel(&self, w: &mut String) {
        let [x0, y0, x1, y1] = PANEL;
        let _ = writeln!(
            w,
            r##"<rect class="panel" x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#888888" stroke-width="0.8"/>"##,
            px(x0),
            px(y0),
            px(x1 - x0),
            px(y1 - y0)
        );
        let x = x0 + 12.0;
        let mut y = y0 + 24.0;
        let _ = writeln!(w, r##"<g class="label-block" fill="#000000">"##);
        for (i, l) in self.panel_lines().iter().enumerate() {
            let weight = if i == 0 { r#" font-weight="bold""# } else { "" };
            let _ = writeln!(w, "{}", svg::text("label", x, y, weight, l));
            y += PANEL_PITCH;
        }
        let _ = writeln!(w, "</g>");

        y += 18.0;
        let _ = writeln!(w, r##"<g class="legend" fill="#000000">"##);
        let bold = r#" font-weight="bold""#;
        let _ = writeln!(w, "{}", svg::text("legend-title", x, y, bold, "LEGEND"));
        y += 20.0;
        let _ = writeln!(
            w,
            "{}",
            svg::text("legend-colours", x, y, "", &colours_line())
        );
        y += 22.0;
        let (lx0, lx1, tx) = (x, x + 40.0, x + 50.0);
        let item = |w: &mut String, glyph: String, text: &str, y: f64| {
            let _ = writeln!(w, "{glyph}");
            let _ = writeln!(w, "{}", svg::text("legend-text", tx, y + 4.0, "", text));
        };
        let legend_line = |class: &str, who: Who, width: f64, opacity: f64, y: f64| {
            let attrs = format!(
                r#" stroke="{}" stroke-width="{}" stroke-opacity="{}"{}"#,
                colour(who),
                px(width),
                px(opacity),
                dash_attr(dash(who), "stroke-dasharray")
            );
            line(
                &format!("{class} {}", who.name()),
                [lx0, y],
                [lx1, y],
                &attrs,
            )
        };
        let whos: &[Who] = if self.origin {
            &[Who::Evader]
        } else {
            &Who::BOTH
        };
        if self.origin {
            let g = format!(
                r#"<circle class="legend-glyph origin pursuer" cx="{}" cy="{}" r="5.5" fill="{}"/>"#,
                px(0.5 * (lx0 + lx1)),
                px(y),
                colour(Who::Pursuer)
            );
            item(w, g, "Pursuer (origin)", y);
            y += 20.0;
            let g = legend_line("legend-line", Who::Evader, 2.2, 1.0, y);
            item(w, g, "Evader rel. pursuer", y);
            y += 20.0;
        } else {
            for &who in whos {
                let name = match who {
                    Who::Pursuer => "Pursuer",
                    Who::Evader => "Evader",
                };
                item(w, legend_line("legend-line", who, 2.2, 1.0, y), name, y);
                y += 20.0;
            }
        }
        for &who in whos {
            let text = format!("{} ground track", initial(who));
            item(w, legend_line("legend-ground", who, 1.0, 0.55, y), &text, y);
            y += 20.0;
        }
        let xm = 0.5 * (lx0 + lx1);
        let drop_attrs = format!(
            r#" stroke="{}" stroke-width="0.7" stroke-opacity="0.5""#,
            colour(whos[0])
        );
        let g = line(
            &format!("legend-drop {}", whos[0].name()),
            [xm, y - 8.0],
            [xm, y + 8.0],
            &drop_attrs,
        );
        let text = format!("drop line, {} s", fmt_fixed(self.drop_interval_shown(), 1));
        item(w, g, &text, y);
        y += 24.0;
        let g = format!(
            r##"<circle class="legend-glyph start" cx="{}" cy="{}" r="5" fill="#ffffff" stroke="#000000" stroke-width="2"/>"##,
            px(xm),
            px(y)
        );
        item(w, g, "Start", y);
        y += 22.0;
        let g = end_marker(self.captured, "legend-glyph", [xm, y], "#000000");
        let end = if self.captured {
            "Capture"
        } else {
            "End (no capture)"
        };
        item(w, g, end, y);
        let _ = writeln!(w, "</g>");
    }

    fn drop_interval_shown(&self) -> f64 {
        match self.drop_times.as_slice() {
            [a, b, ..] => b - a,
            _ => 0.4,
        }
    }

    /// Polyline points on the page, dropping those within half a pixel of the last kept.
    fn points(&self, pts: impl Iterator<Item = [f64; 3]>) -> String {
        svg::points(pts.map(|p| self.view.project(p)), DECIMATE_PX)
    }
}

impl std::fmt::Debug for Figure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Figure")
            .field("space", &self.space)
            .field("caption", &self.caption)
            .field("data", &self.data)
            .field("bounds", &self.bounds)
            .finish_non_exhaustive()
    }
}

/// The legend's line naming the colours: "RED PURSUER, BLUE EVADER".
fn colours_line() -> String {
    let name = |who: Who| crate::style::colour_name(who.player()).to_uppercase();
    format!(
        "{} PURSUER, {} EVADER",
        name(Who::Pursuer),
        name(Who::Evader)
    )
}

fn initial(who: Who) -> &'static str {
    match who {
        Who::Pursuer => "P",
        Who::Evader => "E",
    }
}

fn finite_or(x: f64, d: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        d
    }
}

fn positive_or(x: f64, d: f64) -> f64 {
    if x.is_finite() && x > 0.0 {
        x
    } else {
        d
    }
}
