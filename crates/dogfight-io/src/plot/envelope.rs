//! The pictures of an engagement envelope (`dogfight envelope`, issue 16), drawn with the
//! plane charts of [`super::region`] (SVG by hand; PNG through [`super::render_png`]):
//!
//! - `envelope`: the standard model's Value in filled bands of max_time / 6 s, the capture
//!   boundary of optimal play and each comparison law's;
//! - `envelope_vectogram_difference`: the vectogram model's closed-form Value (Eq. 6-95,
//!   F = k_D V^2 C_Lmax at the start speeds, as the pseudo law takes it, Eq. 7-6) minus the
//!   standard model's Value at every captured start, on a diverging scale: where it is near
//!   zero, the premise of the thesis's pseudo law (Chapter VII: the vectogram solution stands
//!   in for the standard one) holds;
//! - `envelope_loss_LAW`, one per comparison law: the capture time when both sides fly the
//!   law minus the Value, at every captured start; starts where the law does not capture
//!   within max_time are drawn apart.
//!
//! Every figure shows the pursuer at its start (the origin) with its heading, the capture
//! sphere's section at the evader's height, the evader's heading (the same at every start),
//! a scale bar, axes in ft and the fields in s. The diverging scales' bins run from the
//! plotted field's minimum to its maximum, with 0 an edge where the field changes sign; the
//! legend prints every edge ([`Scale`]).

use dogfight_core::study::envelope::{Class, EnvelopeProblem, EnvelopeSolution};

use super::region::{render_chart_svg, Cells, Chart, Line, Mark};
use crate::style;

/// The bins of a diverging colour scale: `edges[0]` is the field's minimum, the last edge
/// its maximum, and 0 is an edge where the field has both signs.
#[derive(Debug, Clone, PartialEq)]
pub struct Scale {
    /// Bin edges, increasing, s.
    pub edges: Vec<f64>,
}

impl Scale {
    /// Eight bins over the finite values of `field`, shared between the sides of 0 in
    /// proportion to their spans where the field changes sign (at least one each); one bin
    /// where every value is the same; None where there is no value.
    pub fn of(field: &[Option<f64>]) -> Option<Scale> {
        let vals = field.iter().flatten().copied().filter(|v| v.is_finite());
        let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        if lo > hi {
            return None;
        }
        let lin = |a: f64, b: f64, n: usize| -> Vec<f64> {
            (0..=n)
                .map(|k| {
                    if k == n {
                        b
                    } else {
                        a + (b - a) * k as f64 / n as f64
                    }
                })
                .collect()
        };
        let edges = if lo == hi {
            vec![lo, hi]
        } else if lo < 0.0 && hi > 0.0 {
            // Eight bins shared between the sides in proportion to their spans.
            let neg = ((8.0 * -lo / (hi - lo)).round() as usize).clamp(1, 7);
            let mut e = lin(lo, 0.0, neg);
            e.extend(lin(0.0, hi, 8 - neg).into_iter().skip(1));
            e
        } else {
            lin(lo, hi, 8)
        };
        Some(Scale { edges })
    }

    /// The bin of `v` (the last bin holds its upper edge).
    pub fn bin(&self, v: f64) -> usize {
        let n = self.edges.len() - 1;
        (1..n).find(|&k| v < self.edges[k]).map_or(n - 1, |k| k - 1)
    }

    /// Decimals that tell every edge from its neighbours: one more than the narrowest bin
    /// needs, at least 2, at most 6.
    pub fn decimals(&self) -> usize {
        let w = self
            .edges
            .windows(2)
            .map(|w| w[1] - w[0])
            .filter(|w| *w > 0.0)
            .fold(f64::INFINITY, f64::min);
        if w.is_finite() {
            ((-w.log10()).ceil() as i64 + 1).clamp(2, 6) as usize
        } else {
            2
        }
    }

