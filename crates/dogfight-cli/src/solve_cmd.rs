//! `dogfight solve`: the open-loop minimax trajectory of the standard model from a given
//! initial state of both aircraft (issue 5; `dogfight_core::solve::shoot`).

use std::path::PathBuf;

use anyhow::Result;
use dogfight_core::model::{Lift, Model, ModelKind, Standard};
use dogfight_core::solve::shoot::{
    saddle_index, Extremal, ShootOptions, Shooter, SolveError, SADDLE_RULE,
};
use dogfight_core::Player;
use dogfight_io::initial::read_initial;
use serde_json::{json, Value};

use crate::usage;

#[derive(clap::Args)]
pub struct SolveArgs {
    /// The JSON of `dogfight backward --json` (its "start" is used), or a scenario TOML with
    /// [initial.pursuer] and [initial.evader].
    #[arg(long)]
    initial: PathBuf,
    /// C_Lmax of both aircraft (default 0.75).
    #[arg(long, allow_hyphen_values = true)]
    clmax: Option<f64>,
    /// Run every stage of the search and list every extremal found (with the saddle point
    /// chosen among them), instead of stopping at the first fold-free one.
    #[arg(long)]
    all: bool,
    /// Optional wall-clock guard on the solve, s (off by default; the solve is bounded by
    /// iterations and evaluations). When it fires the answer is "deadline".
    #[arg(long, allow_hyphen_values = true)]
    deadline: Option<f64>,
    /// Bound on the Newton iterations (default 120).
    #[arg(long)]
    max_iterations: Option<usize>,
    /// Print one JSON object to stdout.
    #[arg(long)]
    json: bool,
}

/// Exit 1 (after printing the answer) when no solution was found.
#[derive(Debug)]
struct NoSolution(String);

