//! Chapter VII's sections of the report, from [`Chapter7`].

use std::fmt::Write as _;

use dogfight_core::study::chapter7::{Chapter7, Forward, Jump, Run};

/// The pursuer's root structure along a flight: the changes of the number of positive roots
/// and the roots at the last update.
fn root_structure(f: &Forward) -> String {
    let changes: Vec<String> = f
        .root_changes
        .iter()
        .take(4)
        .map(|c| format!("{} -> {} at {:.2} s", c.before, c.after, c.t))
        .collect();
    let last: Vec<String> = f
        .roots_last
        .iter()
        .filter(|x| **x > 0.0)
        .map(|x| format!("{x:.2}"))
        .collect();
    format!(
        "positive roots {}; at the last update ({:.2} s) {} s",
        if changes.is_empty() {
            "unchanged".to_string()
        } else {
            changes.join(", ")
        },
        f.t_last,
        if last.is_empty() {
            "none".to_string()
        } else {
            last.join(", ")
        }
    )
}

use super::markdown::{and_list, capture, opt, runs, Section, Table};

/// The thesis's capture time for a run, with Run 3's closest approach where it is known.
fn thesis_capture(ch7: &Chapter7, run: &Run) -> String {
    match (run.run, run.thesis.value) {
        (3, None) => format!(
            "no capture ({:.0} ft at {:.1} s)",
            ch7.thesis.run3_closest_approach, ch7.thesis.run3_closest_time
        ),
        (_, v) => capture(v),
    }
}

/// The model parameters, integration settings and the runs' terminal parameters.
pub fn parameters(ch7: &Chapter7) -> Section {
    let s = &ch7.settings;
    let p = &s.params;
    let mut sec = Section::new("Parameters and terminal conditions");
    let mut r = Table::new(["run", "S1, ft/s", "S2", "S3", "S4", "S5, ft/s", "S6", "S7"]);
    for run in &ch7.runs {
        let mut cells = vec![run.run.to_string()];
        cells.extend(run.terminal.iter().map(|v| v.to_string()));
        r.row(cells);
    }
    sec.text(format!(
        "Terminal parameters of Runs 1-4 (Appendix C; angles in rad):\n\n{}",
        r.render()
    ));
    let mut t = Table::new(["quantity", "pursuer", "evader", "source"]);
    let both = |name: &str, a: f64, b: f64, src: &str| {
        [
            name.to_string(),
            a.to_string(),
            b.to_string(),
            src.to_string(),
        ]
    };
    t.row(both(
        "k_T, ft/s^2",
        p.pursuer.k_t,
        p.evader.k_t,
        "Appendix C",
    ));
    t.row(both("k_D, 1/ft", p.pursuer.k_d, p.evader.k_d, "Appendix C"));
    t.row(both("k_0", p.pursuer.k_0, p.evader.k_0, "Appendix C"));
    t.row(both("k_I", p.pursuer.k_i, p.evader.k_i, "Appendix C"));
    t.row(both(
        "C_Lmax",
        p.pursuer.cl_max,
        p.evader.cl_max,
        "not printed; inferred from the open-loop evader's C_L at the start of Run 2",
    ));
    sec.text(t.render());
    let mut g = Table::new(["setting", "value"]);
    g.row([
        "g".to_string(),
        format!("{} ft/s^2 (not printed in the thesis)", p.g),
    ]);
    g.row([
        "capture radius R".to_string(),
        format!("{} ft", p.capture_radius),
    ]);
    g.row([
        "backward integration".to_string(),
        format!(
            "{} s from each run's terminal parameters, through the capture sphere",
            s.duration
        ),
    ]);
    g.row([
        "forward flights".to_string(),
        format!(
            "both aircraft on the same law, controls updated every {} s and held",
            s.forward_dt
        ),
    ]);
    g.row([
        "integrator".to_string(),
        format!(
            "DOP853, rtol {:e}, atol {:e}; capture located by event location",
            s.rtol, s.atol
        ),
    ]);
    g.row([
        "control update interval dt".to_string(),
        format!("{} s", s.forward_dt),
    ]);
    g.row([
        "agreement with the thesis".to_string(),
        format!(
            "capture times within {} s, or both no capture",
            s.agreement_tol
        ),
    ]);
    sec.text(g.render());
    sec
}