    /// Edge `k` as the legend prints it ([`Scale::decimals`], no negative zero).
    pub fn label(&self, k: usize) -> String {
        let s = format!("{:.*}", self.decimals(), self.edges[k]);
        if s.trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            s.trim_start_matches('-').to_string()
        } else {
            s
        }
    }

    /// The colour of bin `k`: blue below 0, white at 0, red above, its depth the bin's
    /// middle over the largest magnitude of the field.
    pub fn colour(&self, k: usize) -> String {
        let big = self.edges[0]
            .abs()
            .max(self.edges[self.edges.len() - 1].abs());
        let mid = 0.5 * (self.edges[k] + self.edges[k + 1]);
        let t = if big > 0.0 { mid / big } else { 0.0 };
        diverging(t)
    }
}

/// Blue (-1), near-white (0), red (+1): the ends of ColorBrewer's RdBu.
fn diverging(t: f64) -> String {
    let t = t.clamp(-1.0, 1.0);
    let white = [247.0, 247.0, 247.0];
    let end = if t < 0.0 {
        [33.0, 102.0, 172.0]
    } else {
        [178.0, 24.0, 43.0]
    };
    let a = t.abs();
    let c: Vec<u8> = (0..3)
        .map(|i| (white[i] + (end[i] - white[i]) * a).round() as u8)
        .collect();
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// A legend number: three decimals, no negative zero.
fn edge(v: f64) -> String {
    let s = format!("{v:.3}");
    if s == "-0.000" {
        "0.000".to_string()
    } else {
        s
    }
}

/// One figure: its file stem, the chart and, for a field on a diverging scale, the scale.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopeFigure {
    /// File name without extension (`envelope`, `envelope_vectogram_difference`,
    /// `envelope_loss_LAW`).
    pub stem: String,
    /// What it shows, one line.
    pub caption: String,
    /// The chart.
    pub chart: Chart,
    /// The field drawn (per cell, None where not drawn on the scale), for a diverging map.
    pub field: Option<Vec<Option<f64>>>,
    /// Its scale (None: no value to draw).
    pub scale: Option<Scale>,
}

impl EnvelopeFigure {
    /// The figure as SVG text.
    pub fn svg(&self) -> String {
        render_chart_svg(&self.chart)
    }
}

/// The stems of the figures of an envelope with comparison laws `laws`, in the order of
/// [`figures`].
pub fn stems(laws: &[String]) -> Vec<String> {
    let mut v = vec![
        "envelope".to_string(),
        "envelope_vectogram_difference".to_string(),
    ];
    v.extend(laws.iter().map(|l| format!("envelope_loss_{l}")));
    v
}

/// Every figure of the envelope: the Value, the vectogram difference, one loss map per law.
pub fn figures(p: &EnvelopeProblem, s: &EnvelopeSolution) -> Vec<EnvelopeFigure> {
    let mut v = vec![value_figure(p, s), difference_figure(p, s)];
    v.extend((0..s.laws.len()).map(|l| loss_figure(p, s, l)));
    v
}

/// Value bins of the picture: (upper bound s, colour), light to dark.
fn bins(max_time: f64) -> Vec<(f64, String)> {
    const RAMP: [&str; 6] = [
        "#fde0c5", "#facba6", "#f8b58b", "#f59e72", "#f2855d", "#ef6a4c",
    ];
    let step = max_time / RAMP.len() as f64;
    RAMP.iter()
        .enumerate()
        .map(|(k, c)| (step * (k + 1) as f64, c.to_string()))
        .collect()
}

/// Half the grid's spacing along an axis (a cell's half-width), ft.
fn half_step(lo: f64, hi: f64, n: usize, fallback: f64) -> f64 {
    if n > 1 {
        (hi - lo) / (n - 1) as f64 / 2.0
    } else {
        fallback
    }
}

