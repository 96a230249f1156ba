//! The game of kind rendered: pictures ([`charts`]), the files of `capture-region`
//! ([`files`]), its summary lines and the report's section, all from the values of
//! [`dogfight_core::study::capture_region`].

pub mod charts;
pub mod files;

use std::fmt::Write as _;

use dogfight_core::kind::verify::Verification;
use dogfight_core::kind::Class;
use dogfight_core::study::capture_region::{
    CaptureRegion, CaseForces, LevelSetAgreement, OverlayRun,
};

pub use charts::{overlay_charts, region_charts};
pub use files::{
    classification_csv, level_set_csv, overlay_files, region_files, study_files, summary_json,
    surfaces_csv, verify_csv,
};

use super::markdown::{Picture, Section, Table};
use crate::plot::region::{render_chart_svg, Chart};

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

/// What `capture-region` prints: the forces, D and R, the count of each class present, the
/// verification and (when run) the level set's agreement, one line each.
pub fn console_summary(
    region: &dogfight_core::study::capture_region::Region,
    level: Option<&LevelSetAgreement>,
) -> String {
    let f = region.forces;
    let mut s = format!(
        "F_P = {}, F_E = {}, D = {} ft/s^2, R = {} ft\n",
        f[0], f[1], region.d, region.radius
    );
    for (c, n) in region.counts.all() {
        if n > 0 {
            let _ = writeln!(s, "  {:<9} {n}", c.name());
        }
    }
    let _ = writeln!(
        s,
        "verification: {}",
        verify_text(&region.verification, region.d)
    );
    if let Some(a) = level {
        let _ = writeln!(s, "{}", agreement_text(a));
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
