//! The figure's layout (projection, box, axes, drop lines, labels) and its SVG writer.
//!
//! The page is 960 x 720 px: a header band with XMAX..ZMIN (y < 64), the plot on the left,
//! the label block and legend in a panel on the right, the caption at the bottom. The
//! module docs of [`crate::plot`] say how the geometry is chosen.

use std::fmt::Write as _;

use super::{Axes, CsvKind, PlotOptions, Space, Trajectory, Who};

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
/// Smallest axis range, as a fraction of the largest.
const MIN_RANGE_FRACTION: f64 = 0.2;
/// Time step of the drawn curve when velocities allow Hermite interpolation, s.
const CURVE_DT: f64 = 0.05;
/// Points of a polyline closer than this to the last kept one are dropped, px.
const DECIMATE_PX: f64 = 0.5;
/// Most drop lines per aircraft (the interval is widened beyond).
const MAX_DROPS: f64 = 5000.0;

const PURSUER_COLOUR: &str = "#1f5fbf";
const EVADER_COLOUR: &str = "#c62a1f";
const EVADER_DASH: &str = "9 5";
const FONT: &str = "DejaVu Sans Mono, monospace";

fn colour(who: Who) -> &'static str {
    match who {
        Who::Pursuer => PURSUER_COLOUR,
        Who::Evader => EVADER_COLOUR,
    }
}

fn dash(who: Who) -> &'static str {
    match who {
        Who::Pursuer => "",
        Who::Evader => EVADER_DASH,
    }
}

/// An axis-aligned box: per coordinate minimum and maximum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// x, y, z minima, ft.
    pub min: [f64; 3],
    /// x, y, z maxima, ft.
    pub max: [f64; 3],
}

impl Bounds {
    fn empty() -> Self {
        Bounds {
            min: [f64::INFINITY; 3],
            max: [f64::NEG_INFINITY; 3],
        }
    }

    fn add(&mut self, p: [f64; 3]) {
        for (i, c) in p.into_iter().enumerate() {
            self.min[i] = self.min[i].min(c);
            self.max[i] = self.max[i].max(c);
        }
    }

    fn range(&self, i: usize) -> f64 {
        self.max[i] - self.min[i]
    }

    /// Widened so that no range is under 20 % of the largest, nor under 1 ft.
    fn padded(&self) -> Bounds {
        let largest = (0..3).map(|i| self.range(i)).fold(1.0, f64::max);
        let least = (MIN_RANGE_FRACTION * largest).max(1.0);
        let mut b = *self;
        for i in 0..3 {
            if self.range(i) < least {
                let c = 0.5 * (self.min[i] + self.max[i]);
                b.min[i] = c - 0.5 * least;
                b.max[i] = c + 0.5 * least;
            }
        }
        b
    }
}

/// A path to draw: one aircraft in real space, or the evader relative to the pursuer.
struct Track {
    t: Vec<f64>,
    pos: Vec<[f64; 3]>,
    vel: Option<Vec<[f64; 3]>>,
}

impl Track {
    fn real(traj: &Trajectory, who: Who) -> Track {
        Track {
            t: traj.t().to_vec(),
            pos: traj.positions(who).to_vec(),
            vel: traj.velocities(who).map(<[_]>::to_vec),
        }
    }

    fn relative(traj: &Trajectory) -> Track {
        let sub = |a: &[[f64; 3]], b: &[[f64; 3]]| -> Vec<[f64; 3]> {
            a.iter().zip(b).map(|(a, b)| sub3(*a, *b)).collect()
        };
        let vel = match (traj.velocities(Who::Evader), traj.velocities(Who::Pursuer)) {
            (Some(ve), Some(vp)) => Some(sub(ve, vp)),
            _ => None,
        };
        Track {
            t: traj.t().to_vec(),
            pos: sub(traj.positions(Who::Evader), traj.positions(Who::Pursuer)),
            vel,
        }
    }

    /// Position in interval i (t[i] < t[i+1]) at fraction s.
    fn eval(&self, i: usize, s: f64) -> [f64; 3] {
        let (p0, p1) = (self.pos[i], self.pos[i + 1]);
        match &self.vel {
            Some(v) => {
                let dt = self.t[i + 1] - self.t[i];
                let (v0, v1) = (v[i], v[i + 1]);
                let s2 = s * s;
                let s3 = s2 * s;
                let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
                let h10 = s3 - 2.0 * s2 + s;
                let h01 = -2.0 * s3 + 3.0 * s2;
                let h11 = s3 - s2;
                std::array::from_fn(|k| {
                    h00 * p0[k] + h10 * dt * v0[k] + h01 * p1[k] + h11 * dt * v1[k]
                })
            }
            None => std::array::from_fn(|k| p0[k] + s * (p1[k] - p0[k])),
        }
    }