/// Edges between cells where `inside` differs, as line segments (NaN-separated) in ft.
fn boundary(p: &EnvelopeProblem, inside: &dyn Fn(usize) -> bool) -> Vec<(f64, f64)> {
    let (nx, ny) = (p.x().n, p.y().n);
    let hx = half_step(p.x().min, p.x().max, nx, 0.5);
    let hy = half_step(p.y().min, p.y().max, ny, 0.5);
    let mut pts = Vec::new();
    let gap = (f64::NAN, f64::NAN);
    for j in 0..ny {
        for i in 0..nx {
            let k = j * nx + i;
            let (x, y) = p.position(k);
            if i + 1 < nx && inside(k) != inside(k + 1) {
                pts.extend([(x + hx, y - hy), (x + hx, y + hy), gap]);
            }
            if j + 1 < ny && inside(k) != inside(k + nx) {
                pts.extend([(x - hx, y + hy), (x + hx, y + hy), gap]);
            }
        }
    }
    pts
}

/// The optimal-play capture boundary.
fn capture_line(p: &EnvelopeProblem, s: &EnvelopeSolution) -> Line {
    Line {
        points: boundary(p, &|k| s.cells[k].class == Class::Captured),
        color: "#222222".to_string(),
        label: format!(
            "capture boundary, optimal play (Value <= {} s)",
            p.max_time()
        ),
        dashed: false,
        width: 2.0,
    }
}

/// A round length near a fifth of `span`: 1, 2 or 5 times a power of ten.
fn scale_length(span: f64) -> f64 {
    let raw = (0.2 * span).max(1e-9);
    let p = 10f64.powf(raw.log10().floor());
    [5.0, 2.0, 1.0]
        .iter()
        .map(|m| m * p)
        .find(|l| *l <= raw)
        .unwrap_or(p)
}

/// The overlays of every figure: the capture sphere, the headings, a scale bar, and the
/// marks of the pursuer and of the evader's heading.
fn overlays(p: &EnvelopeProblem) -> (Vec<Line>, Vec<Mark>) {
    let mut lines = Vec::new();
    // The capture sphere around the pursuer (its section at the evader's height).
    let r = p.params().capture_radius;
    let dz = p.evader().dz;
    if r > dz.abs() {
        let rr = (r * r - dz * dz).sqrt();
        lines.push(Line {
            points: (0..=72)
                .map(|k| {
                    let a = k as f64 * core::f64::consts::TAU / 72.0;
                    (rr * a.cos(), rr * a.sin())
                })
                .collect(),
            color: style::PURSUER.to_string(),
            label: format!("capture sphere R = {r} ft"),
            dashed: false,
            width: 1.0,
        });
    }
    // Headings: the pursuer's from the origin, the evader's from the slice's corner.
    let (xa, ya) = (p.x(), p.y());
    let span = (xa.max - xa.min).max(ya.max - ya.min).max(1.0);
    let arrow = 0.08 * span;
    lines.push(Line {
        points: vec![(0.0, 0.0), (arrow, 0.0)],
        color: style::PURSUER.to_string(),
        label: format!("pursuer heading (V = {} ft/s)", p.pursuer().v),
        dashed: false,
        width: 3.0,
    });
    let chi = p.evader().chi;
    let (ex, ey) = (
        xa.min + 0.12 * (xa.max - xa.min),
        ya.max - 0.12 * (ya.max - ya.min),
    );
    lines.push(Line {
        points: vec![(ex, ey), (ex + arrow * chi.cos(), ey + arrow * chi.sin())],
        color: style::EVADER.to_string(),
        label: format!(
            "evader heading chi = {:.1} deg (V = {} ft/s), every start",
            chi.to_degrees(),
            p.evader().v
        ),
        dashed: false,
        width: 3.0,
    });
    // A scale bar along the bottom right of the slice.
    let len = scale_length(xa.max - xa.min);
    let (bx, by) = (
        xa.max - 0.05 * (xa.max - xa.min) - len,
        ya.min + 0.05 * (ya.max - ya.min),
    );
    lines.push(Line {
        points: vec![(bx, by), (bx + len, by)],
        color: "#000000".to_string(),
        label: format!("scale bar: {len} ft"),
        dashed: false,
        width: 4.0,
    });
    let marks = vec![
        Mark {
            x: 0.0,
            y: 0.0,
            label: "pursuer".to_string(),
            color: style::PURSUER.to_string(),
        },
        Mark {
            x: ex,
            y: ey,
            label: "evader".to_string(),
            color: style::EVADER.to_string(),
        },
    ];
    (lines, marks)
}

