//! `dogfight capture-region`: the game of kind of the vectogram model (dogfight_core::kind,
//! docs/GAME_OF_KIND.md) over a grid of reduced starts (rho, v_r, v_t), with the barrier and
//! jump surfaces in closed form, pictures, the Ch. VII pseudo-law engagements of Runs 2 and 3
//! in these coordinates, and verification by play. Also the report section of `reproduce`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use dogfight_core::game::THESIS_RUNS;
use dogfight_core::kind::barrier::{double_root_curve, first_root_surface, tau_max};
use dogfight_core::kind::level_set::{agreement, reach, Agreement, LevelSet};
use dogfight_core::kind::play::{check, Check};
use dogfight_core::kind::{
    capture_margin, classify, reduce, Axis, Class, KindParams, Reduced, Tangency,
};
use dogfight_core::model::Standard;
use dogfight_core::solve::backward::{self, BackwardOptions, BackwardProblem};
use dogfight_core::solve::engage::{simulate, EngageOptions, EngageProblem};
use dogfight_core::strategy::pseudo::{Pseudo, Variant};
use dogfight_core::{GameParams, TerminalParams};
use dogfight_io::plot::region::{render_chart_svg, Cells, Chart, Line, Mark};
use serde_json::json;

use crate::usage;

/// Arguments of `capture-region`.
#[derive(clap::Args)]
pub struct CaptureRegionArgs {
    /// The pursuer's force F_P, ft/s^2 (with --fe).
    #[arg(long, allow_hyphen_values = true)]
    fp: Option<f64>,
    /// The evader's force F_E, ft/s^2 (default with --ratio: 181.5, the evader of Runs 1-3).
    #[arg(long, allow_hyphen_values = true)]
    fe: Option<f64>,
    /// F_P / F_E (F_E from --fe or its default).
    #[arg(long, allow_hyphen_values = true)]
    ratio: Option<f64>,
    /// The forces of thesis Run N (1-4): F = k_D V(t_f)^2 C_Lmax for each aircraft.
    #[arg(long)]
    run: Option<usize>,
    /// Capture radius R, ft.
    #[arg(long, allow_hyphen_values = true, default_value_t = 5000.0)]
    radius: f64,
    /// RHO,VR,VT: each axis MIN:MAX:N (or one value); one picture per rho.
    #[arg(
        long,
        allow_hyphen_values = true,
        default_value = "6000:30000:5,-3000:1000:201,0:3000:151"
    )]
    grid: String,
    /// Starts verified by play on each side of the surface, per range (0: none).
    #[arg(long, default_value_t = 3)]
    verify: usize,
    /// v_t displacements from the surface for the play verification, ft/s.
    #[arg(long, value_delimiter = ',', default_value = "10,1,0.1")]
    offsets: Vec<f64>,
    /// Control update interval of the plays, s.
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.01)]
    dt: f64,
    /// Also solve the game of kind by an independent level-set (time-to-reach) iteration on a
    /// grid over the same ranges (41 x 81 x 41 nodes, dt 0.1 s, 20 s horizon, 8 control
    /// directions; about half a minute) and report its agreement with the algebra.
    #[arg(long)]
    level_set: bool,
    /// Skip the PNG copies of the pictures.
    #[arg(long)]
    no_png: bool,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
}

/// F = k_D V(t_f)^2 C_Lmax of each aircraft for thesis run `run` (0-based).
fn run_forces(params: &GameParams, run: usize) -> [f64; 2] {
    let s = THESIS_RUNS[run];
    let f = |a: &dogfight_core::Aircraft, v: f64| a.k_d * v * v * a.cl_max;
    [f(&params.pursuer, s[0]), f(&params.evader, s[4])]
}

/// The default F_E of --ratio: the evader of Runs 1-3.
fn default_fe() -> f64 {
    run_forces(&GameParams::default(), 0)[1]
}

fn forces(a: &CaptureRegionArgs) -> Result<[f64; 2]> {
    let params = GameParams::default();
    let f = match (a.fp, a.fe, a.ratio, a.run) {
        (None, None, None, Some(n)) => {
            if !(1..=4).contains(&n) {
                return Err(usage(format!("--run: must be 1, 2, 3 or 4, got {n}")));
            }
            run_forces(&params, n - 1)
        }
        (Some(fp), Some(fe), None, None) => [fp, fe],
        (None, fe, Some(k), None) => {
            if !(k.is_finite() && k > 0.0) {
                return Err(usage(format!(
                    "--ratio: must be a positive number, got {k}"
                )));
            }
            let fe = fe.unwrap_or_else(default_fe);
            [k * fe, fe]
        }
        (None, None, None, None) => {
            return Err(usage(
                "give the forces: --fp F --fe F, --ratio K [--fe F], or --run N",
            ))
        }
        _ => {
            return Err(usage(
                "give exactly one of: --fp with --fe, --ratio (optionally with --fe), --run",
            ))
        }
    };
    Ok(f)
}