/// The pseudo-law capture times beside the thesis's.
pub fn capture_times(ch7: &Chapter7) -> Section {
    let mut s = Section::new("Capture times with the pseudo-optimal law (Ch. VII)");
    s.text(format!(
        "Both aircraft fly the Ch. VII pseudo-optimal feedback law from the standard model's \
         start {} s before capture, as printed (Eqs 6-96..6-98) and under the validity rule. \
         These are capture times under a feedback law (the thesis's \"Values\"), not the \
         game's Value (the Value is the optimal-vs-optimal time; see Optimal play).",
        ch7.settings.duration
    ));
    let mut t = Table::new([
        "run",
        "thesis",
        "ours, as printed",
        "closest approach (as printed)",
        &format!("within {} s", ch7.settings.agreement_tol),
        "ours, validity rule",
    ]);
    for run in &ch7.runs {
        let f = run.pseudo();
        let fv = run.pseudo_valid();
        t.row([
            run.run.to_string(),
            thesis_capture(ch7, run),
            format!("{} ({})", capture(f.capture_time), f.outcome),
            format!("{:.1} ft at {:.2} s", f.min_range, f.min_range_time),
            if run.agrees() { "yes" } else { "no" }.to_string(),
            format!("{} ({})", capture(fv.capture_time), fv.outcome),
        ]);
    }
    s.text(t.render());
    s
}