/// A chart of the slice with `cells`, `lines` (before the overlays) and `notes`.
fn slice_chart(
    p: &EnvelopeProblem,
    title: String,
    mut cells: Cells,
    mut lines: Vec<Line>,
    mut notes: Vec<String>,
) -> Chart {
    let r = p.params().capture_radius;
    let pad = |lo: f64, hi: f64, n: usize| {
        let h = half_step(lo, hi, n, 0.5 * r);
        (lo - h, hi + h)
    };
    let (gx, gy) = (
        pad(p.x().min, p.x().max, p.x().n),
        pad(p.y().min, p.y().max, p.y().n),
    );
    cells.extent = Some([gx.0, gx.1, gy.0, gy.1]);
    // The chart holds the grid and the pursuer at the origin with room for its mark.
    let m = 0.5 * r;
    let hold = |(lo, hi): (f64, f64)| (lo.min(-m), hi.max(m));
    let (more, marks) = overlays(p);
    lines.extend(more);
    notes.push(format!(
        "Pursuer at the origin heading +x at {} ft/s; evader at each start heading chi = {:.1} deg at {} ft/s, {} ft above; distances ft, times s.",
        p.pursuer().v,
        p.evader().chi.to_degrees(),
        p.evader().v,
        p.evader().dz
    ));
    Chart {
        title,
        x_label: "evader x relative to the pursuer, ft (pursuer heading along +x)".to_string(),
        y_label: "evader y relative to the pursuer, ft".to_string(),
        x_range: hold(gx),
        y_range: hold(gy),
        cells: Some(cells),
        lines,
        marks,
        notes,
    }
}

/// The Value figure: bands of max_time / 6 s, the capture boundary of optimal play and each
/// comparison law's (both sides on it).
fn value_figure(p: &EnvelopeProblem, s: &EnvelopeSolution) -> EnvelopeFigure {
    let b = bins(p.max_time());
    let codes: Vec<u8> = s
        .cells
        .iter()
        .map(|c| match c.class {
            Class::Captured => {
                let t = c.value().unwrap_or(0.0);
                b.iter().position(|(hi, _)| t <= *hi).unwrap_or(b.len() - 1) as u8
            }
            Class::Late => 10,
            Class::Inside => 11,
            Class::NotCaptured => 12,
            Class::Undetermined => 13,
        })
        .collect();
    let mut palette: Vec<(u8, String, String)> = b
        .iter()
        .enumerate()
        .map(|(k, (hi, c))| {
            let lo = if k == 0 { 0.0 } else { b[k - 1].0 };
            (k as u8, c.clone(), format!("Value {lo:.1}-{hi:.1} s"))
        })
        .collect();
    palette.extend(class_palette(p));
    let mut lines = vec![capture_line(p, s)];
    for (l, name) in s.laws.iter().enumerate() {
        lines.push(Line {
            points: boundary(p, &|k| {
                s.cells[k].laws[l].is_some() && s.cells[k].class != Class::Inside
            }),
            color: style::run_colour(l + 1).to_string(),
            label: format!("capture boundary, {name} vs {name}"),
            dashed: true,
            width: 1.5,
        });
    }
    let share = |c: Class| 100.0 * s.share(c);
    let notes = vec![
        format!(
            "{} x {} starts: captured {:.1} %, late {:.1} %, inside {:.1} %, not captured {:.1} %, undetermined {:.1} %.",
            p.x().n,
            p.y().n,
            share(Class::Captured),
            share(Class::Late),
            share(Class::Inside),
            share(Class::NotCaptured),
            share(Class::Undetermined)
        ),
        "Value: T of the fold-free open-loop minimax extremal through the start (warm starts from solved neighbours, cold solves where continuation fails).".to_string(),
        format!(
            "Not captured: no extremal, and no pursuer law of {} captures within max_time against the evader's best of them.",
            s.evidence_laws.join(", ")
        ),
    ];
    let title = format!(
        "Engagement envelope: Value of the standard model (pursuer {} ft/s, evader {} ft/s, dz {} ft)",
        p.pursuer().v,
        p.evader().v,
        p.evader().dz
    );
    EnvelopeFigure {
        stem: "envelope".to_string(),
        caption: format!(
            "The standard model's Value over the slice, s, with the capture boundary of optimal play and of each comparison law ({}).",
            s.laws.join(", ")
        ),
        chart: slice_chart(
            p,
            title,
            Cells {
                nx: p.x().n,
                ny: p.y().n,
                codes,
                palette,
                keep: Vec::new(),
                extent: None,
            },
            lines,
            notes,
        ),
        field: None,
        scale: None,
    }
}

