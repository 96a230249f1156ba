//! The report's section on optimal play and the random starts, from
//! [`OptimalPlay`] and [`RandomStarts`].

use std::fmt::Write as _;

use dogfight_core::solve::shoot::Method;
use dogfight_core::study::optimal_play::{Listed, OptimalPlay, Solved, ThesisExtremal};
use dogfight_core::study::random_starts::{RandomStarts, Stats};

use super::markdown::{and_list, runs, Section, Table};

fn time(t: Option<f64>) -> String {
    t.map_or("no capture".into(), |t| format!("{t:.4}"))
}

fn stats(s: &Option<Stats>) -> String {
    s.map_or("-".into(), |s| {
        format!(
            "mean {:.3} s, median {:.3} s, min {:.3} s, max {:.3} s",
            s.mean, s.median, s.min, s.max
        )
    })
}

fn conj(c: Option<dogfight_core::solve::shoot::jacobi::Conjugate>) -> String {
    c.map_or("-".into(), |c| format!("{}, {}", c.pursuer, c.evader))
}

fn listing(l: &Listed) -> String {
    let e = &l.extremal;
    let folds = e.folds.map_or("-".into(), |f| f.to_string());
    let mut s = format!(
        "T = {:.6} s ({} fold{}, conjugate points {}",
        e.duration,
        folds,
        if e.folds == Some(1) { "" } else { "s" },
        conj(e.conjugate_points)
    );
    if let Some(t) = l.first_fold_before_capture {
        let _ = write!(s, "; the field folds {t:.2} s before capture");
    }
    if l.thesis {
        s.push_str("; the thesis extremal");
    }
    s.push(')');
    s
}

fn method_words(m: Method) -> &'static str {
    match m {
        Method::Branch => "by branch switching at the fold",
        Method::Homotopy => "by the Newton homotopy",
        Method::Continuation => "by continuation",
        Method::Newton => "by Newton's method from a vectogram guess",
        Method::Warm | Method::Chord => "from a warm start",
    }
}

