//! The game of kind rendered: pictures (charts of [`crate::plot::region`]), the CSV files of
//! `capture-region`, its summary lines and the report's section, all from the values of
//! [`dogfight_core::study::capture_region`].

use std::fmt::Write as _;

use dogfight_core::kind::barrier::DoubleRoot;
use dogfight_core::kind::level_set::LevelSet;
use dogfight_core::kind::verify::Verification;
use dogfight_core::kind::{Class, Tangency};
use dogfight_core::study::capture_region::{
    CaptureRegion, CaseForces, LevelSetAgreement, OverlayRun, Region, Slice,
};
use serde_json::{json, Value};

use super::markdown::{Picture, Section, Table};
use super::File;
use crate::plot::region::{render_chart_svg, Cells, Chart, Line, Mark};

/// At most this many ranges get a picture.
pub const MAX_SLICE_PICTURES: usize = 12;
/// At most this many ranges on the surfaces picture.
pub const MAX_SURFACE_CURVES: usize = 6;
const CURVE_COLORS: [&str; 6] = [
    "#1f5fbf", "#c0392b", "#27ae60", "#8e44ad", "#d35400", "#16a085",
];
/// Colours of Runs 2 and 3 on the overlay.
const RUN_COLORS: [&str; 2] = ["#1f5fbf", "#c0392b"];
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