fn jump_text(js: &[Jump]) -> String {
    if js.is_empty() {
        return "none".to_string();
    }
    js.iter()
        .take(4)
        .map(|j| {
            let size = match (j.tau_before, j.tau_after) {
                (Some(a), Some(b)) => format!(" ({:+.2} s)", b - a),
                _ => String::new(),
            };
            format!(
                "{} -> {} s{size} between {:.2} and {:.2} s",
                opt(j.tau_before, 2),
                opt(j.tau_after, 2),
                j.t_before,
                j.t_after
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// A time-to-go at the start with R + D tau^2/2 there.
fn start_tau(f: &Forward) -> String {
    match (f.time_to_go_start, f.denominator_start) {
        (Some(t), Some(d)) => format!("{t:.2} s (R + D tau^2/2 = {d:.0} ft)"),
        (t, _) => format!("{} (no root the law takes: line of sight)", opt(t, 2)),
    }
}

/// The laws as printed and under the validity rule beside the thesis: the Values, and Runs
/// 2 and 3 against the thesis's account.
pub fn printed_and_valid(ch7: &Chapter7) -> Section {
    let th = &ch7.thesis;
    let mut s = Section::new("The pseudo law as printed and under the validity rule");
    s.text(
        "Eqs (6-96)..(6-98) give l = m = (r + v tau)/(R + D tau^2/2), with tau the smallest \
         positive root of (6-95) and the sign of the denominator kept: where R + D tau^2/2 < 0, \
         l points away from r + v tau. The laws `pseudo`, `pseudo-bang` and `pseudo-energy` are \
         exactly that. The validity rule (`pseudo-valid`, `pseudo-bang-valid`, \
         `pseudo-energy-valid`) skips roots with R + D tau^2/2 <= 0: (6-95) is (6-93), \
         |r + v tau| = R + D tau^2/2, squared, and such a root is no capture of the vectogram \
         game; where no root is left the law flies the line of sight. The thesis does not state \
         the rule.",
    );
    let mut t = Table::new([
        "run",
        "law",
        "thesis",
        "as printed",
        "validity rule",
        "same play",
    ]);
    for run in &ch7.runs {
        let thesis = [run.thesis.value, run.thesis.bang, run.thesis.energy];
        for (k, (f, fv)) in run.forward.iter().zip(&run.forward_valid).enumerate() {
            t.row([
                run.run.to_string(),
                f.law.to_string(),
                if k == 0 {
                    thesis_capture(ch7, run)
                } else {
                    capture(thesis[k])
                },
                capture(f.capture_time),
                capture(fv.capture_time),
                if run.identical_to_valid.get(k).copied().unwrap_or(false) {
                    "yes"
                } else {
                    "no"
                }
                .to_string(),
            ]);
        }
    }
    s.text(format!(
        "Values (capture times) with both aircraft on the same law; \"same play\": the two \
         flights are the same update for update (every root the printed law took was \
         valid).\n\n{}",
        t.render()
    ));
    let mut d = Table::new(["quantity", "thesis", "as printed", "validity rule"]);
    if let Some(r2) = ch7.runs.get(1) {
        let (f, fv) = (r2.pseudo(), r2.pseudo_valid());
        let roots: Vec<String> = f.roots_start.iter().map(|x| format!("{x:.2}")).collect();
        d.row([
            "Run 2 time-to-go at the start".to_string(),
            format!("{:.2} s", th.run2_time_to_go_start),
            start_tau(f),
            start_tau(fv),
        ]);
        d.row([
            "Run 2 real roots of (6-95) at the start".to_string(),
            "-".to_string(),
            format!("{} s", roots.join(", ")),
            format!("{} s", roots.join(", ")),
        ]);
        d.row([
            "Run 2 jump of the time-to-go".to_string(),
            format!(
                "{:.2} -> {:.2} s ({:+.2} s) near {:.1} s",
                th.run2_jump.from,
                th.run2_jump.to,
                th.run2_jump.to - th.run2_jump.from,
                th.run2_jump.at
            ),
            jump_text(&f.jumps),
            jump_text(&fv.jumps),
        ]);
        d.row([
            "Run 2 evader C_L at the start, pseudo".to_string(),
            format!("{:.2}", th.run2_evader_cl_pseudo),
            format!("{:.3}", f.evader_cl_start.abs()),
            format!("{:.3}", fv.evader_cl_start.abs()),
        ]);
        let ol = format!("{:.3}", r2.open_loop_evader_cl_start.abs());
        d.row([
            "Run 2 evader C_L at the start, open-loop".to_string(),
            format!("{:.2}", th.run2_evader_cl_open_loop),
            ol.clone(),
            ol,
        ]);
    }
    if let Some(r3) = ch7.runs.get(2) {
        let (f, fv) = (r3.pseudo(), r3.pseudo_valid());
        d.row([
            "Run 3 change of the roots (jump of the time-to-go)".to_string(),
            format!(
                "{:.2} -> {:.2} s after {:.1} s (three positive roots to one)",
                th.run3_jump.from, th.run3_jump.to, th.run3_jump.at
            ),
            jump_text(&f.jumps),
            jump_text(&fv.jumps),
        ]);
        d.row([
            "Run 3 root structure of (6-95)".to_string(),
            "three positive roots to one".to_string(),
            root_structure(f),
            root_structure(fv),
        ]);
        let closest = |f: &Forward| {
            format!(
                "{:.1} ft at {:.2} s, {}",
                f.min_range, f.min_range_time, f.outcome
            )
        };
        d.row([
            "Run 3 closest approach".to_string(),
            format!(
                "{:.0} ft at {:.1} s, no capture",
                th.run3_closest_approach, th.run3_closest_time
            ),
            closest(f),
            closest(fv),
        ]);
    }
    s.text(d.render());
    if let Some(r2) = ch7.runs.get(1) {
        s.text(explained(ch7, r2));
    }
    s
}

/// What the printed law explains of the thesis's Run 2 that the validity rule does not, from
/// the values.
fn explained(ch7: &Chapter7, r2: &Run) -> String {
    let th = &ch7.thesis;
    let tol = ch7.settings.agreement_tol;
    let (f, fv) = (r2.pseudo(), r2.pseudo_valid());
    let mut out = format!(
        "The thesis's account of Run 2: \"the evader thinks he can escape on the first pass \
         since the value obtained for (t_f - t) is {:.2} secs\", and at {:.1} s the value \
         \"jumps from {:.2} secs to {:.2} secs\". Beside it:\n\n",
        th.run2_time_to_go_start, th.run2_jump.at, th.run2_jump.from, th.run2_jump.to
    );
    let mut items = Vec::new();
    // the time-to-go at the start
    let start_explained = f.time_to_go_start.is_some() && fv.time_to_go_start.is_none();
    items.push(match (f.time_to_go_start, fv.time_to_go_start) {
        (Some(p), None) => format!(
            "the time-to-go at the start: as printed {p:.2} s, the smallest positive root{}, \
             against the thesis's {:.2} s; under the validity rule there is no root to take and \
             the law flies the line of sight, so the evader has no time-to-go to \"think\" \
             with",
            f.denominator_start.map_or(String::new(), |d| format!(
                " (R + D tau^2/2 = {d:.0} ft there{})",
                if d < 0.0 {
                    ", which the rule rejects"
                } else {
                    ""
                }
            )),
            th.run2_time_to_go_start
        ),
        (p, v) => format!(
            "the time-to-go at the start: {} as printed, {} under the rule (thesis {:.2} s)",
            opt(p, 2),
            opt(v, 2),
            th.run2_time_to_go_start
        ),
    });
    // the jump
    let (j, k) = (f.jumps.first(), fv.jumps.first());
    let jump_explained =
        j.is_some_and(|j| j.tau_before.is_some()) && k.is_none_or(|k| k.tau_before.is_none());
    let show = |j: Option<&Jump>| {
        j.map_or("no jump".to_string(), |j| {
            format!(
                "{} -> {} s between {:.2} and {:.2} s",
                opt(j.tau_before, 2),
                opt(j.tau_after, 2),
                j.t_before,
                j.t_after
            )
        })
    };
    items.push(format!(
        "the jump: as printed {}, under the rule {} (thesis {:.2} -> {:.2} s near {:.1} s)",
        show(j),
        show(k),
        th.run2_jump.from,
        th.run2_jump.to,
        th.run2_jump.at
    ));
    items.push(format!(
        "the evader's C_L at the start: {:.3} as printed, {:.3} under the rule (thesis {:.2}; \
         open loop {:.3}, thesis {:.2})",
        f.evader_cl_start.abs(),
        fv.evader_cl_start.abs(),
        th.run2_evader_cl_pseudo,
        r2.open_loop_evader_cl_start.abs(),
        th.run2_evader_cl_open_loop
    ));
    let err = |c: Option<f64>| match (c, r2.thesis.value) {
        (Some(a), Some(b)) => (a - b).abs(),
        _ => f64::INFINITY,
    };
    let (ep, ev) = (err(f.capture_time), err(fv.capture_time));
    let closer = if ep < ev {
        "the printed law's is the closer"
    } else if ep > ev {
        "the rule's is the closer"
    } else {
        "neither is the closer"
    };
    items.push(format!(
        "the capture time (the thesis's Value): {} as printed, {} under the rule, against the \
         thesis's {} ({closer}; agreement would need {tol} s)",
        capture(f.capture_time),
        capture(fv.capture_time),
        capture(r2.thesis.value)
    ));
    let n = items.len();
    for (i, item) in items.iter().enumerate() {
        let _ = writeln!(out, "- {item}{}", if i + 1 == n { "." } else { ";" });
    }
    let cl_err = |c: f64| (c.abs() - th.run2_evader_cl_pseudo).abs();
    let cl_explained = cl_err(f.evader_cl_start) < cl_err(fv.evader_cl_start);
    let explains: Vec<&str> = [
        (start_explained, "the long time-to-go at the start"),
        (jump_explained, "its collapse in the first second"),
        (cl_explained, "the evader's C_L at the start"),
    ]
    .iter()
    .filter(|(yes, _)| *yes)
    .map(|(_, what)| *what)
    .collect();
    if !explains.is_empty() {
        let _ = write!(
            out,
            "\nWhat the printed law explains and the validity rule does not: {}.",
            and_list(&explains)
        );
    }
    let same: Vec<usize> = ch7
        .runs
        .iter()
        .filter(|r| r.identical_to_valid.first().copied().unwrap_or(false))
        .map(|r| r.run)
        .collect();
    let _ = write!(
        out,
        " In {} the pseudo law plays the same under both rules (every root it took was \
         valid), so those Values do not depend on the rule.",
        runs(&same)
    );
    out
}

/// The distance of each forward flight from the open-loop minimax path.
pub fn open_loop_distance(ch7: &Chapter7) -> Section {
    let mut s = Section::new("Distance of the forward trajectories from the open-loop ones");
    s.text(format!(
        "Largest distance, over the first {} s (or until capture), between each aircraft's \
         forward position and its position on the open-loop minimax path at the same time.",
        ch7.settings.duration
    ));
    let mut header = vec!["run".to_string()];
    let laws: Vec<&'static str> = ch7
        .runs
        .first()
        .map_or(Vec::new(), |r| r.forward.iter().map(|f| f.law).collect());
    for law in &laws {
        let short = law.strip_prefix("pseudo-").unwrap_or(law);
        header.push(format!("{short}: pursuer"));
        header.push(format!("{short}: evader"));
    }
    let mut t = Table::new(header);
    for run in &ch7.runs {
        let mut cells = vec![run.run.to_string()];
        for f in &run.forward {
            cells.extend(f.max_distance_from_open_loop.map(|d| format!("{d:.0} ft")));
        }
        t.row(cells);
    }
    s.text(t.render());
    s
}

fn capture_table(columns: &[String], rows: &[Vec<Option<f64>>]) -> String {
    let mut header = vec!["run".to_string()];
    header.extend(columns.iter().cloned());
    let mut t = Table::new(header);
    for (i, row) in rows.iter().enumerate() {
        let mut cells = vec![(i + 1).to_string()];
        cells.extend(row.iter().map(|c| capture(*c)));
        t.row(cells);
    }
    t.render()
}

/// The dt and C_Lmax tables (the pseudo law as printed).
pub fn sensitivity(ch7: &Chapter7) -> Section {
    let sens = &ch7.sensitivity;
    let p = &ch7.settings.params;
    let mut s = Section::new("Sensitivity of the pseudo-law capture times");
    s.text(format!(
        "Update interval dt (C_Lmax = {}):\n\n{}",
        p.pursuer.cl_max,
        capture_table(
            &sens
                .dt
                .iter()
                .map(|d| format!("dt = {d}"))
                .collect::<Vec<_>>(),
            &sens.dt_capture_times
        )
    ));
    s.text(format!(
        "C_Lmax of both aircraft (backward start states recomputed, dt = {}):\n\n{}",
        ch7.settings.forward_dt,
        capture_table(
            &sens
                .cl_max
                .iter()
                .map(|c| format!("C_Lmax = {c}"))
                .collect::<Vec<_>>(),
            &sens.cl_max_capture_times
        )
    ));
    s
}

/// The backward paths' stop reasons and invariants.
pub fn backward(ch7: &Chapter7) -> Section {
    let mut s = Section::new(format!(
        "Backward minimax paths (Appendix C), {} s",
        ch7.settings.duration
    ));
    let mut t = Table::new([
        "run",
        "model",
        "stop",
        "entered the capture sphere at",
        "max abs H",
        "H_P drift",
        "H_E drift",
    ]);
    for run in &ch7.runs {
        for b in &run.backward {
            t.row([
                run.run.to_string(),
                b.model.to_string(),
                b.stop.clone(),
                b.entered_capture_sphere
                    .map_or("-".into(), |t| format!("t - t_f = {t:.3} s")),
                format!("{:.1e}", b.hamiltonian_max_abs),
                format!("{:.1e}", b.pursuer_hamiltonian_drift),
                format!("{:.1e}", b.evader_hamiltonian_drift),
            ]);
        }
    }
    s.text(t.render());
    s
}

/// The five lines under the report's title: what reproduces, what does not, and why, from
/// the values. `run2_start_d` is D = F_P - F_E at the start of Run 2, where known.
pub fn summary(ch7: &Chapter7, run2_start_d: Option<f64>) -> String {
    let tol = ch7.settings.agreement_tol;
    let matched = ch7.matched();
    let mut out = String::new();
    let pairs: Vec<String> = ch7
        .runs
        .iter()
        .filter(|r| r.agrees())
        .map(|r| {
            format!(
                "Run {}: {} against {}",
                r.run,
                capture(r.pseudo().capture_time),
                capture(r.thesis.value)
            )
        })
        .collect();
    let _ = writeln!(
        out,
        "- **Reproduced**: the capture times of the pseudo law as printed (Eqs 6-96..6-98, \
         7-1..7-9) in {} lie within {tol} s of the thesis's ({}).",
        runs(&matched),
        and_list(&pairs)
    );
    let missed: Vec<String> = ch7
        .runs
        .iter()
        .filter(|r| !r.agrees())
        .map(|r| {
            format!(
                "Run {} (thesis: {}; ours: {})",
                r.run,
                thesis_capture(ch7, r)
                    .replace(" (", ", closest ")
                    .replace(')', ""),
                capture(r.pseudo().capture_time)
            )
        })
        .collect();
    let _ = writeln!(
        out,
        "- **Not reproduced**: {}; the two variations agree in {} of {} outcomes (within {tol} \
         s, or both no capture).",
        and_list(&missed),
        ch7.variations_agreeing(),
        2 * ch7.runs.len()
    );
    if let Some(r2) = ch7.runs.get(1) {
        let _ = writeln!(out, "- {}", run2_line(ch7, r2, run2_start_d));
    }
    let sens = &ch7.sensitivity;
    let spread = |k: usize| -> Option<(f64, f64)> {
        let v: Vec<f64> = sens
            .cl_max_capture_times
            .get(k)?
            .iter()
            .flatten()
            .copied()
            .collect();
        if v.is_empty() {
            return None;
        }
        Some((
            v.iter().copied().fold(f64::INFINITY, f64::min),
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ))
    };
    let cl_lo = sens.cl_max.first().copied().unwrap_or(f64::NAN);
    let cl_hi = sens.cl_max.last().copied().unwrap_or(f64::NAN);
    let spreads: Vec<String> = [1usize, 2]
        .iter()
        .filter_map(|&k| spread(k).map(|(a, b)| format!("Run {}'s from {a:.2} to {b:.2} s", k + 1)))
        .collect();
    let miss = ch7.thesis.run3_closest_approach - ch7.settings.params.capture_radius;
    let _ = writeln!(
        out,
        "- **Why, first**: C_Lmax and g are not printed: over C_Lmax {cl_lo}..{cl_hi} the \
         capture time moves ({}), and the thesis's Run 3 passes only {miss:.0} ft outside the \
         sphere, so small changes flip it between capture and escape.",
        and_list(&spreads)
    );
    let _ = writeln!(
        out,
        "- **Why, second**: the thesis's update interval and integrator are not stated and it \
         prints one decimal; our start states agree with an independent SciPy integration to \
         about {:.0e} relative (BENCHMARKS.md).",
        ch7.settings.scipy_start_agreement
    );
    out
}

/// Run 2 as printed against the thesis's account and the validity rule, in one line.
fn run2_line(ch7: &Chapter7, r2: &Run, start_d: Option<f64>) -> String {
    let th = &ch7.thesis;
    let (f, fv) = (r2.pseudo(), r2.pseudo_valid());
    let d = start_d.filter(|d| *d < 0.0).map_or(String::new(), |d| {
        format!("; D = F_P - F_E = {d:.2} ft/s^2 there, the evader the faster")
    });
    let jump = f.jumps.first().map_or("no jump".to_string(), |j| {
        format!(
            "jumping {} -> {} s at {:.2} s",
            opt(j.tau_before, 2),
            opt(j.tau_after, 2),
            j.t_after
        )
    });
    let follows = f.time_to_go_start.is_some()
        && fv.time_to_go_start.is_none()
        && f.jumps.first().is_some_and(|j| j.tau_before.is_some());
    let secs = |v: Option<f64>| v.map_or("none".to_string(), |x| format!("{x:.2} s"));
    format!(
        "**Run 2**: as printed the time-to-go at the start is {} (thesis {:.2} s{d}), {jump} \
         (thesis {:.2} -> {:.2} s near {:.1} s){}; under the validity rule that root is {}, \
         and the capture time is {} (as printed {}).",
        secs(f.time_to_go_start),
        th.run2_time_to_go_start,
        th.run2_jump.from,
        th.run2_jump.to,
        th.run2_jump.at,
        if follows {
            ", as the thesis tells it"
        } else {
            ""
        },
        if fv.time_to_go_start.is_none() {
            "skipped (no time-to-go: the law flies the line of sight)"
        } else {
            "kept"
        },
        capture(fv.capture_time),
        capture(f.capture_time)
    )
}