/// The Runs 1-4 part.
pub fn section(play: &OptimalPlay, random: &RandomStarts) -> Section {
    let mut s = Section::new("Optimal play: the boundary-value problem");
    s.text(format!(
        "The open-loop minimax trajectory through a given start: S1..S7 and T found by \
         Newton's method with exact sensitivities (variational equations), from guesses by the \
         pseudo-optimal flight and the vectogram quartic, with continuation; each solution is \
         verified (forward replay of its open-loop controls captures at T, H = 0 and H_P, H_E \
         constant). The `optimal` feedback law re-solves at every update, warm-started from \
         the previous extremal, and applies its initial controls. Saddle point among several \
         extremals: {}",
        play.saddle_rule
    ));
    let mut t = Table::new([
        "run",
        &format!("S1..S7 solved from the {} s start", play.thesis_duration),
        "T, s",
        "folds",
        "conjugate points P, E",
        "extremals found",
        "thesis extremal",
        "optimal vs optimal",
        "pseudo P vs optimal E",
        "optimal P vs pseudo E",
        "pursuer loses",
        "evader loses",
    ]);
    for r in &play.runs {
        let (s_txt, t_txt, folds, c) = match &r.solve {
            Solved::Found(e) => (
                e.terminal
                    .iter()
                    .map(|v| format!("{v:.6}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                format!("{:.6}", e.duration),
                e.folds.map_or("-".into(), |f| f.to_string()),
                conj(e.conjugate_points),
            ),
            Solved::Failed { message, .. } => (
                format!("no solution: {message}"),
                "-".into(),
                "-".into(),
                "-".into(),
            ),
        };
        let thesis = match r.thesis_extremal {
            ThesisExtremal::Answer => "the answer",
            ThesisExtremal::Listed => "found, not the answer",
            ThesisExtremal::NotFound => "not found",
        };
        let loss = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:+.4} s"));
        t.row([
            r.run.to_string(),
            s_txt,
            t_txt,
            folds,
            c,
            r.extremals.len().to_string(),
            thesis.to_string(),
            time(r.times[0]),
            time(r.times[1]),
            time(r.times[2]),
            loss(r.pursuer_loss()),
            loss(r.evader_loss()),
        ]);
    }
    s.text(t.render());
    s.text(format!(
        "Updates every {} s. \"Pursuer loses\" is the capture time with the pursuer on the \
         Ch. VII pseudo-optimal law against the optimal evader minus the optimal-vs-optimal \
         time; \"evader loses\" is the optimal-vs-optimal time minus the time with the evader \
         on the pseudo law. \"Conjugate points P, E\": each player's, as a reply to the \
         other's open-loop play (the Jacobi condition of each player's problem). Updates at \
         which an optimal player found no solution and fell back to the pseudo law: {} in \
         optimal vs optimal, {} in pseudo vs optimal (an evader that escapes has no capturing \
         extremal), {} in optimal vs pseudo.",
        play.dt, play.fallbacks[0], play.fallbacks[1], play.fallbacks[2]
    ));
    let mut list = format!(
        "Every extremal the full search finds through the {} s starts (folds of the field of \
         extremals, conjugate points of the pursuer and the evader):\n\n",
        play.thesis_duration
    );
    for r in &play.runs {
        let items: Vec<String> = r.extremals.iter().map(listing).collect();
        let _ = writeln!(list, "- Run {}: {}", r.run, items.join("; "));
    }
    s.text(list);
    s.text(reading(play));
    s.subsections.push(random_section(random));
    s
}

/// The computed reading of the table.
fn reading(play: &OptimalPlay) -> String {
    let answered: Vec<usize> = play
        .runs
        .iter()
        .filter(|r| r.thesis_extremal == ThesisExtremal::Answer)
        .map(|r| r.run)
        .collect();
    let mut out = String::new();
    if !answered.is_empty() {
        let _ = write!(
            out,
            "{}: the cold solve recovers the thesis's S1..S7 and T = {} s.",
            runs(&answered),
            play.thesis_duration
        );
    }
    for r in play
        .runs
        .iter()
        .filter(|r| r.thesis_extremal == ThesisExtremal::Listed)
    {
        let (Some(th), Some(ans)) = (r.thesis(), r.solve.extremal()) else {
            continue;
        };
        let fold = th.first_fold_before_capture.map_or(String::new(), |t| {
            format!(
                " (the determinant of the shooting Jacobian changes sign {t:.2} s before \
                     capture)"
            )
        });
        let _ = write!(
            out,
            " Run {}'s thesis extremal has passed a fold of the field{fold}: it is an exact \
             solution, and the full search finds it {} from the fold-free extremal through \
             the same start (T = {:.3} s), which the cold solve returns as the saddle point by \
             the rule above.",
            r.run,
            method_words(th.extremal.method),
            ans.duration
        );
        if let (Some(loss), Some(t)) = (r.pursuer_loss(), th.first_fold_before_capture) {
            if loss < 0.0 {
                let _ = write!(
                    out,
                    " The two meet at a fold {:.2} s of flight from this start, so small \
                     deviations move the state to where neither exists: the negative loss \
                     there ({loss:+.2} s, the pseudo-law pursuer capturing the optimal evader \
                     sooner than the optimal pursuer does) shows that the fold-free extremal \
                     is at best a local saddle point.",
                    th.extremal.duration - t
                );
            }
        }
    }
    if let Some((lo, hi, which)) = play.evader_conjugate_range() {
        let (lo, hi) = (format!("{lo:.1}"), format!("{hi:.1}"));
        let span = if lo == hi { lo } else { format!("{lo}-{hi}") };
        let _ = write!(
            out,
            " The evader's conjugate point {span} s before capture on {} means that \
             against a pursuer who keeps to its open-loop controls the evader could delay \
             capture (confirmed in the solver's tests by perturbing its bank angle); in \
             feedback play the pursuer answers, and the extremal stays the candidate saddle \
             point.",
            runs(&which)
        );
    }
    out.trim_start().to_string()
}

/// "S1 in [700, 1300] ft/s, S2, S3, S6 in [-0.3, 0.3] rad, ...": the ranges, grouped.
pub fn ranges_text(lo: &[f64; 7], hi: &[f64; 7]) -> String {
    let mut groups: Vec<(Vec<usize>, f64, f64)> = Vec::new();
    for k in 0..7 {
        match groups.iter_mut().find(|g| {
            g.1 == lo[k] && g.2 == hi[k] && (k == 0 || k == 4) == (g.0[0] == 0 || g.0[0] == 4)
        }) {
            Some(g) => g.0.push(k),
            None => groups.push((vec![k], lo[k], hi[k])),
        }
    }
    let parts: Vec<String> = groups
        .iter()
        .map(|(ks, a, b)| {
            let names: Vec<String> = ks.iter().map(|k| format!("S{}", k + 1)).collect();
            let unit = if ks[0] == 0 || ks[0] == 4 {
                "ft/s"
            } else {
                "rad"
            };
            format!("{} in [{a}, {b}] {unit}", names.join(", "))
        })
        .collect();
    and_list(&parts)
}

fn random_section(r: &RandomStarts) -> Section {
    let share = RandomStarts::share;
    let n = r.starts;
    let d = &r.design;
    let mut s = Section::new("Randomised starts");
    s.text(format!(
        "{n} starts (seed {}; {} draws rejected because their backward path entered the \
         capture sphere or left the domain limits, or they closed at capture slower than {} \
         ft/s), each drawn by backward integration from random terminal parameters: {}; \
         closing speed at capture at least {} ft/s, T in [{}, {}] s, all uniform, each start \
         from its own random stream.",
        r.seed,
        r.rejected,
        d.min_closing,
        ranges_text(&d.ranges.lo, &d.ranges.hi),
        d.min_closing,
        d.duration.0,
        d.duration.1
    ));
    let mut items = String::new();
    let _ = writeln!(
        items,
        "- solved to residual <= {:e} with the drawn T (within {:e} s): **{} of {n} ({:.1} \
         %)**;",
        r.residual_tol,
        r.same_tol,
        r.right,
        share(r.right, n)
    );
    let _ = writeln!(
        items,
        "- the drawn extremal (S1..S7 and T within {:e}) is the cold solve's answer or among \
         the extremals of the full search: **{} of {n} ({:.1} %)**;",
        r.same_tol,
        r.listed,
        share(r.listed, n)
    );
    let folded = n - r.fold_free;
    let shortest = if r.shortest_folded.is_finite() {
        format!(" (the shortest of them {:.2} s long)", r.shortest_folded)
    } else {
        String::new()
    };
    let _ = writeln!(
        items,
        "- of the {} drawn extremals without a fold (the determinant of the shooting Jacobian \
         keeps its sign along the path), the cold solve's answer: {} ({:.1} %); the other \
         {folded} have passed a fold{shortest}, are not taken as saddle points, and from their \
         starts the cold solve returns another extremal or none; the full search finds the \
         drawn one for {} of them;",
        r.fold_free,
        r.right_fold_free,
        share(r.right_fold_free, r.fold_free),
        r.listed_past_a_fold
    );
    let _ = writeln!(
        items,
        "- drawn extremal not found, by what was found instead:"
    );
    if r.not_listed.is_empty() {
        let _ = writeln!(items, "  - none");
    }
    for (k, c) in &r.not_listed {
        let _ = writeln!(items, "  - {k}: {c}");
    }
    let _ = writeln!(
        items,
        "- not solved with the drawn T, by reason (drawn extremal fold-free / past a fold):"
    );
    if r.failures.is_empty() {
        let _ = writeln!(items, "  - none");
    }
    for (k, [a, b]) in &r.failures {
        let _ = writeln!(items, "  - {k}: {a} / {b}");
    }
    s.text(items);
    let p = &r.plays;
    s.text(format!(
        "The first {} of these starts solved fold-free, played with updates every {} s:\n\n\
         - optimal vs optimal: captured in {} of them, |capture time - T| {};\n\
         - what the pursuer loses on the pseudo law against the optimal evader: {} ({} escapes \
         or timeouts; a negative loss would contradict the saddle point, {} of them);\n\
         - what the evader loses on the pseudo law against the optimal pursuer: {} ({} \
         negative).\n\nUpdates at which an optimal player found no solution and fell back to \
         the pseudo law: {} in optimal vs optimal, {} in pseudo vs optimal, {} in optimal vs \
         pseudo.",
        p.played,
        p.dt,
        p.captured_optimal,
        stats(&p.optimal_error),
        stats(&p.pursuer_loss),
        p.pursuer_no_capture,
        p.pursuer_negative,
        stats(&p.evader_loss),
        p.evader_negative,
        p.fallbacks[0],
        p.fallbacks[1],
        p.fallbacks[2],
    ));
    s
}

/// The summary's optimal-play items.
pub fn summary(play: &OptimalPlay, random: &RandomStarts) -> String {
    let mut out = String::new();
    let answered: Vec<usize> = play
        .runs
        .iter()
        .filter(|r| r.thesis_extremal == ThesisExtremal::Answer)
        .map(|r| r.run)
        .collect();
    let others: Vec<String> = play
        .runs
        .iter()
        .filter(|r| r.thesis_extremal != ThesisExtremal::Answer)
        .map(|r| match (r.thesis_extremal, r.solve.extremal()) {
            (ThesisExtremal::Listed, Some(e)) => format!(
                "for Run {} it returns a fold-free extremal (T = {:.3} s), and the thesis's lies \
                 past a fold of the field",
                r.run, e.duration
            ),
            (_, _) => format!("for Run {} the thesis's extremal is not found", r.run),
        })
        .collect();
    let _ = write!(
        out,
        "- **Optimal play**: the boundary-value solver recovers the thesis's extremal (S1..S7, \
         T = {t} s) from the {t} s starts of {}",
        runs(&answered),
        t = play.thesis_duration
    );
    if !others.is_empty() {
        let _ = write!(out, "; {}", and_list(&others));
    }
    let _ = writeln!(
        out,
        ". Of {} random starts the drawn extremal is found again for {} ({:.1} %).",
        random.starts,
        random.listed,
        RandomStarts::share(random.listed, random.starts)
    );
    out
}

/// The measured times, for the provenance block.
pub fn provenance(random: &RandomStarts) -> String {
    let t = &random.solve_times;
    format!(
        "- cold-solve time per random start (verification and fold count included): median \
         {:.1} ms, 90th percentile {:.1} ms, max {:.1} ms",
        1e3 * t.median,
        1e3 * t.p90,
        1e3 * t.max
    )
}