/// The classes without a Value, codes 10..=13.
fn class_palette(p: &EnvelopeProblem) -> Vec<(u8, String, String)> {
    vec![
        (
            10,
            "#d9d9d9".to_string(),
            format!("late: Value > {} s", p.max_time()),
        ),
        (
            11,
            "#555555".to_string(),
            "inside the capture sphere".to_string(),
        ),
        (
            12,
            "#f4f7fb".to_string(),
            "not captured (evidence by play)".to_string(),
        ),
        (
            13,
            "#c9a0dc".to_string(),
            "undetermined (solver gap)".to_string(),
        ),
    ]
}

/// Codes 0.. of `field`'s bins, `other(cell)` elsewhere; the palette of the bins, labelled
/// with their edges and `unit`.
fn field_cells(
    p: &EnvelopeProblem,
    field: &[Option<f64>],
    scale: Option<&Scale>,
    other: &dyn Fn(usize) -> u8,
    mut palette: Vec<(u8, String, String)>,
) -> Cells {
    let bins = scale.map_or(0, |sc| sc.edges.len() - 1);
    let codes = field
        .iter()
        .enumerate()
        .map(|(k, f)| match (f, scale) {
            (Some(v), Some(sc)) => sc.bin(*v) as u8,
            _ => other(k),
        })
        .collect();
    if let Some(sc) = scale {
        let bins: Vec<(u8, String, String)> = (0..sc.edges.len() - 1)
            .map(|k| {
                (
                    k as u8,
                    sc.colour(k),
                    format!("{} to {} s", sc.label(k), sc.label(k + 1)),
                )
            })
            .collect();
        palette.splice(0..0, bins);
    }
    Cells {
        nx: p.x().n,
        ny: p.y().n,
        codes,
        palette,
        keep: (0..bins as u8).collect(),
        extent: None,
    }
}

/// The field's extremes and where they are, for the notes.
fn extremes(field: &[Option<f64>], s: &EnvelopeSolution) -> Option<String> {
    let mut best: Option<(usize, f64, usize, f64)> = None;
    for (k, v) in field.iter().enumerate() {
        if let Some(v) = *v {
            best = Some(match best {
                None => (k, v, k, v),
                Some((a, lo, b, hi)) => {
                    let (a, lo) = if v < lo { (k, v) } else { (a, lo) };
                    let (b, hi) = if v > hi { (k, v) } else { (b, hi) };
                    (a, lo, b, hi)
                }
            });
        }
    }
    best.map(|(a, lo, b, hi)| {
        let c = |k: usize| (s.cells[k].x, s.cells[k].y);
        format!(
            "Range {} s at ({:.0}, {:.0}) ft to {} s at ({:.0}, {:.0}) ft over {} starts.",
            edge(lo),
            c(a).0,
            c(a).1,
            edge(hi),
            c(b).0,
            c(b).1,
            field.iter().flatten().count()
        )
    })
}

