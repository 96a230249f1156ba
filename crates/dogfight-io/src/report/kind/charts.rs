//! The game-of-kind pictures as charts of [`crate::plot::region`]: the classified grid at one
//! range with its surfaces, the surfaces of several ranges, and the Runs 2-3 engagements in
//! (v_r, v_t) with the surfaces they cross.

use dogfight_core::kind::barrier::DoubleRoot;
use dogfight_core::kind::{Class, Tangency};
use dogfight_core::study::capture_region::{OverlayRun, Region, Slice};

use crate::plot::region::{Cells, Chart, Line, Mark};

/// At most this many ranges get a picture.
pub const MAX_SLICE_PICTURES: usize = 12;
/// At most this many ranges on the surfaces picture.
pub const MAX_SURFACE_CURVES: usize = 6;
const CURVE_COLORS: [&str; 6] = [
    "#1f5fbf", "#c0392b", "#27ae60", "#8e44ad", "#d35400", "#16a085",
];
/// The gap chart's upper end, ft/s (the surface's v_t grows without bound as rho -> R).
const GAP_CLIP: f64 = 1500.0;
/// Colours of Runs 2 and 3 on the overlay.
const V_R_LABEL: &str = "v_r = r^.v, ft/s (closing < 0)";
const V_T_LABEL: &str = "v_t = |v - v_r r^|, ft/s";

/// Colours of the classes (code, fill, label).
fn palette() -> Vec<(u8, String, String)> {
    [
        (Class::Inside, "#bbbbbb", "inside R"),
        (Class::Escape, "#f4d6a0", "escape (no valid root)"),
        (Class::One, "#b9d7f0", "captured, 1 root"),
        (Class::Two, "#bfe3b4", "captured, 2 roots"),
        (Class::Three, "#8fb8de", "captured, 3 roots"),
        (Class::Undefined, "#ff00ff", "undefined"),
    ]
    .iter()
    .map(|(c, col, l)| (c.code(), col.to_string(), l.to_string()))
    .collect()
}

/// The curves of a double-root surface: solid where the smallest valid root is double
/// (barrier or jump), dashed on the fold.
fn surface_lines(curve: &[DoubleRoot], d: f64, color: &str, tag: &str) -> Vec<Line> {
    let mut first = Vec::new();
    let mut fold = Vec::new();
    for pt in curve {
        let xy = (pt.state.v_r, pt.state.v_t);
        match pt.tangency {
            Tangency::Barrier | Tangency::Jump => first.push(xy),
            Tangency::Fold => fold.push(xy),
            Tangency::Cusp => {
                first.push(xy);
                fold.push(xy);
            }
        }
    }
    let name = if d > 0.0 { "jump" } else { "barrier" };
    let mut out = vec![Line {
        points: first,
        color: color.to_string(),
        label: format!("{name}{tag}"),
        dashed: false,
        width: 2.0,
    }];
    if !fold.is_empty() {
        out.push(Line {
            points: fold,
            color: color.to_string(),
            label: format!("fold{tag}"),
            dashed: true,
            width: 1.5,
        });
    }
    out
}

fn ranges(region: &Region) -> ((f64, f64), (f64, f64)) {
    let [_, va, ta] = region.axes();
    (
        (va.min, va.max.max(va.min + 1.0)),
        (ta.min, ta.max.max(ta.min + 1.0)),
    )
}

/// The classified grid at one range, with the surfaces.
pub fn slice_chart(region: &Region, slice: &Slice) -> Chart {
    let [_, va, ta] = region.axes();
    let (x_range, y_range) = ranges(region);
    Chart {
        title: format!(
            "Capture region at rho = {:.0} ft: F_P = {:.2}, F_E = {:.2}, D = {:.2} ft/s^2, R = {:.0} ft",
            slice.rho, region.forces[0], region.forces[1], region.d, region.radius
        ),
        x_label: V_R_LABEL.into(),
        y_label: V_T_LABEL.into(),
        x_range,
        y_range,
        cells: Some(Cells {
            nx: va.n,
            ny: ta.n,
            codes: slice.cells.iter().map(|c| c.class.class.code()).collect(),
            palette: palette(),
            keep: Vec::new(),
            extent: None,
        }),
        lines: surface_lines(&slice.surface, region.d, "#000000", ""),
        marks: vec![],
        notes: vec![
            "Classes by the number of valid positive roots of Eq. 6-95 (tau > 0, R + D tau^2/2 > 0); the Value is the smallest.".into(),
            "Solid: where the smallest valid root is double (closed form): the barrier (D <= 0) or the jump surface (D > 0).".into(),
            "Dashed: the fold (second and third roots merge; the Value is continuous there).".into(),
        ],
    }
}

/// The surfaces of the first ranges on one chart.
pub fn surfaces_chart(region: &Region) -> Chart {
    let (x_range, y_range) = ranges(region);
    let mut lines = Vec::new();
    for (k, s) in region.slices.iter().take(MAX_SURFACE_CURVES).enumerate() {
        lines.extend(surface_lines(
            &s.surface,
            region.d,
            CURVE_COLORS[k],
            &format!(", rho = {:.0}", s.rho),
        ));
    }
    Chart {
        title: format!(
            "Where the smallest valid root is double: D = {:.2} ft/s^2, R = {:.0} ft",
            region.d, region.radius
        ),
        x_label: "v_r, ft/s".into(),
        y_label: "v_t, ft/s".into(),
        x_range,
        y_range,
        lines,
        notes: vec![if region.d > 0.0 {
            "Below each solid curve: three valid roots (the Value is the first); above: one (the former third). Crossing it the Value jumps.".into()
        } else {
            "Below each curve (and left of its end on v_t = 0): captured (two valid roots); above: escape. The curves are the barrier.".into()
        }],
        ..Default::default()
    }
}

