//! `dogfight reproduce`: Chapter VII of the thesis reproduced. For Runs 1-4: 10 s backward
//! with each model; then both aircraft flown forward from the standard model's start with the
//! pseudo-optimal law and its two variations; the thesis's numbers beside ours in
//! DIR/results.json and DIR/report.md, with sensitivity tables over dt and C_Lmax.
//!
//! Nothing here is tuned toward the thesis: every number is what the solvers give.

use std::fmt::Write as _;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::{Control, Model, Standard, Vectogram, ZeroG};
use dogfight_core::solve::backward::{
    self, BackwardOptions, BackwardProblem, BackwardSolution, Record,
};
use dogfight_core::solve::engage::{simulate, EngageOptions, EngageProblem, EngageSolution};
use dogfight_core::strategy::open_loop::OpenLoop;
use dogfight_core::strategy::pseudo::{Pseudo, Variant};
use dogfight_core::{GameParams, Player, TerminalParams};
use dogfight_io::output;
use serde::Serialize;
use serde_json::json;

/// Arguments of `reproduce`.
#[derive(clap::Args)]
pub struct ReproduceArgs {
    /// Output directory (results.json, report.md, CSV files).
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Also write the four Ch. VII engagements (pseudo vs pseudo, Runs 1-4, side by side
    /// 50,000 ft apart) as one Tacview recording.
    #[command(flatten)]
    acmi: crate::acmi_out::AcmiArgs,
}

/// The thesis's Values with the pseudo law (Ch. VII): None = no capture.
const THESIS_VALUE: [Option<f64>; 4] = [Some(10.0), Some(6.0), None, Some(10.1)];
/// First variation, "bang" lift.
const THESIS_BANG: [Option<f64>; 4] = [Some(10.8), None, None, Some(8.7)];
/// Second variation, energy-based F.
const THESIS_ENERGY: [Option<f64>; 4] = [Some(10.0), None, None, Some(7.6)];
const DTS: [f64; 4] = [0.01, 0.05, 0.1, 0.2];
const CLMAXES: [f64; 4] = [0.74, 0.75, 0.76, 0.77];

#[derive(Serialize, Clone)]
struct Jump {
    t_before: f64,
    tau_before: Option<f64>,
    t_after: f64,
    tau_after: Option<f64>,
}

#[derive(Serialize, Clone)]
struct Forward {
    law: &'static str,
    outcome: &'static str,
    capture_time: Option<f64>,
    min_range: f64,
    min_range_time: f64,
    time_to_go_start: Option<f64>,
    roots_start: Vec<f64>,
    evader_cl_start: f64,
    pursuer_cl_start: f64,
    jumps: Vec<Jump>,
    max_distance_from_open_loop: [f64; 2],
}

#[derive(Serialize, Clone)]
struct BackwardRow {
    model: &'static str,
    stop: String,
    duration: f64,
    entered_capture_sphere: Option<f64>,
    hamiltonian_max_abs: f64,
    pursuer_hamiltonian_drift: f64,
    evader_hamiltonian_drift: f64,
    rhs_evaluations: usize,
}

/// 10 s backward with `model`, the path written to `csv`, its summary row returned.
fn backward_run<const N: usize, M: Model<N>>(
    model: M,
    terminal: dogfight_core::TerminalState,
    capture_radius: f64,
    options: BackwardOptions,
    csv: &Path,
) -> Result<BackwardRow> {
    let problem = BackwardProblem::new(model, terminal, capture_radius, 10.0, options)?;
    let sol = backward::solve(&problem);
    write_csv(csv, problem.model(), &sol)?;
    Ok(backward_row::<N, M>(&sol))
}

fn backward_row<const N: usize, M: Model<N>>(sol: &BackwardSolution<N>) -> BackwardRow {
    BackwardRow {
        model: M::NAME,
        stop: sol.stop.to_string(),
        duration: sol.duration,
        entered_capture_sphere: sol.entered_capture_sphere,
        hamiltonian_max_abs: sol.invariants.hamiltonian_max_abs,
        pursuer_hamiltonian_drift: sol.invariants.pursuer_hamiltonian_drift,
        evader_hamiltonian_drift: sol.invariants.evader_hamiltonian_drift,
        rhs_evaluations: sol.stats.n_rhs,
    }
}

fn cl(c: &Control) -> f64 {
    match c {
        Control::Lift { cl, .. } => *cl,
        Control::Direction(_) => f64::NAN,
    }
}

/// Discontinuities of the time-to-go: a change by more than 2 s (or to/from "no valid
/// root") between consecutive updates, beyond the dt it should decrease by.
fn jumps(sol: &EngageSolution<6>) -> Vec<Jump> {
    let mut out = Vec::new();
    for w in sol.updates.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let (ta, tb) = (a.diagnostics[0].time_to_go, b.diagnostics[0].time_to_go);
        let jump = match (ta, tb) {
            (Some(x), Some(y)) => (y - (x - (b.t - a.t))).abs() > 2.0,
            (None, None) => false,
            _ => true,
        };
        if jump {
            out.push(Jump {
                t_before: a.t,
                tau_before: ta,
                t_after: b.t,
                tau_after: tb,
            });
        }
    }
    out
}