    /// Position at time `time`: interpolated inside the samples, held before the first,
    /// extrapolated with the last velocity (held without one) after the last.
    fn at(&self, time: f64) -> [f64; 3] {
        let n = self.t.len();
        let last = n - 1;
        if time >= self.t[last] {
            let p = self.pos[last];
            return match &self.vel {
                Some(v) => {
                    let d = time - self.t[last];
                    std::array::from_fn(|k| p[k] + d * v[last][k])
                }
                None => p,
            };
        }
        if time <= self.t[0] {
            return self.pos[0];
        }
        let i = self.t.partition_point(|&x| x <= time) - 1;
        let dt = self.t[i + 1] - self.t[i];
        self.eval(i, (time - self.t[i]) / dt)
    }

    /// The curve to draw, from the first sample to `t_end` (>= the last sample's time).
    fn curve(&self, t_end: f64) -> Vec<[f64; 3]> {
        let n = self.t.len();
        let mut out = Vec::with_capacity(n);
        for i in 0..n.saturating_sub(1) {
            let dt = self.t[i + 1] - self.t[i];
            if dt <= 0.0 {
                continue;
            }
            let k = if self.vel.is_some() {
                (dt / CURVE_DT).ceil().clamp(1.0, 200.0) as usize
            } else {
                1
            };
            for j in 0..k {
                out.push(self.eval(i, j as f64 / k as f64));
            }
        }
        out.push(self.pos[n - 1]);
        if t_end > self.t[n - 1] {
            out.push(self.at(t_end));
        }
        out
    }
}

fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm3(a: [f64; 3]) -> f64 {
    dot3(a, a).sqrt()
}

/// How an engagement ends, as far as the CSV tells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ending {
    /// Whether the last point is capture.
    pub captured: bool,
    /// Time of the last point drawn (the capture time where captured), s.
    pub t_end: f64,
    /// Range there, ft.
    pub range: f64,
}