fn parse_grid(spec: &str) -> Result<[Axis; 3]> {
    let parts: Vec<&str> = spec.split(',').collect();
    if parts.len() != 3 {
        return Err(usage(format!(
            "--grid: '{spec}' is not RHO,VR,VT (each MIN:MAX:N or one value)"
        )));
    }
    let rho = Axis::parse("grid.rho", parts[0]).map_err(usage)?;
    let vr = Axis::parse("grid.vr", parts[1]).map_err(usage)?;
    let vt = Axis::parse("grid.vt", parts[2]).map_err(usage)?;
    if rho.min <= 0.0 {
        return Err(usage(format!(
            "grid.rho: must be positive, got {}",
            rho.min
        )));
    }
    if vt.min < 0.0 {
        return Err(usage(format!(
            "grid.vt: the transverse speed is |v - v_r r^| >= 0, got {}",
            vt.min
        )));
    }
    let cells = rho.n as u64 * vr.n as u64 * vt.n as u64;
    if cells > 50_000_000 {
        return Err(usage(format!(
            "--grid: {cells} starts is more than 50,000,000"
        )));
    }
    Ok([rho, vr, vt])
}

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

fn fmt_num(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        String::new()
    }
}

/// The pictures' range of speeds for the curves.
const CURVE_V_MAX: f64 = 20_000.0;