/// The vectogram model's closed-form Value minus the standard model's, at captured starts.
pub fn difference_field(s: &EnvelopeSolution) -> Vec<Option<f64>> {
    s.cells
        .iter()
        .map(|c| match (c.class, c.vectogram, c.value()) {
            (Class::Captured, Some(v), Some(t)) => Some(v - t),
            _ => None,
        })
        .collect()
}

/// The law `l`'s capture time (both sides on it) minus the Value, at captured starts where
/// it captures within max_time.
pub fn loss_field(s: &EnvelopeSolution, l: usize) -> Vec<Option<f64>> {
    s.cells
        .iter()
        .map(|c| match (c.class, c.laws[l], c.value()) {
            (Class::Captured, Some(t), Some(v)) => Some(t - v),
            _ => None,
        })
        .collect()
}

/// A loss as a mark's label prints it: signed, two decimals, '-' for none.
pub fn loss_label(v: Option<f64>) -> String {
    v.map_or("-".to_string(), |v| {
        let s = format!("{v:+.2}");
        if s == "-0.00" {
            "+0.00".to_string()
        } else {
            s
        }
    })
}

/// The starts of law `l`'s loss subsample, each marked with its pursuer and evader losses
/// against the optimal opponent ([`dogfight_core::study::envelope::LawLoss`]).
fn loss_marks(s: &EnvelopeSolution, l: usize) -> Vec<Mark> {
    s.cells
        .iter()
        .filter_map(|c| {
            let x = c.losses.get(l).copied().flatten()?;
            Some(Mark {
                x: c.x,
                y: c.y,
                label: format!(
                    "{}/{}",
                    loss_label(x.pursuer_loss),
                    loss_label(x.evader_loss)
                ),
                color: "#000000".to_string(),
            })
        })
        .collect()
}

fn difference_figure(p: &EnvelopeProblem, s: &EnvelopeSolution) -> EnvelopeFigure {
    let field = difference_field(s);
    let scale = Scale::of(&field);
    let other = |k: usize| match s.cells[k].class {
        Class::Captured => 20,
        Class::Inside => 11,
        _ => 21,
    };
    let palette = vec![
        (
            20,
            "#7fbc41".to_string(),
            "captured, no vectogram capture".to_string(),
        ),
        (
            11,
            "#555555".to_string(),
            "inside the capture sphere".to_string(),
        ),
        (
            21,
            "#fbfbf0".to_string(),
            "no Value within max_time".to_string(),
        ),
    ];
    let cells = field_cells(p, &field, scale.as_ref(), &other, palette);
    let mut notes = vec![
        "Vectogram model's closed-form Value (Eq. 6-95, F = k_D V^2 C_Lmax at the start speeds, as the pseudo law takes it) minus the standard model's Value, s: red where the vectogram model is slower, blue where faster; near 0 the pseudo law's premise holds.".to_string(),
    ];
    notes.extend(extremes(&field, s));
    EnvelopeFigure {
        stem: "envelope_vectogram_difference".to_string(),
        caption: "The vectogram model's closed-form Value minus the standard model's Value at each captured start, s.".to_string(),
        chart: slice_chart(
            p,
            "Engagement envelope: vectogram Value minus standard Value, s".to_string(),
            cells,
            vec![capture_line(p, s)],
            notes,
        ),
        field: Some(field),
        scale,
    }
}