struct Case {
    model: Standard,
    start: [[f64; 6]; 2],
    open_loop: OpenLoop<Standard, 6>,
    open_loop_evader_cl: f64,
    backward: BackwardSolution<6>,
}

fn standard_case(params: &GameParams, run: usize) -> Result<Case> {
    let r = params.capture_radius;
    let t = TerminalParams::new(THESIS_RUNS[run]).terminal_state(r);
    let model = Standard::new(params);
    let opts = BackwardOptions {
        record: Record::Every(0.01),
        ..Default::default()
    };
    let bp = BackwardProblem::new(model.clone(), t, r, 10.0, opts)?;
    let sol = backward::solve(&bp);
    Ok(Case {
        start: [sol.start.y[0], sol.start.y[2]],
        open_loop: OpenLoop::new(model.clone(), &sol),
        open_loop_evader_cl: cl(&sol.start.controls[1]),
        model,
        backward: sol,
    })
}

fn fly(case: &Case, law: Pseudo, dt: f64, r: f64) -> Result<(Forward, EngageSolution<6>)> {
    let opts = EngageOptions {
        dt,
        ..Default::default()
    };
    let ep = EngageProblem::from_states(case.model.clone(), case.start, r, opts)?;
    let (mut p, mut e) = (law, law);
    let sol = simulate(&ep, &mut p, &mut e);
    let first = &sol.updates[0];
    let mut dmax = [0.0f64; 2];
    for u in sol.updates.iter().filter(|u| u.t <= 10.0) {
        let ol = case.open_loop.path_at(u.t);
        for who in Player::BOTH {
            let i = who.index();
            let d: f64 = (0..3)
                .map(|k| (u.state[i][k] - ol[2 * i][k]).powi(2))
                .sum::<f64>()
                .sqrt();
            dmax[i] = dmax[i].max(d);
        }
    }
    let f = Forward {
        law: law.variant_name(),
        outcome: sol.outcome.name(),
        capture_time: sol.capture_time,
        min_range: sol.min_range,
        min_range_time: sol.min_range_time,
        time_to_go_start: first.diagnostics[0].time_to_go,
        roots_start: first.diagnostics[0]
            .roots
            .map(|r| r.as_slice().to_vec())
            .unwrap_or_default(),
        evader_cl_start: cl(&first.controls[1]),
        pursuer_cl_start: cl(&first.controls[0]),
        jumps: jumps(&sol),
        max_distance_from_open_loop: dmax,
    };
    Ok((f, sol))
}

fn write_csv<const N: usize, M: Model<N>>(
    path: &Path,
    model: &M,
    sol: &BackwardSolution<N>,
) -> Result<()> {
    let f = File::create(path).with_context(|| path.display().to_string())?;
    output::write_backward_csv(BufWriter::new(f), model, sol)?;
    Ok(())
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("none".to_string(), |x| format!("{x:.digits$}"))
}

fn fmt_capture(v: Option<f64>) -> String {
    v.map_or("no capture".to_string(), |x| format!("{x:.2} s"))
}

/// Whether ours agrees with the thesis: both no capture, or both captured within `tol` s.
fn agrees(thesis: Option<f64>, ours: Option<f64>, tol: f64) -> bool {
    match (thesis, ours) {
        (None, None) => true,
        (Some(a), Some(b)) => (a - b).abs() <= tol,
        _ => false,
    }
}

