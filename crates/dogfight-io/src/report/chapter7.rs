//! Chapter VII's sections of the report, from [`Chapter7`].

use std::fmt::Write as _;

use dogfight_core::study::chapter7::{Chapter7, Forward, Jump, Run};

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
        "agreement with the thesis".to_string(),
        format!(
            "capture times within {} s, or both no capture",
            s.agreement_tol
        ),
    ]);
    sec.text(g.render());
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
    sec
}

/// The pseudo-law capture times beside the thesis's.
pub fn capture_times(ch7: &Chapter7) -> Section {
    let mut s = Section::new("Capture times with the pseudo-optimal law (Ch. VII)");
    s.text(format!(
        "Both aircraft fly the Ch. VII pseudo-optimal feedback law from the standard model's \
         start {} s before capture. These are capture times under a feedback law, not the \
         game's Value (the Value is the optimal-vs-optimal time; see Optimal play).",
        ch7.settings.duration
    ));
    let mut t = Table::new([
        "run",
        "thesis",
        "ours",
        "closest approach (ours)",
        &format!("within {} s", ch7.settings.agreement_tol),
    ]);
    for run in &ch7.runs {
        let f = run.pseudo();
        t.row([
            run.run.to_string(),
            thesis_capture(ch7, run),
            format!("{} ({})", capture(f.capture_time), f.outcome),
            format!("{:.1} ft at {:.2} s", f.min_range, f.min_range_time),
            if run.agrees() { "yes" } else { "no" }.to_string(),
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
            format!(
                "{} -> {} between {:.2} and {:.2} s",
                opt(j.tau_before, 2),
                opt(j.tau_after, 2),
                j.t_before,
                j.t_after
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// Runs 2 and 3 against the thesis's account.
pub fn details(ch7: &Chapter7) -> Section {
    let th = &ch7.thesis;
    let mut s = Section::new("Run 2 and Run 3 in detail");
    let mut t = Table::new(["quantity", "thesis", "ours"]);
    if let Some(r2) = ch7.runs.get(1) {
        let f2 = r2.pseudo();
        let roots: Vec<String> = f2.roots_start.iter().map(|x| format!("{x:.2}")).collect();
        t.row([
            "Run 2 time-to-go at the start".to_string(),
            format!("{:.2} s", th.run2_time_to_go_start),
            format!(
                "{} (real roots {})",
                opt(f2.time_to_go_start, 2),
                roots.join(", ")
            ),
        ]);
        t.row([
            "Run 2 jump of the time-to-go".to_string(),
            format!(
                "{:.2} -> {:.2} s near {:.1} s",
                th.run2_jump.from, th.run2_jump.to, th.run2_jump.at
            ),
            jump_text(&f2.jumps),
        ]);
        t.row([
            "Run 2 evader C_L at the start, pseudo".to_string(),
            format!("{:.2}", th.run2_evader_cl_pseudo),
            format!("{:.3}", f2.evader_cl_start.abs()),
        ]);
        t.row([
            "Run 2 evader C_L at the start, open-loop".to_string(),
            format!("{:.2}", th.run2_evader_cl_open_loop),
            format!("{:.3}", r2.open_loop_evader_cl_start.abs()),
        ]);
    }
    if let Some(r3) = ch7.runs.get(2) {
        let f3 = r3.pseudo();
        t.row([
            "Run 3 jump of the time-to-go".to_string(),
            format!(
                "{:.2} -> {:.2} s after {:.1} s",
                th.run3_jump.from, th.run3_jump.to, th.run3_jump.at
            ),
            jump_text(&f3.jumps),
        ]);
        t.row([
            "Run 3 closest approach".to_string(),
            format!(
                "{:.0} ft at {:.1} s, no capture",
                th.run3_closest_approach, th.run3_closest_time
            ),
            format!(
                "{:.1} ft at {:.2} s, {}",
                f3.min_range, f3.min_range_time, f3.outcome
            ),
        ]);
    }
    s.text(t.render());
    s
}

/// The two variations.
pub fn variations(ch7: &Chapter7) -> Section {
    let mut s = Section::new("The two variations (Ch. VII)");
    let mut t = Table::new([
        "run",
        "bang lift, thesis",
        "ours",
        "energy F, thesis",
        "ours",
    ]);
    for run in &ch7.runs {
        t.row([
            run.run.to_string(),
            capture(run.thesis.bang),
            capture(run.bang().capture_time),
            capture(run.thesis.energy),
            capture(run.energy().capture_time),
        ]);
    }
    s.text(t.render());
    s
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

/// The dt and C_Lmax tables and the pseudo law without its validity condition.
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
    let mut t = Table::new([
        "run",
        "thesis",
        "ours, with the condition",
        "ours, without",
        "time-to-go at start, without",
    ]);
    for run in &ch7.runs {
        let nv = &run.forward_pseudo_without_validity_condition;
        t.row([
            run.run.to_string(),
            capture(run.thesis.value),
            capture(run.pseudo().capture_time),
            capture(nv.capture_time),
            opt(nv.time_to_go_start, 2),
        ]);
    }
    s.text(format!(
        "The pseudo law without the validity condition R + D tau^2/2 > 0 (smallest positive \
         root taken whatever its sign of R + D tau^2/2):\n\n{}",
        t.render()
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

/// The summary's Chapter VII items: what reproduces, what does not, and why.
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
        "- **Reproduced**: the pseudo-law capture times of {} lie within {tol} s of the \
         thesis's ({}).",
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
        "- **Not reproduced**: {}. The variations agree in {} of {} outcomes (within {tol} s, \
         or both no capture).",
        and_list(&missed),
        ch7.variations_agreeing(),
        2 * ch7.runs.len()
    );
    let _ = writeln!(out, "- **Likely reasons**:");
    if let Some(r2) = ch7.runs.get(1) {
        let _ = writeln!(out, "  - {}", run2_reason(ch7, r2, run2_start_d));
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
        "  - C_Lmax and g are not printed: over C_Lmax {cl_lo}..{cl_hi} the capture time moves \
         ({}), and in the thesis Run 3's closest approach is only {miss:.0} ft outside the \
         sphere, so small changes flip it between capture and escape.",
        and_list(&spreads)
    );
    let _ = writeln!(
        out,
        "  - The thesis's update interval and integrator are not stated (the dt table); it \
         prints its numbers to one decimal."
    );
    let _ = writeln!(
        out,
        "  - The start states come from our backward integration, which agrees with an \
         independent SciPy integration to about {:.0e} relative (BENCHMARKS.md); the thesis's \
         own backward paths were integrated with 1971 tolerances.",
        ch7.settings.scipy_start_agreement
    );
    out
}

/// "capture at 5.26 s" or "no capture".
fn outcome(f: &Forward) -> String {
    f.capture_time
        .map_or("no capture".into(), |t| format!("capture at {t:.2} s"))
}

fn run2_reason(ch7: &Chapter7, r2: &Run, start_d: Option<f64>) -> String {
    let f2: &Forward = r2.pseudo();
    let nv = &r2.forward_pseudo_without_validity_condition;
    let positive: Vec<String> = f2
        .roots_start
        .iter()
        .filter(|x| **x > 0.0)
        .map(|x| format!("{x:.2} s"))
        .collect();
    let thesis = ch7.thesis.run2_time_to_go_start;
    match f2.time_to_go_start {
        None if !positive.is_empty() => format!(
            "Run 2: at the start the validity condition R + D tau^2/2 > 0 rejects the positive \
             root {}{}, so the law falls back to the line of sight; without the condition the \
             time-to-go at the start is {} s against the thesis's {thesis:.2} s, and the \
             engagement ends in {} instead of {}. The thesis does not state the condition; that it reports a \
             {thesis:.2} s time-to-go suggests its program took the smallest positive root as \
             it came.",
            and_list(&positive),
            start_d.filter(|d| *d < 0.0).map_or(String::new(), |d| format!(
                " (D = F_P - F_E = {d:.2} ft/s^2 there: the evader is the faster)"
            )),
            opt(nv.time_to_go_start, 2),
            outcome(nv),
            outcome(f2),
        ),
        t => format!(
            "Run 2: the pseudo law's time-to-go at the start is {} against the thesis's \
             {thesis:.2} s.",
            opt(t, 2)
        ),
    }
}