impl std::fmt::Display for NoSolution {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for NoSolution {}

fn lift_json(u: &Lift) -> Value {
    json!({"cl": u.cl, "mu": u.mu})
}

/// One extremal as JSON.
pub fn extremal_json(e: &Extremal) -> Value {
    json!({
        "terminal": e.terminal.to_array(),
        "duration": e.duration,
        "residual": e.residual,
        "iterations": e.iterations,
        "method": e.method,
        "folds": e.folds,
        "conjugate_points": e.conjugate,
        "open_loop_saddle": e.conjugate.map(|c| c.none()),
        "verification": e.verification,
        "controls": {
            "pursuer": lift_json(&e.controls[0]),
            "evader": lift_json(&e.controls[1]),
        },
    })
}

pub fn run(a: SolveArgs) -> Result<()> {
    let init = read_initial(&a.initial).map_err(usage)?;
    if let Some(m) = init.model {
        if m != ModelKind::Standard {
            return Err(usage(format!(
                "model: solve is for the standard model, the file names {m}"
            )));
        }
    }
    let mut scenario = init.scenario.clone();
    if let Some(c) = a.clmax {
        for s in [&mut scenario.pursuer, &mut scenario.evader] {
            s.get_or_insert_with(Default::default).cl_max = Some(c);
        }
    }
    let params = scenario.game_params();
    params.validate().map_err(usage)?;
    let mut opts = ShootOptions {
        limits: scenario.backward_options().limits,
        ..ShootOptions::default()
    };
    if let Some(t) = a.deadline {
        if !(t.is_finite() && t > 0.0) {
            return Err(usage(format!("deadline: must be positive, got {t}")));
        }
        opts.deadline = Some(std::time::Duration::from_secs_f64(t.min(3600.0)));
    }
    if let Some(n) = a.max_iterations {
        if n == 0 {
            return Err(usage("max_iterations: must be at least 1"));
        }
        opts.budget.max_iterations = n;
    }
    let model = Standard::new(&params);
    let mut states = [[0.0; 6]; 2];
    for who in Player::BOTH {
        let i = who.index();
        states[i] = model
            .state(who, &init.flights[i], who.name())
            .map_err(usage)?;
    }
    let shooter = Shooter::new(model, params.capture_radius, opts).map_err(usage)?;
    let t0 = std::time::Instant::now();
    let result = if a.all {
        shooter.solve_all(&states)
    } else {
        shooter.solve(&states).map(|e| vec![e])
    };
    let seconds = t0.elapsed().as_secs_f64();
    match result {
        Ok(found) => {
            let saddle = saddle_index(&found);
            let k = saddle.unwrap_or(0);
            let e = &found[k];
            if a.json {
                let mut v = extremal_json(e);
                v["converged"] = json!(true);
                v["seconds"] = json!(seconds);
                // null: every extremal found has passed a fold (none is a saddle point by
                // the rule); the first is printed.
                v["saddle"] = json!(saddle);
                v["saddle_rule"] = json!(SADDLE_RULE);
                v["extremals"] = Value::Array(found.iter().map(extremal_json).collect());
                println!("{}", serde_json::to_string_pretty(&v)?);
            } else {
                let s = e.terminal.to_array();
                println!(
                    "converged: S = {:.9}, {:.9}, {:.9}, {:.9}, {:.9}, {:.9}, {:.9}; T = {:.9} s; \
                     residual {:.2e}; {} iterations ({:?}); folds {}; {:.3} s",
                    s[0],
                    s[1],
                    s[2],
                    s[3],
                    s[4],
                    s[5],
                    s[6],
                    e.duration,
                    e.residual,
                    e.iterations,
                    e.method,
                    e.folds.map_or("-".into(), |f| f.to_string()),
                    seconds
                );
                if saddle.is_none() {
                    println!(
                        "warning: this extremal has passed a fold of the field of extremals and \
                         is not a saddle point by the Jacobi condition; no fold-free extremal \
                         was found"
                    );
                }
                if found.len() > 1 {
                    println!(
                        "{} extremals through this start (saddle point: #{k}):",
                        found.len()
                    );
                    for (i, x) in found.iter().enumerate() {
                        println!(
                            "  #{i}: T = {:.9} s, folds {}, conjugate points (pursuer, evader) \
                             {}, S = {:?} ({:?})",
                            x.duration,
                            x.folds.map_or("-".into(), |f| f.to_string()),
                            x.conjugate
                                .map_or("-".into(), |c| format!("({}, {})", c.pursuer, c.evader)),
                            x.terminal.to_array(),
                            x.method
                        );
                    }
                    println!("  rule: {SADDLE_RULE}");
                }
            }
            Ok(())
        }
        Err(SolveError::Invalid(e)) => Err(usage(e)),
        Err(err) => {
            if a.json {
                let v = json!({
                    "converged": false,
                    "reason": err.reason(),
                    "message": err.to_string(),
                    "seconds": seconds,
                });
                println!("{}", serde_json::to_string_pretty(&v)?);
            } else {
                println!("no solution ({}): {err}", err.reason());
            }
            Err(NoSolution(format!("no solution: {err}")).into())
        }
    }
}

/// Number of randomised starts of the report's statistics.
pub const RANDOM_STARTS: usize = 300;
/// How many of them are also played optimal-vs-optimal, pseudo-vs-optimal and
/// optimal-vs-pseudo.
pub const RANDOM_PLAYS: usize = 40;
/// Seed of the randomised starts.
pub const RANDOM_SEED: u64 = 1971;
/// Update interval of the random-start engagements, s (Runs 1-4 use 0.01 s).
pub const RANDOM_DT: f64 = 0.05;

/// Runs `f` over `items` on up to two threads; results in input order (deterministic
/// numerics: every item is independent).
fn par_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let workers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, 2);
    let mut out: Vec<Option<R>> = (0..items.len()).map(|_| None).collect();
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..workers)
            .map(|w| {
                let f = &f;
                s.spawn(move || {
                    items
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| i % workers == w)
                        .map(|(i, x)| (i, f(x)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for h in handles {
            for (i, r) in h.join().expect("worker") {
                out[i] = Some(r);
            }
        }
    });
    out.into_iter().map(|r| r.expect("every item")).collect()
}

fn fmt_t(t: Option<f64>) -> String {
    t.map_or("no capture".into(), |t| format!("{t:.4}"))
}

fn stats(v: &[f64]) -> String {
    if v.is_empty() {
        return "-".into();
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let mean = s.iter().sum::<f64>() / s.len() as f64;
    format!(
        "mean {mean:.3} s, median {:.3} s, min {:.3} s, max {:.3} s",
        s[s.len() / 2],
        s[0],
        s[s.len() - 1]
    )
}

/// The reproduction report's section on optimal play (issue 5): Runs 1-4 solved from their
/// 10 s starts and played optimal-vs-optimal, pseudo-vs-optimal and optimal-vs-pseudo, and
/// the statistics over randomised starts. Writes `optimal.json` into `dir`.
pub fn report_section(dir: &std::path::Path) -> Result<String> {
    use dogfight_core::game::THESIS_RUNS;
    use dogfight_core::solve::backward::{self, BackwardOptions, BackwardProblem, Record};
    use dogfight_core::solve::shoot::study::{self, Law, StartRange};
    use dogfight_core::{GameParams, TerminalParams};
    use std::fmt::Write as _;

    let clock = std::time::Instant::now();
    let params = GameParams::default();
    let r = params.capture_radius;
    let model = Standard::new(&params);
    let shooter = Shooter::new(model.clone(), r, ShootOptions::default())?;
    let mut rep = String::new();
    writeln!(
        rep,
        "\n## Optimal play: the boundary-value solver (issue 5)\n"
    )?;
    writeln!(
        rep,
        "`dogfight solve` finds the open-loop minimax trajectory from a given start: S1..S7 \
         and T by Newton's method with exact sensitivities (variational equations), from \
         guesses by the pseudo-optimal flight and the vectogram quartic, with continuation; \
         each solution is verified (forward replay of its open-loop controls captures at T, H = \
         0 and H_P, H_E constant). The `optimal` strategy re-solves at every update, warm-started \
         from the previous extremal, and applies its initial controls. Saddle point among \
         several extremals: {SADDLE_RULE}\n"
    )?;
    // Runs 1-4.
    writeln!(
        rep,
        "| run | S1..S7 solved from the 10 s start | T, s | folds | conjugate points P, E | extremals (--all) | thesis extremal | optimal vs optimal | pseudo P vs optimal E | optimal P vs pseudo E | pursuer loses | evader loses |"
    )?;
    writeln!(rep, "|---|---|---|---|---|---|---|---|---|---|---|---|")?;
    let bopts = BackwardOptions {
        record: Record::Ends,
        ..BackwardOptions::default()
    };
    let starts: Vec<[[f64; 6]; 2]> = THESIS_RUNS
        .iter()
        .map(|s| {
            let ts = TerminalParams::new(*s).terminal_state(r);
            let bp = BackwardProblem::new(model.clone(), ts, r, 10.0, bopts)?;
            let sol = backward::solve(&bp);
            Ok([sol.start.y[0], sol.start.y[2]])
        })
        .collect::<Result<_>>()?;
    let run_rows = par_map(&starts, |st| {
        let e = shooter.solve(st);
        let all = shooter.solve_all(st).unwrap_or_default();
        let horizon = e.as_ref().map_or(20.0, |e| e.duration + 5.0);
        let plays = [
            [Law::Optimal, Law::Optimal],
            [Law::Pseudo, Law::Optimal],
            [Law::Optimal, Law::Pseudo],
        ]
        .map(|laws| study::play(&model, r, st, laws, 0.01, horizon));
        (
            e,
            plays.map(|p| p.capture_time),
            plays.map(|p| p.fallbacks),
            all,
        )
    });
    let mut runs_json = Vec::new();
    let run_fallbacks: [usize; 3] = core::array::from_fn(|k| run_rows.iter().map(|r| r.2[k]).sum());
    let mut listings = String::new();
    for (i, (e, plays, _, all)) in run_rows.iter().enumerate() {
        // Is the thesis extremal (S of the run, T = 10 s) the answer, or listed by --all?
        let is_thesis = |x: &Extremal| {
            let s = x.terminal.to_array();
            (0..7).all(|k| (s[k] - THESIS_RUNS[i][k]).abs() <= 1e-6)
                && (x.duration - 10.0).abs() <= 1e-6
        };
        let thesis = if e.as_ref().is_ok_and(is_thesis) {
            "the answer"
        } else if all.iter().any(is_thesis) {
            "listed by --all"
        } else {
            "not found"
        };
        let conj = e
            .as_ref()
            .ok()
            .and_then(|e| e.conjugate)
            .map_or("-".into(), |c| format!("{}, {}", c.pursuer, c.evader));
        write!(listings, "- Run {}: ", i + 1)?;
        for (k, x) in all.iter().enumerate() {
            write!(
                listings,
                "{}T = {:.6} s ({} fold{}, conjugate points {}{})",
                if k > 0 { "; " } else { "" },
                x.duration,
                x.folds.map_or("-".into(), |f| f.to_string()),
                if x.folds == Some(1) { "" } else { "s" },
                x.conjugate
                    .map_or("-".into(), |c| format!("{}, {}", c.pursuer, c.evader)),
                if is_thesis(x) {
                    ", the thesis extremal"
                } else {
                    ""
                },
            )?;
        }
        writeln!(listings)?;
        let loss_p = plays[1].zip(plays[0]).map(|(a, b)| a - b);
        let loss_e = plays[0].zip(plays[2]).map(|(a, b)| a - b);
        let (s_txt, t_txt, folds) = match e {
            Ok(e) => (
                e.terminal
                    .to_array()
                    .iter()
                    .map(|v| format!("{v:.6}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                format!("{:.6}", e.duration),
                e.folds.map_or("-".into(), |f| f.to_string()),
            ),
            Err(err) => (format!("no solution: {err}"), "-".into(), "-".into()),
        };
        writeln!(
            rep,
            "| {} | {s_txt} | {t_txt} | {folds} | {conj} | {} | {thesis} | {} | {} | {} | {} | {} |",
            i + 1,
            all.len(),
            fmt_t(plays[0]),
            fmt_t(plays[1]),
            fmt_t(plays[2]),
            loss_p.map_or("-".into(), |v| format!("{v:+.4} s")),
            loss_e.map_or("-".into(), |v| format!("{v:+.4} s")),
        )?;
        runs_json.push(json!({
            "run": i + 1,
            "solve": e.as_ref().map(extremal_json).unwrap_or_else(|err| json!({"reason": err.reason()})),
            "optimal_vs_optimal": plays[0],
            "pseudo_vs_optimal": plays[1],
            "optimal_vs_pseudo": plays[2],
            "extremals": all.iter().map(extremal_json).collect::<Vec<_>>(),
            "thesis_extremal": thesis,
        }));
    }
    writeln!(
        rep,
        "\nUpdates every 0.01 s. \"Pursuer loses\" is the capture time with the pursuer on the \
         Ch. VII pseudo-optimal law against the optimal evader minus the optimal-vs-optimal \
         time; \"evader loses\" is the optimal-vs-optimal time minus the time with the evader \
         on the pseudo law. \"Conjugate points P, E\": each player's, as a reply to the \
         other's open-loop play (solve/shoot/jacobi.rs). Updates at which an optimal player \
         found no solution and fell back to the pseudo law: {} in optimal vs optimal, {} in \
         pseudo vs optimal (an evader that escapes has no capturing extremal), {} in optimal vs \
         pseudo.\n\nEvery extremal \
         `dogfight solve --all` finds through the 10 s starts (folds of the field of extremals, \
         conjugate points of the pursuer and the evader):\n\n{listings}\nRuns 1, 2 and 4: the \
         cold solve recovers the thesis's S1..S7 and T = 10 s. Run 3's 10 s extremal has passed \
         a fold of the field (the determinant of the shooting Jacobian changes sign about 9.7 s \
         before capture): it is an exact solution, and `--all` finds it by branch switching at \
         the fold from the fold-free extremal through the same start (T = 10.012 s), which the \
         cold solve returns as the saddle point by the rule above. The two meet at a fold \
         close to this start, so small deviations move the state to where neither exists: a \
         negative loss there (the pseudo-law pursuer capturing the optimal evader sooner than \
         the optimal pursuer does) shows that the fold-free extremal is at best a local saddle \
         point. The evader's conjugate point 7.3-8.0 s before capture on Runs 1-3 means that \
         against a pursuer who keeps to its open-loop controls the evader could delay capture \
         (confirmed by perturbing its bank angle, tests/shoot.rs); in feedback play the \
         pursuer answers, and the extremal stays the candidate saddle point.",
        run_fallbacks[0], run_fallbacks[1], run_fallbacks[2],
    )?;
    // Randomised starts.
    let range = StartRange::default();
    let drawn = study::draw(&model, r, &range, RANDOM_STARTS, RANDOM_SEED);
    let results = par_map(&drawn.cases, |c| study::solve_case(&shooter, c));
    let n = results.len();
    let right = results.iter().filter(|c| c.right).count();
    let regular: Vec<_> = results
        .iter()
        .filter(|c| c.drawn_folds == Some(0))
        .collect();
    let right_regular = regular.iter().filter(|c| c.right).count();
    let shortest_folded = drawn
        .cases
        .iter()
        .zip(&results)
        .filter(|(_, c)| c.drawn_folds != Some(0))
        .map(|(case, _)| case.duration)
        .fold(f64::INFINITY, f64::min);
    let listed = results.iter().filter(|c| c.listed).count();
    let listed_folded = results
        .iter()
        .filter(|c| c.listed && c.drawn_folds != Some(0))
        .count();
    let mut unlisted: std::collections::BTreeMap<String, usize> = Default::default();
    for c in results.iter().filter(|c| !c.listed) {
        let key = match (&c.result, c.all_count) {
            (Ok(_), Some(k)) => format!("other extremals only ({k} listed)"),
            (Ok(_), None) => "other extremal".to_string(),
            (Err(e), _) => e.reason().to_string(),
        };
        *unlisted.entry(key).or_default() += 1;
    }
    let mut reasons: std::collections::BTreeMap<String, [usize; 2]> = Default::default();
    for c in &results {
        if c.right {
            continue;
        }
        let key = match &c.result {
            Ok(_) => "another extremal (different T)".to_string(),
            Err(e) => e.reason().to_string(),
        };
        reasons.entry(key).or_default()[usize::from(c.drawn_folds != Some(0))] += 1;
    }
    let mut secs: Vec<f64> = results.iter().map(|c| c.seconds).collect();
    secs.sort_by(f64::total_cmp);
    writeln!(
        rep,
        "\n### Randomised starts\n\n{n} starts (seed {RANDOM_SEED}; {} draws rejected because \
         their backward path entered the capture sphere or left the domain limits), each \
         drawn by backward integration from random terminal parameters: S1 in [700, 1300] ft/s, \
         S2, S3, S6 in [-0.3, 0.3] rad, S4, S7 in [-0.8, 0.8] rad, closing speed at capture at \
         least 100 ft/s, T in [2, 12] s, all uniform (`solve/shoot/study.rs`).\n",
        drawn.rejected
    )?;
    writeln!(
        rep,
        "- solved to residual <= 1e-8 with the drawn T (within 1e-6 s): **{right} of {n} ({:.1} \
         %)**;",
        100.0 * right as f64 / n.max(1) as f64
    )?;
    writeln!(
        rep,
        "- the drawn extremal (S1..S7 and T within 1e-6) is the answer of `solve` or among those \
         `solve --all` lists: **{listed} of {n} ({:.1} %)**;",
        100.0 * listed as f64 / n.max(1) as f64
    )?;
    writeln!(
        rep,
        "- of the {} drawn extremals without a fold (the determinant of the shooting Jacobian \
         keeps its sign along the path), the cold solve's answer: {right_regular} ({:.1} %); \
         the other {} have passed a fold (the shortest of them {shortest_folded:.2} s long), \
         are not taken as saddle points, and from their starts the cold solve returns another \
         extremal or none; `--all` lists the drawn one for {listed_folded} of them;",
        regular.len(),
        100.0 * right_regular as f64 / regular.len().max(1) as f64,
        n - regular.len()
    )?;
    writeln!(
        rep,
        "- drawn extremal not found, by what was found instead:"
    )?;
    for (k, c) in &unlisted {
        writeln!(rep, "  - {k}: {c}")?;
    }
    writeln!(
        rep,
        "- not solved with the drawn T, by reason (drawn extremal fold-free / past a fold):"
    )?;
    for (k, [a, b]) in &reasons {
        writeln!(rep, "  - {k}: {a} / {b}")?;
    }
    writeln!(
        rep,
        "- cold-solve time per start (verification and fold count included): median {:.1} ms, \
         90th percentile {:.1} ms, max {:.1} ms.",
        1e3 * secs[secs.len() / 2],
        1e3 * secs[secs.len() * 9 / 10],
        1e3 * secs[secs.len() - 1]
    )?;
    // Plays on the first RANDOM_PLAYS correctly solved fold-free starts.
    let chosen: Vec<_> = drawn
        .cases
        .iter()
        .zip(&results)
        .filter(|(_, c)| c.right && c.drawn_folds == Some(0))
        .take(RANDOM_PLAYS)
        .map(|(case, c)| (*case, c.result.as_ref().map(|e| e.duration).unwrap_or(0.0)))
        .collect();
    let plays = par_map(&chosen, |(case, t)| {
        [
            [Law::Optimal, Law::Optimal],
            [Law::Pseudo, Law::Optimal],
            [Law::Optimal, Law::Pseudo],
        ]
        .map(|laws| study::play(&model, r, &case.start, laws, RANDOM_DT, t + 10.0))
    });
    let play_fallbacks: [usize; 3] =
        core::array::from_fn(|k| plays.iter().map(|p| p[k].fallbacks).sum());
    let plays: Vec<[Option<f64>; 3]> = plays.iter().map(|p| p.map(|x| x.capture_time)).collect();
    let oo_err: Vec<f64> = chosen
        .iter()
        .zip(&plays)
        .filter_map(|((_, t), p)| p[0].map(|tc| (tc - t).abs()))
        .collect();
    let loss_p: Vec<f64> = plays
        .iter()
        .filter_map(|p| p[1].zip(p[0]).map(|(a, b)| a - b))
        .collect();
    let loss_e: Vec<f64> = plays
        .iter()
        .filter_map(|p| p[0].zip(p[2]).map(|(a, b)| a - b))
        .collect();
    let no_cap = |k: usize| plays.iter().filter(|p| p[k].is_none()).count();
    writeln!(
        rep,
        "\nThe first {} of these starts solved fold-free, played with updates every \
         {RANDOM_DT} s:\n\n- optimal vs optimal: captured in {} of them, |capture time - T| \
         {};\n- what the pursuer loses on the pseudo law against the optimal evader: {} ({} \
         escapes or timeouts; a negative loss would contradict the saddle point, {} of \
         them);\n- what the evader loses on the pseudo law against the optimal pursuer: {} ({} \
         negative).\n\nUpdates at which an optimal player found no solution and fell back to \
         the pseudo law: {} in optimal vs optimal, {} in pseudo vs optimal, {} in optimal vs \
         pseudo.",
        chosen.len(),
        chosen.len() - no_cap(0),
        stats(&oo_err),
        stats(&loss_p),
        no_cap(1),
        loss_p.iter().filter(|v| **v < -1e-3).count(),
        stats(&loss_e),
        loss_e.iter().filter(|v| **v < -1e-3).count(),
        play_fallbacks[0],
        play_fallbacks[1],
        play_fallbacks[2],
    )?;
    let v = json!({
        "seconds": clock.elapsed().as_secs_f64(),
        "runs": runs_json,
        "random": {
            "seed": RANDOM_SEED,
            "starts": n,
            "rejected": drawn.rejected,
            "right": right,
            "fold_free": regular.len(),
            "right_fold_free": right_regular,
            "listed": listed,
            "listed_past_a_fold": listed_folded,
            "not_listed": unlisted,
            "failures": reasons,
            "median_solve_seconds": secs[secs.len() / 2],
            "plays": chosen.iter().zip(&plays).map(|((c, t), p)| json!({
                "terminal": c.terminal, "duration": t,
                "optimal_vs_optimal": p[0], "pseudo_vs_optimal": p[1], "optimal_vs_pseudo": p[2],
            })).collect::<Vec<_>>(),
        },
    });
    std::fs::write(dir.join("optimal.json"), serde_json::to_string_pretty(&v)?)?;
    Ok(rep)
}