/// A markdown table of capture times, one row per run and one column per setting.
fn capture_table(rep: &mut String, columns: &[String], rows: &[Vec<Option<f64>>]) -> Result<()> {
    writeln!(rep, "| run | {} |", columns.join(" | "))?;
    writeln!(rep, "|---|{}", "---|".repeat(columns.len()))?;
    for (i, row) in rows.iter().enumerate() {
        let cells: Vec<String> = row.iter().map(|c| fmt_capture(*c)).collect();
        writeln!(rep, "| {} | {} |", i + 1, cells.join(" | "))?;
    }
    Ok(())
}

/// Runs the reproduction.
pub fn run(a: ReproduceArgs) -> Result<()> {
    let dir = &a.out;
    a.acmi.options()?;
    let mut acmi_tracks = Vec::new();
    for sub in ["backward", "forward"] {
        std::fs::create_dir_all(dir.join(sub))
            .with_context(|| format!("--out {}", dir.display()))?;
    }
    let params = GameParams::default();
    let r = params.capture_radius;
    let mut runs_json = Vec::new();
    let mut rep = String::new();
    let mut values = Vec::new();
    let mut variations = Vec::new();
    let mut run_details = Vec::new();
    let mut backward_rows = Vec::new();
    let mut no_validity = Vec::new();

    for run in 0..4 {
        let s = THESIS_RUNS[run];
        let t = TerminalParams::new(s).terminal_state(r);
        // Backward, every model, as the thesis's figures (10 s; the path is reported even
        // where it passes inside the capture sphere, with the entry time).
        let through = BackwardOptions {
            through_capture_sphere: true,
            ..Default::default()
        };
        let csv = |model: &str| dir.join(format!("backward/run{}_{model}.csv", run + 1));
        let rows = vec![
            backward_run(Standard::new(&params), t, r, through, &csv(Standard::NAME))?,
            backward_run(
                ZeroG::from_terminal(&params, &t),
                t,
                r,
                through,
                &csv(ZeroG::NAME),
            )?,
            backward_run(
                Vectogram::from_terminal(&params, &t),
                t,
                r,
                through,
                &csv(Vectogram::NAME),
            )?,
        ];
        backward_rows.push(rows.clone());

        let case = standard_case(&params, run)?;
        let mut forwards = Vec::new();
        for v in [Variant::Pseudo, Variant::Bang, Variant::Energy] {
            let (f, sol) = fly(&case, Pseudo::new(v), 0.01, r)?;
            if v == Variant::Pseudo {
                acmi_tracks.push(dogfight_io::acmi::Track::from_engage(
                    &case.model,
                    &format!("Run {}", run + 1),
                    ["pseudo", "pseudo"],
                    &sol,
                ));
            }
            let path = dir.join(format!("forward/run{}_{}.csv", run + 1, f.law));
            let file = File::create(&path).with_context(|| path.display().to_string())?;
            output::write_engage_csv(BufWriter::new(file), &case.model, &sol)?;
            forwards.push(f);
        }
        let mut nv = Pseudo::new(Variant::Pseudo);
        nv.require_valid = false;
        let (fnv, _) = fly(&case, nv, 0.01, r)?;
        no_validity.push(fnv.clone());
        values.push((THESIS_VALUE[run], forwards[0].clone()));
        variations.push((forwards[1].clone(), forwards[2].clone()));
        run_details.push((case.open_loop_evader_cl, forwards[0].clone()));
        runs_json.push(json!({
            "run": run + 1,
            "terminal": s,
            "backward": rows,
            "open_loop_evader_cl_start": case.open_loop_evader_cl,
            "open_loop_pursuer_cl_start": cl(&case.backward.start.controls[0]),
            "forward": forwards,
            "forward_pseudo_without_validity_condition": fnv,
            "thesis": {
                "value": THESIS_VALUE[run],
                "bang": THESIS_BANG[run],
                "energy": THESIS_ENERGY[run],
            },
        }));
    }

    // Sensitivity: dt (pseudo law, C_Lmax 0.75) and C_Lmax (backward and forward redone).
    let mut dt_rows = Vec::new();
    let mut cl_rows = Vec::new();
    for run in 0..4 {
        let case = standard_case(&params, run)?;
        let mut row = Vec::new();
        for dt in DTS {
            let (f, _) = fly(&case, Pseudo::new(Variant::Pseudo), dt, r)?;
            row.push(f.capture_time);
        }
        dt_rows.push(row);
        let mut row = Vec::new();
        for c in CLMAXES {
            let p = params.with_cl_max(c);
            let case = standard_case(&p, run)?;
            let (f, _) = fly(&case, Pseudo::new(Variant::Pseudo), 0.01, r)?;
            row.push(f.capture_time);
        }
        cl_rows.push(row);
    }

    // The report.
    writeln!(rep, "# Chapter VII reproduced\n")?;
    writeln!(
        rep,
        "Generated by `dogfight reproduce` (dogfight {}). g = {} ft/s^2, C_Lmax = {} for both \
         aircraft (neither is printed in the thesis), Appendix C's k_T, k_D, k_0, k_I, R = {} ft. \
         Forward runs: both aircraft use the same law, controls updated every dt = 0.01 s and \
         held, motion integrated by DOP853 at rtol 1e-10, capture located by event location. \
         Start states: 10 s of standard-model backward integration from each run's terminal \
         parameters. Nothing is tuned toward the thesis's numbers.\n",
        env!("CARGO_PKG_VERSION"),
        params.g,
        params.pursuer.cl_max,
        r
    )?;
    writeln!(
        rep,
        "## Values of the game with the pseudo-optimal law (Ch. VII)\n"
    )?;
    writeln!(
        rep,
        "| run | thesis | ours | closest approach (ours) | within 0.1 s |"
    )?;
    writeln!(rep, "|---|---|---|---|---|")?;
    for (i, (th, f)) in values.iter().enumerate() {
        let thesis = match (i, th) {
            (2, None) => "no capture (5014 ft at 10.0 s)".to_string(),
            _ => fmt_capture(*th),
        };
        writeln!(
            rep,
            "| {} | {} | {} ({}) | {:.1} ft at {:.2} s | {} |",
            i + 1,
            thesis,
            fmt_capture(f.capture_time),
            f.outcome,
            f.min_range,
            f.min_range_time,
            if agrees(*th, f.capture_time, 0.1) {
                "yes"
            } else {
                "no"
            }
        )?;
    }
    let (ol_cl2, f2) = &run_details[1];
    let f3 = &run_details[2].1;
    writeln!(rep, "\n## Run 2 and Run 3 in detail\n")?;
    writeln!(rep, "| quantity | thesis | ours |")?;
    writeln!(rep, "|---|---|---|")?;
    writeln!(
        rep,
        "| Run 2 time-to-go at the start | 46.89 s | {} (real roots {:?}) |",
        fmt_opt(f2.time_to_go_start, 2),
        f2.roots_start
            .iter()
            .map(|x| (x * 100.0).round() / 100.0)
            .collect::<Vec<_>>()
    )?;
    let jump_text = |js: &[Jump]| {
        if js.is_empty() {
            return "none".to_string();
        }
        js.iter()
            .take(4)
            .map(|j| {
                format!(
                    "{} -> {} between {:.2} and {:.2} s",
                    fmt_opt(j.tau_before, 2),
                    fmt_opt(j.tau_after, 2),
                    j.t_before,
                    j.t_after
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    writeln!(
        rep,
        "| Run 2 jump of the time-to-go | 48.04 -> 6.83 s near 0.6 s | {} |",
        jump_text(&f2.jumps)
    )?;
    writeln!(
        rep,
        "| Run 2 evader C_L at the start, pseudo | 0.70 | {:.3} |",
        f2.evader_cl_start.abs()
    )?;
    writeln!(
        rep,
        "| Run 2 evader C_L at the start, open-loop | 0.75 | {:.3} |",
        ol_cl2.abs()
    )?;
    writeln!(
        rep,
        "| Run 3 jump of the time-to-go | 1.11 -> 104.20 s after 9.0 s | {} |",
        jump_text(&f3.jumps)
    )?;
    writeln!(
        rep,
        "| Run 3 closest approach | 5014 ft at 10.0 s, no capture | {:.1} ft at {:.2} s, {} |",
        f3.min_range, f3.min_range_time, f3.outcome
    )?;

    writeln!(rep, "\n## The two variations (Ch. VII)\n")?;
    writeln!(
        rep,
        "| run | bang lift, thesis | ours | energy F, thesis | ours |"
    )?;
    writeln!(rep, "|---|---|---|---|---|")?;
    for (i, (b, e)) in variations.iter().enumerate() {
        writeln!(
            rep,
            "| {} | {} | {} | {} | {} |",
            i + 1,
            fmt_capture(THESIS_BANG[i]),
            fmt_capture(b.capture_time),
            fmt_capture(THESIS_ENERGY[i]),
            fmt_capture(e.capture_time)
        )?;
    }

    writeln!(
        rep,
        "\n## Distance of the forward trajectories from the open-loop ones\n"
    )?;
    writeln!(rep, "Largest distance, over the first 10 s (or until capture), between each aircraft's forward position and its position on the open-loop minimax path at the same time.\n")?;
    writeln!(rep, "| run | pseudo: pursuer | pseudo: evader | bang: pursuer | bang: evader | energy: pursuer | energy: evader |")?;
    writeln!(rep, "|---|---|---|---|---|---|---|")?;
    for (i, ((_, p), (b, e))) in values.iter().zip(&variations).enumerate() {
        let d = |f: &Forward, k: usize| format!("{:.0} ft", f.max_distance_from_open_loop[k]);
        writeln!(
            rep,
            "| {} | {} | {} | {} | {} | {} | {} |",
            i + 1,
            d(p, 0),
            d(p, 1),
            d(b, 0),
            d(b, 1),
            d(e, 0),
            d(e, 1)
        )?;
    }

    writeln!(rep, "\n## Sensitivity of the pseudo-law Values\n")?;
    writeln!(rep, "Update interval dt (C_Lmax = 0.75):\n")?;
    capture_table(&mut rep, &DTS.map(|d| format!("dt = {d}")), &dt_rows)?;
    writeln!(
        rep,
        "\nC_Lmax of both aircraft (backward start states recomputed, dt = 0.01):\n"
    )?;
    capture_table(
        &mut rep,
        &CLMAXES.map(|c| format!("C_Lmax = {c}")),
        &cl_rows,
    )?;
    writeln!(rep, "\nThe pseudo law without the validity condition R + D tau^2/2 > 0 (smallest positive root taken whatever its sign of R + D tau^2/2):\n")?;
    writeln!(rep, "| run | thesis | ours, with the condition | ours, without | time-to-go at start, without |")?;
    writeln!(rep, "|---|---|---|---|---|")?;
    for (i, ((th, f), nv)) in values.iter().zip(&no_validity).enumerate() {
        writeln!(
            rep,
            "| {} | {} | {} | {} | {} |",
            i + 1,
            fmt_capture(*th),
            fmt_capture(f.capture_time),
            fmt_capture(nv.capture_time),
            fmt_opt(nv.time_to_go_start, 2)
        )?;
    }

    writeln!(rep, "\n## Backward minimax paths (Appendix C), 10 s\n")?;
    writeln!(rep, "| run | model | stop | entered the capture sphere at | max abs H | H_P drift | H_E drift |")?;
    writeln!(rep, "|---|---|---|---|---|---|---|")?;
    for (i, rows) in backward_rows.iter().enumerate() {
        for b in rows {
            writeln!(
                rep,
                "| {} | {} | {} | {} | {:.1e} | {:.1e} | {:.1e} |",
                i + 1,
                b.model,
                b.stop,
                b.entered_capture_sphere
                    .map_or("-".into(), |t| format!("t - t_f = {t:.3} s")),
                b.hamiltonian_max_abs,
                b.pursuer_hamiltonian_drift,
                b.evader_hamiltonian_drift
            )?;
        }
    }

    // What matches, in words (computed, not asserted).
    writeln!(rep, "\n## What matches and what does not\n")?;
    let matched: Vec<String> = values
        .iter()
        .enumerate()
        .filter(|(_, (th, f))| agrees(*th, f.capture_time, 0.1))
        .map(|(i, _)| format!("Run {}", i + 1))
        .collect();
    let unmatched: Vec<String> = values
        .iter()
        .enumerate()
        .filter(|(_, (th, f))| !agrees(*th, f.capture_time, 0.1))
        .map(|(i, (th, f))| {
            format!(
                "Run {} (thesis {}, ours {})",
                i + 1,
                fmt_capture(*th),
                fmt_capture(f.capture_time)
            )
        })
        .collect();
    writeln!(
        rep,
        "- Pseudo-law Values within 0.1 s of the thesis: {}.",
        if matched.is_empty() {
            "none".into()
        } else {
            matched.join(", ")
        }
    )?;
    writeln!(
        rep,
        "- Not within 0.1 s: {}.",
        if unmatched.is_empty() {
            "none".into()
        } else {
            unmatched.join(", ")
        }
    )?;
    let var_match = variations
        .iter()
        .enumerate()
        .map(|(i, (b, e))| {
            (agrees(THESIS_BANG[i], b.capture_time, 0.1) as usize)
                + (agrees(THESIS_ENERGY[i], e.capture_time, 0.1) as usize)
        })
        .sum::<usize>();
    writeln!(rep, "- Variations: {var_match} of 8 outcomes agree with the thesis (within 0.1 s, or both no capture).")?;
    writeln!(
        rep,
        "- Run 2: at the start the validity condition rejects the positive root {} s (the evader \
         is the faster at the start, D = F_P - F_E < 0, and R + D tau^2/2 < 0 there), so the law \
         falls back to the line of sight; without the condition the time-to-go at the start is {} s \
         against the thesis's 46.89 s. The thesis does not state the condition; that it reports \
         a 46.89 s time-to-go suggests its program took the smallest positive root as it came.",
        f2.roots_start.iter().filter(|x| **x > 0.0).map(|x| format!("{x:.2}")).collect::<Vec<_>>().join(", "),
        fmt_opt(no_validity[1].time_to_go_start, 2)
    )?;
    writeln!(
        rep,
        "- Likely reasons for the differences that remain: C_Lmax and g are not printed (the \
         C_Lmax table shows how strongly Runs 2 and 3 depend on it; in the thesis Run 3's closest \
         approach is only 14 ft outside the sphere, so small changes flip it between capture and \
         escape); the thesis's update interval and integrator \
         are not stated (the dt table); the start states come from our backward integration, \
         which agrees with an independent SciPy integration to about 1e-9 relative, but the \
         thesis's own backward paths were integrated with 1971 tolerances; and the thesis reports \
         its numbers to one decimal."
    )?;

    rep.push_str(&crate::capture_region::report_section(dir)?);
    rep.push_str(&crate::solve_cmd::report_section(dir)?);
    let figs = crate::figures::write_figures(dir, r)?;
    writeln!(rep, "\n## Figures\n")?;
    writeln!(
        rep,
        "Every figure of Appendix C (Figs 3-30) is drawn from the CSV files above into \
         `figures/` as SVG and PNG, and shown in `index.html`:\n"
    )?;
    for f in &figs {
        writeln!(rep, "- [{}](figures/{}.png)", f.caption, f.stem)?;
    }
    crate::figures::write_index(dir, &rep, &figs)?;
    std::fs::write(dir.join("report.md"), &rep)
        .with_context(|| dir.join("report.md").display().to_string())?;
    let results = json!({
        "g": params.g,
        "cl_max": params.pursuer.cl_max,
        "capture_radius": r,
        "runs": runs_json,
        "sensitivity": {
            "dt": DTS,
            "dt_capture_times": dt_rows,
            "cl_max": CLMAXES,
            "cl_max_capture_times": cl_rows,
        },
    });
    let path = dir.join("results.json");
    std::fs::write(&path, serde_json::to_string_pretty(&results)?)
        .with_context(|| path.display().to_string())?;
    a.acmi.write(
        &acmi_tracks,
        "dogfight: Ch. VII Runs 1-4, pseudo-optimal vs pseudo-optimal",
    )?;
    print!("{rep}");
    eprintln!(
        "wrote {}, {}, {} and {} figures, with CSV files, under {}",
        dir.join("index.html").display(),
        dir.join("report.md").display(),
        path.display(),
        figs.len(),
        dir.display()
    );
    Ok(())
}