fn surface_lines(p: &KindParams, rho: f64, color: &str, tag: &str) -> Vec<Line> {
    let curve = double_root_curve(p, rho, CURVE_V_MAX, 400);
    let mut first = Vec::new();
    let mut fold = Vec::new();
    for pt in &curve {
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
    let name = if p.d > 0.0 { "jump" } else { "barrier" };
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

fn write_picture(dir: &Path, name: &str, chart: &Chart, png: bool) -> Result<Vec<String>> {
    let svg = render_chart_svg(chart);
    let path = dir.join(format!("{name}.svg"));
    std::fs::write(&path, &svg).with_context(|| path.display().to_string())?;
    let mut files = vec![format!("{name}.svg")];
    if png {
        match dogfight_io::plot::render_png(&svg) {
            Ok(bytes) => {
                let path = dir.join(format!("{name}.png"));
                std::fs::write(&path, bytes).with_context(|| path.display().to_string())?;
                files.push(format!("{name}.png"));
            }
            Err(dogfight_io::plot::PlotError::PngUnsupported) => {}
            Err(e) => return Err(e.into()),
        }
    }
    Ok(files)
}

/// One update of a pseudo-law engagement in reduced coordinates.
pub struct PathPoint {
    /// Time since the start, s.
    pub t: f64,
    /// (rho, v_r, v_t).
    pub state: Reduced,
    /// The local D = k_D (V_P^2 - V_E^2) C_Lmax, ft/s^2.
    pub d: f64,
    /// The classification's Value (smallest valid root).
    pub value: Option<f64>,
    /// Valid positive roots.
    pub valid: u8,
    /// [V_P, V_E], ft/s.
    pub speeds: [f64; 2],
}

/// One Ch. VII pseudo-law engagement in reduced coordinates.
pub struct RunPath {
    /// Every update.
    pub points: Vec<PathPoint>,
    /// Updates where the pursuer's time-to-go jumped: (index before, index after).
    pub jumps: Vec<(usize, usize)>,
    /// How it ended.
    pub outcome: &'static str,
    /// Capture time, if any.
    pub capture_time: Option<f64>,
}

/// Runs `run` (1-based) forward with the pseudo law (both players), from the standard
/// model's state 10 s before capture on the backward path, as `reproduce` does; each update
/// reduced to (rho, v_r, v_t) with the local D = k_D (V_P^2 - V_E^2) C_Lmax (Eq. 7-6).
pub fn pseudo_path(run: usize) -> Result<RunPath> {
    let params = GameParams::default();
    let r = params.capture_radius;
    let t = TerminalParams::new(THESIS_RUNS[run - 1]).terminal_state(r);
    let model = Standard::new(&params);
    let bp = BackwardProblem::new(model.clone(), t, r, 10.0, BackwardOptions::default())?;
    let sol = backward::solve(&bp);
    let start = [sol.start.y[0], sol.start.y[2]];
    let ep = EngageProblem::from_states(
        model.clone(),
        start,
        r,
        EngageOptions {
            dt: 0.01,
            ..Default::default()
        },
    )?;
    let law = Pseudo::new(Variant::Pseudo);
    let (mut p, mut e) = (law, law);
    let eng = simulate(&ep, &mut p, &mut e);
    let [ap, ae] = &model.aircraft;
    let mut points = Vec::new();
    for u in &eng.updates {
        let (rv, vv) = dogfight_core::model::relative(&model, &u.state[0], &u.state[1]);
        let (vp, ve) = (u.state[0][3], u.state[1][3]);
        let d = ap.k_d * vp * vp * ap.cl_max - ae.k_d * ve * ve * ae.cl_max;
        let s = reduce(rv, vv);
        let c = classify(
            &KindParams {
                capture_radius: r,
                d,
            },
            &s,
        );
        points.push(PathPoint {
            t: u.t,
            state: s,
            d,
            value: c.value,
            valid: c.valid_positive,
            speeds: [vp, ve],
        });
    }
    let mut jumps = Vec::new();
    for i in 1..points.len() {
        let (a, b) = (&points[i - 1], &points[i]);
        let jump = match (a.value, b.value) {
            (Some(x), Some(y)) => (y - (x - (b.t - a.t))).abs() > 2.0,
            (None, None) => false,
            _ => true,
        };
        if jump {
            jumps.push((i - 1, i));
        }
    }
    Ok(RunPath {
        points,
        jumps,
        outcome: eng.outcome.name(),
        capture_time: eng.capture_time,
    })
}

/// The overlay picture of Runs 2 and 3, and the jump lines for the report.
fn runs_overlay(dir: &Path, png: bool) -> Result<(Vec<String>, Vec<String>)> {
    let r = GameParams::default().capture_radius;
    let mut chart = Chart {
        title: "Ch. VII pseudo-law engagements, Runs 2 and 3, in (v_r, v_t); jump surfaces at the jumps"
            .into(),
        x_label: "v_r = r^.v, ft/s (closing < 0)".into(),
        y_label: "v_t = |v - v_r r^|, ft/s".into(),
        ..Default::default()
    };
    let mut lines = Vec::new();
    let mut gaps = Vec::new();
    let mut xs = vec![];
    let mut ys = vec![];
    for (run, color) in [(2usize, "#1f5fbf"), (3, "#c0392b")] {
        let path = pseudo_path(run)?;
        let pts: Vec<(f64, f64)> = path
            .points
            .iter()
            .map(|p| (p.state.v_r, p.state.v_t))
            .collect();
        xs.extend(pts.iter().map(|p| p.0));
        ys.extend(pts.iter().map(|p| p.1));
        if let Some(first) = pts.first() {
            chart.marks.push(Mark {
                x: first.0,
                y: first.1,
                label: format!("Run {run} start"),
                color: color.into(),
            });
        }
        chart.lines.push(Line {
            points: pts,
            color: color.into(),
            label: format!("Run {run} path"),
            dashed: false,
            width: 2.5,
        });
        for &(i, j) in &path.jumps {
            let (a, b) = (&path.points[i], &path.points[j]);
            let p = KindParams {
                capture_radius: r,
                d: b.d,
            };
            // the surface the path crossed, at the range of the crossing
            let surf = first_root_surface(&p, b.state.rho, b.state.v_r);
            for mut l in surface_lines(
                &p,
                b.state.rho,
                color,
                &format!(", Run {run} at t = {:.2} s", b.t),
            ) {
                l.dashed = true;
                l.width = 1.0;
                chart.lines.push(l);
            }
            chart.marks.push(Mark {
                x: b.state.v_r,
                y: b.state.v_t,
                label: format!("jump t = {:.2} s", b.t),
                color: color.into(),
            });
            lines.push(format!(
                "Run {run}: at t = {:.2} -> {:.2} s the pursuer's smallest valid root goes {} -> {} ({} -> {} valid roots); rho = {:.0} ft, v_r = {:.1} ft/s, v_t = {:.1} ft/s, D = {:.2} ft/s^2; the {} surface at this (rho, v_r) has v_t = {} ft/s (double root at tau = {} s)",
                a.t,
                b.t,
                a.value.map_or("none".into(), |x| format!("{x:.2} s")),
                b.value.map_or("none".into(), |x| format!("{x:.2} s")),
                a.valid,
                b.valid,
                b.state.rho,
                b.state.v_r,
                b.state.v_t,
                b.d,
                if b.d > 0.0 { "jump" } else { "barrier" },
                surf.map_or("(none)".into(), |s| format!("{:.1}", s.state.v_t)),
                surf.map_or("(none)".into(), |s| format!("{:.2}", s.tau)),
            ));
        }
        // signed distance in v_t to the surface where the smallest valid root is double,
        // at each update's rho, v_r and D (positive: below it, the side with the early roots)
        let gap: Vec<(f64, f64)> = path
            .points
            .iter()
            .map(|q| {
                let p = KindParams {
                    capture_radius: r,
                    d: q.d,
                };
                let g = first_root_surface(&p, q.state.rho, q.state.v_r)
                    .map_or(f64::NAN, |s| s.state.v_t - q.state.v_t);
                (q.t, g)
            })
            .collect();
        let closest = gap
            .iter()
            .filter(|x| x.1.is_finite())
            .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
        if let Some(q) = path.points.first() {
            let p = KindParams {
                capture_radius: r,
                d: q.d,
            };
            let c = classify(&p, &q.state);
            let pos: Vec<String> = c
                .roots
                .iter()
                .filter(|x| **x > 0.0)
                .map(|x| {
                    let valid = p.radius_at(*x) > 0.0;
                    format!("{x:.2}{}", if valid { "" } else { " (spurious)" })
                })
                .collect();
            lines.push(format!(
                "Run {run} at the start: D = {:.2} ft/s^2 (V_P = {:.0}, V_E = {:.0} ft/s), positive roots {}; class {}",
                q.d,
                q.speeds[0],
                q.speeds[1],
                if pos.is_empty() { "none".into() } else { pos.join(", ") },
                c.class.name()
            ));
        }
        if let Some(&(t, g)) = closest {
            lines.push(format!(
                "Run {run}: {}{}; closest to the surface at t = {t:.2} s, v_t {:.1} ft/s {} it",
                path.outcome,
                path.capture_time
                    .map_or(String::new(), |t| format!(" at {t:.2} s")),
                g.abs(),
                if g > 0.0 { "below" } else { "above" }
            ));
        }
        gaps.push((run, color, gap));
        chart.notes.push(format!(
            "Run {run}: {} {}; {} jump(s) of the time-to-go",
            path.outcome,
            path.capture_time
                .map_or(String::new(), |t| format!("at {t:.2} s")),
            path.jumps.len()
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
        "Dashed: the jump surface (first two roots of Eq. 6-95 merge) at the range and D of each jump."
            .into(),
    );
    chart.notes.pop();
    chart.notes.push(
        "Dashed: where the smallest valid root is double at the jump's rho and D: barrier (D <= 0) or jump surface (D > 0)."
            .into(),
    );
    let mut files = write_picture(dir, "runs_overlay", &chart, png)?;
    let mut gchart = Chart {
        title: "Runs 2 and 3: v_t of the surface minus v_t of the path (local rho, v_r, D)".into(),
        x_label: "t, s".into(),
        y_label: "v_t(surface) - v_t, ft/s".into(),
        ..Default::default()
    };
    let (mut t1, mut g0, mut g1) = (1.0f64, -1.0f64, 1.0f64);
    for (run, color, gap) in gaps {
        for &(t, g) in &gap {
            if g.is_finite() {
                t1 = t1.max(t);
                g0 = g0.min(g);
                g1 = g1.max(g);
            }
        }
        gchart.lines.push(Line {
            points: gap,
            color: color.into(),
            label: format!("Run {run}"),
            dashed: false,
            width: 2.0,
        });
    }
    gchart.lines.push(Line {
        points: vec![(0.0, 0.0), (t1, 0.0)],
        color: "#000000".into(),
        label: String::new(),
        dashed: true,
        width: 1.0,
    });
    // the surface's v_t grows without bound as rho -> R: clip
    let g1 = g1.min(1500.0).max(g0 + 1.0);
    let pad = 0.1 * (g1 - g0);
    gchart.x_range = (0.0, t1);
    gchart.y_range = (g0 - pad, g1 + pad);
    gchart
        .notes
        .push("Positive: below the surface (D > 0: three valid roots, the Value the first;".into());
    gchart.notes.push(
        "D <= 0: captured). A sign change is a jump of the time-to-go. Gaps: no surface at".into(),
    );
    gchart.notes.push("that (rho, v_r). Clipped at 1500 ft/s (the surface's v_t grows without bound as rho -> R).".into());
    files.extend(write_picture(dir, "runs_surface_gap", &gchart, png)?);
    Ok((files, lines))
}

/// What a verification found, for the summary.
struct VerifySummary {
    rows: Vec<String>,
    checks: usize,
    passed: usize,
    min_offset_all_passed: Option<f64>,
    worst_escape_clearance_ratio: f64,
    worst_capture_excess: f64,
}

fn verify(
    forces: [f64; 2],
    p: &KindParams,
    rhos: &[f64],
    vr_axis: &Axis,
    per_rho: usize,
    offsets: &[f64],
    dt: f64,
) -> VerifySummary {
    let r = p.capture_radius;
    let mut rows = Vec::new();
    let (mut checks, mut passed) = (0, 0);
    let mut ok_by_offset: Vec<(f64, bool)> = offsets.iter().map(|&o| (o, true)).collect();
    let mut worst_ratio = f64::INFINITY;
    let mut worst_excess = f64::NEG_INFINITY;
    for &rho in rhos {
        if tau_max(p, rho).is_none() || per_rho == 0 {
            continue;
        }
        // v_r values along the surface, between the grid's least v_r and the surface's end
        let lo = vr_axis.min.min(-1.0);
        let mut samples = Vec::new();
        for k in 0..per_rho {
            let vr = lo * (1.0 - (k as f64 + 0.5) / per_rho as f64 * 0.9);
            if let Some(s) = first_root_surface(p, rho, vr) {
                if s.state.v_t > 1.0 {
                    samples.push(s);
                }
            }
        }
        for s in samples {
            for (oi, &off) in offsets.iter().enumerate() {
                for sign in [-1.0, 1.0] {
                    let dv = sign * off;
                    let st = Reduced::new(rho, s.state.v_r, (s.state.v_t + dv).max(0.0));
                    let ch: Check = check(forces, r, &st, s.tau, dv, dt);
                    let ok = ch.passed(1e-9);
                    checks += 1;
                    passed += ok as usize;
                    if !ok {
                        ok_by_offset[oi].1 = false;
                    }
                    let worst = ch.worst(r);
                    match ch.value {
                        Some(v) => worst_excess = worst_excess.max(worst - v),
                        None => {
                            if ch.margin < 0.0 {
                                worst_ratio = worst_ratio.min(worst / -ch.margin);
                            }
                        }
                    }
                    for (name, res) in &ch.plays {
                        rows.push(format!(
                            "{},{},{},{},{},{},{},{},{},{},{}",
                            rho,
                            st.v_r,
                            st.v_t,
                            s.tau,
                            dv,
                            ch.margin,
                            ch.value.map_or(String::new(), |v| v.to_string()),
                            if ch.value.is_some() {
                                "vectogram"
                            } else {
                                name
                            },
                            if ch.value.is_some() { name } else { "escape" },
                            res.capture_time.map_or(String::new(), |v| v.to_string()),
                            res.min_range,
                        ));
                    }
                }
            }
        }
    }
    let min_offset_all_passed = ok_by_offset
        .iter()
        .filter(|(_, ok)| *ok)
        .map(|(o, _)| *o)
        .fold(None, |m: Option<f64>, o| Some(m.map_or(o, |m| m.min(o))));
    VerifySummary {
        rows,
        checks,
        passed,
        min_offset_all_passed,
        worst_escape_clearance_ratio: worst_ratio,
        worst_capture_excess: worst_excess,
    }
}

/// The level-set check over the rho range up to `rho_max` and the given speed ranges:
/// (agreement, the level set). The rho axis starts three cells below R (module docs of
/// `kind::level_set`).
fn level_set_check(
    p: &KindParams,
    rho_max: f64,
    vr: (f64, f64),
    vt: (f64, f64),
    n: [usize; 3],
) -> (Agreement, LevelSet) {
    let r = p.capture_radius;
    let h = (rho_max - r) / (n[0] - 4) as f64;
    let axes = [
        (r - 3.0 * h, rho_max, n[0]),
        (vr.0, vr.1, n[1]),
        (vt.0, vt.1, n[2]),
    ];
    let ls = reach(p, axes, 0.1, 20.0, 8);
    (agreement(p, &ls), ls)
}

fn agreement_text(a: &Agreement, ls: &LevelSet) -> String {
    format!(
        "level set ({} x {} x {} nodes, dt {} s, horizon {} s): {:.2} % of {} nodes agree with the algebra (captured within the horizon vs Value <= horizon); barrier/jump v_t over {} (rho, v_r) columns: median error {:.1} ft/s, max {:.1} ft/s (v_t spacing {:.1} ft/s)",
        ls.axes[0].2,
        ls.axes[1].2,
        ls.axes[2].2,
        ls.dt,
        ls.steps as f64 * ls.dt,
        100.0 * a.agree as f64 / a.nodes.max(1) as f64,
        a.nodes,
        a.columns,
        a.median_surface_error,
        a.max_surface_error,
        a.vt_spacing
    )
}

/// Everything `capture-region` computes for one pair of forces, written under `dir`.
struct RegionOutput {
    counts: Vec<(Class, usize)>,
    pictures: Vec<String>,
    verify: VerifySummary,
}

#[allow(clippy::too_many_arguments)]
fn region(
    dir: &Path,
    forces: [f64; 2],
    radius: f64,
    axes: &[Axis; 3],
    per_rho: usize,
    offsets: &[f64],
    dt: f64,
    png: bool,
) -> Result<RegionOutput> {
    std::fs::create_dir_all(dir).with_context(|| format!("--out {}", dir.display()))?;
    let p = KindParams::from_forces(radius, forces[0], forces[1]).map_err(usage)?;
    let [ra, va, ta] = axes;
    // classification.csv
    let mut csv = String::from(
        "rho,v_r,v_t,class,valid_positive,value,capture_margin,tangency,root1,root2,root3,root4\n",
    );
    let mut counts = [0usize; 6];
    let mut pictures = Vec::new();
    let mut surfaces = String::from("rho,tau,v_r,v_t,surface,other_root\n");
    let rhos: Vec<f64> = ra.values().collect();
    for (k, &rho) in rhos.iter().enumerate() {
        let mut codes = Vec::with_capacity(va.n * ta.n);
        for vt in ta.values() {
            for vr in va.values() {
                let s = Reduced::new(rho, vr, vt);
                let c = classify(&p, &s);
                counts[c.class.code() as usize] += 1;
                codes.push(c.class.code());
                let roots: Vec<String> = (0..4)
                    .map(|i| c.roots.get(i).map_or(String::new(), |x| x.to_string()))
                    .collect();
                let margin = if p.d <= 0.0 {
                    fmt_num(capture_margin(&p, &s))
                } else {
                    String::new()
                };
                let _ = writeln!(
                    csv,
                    "{rho},{vr},{vt},{},{},{},{margin},{},{}",
                    c.class.name(),
                    c.valid_positive,
                    c.value.map_or(String::new(), |v| v.to_string()),
                    c.tangency.map_or("", |t| t.name()),
                    roots.join(",")
                );
            }
        }
        for pt in double_root_curve(&p, rho, CURVE_V_MAX, 400) {
            let _ = writeln!(
                surfaces,
                "{rho},{},{},{},{},{}",
                pt.tau,
                pt.state.v_r,
                pt.state.v_t,
                pt.tangency.name(),
                pt.other.map_or(String::new(), |x| x.to_string())
            );
        }
        if k < 12 {
            let chart = Chart {
                title: format!(
                    "Capture region at rho = {rho:.0} ft: F_P = {:.2}, F_E = {:.2}, D = {:.2} ft/s^2, R = {radius:.0} ft",
                    forces[0], forces[1], p.d
                ),
                x_label: "v_r = r^.v, ft/s (closing < 0)".into(),
                y_label: "v_t = |v - v_r r^|, ft/s".into(),
                x_range: (va.min, va.max.max(va.min + 1.0)),
                y_range: (ta.min, ta.max.max(ta.min + 1.0)),
                cells: Some(Cells {
                    nx: va.n,
                    ny: ta.n,
                    codes,
                    palette: palette(),
                }),
                lines: surface_lines(&p, rho, "#000000", ""),
                marks: vec![],
                notes: vec![
                    "Classes by the number of valid positive roots of Eq. 6-95 (tau > 0, R + D tau^2/2 > 0); the Value is the smallest.".into(),
                    "Solid: where the smallest valid root is double (closed form): the barrier (D <= 0) or the jump surface (D > 0).".into(),
                    "Dashed: the fold (second and third roots merge; the Value is continuous there).".into(),
                ],
            };
            pictures.extend(write_picture(
                dir,
                &format!("slice_rho_{rho:.0}"),
                &chart,
                png,
            )?);
        }
    }
    let path = dir.join("classification.csv");
    std::fs::write(&path, csv).with_context(|| path.display().to_string())?;
    let path = dir.join("surfaces.csv");
    std::fs::write(&path, surfaces).with_context(|| path.display().to_string())?;
    // all the surfaces on one picture
    let colors = [
        "#1f5fbf", "#c0392b", "#27ae60", "#8e44ad", "#d35400", "#16a085",
    ];
    let mut lines = Vec::new();
    for (k, &rho) in rhos.iter().take(6).enumerate() {
        lines.extend(surface_lines(
            &p,
            rho,
            colors[k],
            &format!(", rho = {rho:.0}"),
        ));
    }
    let chart = Chart {
        title: format!(
            "Where the smallest valid root is double: D = {:.2} ft/s^2, R = {radius:.0} ft",
            p.d
        ),
        x_label: "v_r, ft/s".into(),
        y_label: "v_t, ft/s".into(),
        x_range: (va.min, va.max.max(va.min + 1.0)),
        y_range: (ta.min, ta.max.max(ta.min + 1.0)),
        lines,
        notes: vec![if p.d > 0.0 {
            "Below each solid curve: three valid roots (the Value is the first); above: one (the former third). Crossing it the Value jumps.".into()
        } else {
            "Below each curve (and left of its end on v_t = 0): captured (two valid roots); above: escape. The curves are the barrier.".into()
        }],
        ..Default::default()
    };
    pictures.extend(write_picture(dir, "surfaces", &chart, png)?);
    let verify = verify(forces, &p, &rhos, va, per_rho, offsets, dt);
    let mut vcsv = String::from(
        "rho,v_r,v_t,tau_surface,dv_t,capture_margin,value,pursuer,evader,capture_time,min_range\n",
    );
    for row in &verify.rows {
        vcsv.push_str(row);
        vcsv.push('\n');
    }
    let path = dir.join("verify.csv");
    std::fs::write(&path, vcsv).with_context(|| path.display().to_string())?;
    let classes = [
        Class::Inside,
        Class::Escape,
        Class::One,
        Class::Two,
        Class::Three,
        Class::Undefined,
    ];
    Ok(RegionOutput {
        counts: classes
            .iter()
            .map(|c| (*c, counts[c.code() as usize]))
            .collect(),
        pictures,
        verify,
    })
}

fn verify_text(v: &VerifySummary, d: f64) -> String {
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

/// Runs `capture-region`.
pub fn run(a: CaptureRegionArgs) -> Result<()> {
    let f = forces(&a)?;
    let axes = parse_grid(&a.grid)?;
    if !(a.dt.is_finite() && a.dt > 0.0) {
        return Err(usage(format!(
            "--dt: must be a positive number, got {}",
            a.dt
        )));
    }
    if a.offsets.iter().any(|o| !(o.is_finite() && *o > 0.0)) {
        return Err(usage("--offsets: every offset must be a positive number"));
    }
    let p = KindParams::from_forces(a.radius, f[0], f[1]).map_err(usage)?;
    let out = region(
        &a.out, f, a.radius, &axes, a.verify, &a.offsets, a.dt, !a.no_png,
    )?;
    let (overlay, jump_lines) = runs_overlay(&a.out, !a.no_png)?;
    let level = if a.level_set {
        let [ra, va, ta] = &axes;
        let (ag, ls) = level_set_check(
            &p,
            ra.max.max(2.0 * a.radius),
            (va.min, va.max.max(va.min + 1.0)),
            (ta.min, ta.max.max(ta.min + 1.0)),
            [41, 81, 41],
        );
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
        let path = a.out.join("level_set.csv");
        std::fs::write(&path, csv).with_context(|| path.display().to_string())?;
        Some((ag, agreement_text(&ag, &ls)))
    } else {
        None
    };
    let summary = json!({
        "fp": f[0], "fe": f[1], "d": p.d, "capture_radius": a.radius,
        "grid": a.grid,
        "counts": out.counts.iter().map(|(c, n)| (c.name().to_string(), json!(n))).collect::<serde_json::Map<_, _>>(),
        "verify": {
            "checks": out.verify.checks, "passed": out.verify.passed,
            "min_offset_all_passed": out.verify.min_offset_all_passed,
            "worst_capture_minus_value": finite_or_null(out.verify.worst_capture_excess),
            "least_clearance_over_margin": finite_or_null(out.verify.worst_escape_clearance_ratio),
        },
        "runs_overlay_jumps": jump_lines,
        "level_set": level.as_ref().map(|(ag, text)| json!({
            "nodes": ag.nodes, "agree": ag.agree, "columns": ag.columns,
            "median_surface_error": finite_or_null(ag.median_surface_error),
            "max_surface_error": finite_or_null(ag.max_surface_error),
            "vt_spacing": ag.vt_spacing, "text": text,
        })),
        "files": out.pictures.iter().chain(overlay.iter()).cloned().chain(["classification.csv".to_string(), "surfaces.csv".into(), "verify.csv".into()]).collect::<Vec<_>>(),
    });
    let path = a.out.join("summary.json");
    std::fs::write(&path, serde_json::to_string_pretty(&summary)?)
        .with_context(|| path.display().to_string())?;
    println!(
        "F_P = {}, F_E = {}, D = {} ft/s^2, R = {} ft",
        f[0], f[1], p.d, a.radius
    );
    for (c, n) in &out.counts {
        if *n > 0 {
            println!("  {:<9} {n}", c.name());
        }
    }
    println!("verification: {}", verify_text(&out.verify, p.d));
    if let Some((_, text)) = &level {
        println!("{text}");
    }
    eprintln!(
        "wrote classification.csv, surfaces.csv, verify.csv, summary.json and {} pictures under {}",
        out.pictures.len() + overlay.len(),
        a.out.display()
    );
    Ok(())
}

fn finite_or_null(x: f64) -> serde_json::Value {
    if x.is_finite() {
        json!(x)
    } else {
        serde_json::Value::Null
    }
}

/// The report section of `reproduce`: the capture regions for the speeds of Runs 1-4, a
/// slower pursuer for contrast, and the root jumps of Runs 2 and 3; files under DIR/kind/.
pub fn report_section(dir: &Path) -> Result<String> {
    let kdir = dir.join("kind");
    std::fs::create_dir_all(&kdir).with_context(|| kdir.display().to_string())?;
    let params = GameParams::default();
    let r = params.capture_radius;
    let axes = [
        Axis::new("rho", 6000.0, 30000.0, 3)?,
        Axis::new("vr", -3000.0, 1000.0, 81)?,
        Axis::new("vt", 0.0, 3000.0, 61)?,
    ];
    let mut rep = String::new();
    writeln!(
        rep,
        "\n## The game of kind (vectogram model, Ch. VIII recommendation 2)\n"
    )?;
    writeln!(rep, "By rotational symmetry the quartic (6-95) depends on the relative state only through rho = |r|, v_r = r^.v and v_t = |v - v_r r^|, with R and D = F_P - F_E. A start outside the sphere is captured under optimal play iff (6-95) has a valid positive root (tau > 0, R + D tau^2/2 > 0); the Value is the smallest. For D > 0 every start is captured (1 or 3 valid roots); for D <= 0 there are 0 or 2, and the barrier is where the pair is double. Derivation: docs/GAME_OF_KIND.md. Files: kind/.\n")?;
    writeln!(rep, "| forces | F_P | F_E | D, ft/s^2 | inside | escape | 1 root | 2 roots | 3 roots | play checks passed |")?;
    writeln!(rep, "|---|---|---|---|---|---|---|---|---|---|")?;
    let mut cases: Vec<(String, [f64; 2])> = Vec::new();
    cases.push((
        "Runs 1-3 (V_P 1200, V_E 1100 ft/s)".into(),
        run_forces(&params, 0),
    ));
    cases.push((
        "Run 4 (V_P 900, V_E 700 ft/s)".into(),
        run_forces(&params, 3),
    ));
    let fe = run_forces(&params, 0)[1];
    cases.push(("F_P/F_E = 0.9 (contrast)".into(), [0.9 * fe, fe]));
    cases.push(("F_P = F_E (contrast)".into(), [fe, fe]));
    let mut notes = Vec::new();
    for (k, (name, f)) in cases.iter().enumerate() {
        let sub = kdir.join(format!("case{}", k + 1));
        let out = region(&sub, *f, r, &axes, 2, &[10.0, 1.0], 0.01, true)?;
        let n = |c: Class| out.counts.iter().find(|x| x.0 == c).map_or(0, |x| x.1);
        writeln!(
            rep,
            "| {name} | {:.2} | {:.2} | {:.2} | {} | {} | {} | {} | {} | {}/{} |",
            f[0],
            f[1],
            f[0] - f[1],
            n(Class::Inside),
            n(Class::Escape),
            n(Class::One),
            n(Class::Two),
            n(Class::Three),
            out.verify.passed,
            out.verify.checks
        )?;
        let level = if f[0] <= f[1] {
            let p = KindParams::from_forces(r, f[0], f[1])?;
            let (ag, ls) =
                level_set_check(&p, 20000.0, (-3000.0, 1000.0), (0.0, 2000.0), [31, 41, 31]);
            format!(" Independent check, {}.", agreement_text(&ag, &ls))
        } else {
            String::new()
        };
        notes.push(format!(
            "- {name}: {}.{level} Pictures: {}.",
            verify_text(&out.verify, f[0] - f[1]),
            out.pictures
                .iter()
                .filter(|p| p.ends_with(".svg"))
                .map(|p| format!("[{p}](kind/case{}/{p})", k + 1))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    writeln!(rep, "\nGrid: rho 6000..30000 ft (3 ranges), v_r -3000..1000 ft/s (81), v_t 0..3000 ft/s (61). Verification by play (exact constant-acceleration integration between updates every 0.01 s; no escape rule) from starts 10 and 1 ft/s in v_t either side of the surface:\n")?;
    for n in notes {
        writeln!(rep, "{n}")?;
    }
    let (files, jumps) = runs_overlay(&kdir, true)?;
    writeln!(rep, "\n### The root jumps of Runs 2 and 3\n")?;
    writeln!(rep, "With the terminal speeds of Runs 1-4, D > 0: there is no escape region, and the capture region is all of space; the structure that matters is the **jump surface**, where the first two valid roots (entry into and exit from the moving sphere of radius R + D tau^2/2) merge and vanish and the Value jumps to the former third root (the re-entry). But the pseudo law uses the *local* D = k_D (V_P^2 - V_E^2) C_Lmax (Eq. 7-6), which changes with the speeds along the path and can change sign; where it is negative the relevant surface is the barrier, and roots with R + D tau^2/2 <= 0 are spurious. Each engagement (standard model, pseudo law both sides, dt = 0.01 s, as above) is reduced to (rho, v_r, v_t) at every update and compared with the surface at that update's rho, v_r and D ({}):\n", files.iter().filter(|f| f.ends_with(".svg")).map(|f| format!("kind/{f}")).collect::<Vec<_>>().join(", "))?;
    for f in files.iter().filter(|f| f.ends_with(".svg")) {
        writeln!(rep, "![{f}](kind/{f})\n")?;
    }
    for j in jumps {
        writeln!(rep, "- {j}")?;
    }
    writeln!(rep, "\nReading, against the thesis's account (Ch. VII): in Run 2 \"the evader thinks he can escape on the first pass since the value obtained for (t_f - t) is 46.89 secs\", and at 0.6 s the value \"jumps from 48.04 secs to 6.83 secs\". In this reduction the start of Run 2 has D < 0 (the evader is the faster there) and its only positive root is spurious (R + D tau^2/2 < 0; the thesis states no validity condition): the start is in the escape region of the local game, and the jump is the path crossing the barrier into the capture region (lines above). In Run 3 the thesis's value jumps at 9.0 s from 1.11 to 104.20 s, \"a change from the quartic having three real positive roots to its having only one\": a crossing of the jump surface from below, the first pass missing (by 14 ft in the thesis). Our Run 3 runs below the jump surface to capture; the gap figure shows how close it stays, which is why Run 3 is as sensitive as the sensitivity tables above show.")?;
    Ok(rep)
}