/// How the trajectory ends: a backward CSV at capture (its last row, t = 0); a simulate CSV
/// at capture when the last row's relative motion, extrapolated, reaches the capture radius
/// within two update intervals (or the last row is inside it already).
pub fn ending(traj: &Trajectory, capture_radius: f64) -> Ending {
    let n = traj.len();
    let last = n - 1;
    let t_last = traj.t()[last];
    let d = sub3(
        traj.positions(Who::Evader)[last],
        traj.positions(Who::Pursuer)[last],
    );
    let r = norm3(d);
    let no = Ending {
        captured: false,
        t_end: t_last,
        range: r,
    };
    let at_last = Ending {
        captured: true,
        ..no
    };
    let radius = if capture_radius.is_finite() && capture_radius > 0.0 {
        capture_radius
    } else {
        5000.0
    };
    if traj.kind() == CsvKind::Backward || r <= radius {
        return at_last;
    }
    match (traj.velocities(Who::Evader), traj.velocities(Who::Pursuer)) {
        (Some(ve), Some(vp)) => {
            let w = sub3(ve[last], vp[last]);
            let (a, b, c) = (dot3(w, w), 2.0 * dot3(d, w), r * r - radius * radius);
            let disc = b * b - 4.0 * a * c;
            let limit = if n >= 2 {
                2.0 * (t_last - traj.t()[n - 2])
            } else {
                0.0
            };
            if a > 0.0 && b < 0.0 && disc >= 0.0 {
                // The smaller root, written without cancellation.
                let tau = 2.0 * c / (-b + disc.sqrt());
                if tau <= limit {
                    return Ending {
                        captured: true,
                        t_end: t_last + tau,
                        range: radius,
                    };
                }
            }
            no
        }
        _ if r <= radius * 1.001 => at_last,
        _ => no,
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

/// The orthographic view and its fit to the plot region.
#[derive(Debug, Clone, Copy)]
struct View {
    right: [f64; 3],
    up: [f64; 3],
    toward: [f64; 3],
    centre: [f64; 3],
    unit: [f64; 3],
    scale: f64,
    offset: [f64; 2],
}

impl View {
    fn new(bounds: &Bounds, axes: Axes, az_deg: f64, el_deg: f64) -> View {
        let (sa, ca) = az_deg.to_radians().sin_cos();
        let (se, ce) = el_deg.to_radians().sin_cos();
        let right = [-sa, ca, 0.0];
        let up = [-se * ca, -se * sa, ce];
        let toward = [ce * ca, ce * sa, se];
        let centre: [f64; 3] = std::array::from_fn(|i| 0.5 * (bounds.min[i] + bounds.max[i]));
        let largest = (0..3).map(|i| bounds.range(i)).fold(0.0, f64::max);
        let unit: [f64; 3] = std::array::from_fn(|i| match axes {
            Axes::Equal => largest,
            Axes::Fill => bounds.range(i),
        });
        let mut v = View {
            right,
            up,
            toward,
            centre,
            unit,
            scale: 1.0,
            offset: [0.0, 0.0],
        };
        // Fit the box's eight corners into the plot region, centred.
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for k in 0..8 {
            let c = corner(bounds, k & 1 != 0, k & 2 != 0, k & 4 != 0);
            let q = v.raw(c);
            for j in 0..2 {
                lo[j] = lo[j].min(q[j]);
                hi[j] = hi[j].max(q[j]);
            }
        }
        let w = PLOT[2] - PLOT[0] - 2.0 * PLOT_MARGIN[0];
        let h = PLOT[3] - PLOT[1] - 2.0 * PLOT_MARGIN[1];
        let bw = (hi[0] - lo[0]).max(1e-9);
        let bh = (hi[1] - lo[1]).max(1e-9);
        v.scale = (w / bw).min(h / bh);
        let (cx, cy) = (0.5 * (PLOT[0] + PLOT[2]), 0.5 * (PLOT[1] + PLOT[3]));
        v.offset = [
            cx - v.scale * 0.5 * (lo[0] + hi[0]),
            cy + v.scale * 0.5 * (lo[1] + hi[1]),
        ];
        v
    }

    /// Normalised view coordinates (right, up).
    fn raw(&self, p: [f64; 3]) -> [f64; 2] {
        let u: [f64; 3] = std::array::from_fn(|i| (p[i] - self.centre[i]) / self.unit[i]);
        [dot3(u, self.right), dot3(u, self.up)]
    }

    /// Page coordinates, px (y down).
    fn project(&self, p: [f64; 3]) -> [f64; 2] {
        let q = self.raw(p);
        [
            self.offset[0] + self.scale * q[0],
            self.offset[1] - self.scale * q[1],
        ]
    }
}

fn corner(b: &Bounds, x: bool, y: bool, z: bool) -> [f64; 3] {
    [
        if x { b.max[0] } else { b.min[0] },
        if y { b.max[1] } else { b.min[1] },
        if z { b.max[2] } else { b.min[2] },
    ]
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
        let view = View::new(&bounds, opts.axes, az, el);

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

    /// Where a point (ft) lands on the page (px, y down).
    pub fn project(&self, p: [f64; 3]) -> [f64; 2] {
        self.view.project(p)
    }

    /// The caption.
    pub fn caption(&self) -> &str {
        &self.caption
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
        let _ = writeln!(w, "<title>{}</title>", esc(&self.caption));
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
        if self.origin {
            let o = self.view.project([0.0; 3]);
            let f = self.view.project([0.0, 0.0, self.bounds.min[2]]);
            let _ = writeln!(
                w,
                r#"<line class="origin-drop pursuer" x1="{}" y1="{}" x2="{}" y2="{}" stroke="{PURSUER_COLOUR}" stroke-width="0.8" stroke-opacity="0.6"/>"#,
                px(o[0]),
                px(o[1]),
                px(f[0]),
                px(f[1])
            );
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
                r#"<circle class="origin pursuer" cx="{}" cy="{}" r="5.5" fill="{PURSUER_COLOUR}" stroke="{PURSUER_COLOUR}" stroke-width="1"/>"#,
                px(o[0]),
                px(o[1])
            );
        }
        self.write_panel(w);
        let _ = writeln!(
            w,
            r##"<text class="caption" x="{}" y="702" text-anchor="middle" font-size="18" fill="#000000">{}</text>"##,
            px(0.5 * f64::from(WIDTH)),
            esc(&self.caption)
        );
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
            let (p, q) = (floor(a.0, a.1), floor(c.0, c.1));
            let _ = writeln!(
                w,
                r#"<line class="floor" x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
                px(p[0]),
                px(p[1]),
                px(q[0]),
                px(q[1])
            );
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
                let _ = writeln!(
                    w,
                    r#"<line class="{class}" x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
                    px(p[0]),
                    px(p[1]),
                    px(q[0]),
                    px(q[1])
                );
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
            let _ = writeln!(
                w,
                r#"<line class="axis {name}" x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
                px(p[0]),
                px(p[1]),
                px(q[0]),
                px(q[1])
            );
        }
        let _ = writeln!(w, "</g>");
        let _ = writeln!(w, r##"<g class="axis-labels" fill="#000000">"##);
        // Values first, then names; each label moved further out from its axis until it
        // overlaps none placed before it (short axes of a nearly vertical or planar path
        // crowd their labels together).
        let mut placed: Vec<[f64; 4]> = Vec::new();
        let mut labels = Vec::new();
        for (name, i, a, c) in &axes {
            let (p, q) = (self.view.project(*a), self.view.project(*c));
            let n = outward(p, q, mid);
            // Along an axis that runs across the page each value reads inward from its end,
            // so that two axes meeting at a corner keep their labels apart.
            let across = (q[0] - p[0]).abs() > 0.3 * (q[0] - p[0]).hypot(q[1] - p[1]);
            let left = if p[0] <= q[0] { "min" } else { "max" };
            for (end, pt, v) in [("min", p, b.min[*i]), ("max", q, b.max[*i])] {
                let text = fmt_fixed(v, 1);
                let (x, y, mut anchor) = label_at(pt, n, 12.0);
                if across {
                    anchor = if end == left { "start" } else { "end" };
                }
                let (x, y) = place(&mut placed, [x, y], n, anchor, &text, 12.0);
                labels.push(format!(
                    r#"<text class="axis-value {name} {end}" x="{}" y="{}" text-anchor="{anchor}">{text}</text>"#,
                    px(x),
                    px(y),
                ));
            }
        }
        for (name, _, a, c) in &axes {
            let (p, q) = (self.view.project(*a), self.view.project(*c));
            let n = outward(p, q, mid);
            let m = [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])];
            let text = format!("{} (ft)", name.to_uppercase());
            let (x, y, anchor) = label_at(m, n, 16.0);
            let (x, y) = place(&mut placed, [x, y], n, anchor, &text, 14.0);
            labels.push(format!(
                r#"<text class="axis-name {name}" x="{}" y="{}" text-anchor="{anchor}" font-size="14">{text}</text>"#,
                px(x),
                px(y),
            ));
        }
        for l in labels {
            let _ = writeln!(w, "{l}");
        }
        let _ = writeln!(w, "</g>");
    }

    fn write_ground(&self, w: &mut String, s: &Series) {
        let z = self.bounds.min[2];
        let pts = self.points(s.curve.iter().map(|p| [p[0], p[1], z]));
        let dash = dash_attr(s.who, "stroke-dasharray");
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
        for p in &s.drops {
            let a = self.view.project(*p);
            let c = self.view.project([p[0], p[1], z]);
            let _ = writeln!(
                w,
                r#"<line class="drop {}" x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
                s.who.name(),
                px(a[0]),
                px(a[1]),
                px(c[0]),
                px(c[1])
            );
        }
        let _ = writeln!(w, "</g>");
    }

    fn write_path(&self, w: &mut String, s: &Series) {
        let pts = self.points(s.curve.iter().copied());
        let dash = dash_attr(s.who, "stroke-dasharray");
        let _ = writeln!(
            w,
            r#"<polyline class="path {}" points="{pts}" fill="none" stroke="{}" stroke-width="2.2" stroke-linejoin="round"{dash}/>"#,
            s.who.name(),
            colour(s.who)
        );
    }

    fn write_markers(&self, w: &mut String, s: &Series) {
        let c = colour(s.who);
        let first = s.curve[0];
        let last = s.curve[s.curve.len() - 1];
        let p = self.view.project(first);
        let _ = writeln!(
            w,
            r##"<circle class="start {}" cx="{}" cy="{}" r="5" fill="#ffffff" stroke="{c}" stroke-width="2"/>"##,
            s.who.name(),
            px(p[0]),
            px(p[1])
        );
        let q = self.view.project(last);
        let _ = writeln!(w, "{}", end_marker(self.captured, s.who.name(), q, c));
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
        for (i, line) in self.block.iter().enumerate() {
            let weight = if i == 0 { r#" font-weight="bold""# } else { "" };
            let _ = writeln!(
                w,
                r#"<text class="label" x="{}" y="{}"{weight}>{}</text>"#,
                px(x),
                px(y),
                esc(line)
            );
            y += 19.0;
        }
        let _ = writeln!(w, "</g>");

        y += 18.0;
        let _ = writeln!(w, r##"<g class="legend" fill="#000000">"##);
        let _ = writeln!(
            w,
            r#"<text class="legend-title" x="{}" y="{}" font-weight="bold">LEGEND</text>"#,
            px(x),
            px(y)
        );
        y += 22.0;
        let (lx0, lx1, tx) = (x, x + 40.0, x + 50.0);
        let item = |w: &mut String, glyph: String, text: &str, y: f64| {
            let _ = writeln!(w, "{glyph}");
            let _ = writeln!(
                w,
                r#"<text class="legend-text" x="{}" y="{}">{}</text>"#,
                px(tx),
                px(y + 4.0),
                esc(text)
            );
        };
        let line = |class: &str, who: Who, width: f64, opacity: f64, y: f64| {
            format!(
                r#"<line class="{class} {}" x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="{}" stroke-opacity="{}"{}/>"#,
                who.name(),
                px(lx0),
                px(y),
                px(lx1),
                px(y),
                colour(who),
                px(width),
                px(opacity),
                dash_attr(who, "stroke-dasharray")
            )
        };
        let whos: &[Who] = if self.origin {
            &[Who::Evader]
        } else {
            &Who::BOTH
        };
        if self.origin {
            let g = format!(
                r#"<circle class="legend-glyph origin pursuer" cx="{}" cy="{}" r="5.5" fill="{PURSUER_COLOUR}"/>"#,
                px(0.5 * (lx0 + lx1)),
                px(y)
            );
            item(w, g, "Pursuer (origin)", y);
            y += 20.0;
            item(
                w,
                line("legend-line", Who::Evader, 2.2, 1.0, y),
                "Evader rel. pursuer",
                y,
            );
            y += 20.0;
        } else {
            for &who in whos {
                let name = match who {
                    Who::Pursuer => "Pursuer",
                    Who::Evader => "Evader",
                };
                item(w, line("legend-line", who, 2.2, 1.0, y), name, y);
                y += 20.0;
            }
        }
        for &who in whos {
            let text = format!("{} ground track", initial(who));
            item(w, line("legend-ground", who, 1.0, 0.55, y), &text, y);
            y += 20.0;
        }
        let drop = |who: Who, y: f64| {
            format!(
                r#"<line class="legend-drop {}" x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="0.7" stroke-opacity="0.5"/>"#,
                who.name(),
                px(0.5 * (lx0 + lx1)),
                px(y - 8.0),
                px(0.5 * (lx0 + lx1)),
                px(y + 8.0),
                colour(who)
            )
        };
        let text = format!("drop line, {} s", fmt_fixed(self.drop_interval_shown(), 1));
        item(w, drop(whos[0], y), &text, y);
        y += 24.0;
        let mid = [0.5 * (lx0 + lx1), y];
        let g = format!(
            r##"<circle class="legend-glyph start" cx="{}" cy="{}" r="5" fill="#ffffff" stroke="#000000" stroke-width="2"/>"##,
            px(mid[0]),
            px(mid[1])
        );
        item(w, g, "Start", y);
        y += 22.0;
        let mid = [0.5 * (lx0 + lx1), y];
        let g = end_marker(self.captured, "legend-glyph", mid, "#000000");
        item(
            w,
            g,
            if self.captured {
                "Capture"
            } else {
                "End (no capture)"
            },
            y,
        );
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
        let mut out = String::new();
        let mut last: Option<[f64; 2]> = None;
        let mut pending: Option<[f64; 2]> = None;
        for p in pts {
            let q = self.view.project(p);
            if let Some(l) = last {
                if (q[0] - l[0]).hypot(q[1] - l[1]) < DECIMATE_PX {
                    pending = Some(q);
                    continue;
                }
            }
            push_point(&mut out, q);
            last = Some(q);
            pending = None;
        }
        if let Some(q) = pending {
            push_point(&mut out, q);
        }
        if last.is_some() && !out.contains(' ') {
            // A single point: repeat it so the polyline has two.
            let first = out.clone();
            out.push(' ');
            out.push_str(&first);
        }
        out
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

fn initial(who: Who) -> &'static str {
    match who {
        Who::Pursuer => "P",
        Who::Evader => "E",
    }
}

fn push_point(out: &mut String, q: [f64; 2]) {
    if !out.is_empty() {
        out.push(' ');
    }
    let _ = write!(out, "{},{}", px(q[0]), px(q[1]));
}

fn dash_attr(who: Who, attr: &str) -> String {
    match dash(who) {
        "" => String::new(),
        d => format!(r#" {attr}="{d}""#),
    }
}

/// A filled diamond (capture) or a hollow square (the end without capture).
fn end_marker(captured: bool, class: &str, q: [f64; 2], c: &str) -> String {
    let (x, y) = (q[0], q[1]);
    if captured {
        let r = 7.0;
        format!(
            r#"<path class="capture {class}" d="M {} {} L {} {} L {} {} L {} {} Z" fill="{c}" stroke="{c}" stroke-width="1"/>"#,
            px(x),
            px(y - r),
            px(x + r),
            px(y),
            px(x),
            px(y + r),
            px(x - r),
            px(y)
        )
    } else {
        let r = 5.0;
        format!(
            r##"<rect class="end {class}" x="{}" y="{}" width="{}" height="{}" fill="#ffffff" stroke="{c}" stroke-width="2"/>"##,
            px(x - r),
            px(y - r),
            px(2.0 * r),
            px(2.0 * r)
        )
    }
}

/// Unit normal of segment p-q on the page, pointing away from `mid`.
fn outward(p: [f64; 2], q: [f64; 2], mid: [f64; 2]) -> [f64; 2] {
    let d = [q[0] - p[0], q[1] - p[1]];
    let len = d[0].hypot(d[1]);
    let m = [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])];
    let away = [m[0] - mid[0], m[1] - mid[1]];
    let n = if len > 1e-9 {
        [-d[1] / len, d[0] / len]
    } else {
        let l = away[0].hypot(away[1]);
        if l > 1e-9 {
            [away[0] / l, away[1] / l]
        } else {
            [-1.0, 0.0]
        }
    };
    if n[0] * away[0] + n[1] * away[1] < 0.0 {
        [-n[0], -n[1]]
    } else {
        n
    }
}

/// Where a label goes: `dist` px from `pt` along `n`, anchored on its side.
fn label_at(pt: [f64; 2], n: [f64; 2], dist: f64) -> (f64, f64, &'static str) {
    let anchor = if n[0] > 0.5 {
        "start"
    } else if n[0] < -0.5 {
        "end"
    } else {
        "middle"
    };
    // Centre the text on the point vertically (12 px type: about 4 px below the middle).
    (
        pt[0] + dist * n[0],
        pt[1] + dist * n[1] + 4.0 + 4.0 * n[1],
        anchor,
    )
}

/// Moves a label (baseline point `at`, anchored `anchor`) along `n` in 6 px steps until its
/// box overlaps none in `placed` (at most 12 steps), records its box and returns the point.
fn place(
    placed: &mut Vec<[f64; 4]>,
    at: [f64; 2],
    n: [f64; 2],
    anchor: &str,
    text: &str,
    size: f64,
) -> (f64, f64) {
    // DejaVu Sans Mono: every glyph 0.602 em wide; ascent about 0.76 em.
    let w = 0.602 * size * text.chars().count() as f64;
    let bbox = |x: f64, y: f64| {
        let x0 = match anchor {
            "start" => x,
            "end" => x - w,
            _ => x - 0.5 * w,
        };
        [
            x0 - 2.0,
            y - 0.76 * size - 1.0,
            x0 + w + 2.0,
            y + 0.24 * size + 1.0,
        ]
    };
    let overlaps =
        |a: &[f64; 4], b: &[f64; 4]| a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
    let (mut x, mut y) = (at[0], at[1]);
    for _ in 0..12 {
        let b = bbox(x, y);
        if !placed.iter().any(|p| overlaps(p, &b)) {
            break;
        }
        x += 6.0 * n[0];
        y += 6.0 * n[1];
    }
    placed.push(bbox(x, y));
    (x, y)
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

/// A page coordinate: two decimals, never "-0.00", never NaN.
fn px(x: f64) -> String {
    fmt_fixed(x, 2)
}

/// `x` with `decimals` decimals; "-0.0" written "0.0"; a non-finite number written "0".
pub(crate) fn fmt_fixed(x: f64, decimals: usize) -> String {
    if !x.is_finite() {
        return "0".into();
    }
    let s = format!("{x:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
        _ => s,
    }
}

/// XML text escaping.
fn esc(s: &str) -> String {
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