fn loss_figure(p: &EnvelopeProblem, s: &EnvelopeSolution, l: usize) -> EnvelopeFigure {
    let name = &s.laws[l];
    let field = loss_field(s, l);
    let scale = Scale::of(&field);
    let other = |k: usize| {
        let c = &s.cells[k];
        match (c.class, c.laws[l].is_some()) {
            (Class::Captured, false) => 20,
            (Class::Inside, _) => 11,
            (_, true) => 22,
            _ => 21,
        }
    };
    let palette = vec![
        (
            20,
            "#7fbc41".to_string(),
            format!("{name} does not capture within {} s", p.max_time()),
        ),
        (
            22,
            "#9e9ac8".to_string(),
            format!("{name} captures, no Value within max_time"),
        ),
        (
            11,
            "#555555".to_string(),
            "inside the capture sphere".to_string(),
        ),
        (21, "#fbfbf0".to_string(), "neither captures".to_string()),
    ];
    let cells = field_cells(p, &field, scale.as_ref(), &other, palette);
    let mut notes = vec![format!(
        "Capture time with both sides flying {name} minus the Value (optimal play), s: red where {name} takes longer, blue where sooner."
    )];
    notes.extend(extremes(&field, s));
    let sampled = loss_marks(s, l);
    if !sampled.is_empty() {
        notes.push(format!(
            "Dots: the {} starts of the loss subsample, labelled P/E: {name}'s loss against the optimal opponent as pursuer (t_P - Value) / as evader (Value - t_E), s; '-' where no capture within max_time.",
            sampled.len()
        ));
    }
    let law_line = Line {
        points: boundary(p, &|k| {
            s.cells[k].laws[l].is_some() && s.cells[k].class != Class::Inside
        }),
        color: style::run_colour(l + 1).to_string(),
        label: format!("capture boundary, {name} vs {name}"),
        dashed: true,
        width: 1.5,
    };
    let mut chart = slice_chart(
        p,
        format!("Engagement envelope: {name} vs {name} capture time minus the Value, s"),
        cells,
        vec![capture_line(p, s), law_line],
        notes,
    );
    chart.marks.extend(sampled);
    EnvelopeFigure {
        stem: format!("envelope_loss_{name}"),
        caption: format!(
            "Capture time with both sides flying {name} minus the Value, s, at each captured start."
        ),
        chart,
        field: Some(field),
        scale,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_spans_the_field_with_zero_an_edge() {
        let f = [Some(-2.0), None, Some(0.5), Some(3.0)];
        let s = Scale::of(&f).unwrap();
        assert_eq!(s.edges.first(), Some(&-2.0));
        assert_eq!(s.edges.last(), Some(&3.0));
        assert!(s.edges.contains(&0.0));
        assert!(s.edges.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(s.bin(-2.0), 0);
        assert_eq!(s.bin(3.0), s.edges.len() - 2);
        let zero = s.edges.iter().position(|e| *e == 0.0).unwrap();
        assert_eq!(s.bin(-0.1), zero - 1);
        assert_eq!(s.bin(0.0), zero);
        // blue below zero, red above, the deepest at the largest magnitude
        let rgb = |c: String| -> [u8; 3] {
            [1, 3, 5].map(|i| u8::from_str_radix(&c[i..i + 2], 16).unwrap())
        };
        let (first, last) = (rgb(s.colour(0)), rgb(s.colour(s.edges.len() - 2)));
        assert!(first[2] > first[0] && last[0] > last[2]);
        assert!(last[1] < first[1]);
        // tiny sides get one bin, and the labels tell the edges apart
        let t = Scale::of(&[Some(-0.0007), Some(0.908)]).unwrap();
        assert_eq!(t.edges.len(), 9);
        assert_eq!(t.edges[1], 0.0);
        let labels: Vec<String> = (0..t.edges.len()).map(|k| t.label(k)).collect();
        assert!(labels.windows(2).all(|w| w[0] != w[1]), "{labels:?}");
        assert!(!labels[1].starts_with('-') && labels[1].parse::<f64>().unwrap() == 0.0);
        assert_eq!(labels[0], "-0.00070");
        let one = Scale::of(&[Some(1.5), Some(1.5)]).unwrap();
        assert_eq!(one.edges, [1.5, 1.5]);
        assert_eq!(one.bin(1.5), 0);
        assert!(Scale::of(&[None, None]).is_none());
        let pos = Scale::of(&[Some(1.0), Some(2.0)]).unwrap();
        assert_eq!(pos.edges.len(), 9);
    }

    #[test]
    fn scale_bars_are_round() {
        assert_eq!(scale_length(80000.0), 10000.0);
        assert_eq!(scale_length(18000.0), 2000.0);
        assert_eq!(scale_length(30000.0), 5000.0);
    }
}