fn run_color(k: usize) -> &'static str {
    RUN_COLORS[k % RUN_COLORS.len()]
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
    for (k, o) in runs.iter().enumerate() {
        let color = run_color(k);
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
    for (k, o) in runs.iter().enumerate() {
        for &(t, g) in &o.gaps {
            if g.is_finite() {
                t1 = t1.max(t);
                g0 = g0.min(g);
                g1 = g1.max(g);
            }
        }
        chart.lines.push(Line {
            points: o.gaps.clone(),
            color: run_color(k).into(),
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
    let g1 = g1.min(1500.0).max(g0 + 1.0);
    let pad = 0.1 * (g1 - g0);
    chart.x_range = (0.0, t1);
    chart.y_range = (g0 - pad, g1 + pad);
    chart.notes = vec![
        "Positive: below the surface (D > 0: three valid roots, the Value the first;".into(),
        "D <= 0: captured). A sign change is a jump of the time-to-go. Gaps: no surface at".into(),
        "that (rho, v_r). Clipped at 1500 ft/s (the surface's v_t grows without bound as rho -> R).".into(),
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

fn or_empty(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| x.to_string())
}

/// classification.csv: every start with its class, roots and (D <= 0) capture margin.
pub fn classification_csv(region: &Region) -> String {
    let mut csv = String::from(
        "rho,v_r,v_t,class,valid_positive,value,capture_margin,tangency,root1,root2,root3,root4\n",
    );
    for s in &region.slices {
        for c in &s.cells {
            let roots: Vec<String> = (0..4)
                .map(|i| or_empty(c.class.roots.as_slice().get(i).copied()))
                .collect();
            let margin = or_empty(c.margin.filter(|m| m.is_finite()));
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{margin},{},{}",
                s.rho,
                c.state.v_r,
                c.state.v_t,
                c.class.class.name(),
                c.class.valid_positive,
                or_empty(c.class.value),
                c.class.tangency.map_or("", |t| t.name()),
                roots.join(",")
            );
        }
    }
    csv
}

/// surfaces.csv: the double-root curves.
pub fn surfaces_csv(region: &Region) -> String {
    let mut csv = String::from("rho,tau,v_r,v_t,surface,other_root\n");
    for s in &region.slices {
        for pt in &s.surface {
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{}",
                s.rho,
                pt.tau,
                pt.state.v_r,
                pt.state.v_t,
                pt.tangency.name(),
                or_empty(pt.other)
            );
        }
    }
    csv
}

/// verify.csv: every play of the verification.
pub fn verify_csv(v: &Verification) -> String {
    let mut csv = String::from(
        "rho,v_r,v_t,tau_surface,dv_t,capture_margin,value,pursuer,evader,capture_time,min_range\n",
    );
    for r in &v.rows {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{},{}",
            r.rho,
            r.v_r,
            r.v_t,
            r.tau_surface,
            r.dv_t,
            r.capture_margin,
            or_empty(r.value),
            r.pursuer,
            r.evader,
            or_empty(r.capture_time),
            r.min_range
        );
    }
    csv
}

/// level_set.csv: phi at every node.
pub fn level_set_csv(ls: &LevelSet) -> String {
    let mut csv = String::from("rho,v_r,v_t,phi\n");
    for i in 0..ls.axes[0].2 {
        for j in 0..ls.axes[1].2 {
            for k in 0..ls.axes[2].2 {
                let _ = writeln!(
                    csv,
                    "{},{},{},{}",
                    ls.coord(0, i),
                    ls.coord(1, j),
                    ls.coord(2, k),
                    ls.at(i, j, k)
                );
            }
        }
    }
    csv
}

/// What a verification found, in one sentence.
pub fn verify_text(v: &Verification, d: f64) -> String {
    if v.checks == 0 {
        return "no play verification (no surface in the grid's range)".into();
    }
    let side = if d > 0.0 {
        "both sides of the jump surface: the pursuer's vectogram law captured by the Value against every evader"
    } else {
        "inside: the pursuer's vectogram law captured by the Value against every evader; outside: the escape law kept clear of R against every pursuer"
    };
    let mut s = format!(
        "{}/{} starts passed ({side}); smallest v_t offset at which every start passed: {}",
        v.passed,
        v.checks,
        v.min_offset_all_passed
            .map_or("none".into(), |o| format!("{o} ft/s"))
    );
    if v.worst_capture_excess.is_finite() {
        let _ = write!(
            s,
            "; latest capture minus Value over all plays: {:.3e} s",
            v.worst_capture_excess
        );
    }
    if v.worst_escape_clearance_ratio.is_finite() {
        let _ = write!(
            s,
            "; least (min range - R) / |G| over all escapes: {:.6}",
            v.worst_escape_clearance_ratio
        );
    }
    s
}

/// The level-set agreement in one sentence.
pub fn agreement_text(a: &LevelSetAgreement) -> String {
    format!(
        "level set ({} x {} x {} nodes, dt {} s, horizon {} s): {:.2} % of {} nodes agree with the algebra (captured within the horizon vs Value <= horizon); barrier/jump v_t over {} (rho, v_r) columns: median error {:.1} ft/s, max {:.1} ft/s (v_t spacing {:.1} ft/s)",
        a.grid[0],
        a.grid[1],
        a.grid[2],
        a.dt,
        a.horizon,
        a.share(),
        a.nodes,
        a.columns,
        a.median_surface_error,
        a.max_surface_error,
        a.vt_spacing
    )
}

/// The engagements' jumps, start roots and closest approach to the surface, one line each
/// (summary.json's `runs_overlay_jumps`).
pub fn overlay_lines(runs: &[OverlayRun]) -> Vec<String> {
    let secs = |v: Option<f64>| v.map_or("none".into(), |x| format!("{x:.2} s"));
    let mut lines = Vec::new();
    for o in runs {
        for c in &o.crossings {
            let (a, b) = (&c.before, &c.after);
            lines.push(format!(
                "Run {}: at t = {:.2} -> {:.2} s the pursuer's smallest valid root goes {} -> {} ({} -> {} valid roots); rho = {:.0} ft, v_r = {:.1} ft/s, v_t = {:.1} ft/s, D = {:.2} ft/s^2; the {} surface at this (rho, v_r) has v_t = {} ft/s (double root at tau = {} s)",
                o.run,
                a.t,
                b.t,
                secs(a.value),
                secs(b.value),
                a.valid,
                b.valid,
                b.rho,
                b.v_r,
                b.v_t,
                b.d,
                if c.jump_surface { "jump" } else { "barrier" },
                c.surface_v_t.map_or("(none)".into(), |v| format!("{v:.1}")),
                c.surface_tau.map_or("(none)".into(), |v| format!("{v:.2}")),
            ));
        }
        if let (Some(q), Some(st)) = (o.path.points.first(), &o.start) {
            let pos: Vec<String> = st
                .positive
                .iter()
                .map(|r| format!("{:.2}{}", r.tau, if r.valid { "" } else { " (spurious)" }))
                .collect();
            lines.push(format!(
                "Run {} at the start: D = {:.2} ft/s^2 (V_P = {:.0}, V_E = {:.0} ft/s), positive roots {}; class {}",
                o.run,
                q.d,
                q.speeds[0],
                q.speeds[1],
                if pos.is_empty() { "none".into() } else { pos.join(", ") },
                st.class
            ));
        }
        if let Some((t, g)) = o.closest {
            lines.push(format!(
                "Run {}: {}{}; closest to the surface at t = {t:.2} s, v_t {:.1} ft/s {} it",
                o.run,
                o.path.outcome,
                o.path
                    .capture_time
                    .map_or(String::new(), |t| format!(" at {t:.2} s")),
                g.abs(),
                if g > 0.0 { "below" } else { "above" }
            ));
        }
    }
    lines
}

/// A chart as a picture file `dir/name.svg` (and `.png` when `png`), with its file names.
fn chart_files(
    dir: &str,
    name: &str,
    chart: &Chart,
    png: bool,
    out: &mut Vec<File>,
) -> Result<Vec<String>, super::ReportError> {
    let svg = render_chart_svg(chart);
    let mut names = vec![format!("{name}.svg")];
    let mut files = vec![File::new(
        format!("{dir}{name}.svg"),
        svg.clone().into_bytes(),
    )];
    if png {
        if let Some(bytes) = super::png_of(&svg)? {
            names.push(format!("{name}.png"));
            files.push(File::new(format!("{dir}{name}.png"), bytes));
        }
    }
    out.extend(files);
    Ok(names)
}

/// The files of one region under `dir` (ending in `/`, or empty): its pictures and
/// classification.csv, surfaces.csv, verify.csv; and the names of the pictures.
pub fn region_files(
    dir: &str,
    region: &Region,
    png: bool,
    out: &mut Vec<File>,
) -> Result<Vec<String>, super::ReportError> {
    let mut pictures = Vec::new();
    for (name, chart) in region_charts(region) {
        pictures.extend(chart_files(dir, &name, &chart, png, out)?);
    }
    out.push(File::new(
        format!("{dir}classification.csv"),
        classification_csv(region).into_bytes(),
    ));
    out.push(File::new(
        format!("{dir}surfaces.csv"),
        surfaces_csv(region).into_bytes(),
    ));
    out.push(File::new(
        format!("{dir}verify.csv"),
        verify_csv(&region.verification).into_bytes(),
    ));
    Ok(pictures)
}

/// The overlay pictures under `dir`; their names.
pub fn overlay_files(
    dir: &str,
    runs: &[OverlayRun],
    png: bool,
    out: &mut Vec<File>,
) -> Result<Vec<String>, super::ReportError> {
    let mut names = Vec::new();
    for (name, chart) in overlay_charts(runs) {
        names.extend(chart_files(dir, &name, &chart, png, out)?);
    }
    Ok(names)
}

fn finite_or_null(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

/// summary.json of `capture-region`: forces, counts, verification, the overlay's lines, the
/// level set (with its sentence) and the files written.
pub fn summary_json(
    region: &Region,
    grid: &str,
    overlay: &[OverlayRun],
    level_set: Option<&LevelSetAgreement>,
    files: &[String],
) -> Value {
    let v = &region.verification;
    json!({
        "fp": region.forces[0], "fe": region.forces[1], "d": region.d,
        "capture_radius": region.radius,
        "grid": grid,
        "counts": region.counts.all().iter()
            .map(|(c, n)| (c.name().to_string(), json!(n)))
            .collect::<serde_json::Map<_, _>>(),
        "verify": {
            "checks": v.checks, "passed": v.passed,
            "min_offset_all_passed": v.min_offset_all_passed,
            "worst_capture_minus_value": finite_or_null(v.worst_capture_excess),
            "least_clearance_over_margin": finite_or_null(v.worst_escape_clearance_ratio),
        },
        "runs_overlay_jumps": overlay_lines(overlay),
        "level_set": level_set.map(|a| json!({
            "nodes": a.nodes, "agree": a.agree, "columns": a.columns,
            "median_surface_error": finite_or_null(a.median_surface_error),
            "max_surface_error": finite_or_null(a.max_surface_error),
            "vt_spacing": a.vt_spacing, "text": agreement_text(a),
        })),
        "files": files,
    })
}

/// The name of a case of the report.
pub fn case_name(f: &CaseForces) -> String {
    match f {
        CaseForces::Runs {
            first,
            last,
            v_p,
            v_e,
        } => {
            let runs = if first == last {
                format!("Run {first}")
            } else {
                format!("Runs {first}-{last}")
            };
            format!("{runs} (V_P {v_p}, V_E {v_e} ft/s)")
        }
        CaseForces::Ratio(k) if *k == 1.0 => "F_P = F_E (contrast)".to_string(),
        CaseForces::Ratio(k) => format!("F_P/F_E = {k} (contrast)"),
    }
}

fn picture(dir: &str, name: &str, chart: &Chart) -> Picture {
    Picture {
        id: format!("{}{name}", dir.replace('/', "-")),
        file: format!("{dir}{name}.svg"),
        caption: chart.title.clone(),
        svg: render_chart_svg(chart),
        inline: false,
    }
}

/// The report's files of the study under `kind/`: each case's region under `kind/caseN/`,
/// the overlay pictures under `kind/`.
pub fn study_files(study: &CaptureRegion, png: bool) -> Result<Vec<File>, super::ReportError> {
    let mut out = Vec::new();
    for (k, c) in study.cases.iter().enumerate() {
        region_files(&format!("kind/case{}/", k + 1), &c.region, png, &mut out)?;
    }
    overlay_files("kind/", &study.overlay, png, &mut out)?;
    Ok(out)
}

/// What the thesis says of Runs 2 and 3 (the numbers quoted in the reading).
pub struct ThesisQuotes {
    /// Run 2's time-to-go at the start, s.
    pub run2_time_to_go: f64,
    /// Run 2's jump: (from, to, at), s.
    pub run2_jump: (f64, f64, f64),
    /// Run 3's jump: (from, to, at), s.
    pub run3_jump: (f64, f64, f64),
    /// Run 3's miss distance outside the sphere, ft.
    pub run3_miss: f64,
}

/// The report's section on the game of kind.
pub fn section(study: &CaptureRegion, quotes: &ThesisQuotes) -> Section {
    let mut s = Section::new("The game of kind (vectogram model, Ch. VIII recommendation 2)");
    s.text(
        "By rotational symmetry the quartic (6-95) depends on the relative state only through \
         rho = |r|, v_r = r^.v and v_t = |v - v_r r^|, with R and D = F_P - F_E. A start outside \
         the sphere is captured under optimal play iff (6-95) has a valid positive root (tau > \
         0, R + D tau^2/2 > 0); the Value is the smallest. For D > 0 every start is captured (1 \
         or 3 valid roots); for D <= 0 there are 0 or 2, and the barrier is where the pair is \
         double. Derivation: docs/GAME_OF_KIND.md.",
    );
    let mut t = Table::new([
        "forces",
        "F_P",
        "F_E",
        "D, ft/s^2",
        "inside",
        "escape",
        "1 root",
        "2 roots",
        "3 roots",
        "play checks passed",
    ]);
    for c in &study.cases {
        let r = &c.region;
        let n = |k: Class| r.counts.get(k).to_string();
        t.row([
            case_name(&c.forces),
            format!("{:.2}", r.forces[0]),
            format!("{:.2}", r.forces[1]),
            format!("{:.2}", r.d),
            n(Class::Inside),
            n(Class::Escape),
            n(Class::One),
            n(Class::Two),
            n(Class::Three),
            format!("{}/{}", r.verification.passed, r.verification.checks),
        ]);
    }
    s.text(t.render());
    if let Some(c) = study.cases.first() {
        let g = c.region.grid;
        let offsets: Vec<String> = study.offsets.iter().map(|o| o.to_string()).collect();
        s.text(format!(
            "Grid: rho {}..{} ft ({} ranges), v_r {}..{} ft/s ({}), v_t {}..{} ft/s ({}). \
             Verification by play (exact constant-acceleration integration between updates every \
             {} s; no escape rule) from starts {} ft/s in v_t either side of the surface:",
            g[0].0,
            g[0].1,
            g[0].2,
            g[1].0,
            g[1].1,
            g[1].2,
            g[2].0,
            g[2].1,
            g[2].2,
            study.dt,
            super::markdown::and_list(&offsets)
        ));
    }
    let mut notes = String::new();
    for c in &study.cases {
        let level = c.level_set.as_ref().map_or(String::new(), |a| {
            format!(" Independent check, {}.", agreement_text(a))
        });
        let _ = writeln!(
            notes,
            "- {}: {}.{level}",
            case_name(&c.forces),
            verify_text(&c.region.verification, c.region.d)
        );
    }
    s.text(notes);
    for (k, c) in study.cases.iter().enumerate() {
        let dir = format!("kind/case{}/", k + 1);
        s.pictures(
            region_charts(&c.region)
                .iter()
                .map(|(name, chart)| picture(&dir, name, chart))
                .collect(),
        );
    }
    s.subsections.push(jumps_section(study, quotes));
    s
}

fn jumps_section(study: &CaptureRegion, q: &ThesisQuotes) -> Section {
    let names: Vec<String> = study.overlay.iter().map(|o| o.run.to_string()).collect();
    let mut s = Section::new(format!("The root jumps of Runs {}", names.join(" and ")));
    s.text(format!(
        "With the terminal speeds of the thesis runs, D > 0: there is no escape region, and the \
         capture region is all of space; the structure that matters is the **jump surface**, \
         where the first two valid roots (entry into and exit from the moving sphere of radius \
         R + D tau^2/2) merge and vanish and the Value jumps to the former third root (the \
         re-entry). But the pseudo law uses the *local* D = k_D (V_P^2 - V_E^2) C_Lmax (Eq. \
         7-6), which changes with the speeds along the path and can change sign; where it is \
         negative the relevant surface is the barrier, and roots with R + D tau^2/2 <= 0 are \
         spurious. Each engagement (standard model, pseudo law both sides, updates every {} s) \
         is reduced to (rho, v_r, v_t) at every update and compared with the surface at that \
         update's rho, v_r and D:",
        study.dt
    ));
    s.pictures(
        overlay_charts(&study.overlay)
            .iter()
            .map(|(name, chart)| picture("kind/", name, chart))
            .collect(),
    );
    let lines: String = overlay_lines(&study.overlay)
        .iter()
        .map(|l| format!("- {l}\n"))
        .collect();
    s.text(lines);
    s.text(reading(study, q));
    s
}

/// The reading of Runs 2 and 3 against the thesis, from the values.
fn reading(study: &CaptureRegion, q: &ThesisQuotes) -> String {
    let mut out = format!(
        "Reading, against the thesis's account (Ch. VII): in Run 2 \"the evader thinks he can \
         escape on the first pass since the value obtained for (t_f - t) is {:.2} secs\", and at \
         {:.1} s the value \"jumps from {:.2} secs to {:.2} secs\".",
        q.run2_time_to_go, q.run2_jump.2, q.run2_jump.0, q.run2_jump.1
    );
    let find = |run: usize| study.overlay.iter().find(|o| o.run == run);
    if let Some(o) = find(2) {
        let start_d = o.path.points.first().map_or(0.0, |p| p.d);
        let positive = o.start.as_ref().map_or(0, |s| s.positive.len());
        let spurious_only = o
            .start
            .as_ref()
            .is_some_and(|s| positive > 0 && s.positive.iter().all(|r| !r.valid));
        let crossed_barrier = o.crossings.iter().any(|c| !c.jump_surface);
        out.push_str(&format!(
            " In this reduction the start of Run 2 has D {} 0{}{}",
            if start_d < 0.0 { "<" } else { ">=" },
            if start_d < 0.0 {
                " (the evader is the faster there)"
            } else {
                ""
            },
            if !spurious_only {
                ""
            } else if positive == 1 {
                " and its only positive root is spurious (R + D tau^2/2 < 0; the thesis states \
                 no validity condition): the start is in the escape region of the local game"
            } else {
                " and its positive roots are spurious (R + D tau^2/2 < 0; the thesis states no \
                 validity condition): the start is in the escape region of the local game"
            },
        ));
        out.push_str(if crossed_barrier {
            ", and the jump is the path crossing the barrier into the capture region (lines above)."
        } else {
            "."
        });
    }
    out.push_str(&format!(
        " In Run 3 the thesis's value jumps at {:.1} s from {:.2} to {:.2} s, \"a change from the \
         quartic having three real positive roots to its having only one\": a crossing of the \
         jump surface from below, the first pass missing (by {:.0} ft in the thesis).",
        q.run3_jump.2, q.run3_jump.0, q.run3_jump.1, q.run3_miss
    ));
    if let Some(o) = find(3) {
        let outcome = o
            .path
            .capture_time
            .map_or(format!("to {}", o.path.outcome), |_| "to capture".into());
        if o.stays_below {
            let closest = o.closest.map_or(String::new(), |(t, g)| {
                format!(" (closest at t = {t:.2} s, {:.1} ft/s below)", g.abs())
            });
            out.push_str(&format!(
                " Our Run 3 stays below the surface {outcome}{closest}: the gap figure shows how \
                 close it comes, which is why Run 3 is as sensitive as the sensitivity tables \
                 show."
            ));
        } else {
            let times: Vec<String> = o
                .crossings
                .iter()
                .map(|c| format!("{:.2} s", c.after.t))
                .collect();
            out.push_str(&format!(
                " Our Run 3 crosses the surface ({}) and runs on {outcome}.",
                super::markdown::and_list(&times)
            ));
        }
    }
    out
}