/// The pictures of a region: `slice_rho_RHO` for the first [`MAX_SLICE_PICTURES`] ranges,
/// then `surfaces`.
pub fn region_charts(region: &Region) -> Vec<(String, Chart)> {
    let mut out: Vec<(String, Chart)> = region
        .slices
        .iter()
        .take(MAX_SLICE_PICTURES)
        .map(|s| (format!("slice_rho_{:.0}", s.rho), slice_chart(region, s)))
        .collect();
    out.push(("surfaces".into(), surfaces_chart(region)));
    out
}

/// The engagements in (v_r, v_t) with the surfaces at their jumps.
pub fn overlay_chart(runs: &[OverlayRun]) -> Chart {
    let names: Vec<String> = runs.iter().map(|r| r.run.to_string()).collect();
    let mut chart = Chart {
        title: format!(
            "Ch. VII pseudo-law engagements, Runs {}, in (v_r, v_t), with the surfaces crossed",
            names.join(" and ")
        ),
        x_label: V_R_LABEL.into(),
        y_label: V_T_LABEL.into(),
        ..Default::default()
    };
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for o in runs {
        let color = crate::style::run_colour(o.run);
        let pts: Vec<(f64, f64)> = o.path.points.iter().map(|p| (p.v_r, p.v_t)).collect();
        xs.extend(pts.iter().map(|p| p.0));
        ys.extend(pts.iter().map(|p| p.1));
        if let Some(first) = pts.first() {
            chart.marks.push(Mark {
                x: first.0,
                y: first.1,
                label: format!("Run {} start", o.run),
                color: color.into(),
            });
        }
        chart.lines.push(Line {
            points: pts,
            color: color.into(),
            label: format!("Run {} path", o.run),
            dashed: false,
            width: 2.5,
        });
        for (c, curve) in o.crossings.iter().zip(&o.crossing_surfaces) {
            let b = &c.after;
            for mut l in surface_lines(curve, b.d, color, &format!(" at t = {:.2} s", b.t)) {
                l.dashed = true;
                l.width = 1.0;
                chart.lines.push(l);
            }
            chart.marks.push(Mark {
                x: b.v_r,
                y: b.v_t,
                label: format!("jump t = {:.2} s", b.t),
                color: color.into(),
            });
        }
        chart.notes.push(format!(
            "Run {}: {} {}; {} jump(s) of the time-to-go",
            o.run,
            o.path.outcome,
            o.path
                .capture_time
                .map_or(String::new(), |t| format!("at {t:.2} s")),
            o.path.jumps.len()
        ));
    }
    let (xmin, xmax) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let ymax = ys.iter().fold(0.0f64, |a, &y| a.max(y));
    let padx = 0.15 * (xmax - xmin).max(100.0);
    chart.x_range = (xmin - padx, xmax + padx);
    chart.y_range = (0.0, 1.3 * ymax.max(100.0));
    chart.notes.push(
        "Dashed: where the smallest valid root is double at the jump's rho and D: barrier (D <= 0) or jump surface (D > 0)."
            .into(),
    );
    chart
}

/// v_t of the surface minus v_t of the path against time.
pub fn gap_chart(runs: &[OverlayRun]) -> Chart {
    let names: Vec<String> = runs.iter().map(|r| r.run.to_string()).collect();
    let mut chart = Chart {
        title: format!(
            "Runs {}: v_t of the surface minus v_t of the path (local rho, v_r, D)",
            names.join(" and ")
        ),
        x_label: "t, s".into(),
        y_label: "v_t(surface) - v_t, ft/s".into(),
        ..Default::default()
    };
    let (mut t1, mut g0, mut g1) = (1.0f64, -1.0f64, 1.0f64);
    for o in runs {
        for &(t, g) in &o.gaps {
            if g.is_finite() {
                t1 = t1.max(t);
                g0 = g0.min(g);
                g1 = g1.max(g);
            }
        }
        chart.lines.push(Line {
            points: o.gaps.clone(),
            color: crate::style::run_colour(o.run).into(),
            label: format!("Run {}", o.run),
            dashed: false,
            width: 2.0,
        });
    }
    chart.lines.push(Line {
        points: vec![(0.0, 0.0), (t1, 0.0)],
        color: "#000000".into(),
        label: String::new(),
        dashed: true,
        width: 1.0,
    });
    // the surface's v_t grows without bound as rho -> R: clip
    let g1 = g1.min(GAP_CLIP).max(g0 + 1.0);
    let pad = 0.1 * (g1 - g0);
    chart.x_range = (0.0, t1);
    chart.y_range = (g0 - pad, g1 + pad);
    chart.notes = vec![
        "Positive: below the surface (D > 0: three valid roots, the Value the first;".into(),
        "D <= 0: captured). A sign change is a jump of the time-to-go. Gaps: no surface at".into(),
        format!("that (rho, v_r). Clipped at {GAP_CLIP} ft/s (the surface's v_t grows without bound as rho -> R)."),
    ];
    chart
}

/// The two overlay pictures: `runs_overlay` and `runs_surface_gap`.
pub fn overlay_charts(runs: &[OverlayRun]) -> Vec<(String, Chart)> {
    vec![
        ("runs_overlay".into(), overlay_chart(runs)),
        ("runs_surface_gap".into(), gap_chart(runs)),
    ]
}
