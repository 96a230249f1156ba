//! `dogfight envelope`: the scenario's `[envelope]` table, parsed strictly, validated into a
//! [`EnvelopeProblem`] before any work; the solution written as `envelope.csv`,
//! `summary.json`; the pictures are in [`crate::plot::envelope`].
//!
//! ```toml
//! dt = 0.05                      # s between the plays' control updates (default 0.05)
//! [game]                         # [pursuer], [evader], [integrator], [limits] as in other scenarios
//! capture_radius = 5000.0
//! [envelope]
//! pursuer = { v = 1200.0, gamma = 0.0 }                         # at the origin, heading 0; ft/s, rad
//! evader = { v = 1100.0, gamma = 0.0, chi = 3.14159, dz = 0.0 } # heading (rad), height above the pursuer (ft)
//! x = { min = -40000.0, max = 40000.0, n = 101 }                # the evader's position, ft
//! y = { min = -40000.0, max = 40000.0, n = 101 }
//! max_time = 30.0                                               # s
//! laws = ["pseudo", "pure-pursuit"]                             # played from every start
//! play_optimal = true            # `optimal` in the evidence of play (default true)
//! seed_stride = 10               # the cold-solved seed lattice (default 10)
//! verify_samples = 20            # captured starts verified (default 20)
//! loss_samples = 24              # captured starts where each law plays optimal both ways (default 24)
//! late_margin = 5.0              # s: continuation spreads from T <= max_time + late_margin (default 5)
//! verify_plays = true            # the verification's plays (default true)
//! seed = 1971                    # of the verification's subsample
//! ```
//!
//! The `[integrator]` tolerances are the plays'; the shooting solver keeps its own (rtol =
//! atol = 1e-10). The `[limits]` apply to both. Unknown keys are errors, and so are the
//! top-level keys of other commands (`terminal`, `duration`, `initial`, `strategy`,
//! `max_time`: the envelope's is in its table).

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use dogfight_core::study::envelope::{assemble, play_losses, verify, CellPlays, ValueField};
use dogfight_core::study::envelope::{
    Axis, Cell, Class, EnvelopeOptions, EnvelopeProblem, EnvelopeSolution, EvaderStart, LawLoss,
    PursuerStart, Verification, LANDING_TOL, PLAY_TOL,
};
use dogfight_core::Error;
use serde::Deserialize;
use serde_json::{json, Value};

pub mod journal;

use crate::scenario::{Overrides, Scenario, ScenarioError};

/// `[envelope]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvelopeSection {
    /// The pursuer's start.
    pub pursuer: PursuerSection,
    /// The evader's start.
    pub evader: EvaderSection,
    /// The x axis.
    pub x: AxisSection,
    /// The y axis.
    pub y: AxisSection,
    /// Longest engagement, s.
    pub max_time: f64,
    /// The comparison laws (default pseudo, pure-pursuit).
    pub laws: Option<Vec<String>>,
    /// `optimal` in the evidence of play.
    pub play_optimal: Option<bool>,
    /// The seed lattice's stride.
    pub seed_stride: Option<usize>,
    /// Captured starts verified.
    pub verify_samples: Option<usize>,
    /// Captured starts where each law's losses against optimal are played.
    pub loss_samples: Option<usize>,
    /// Continuation spreads from extremals with T <= max_time + late_margin, s.
    pub late_margin: Option<f64>,
    /// The verification's plays.
    pub verify_plays: Option<bool>,
    /// The subsample's seed.
    pub seed: Option<u64>,
}

/// `pursuer = { v, gamma }`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PursuerSection {
    /// ft/s.
    pub v: f64,
    /// rad.
    pub gamma: f64,
}

/// `evader = { v, gamma, chi, dz }`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaderSection {
    /// ft/s.
    pub v: f64,
    /// rad.
    pub gamma: f64,
    /// rad.
    pub chi: f64,
    /// ft.
    pub dz: f64,
}

/// `x = { min, max, n }`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisSection {
    /// ft.
    pub min: f64,
    /// ft.
    pub max: f64,
    /// Points.
    pub n: usize,
}

/// A validated envelope job.
#[derive(Debug, Clone)]
pub struct EnvelopeJob {
    /// The problem.
    pub problem: EnvelopeProblem,
    /// Whether the verification plays.
    pub verify_plays: bool,
    /// The scenario's name (for errors and the summary).
    pub source: String,
}

/// Why an envelope scenario could not be used.
fn invalid(path: &str, e: Error) -> ScenarioError {
    ScenarioError::Invalid {
        path: path.to_string(),
        source: e,
    }
}

/// Reads and validates an envelope scenario.
pub fn read_job(path: &Path) -> Result<EnvelopeJob, ScenarioError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
        path: name.clone(),
        source,
    })?;
    job_from_toml(&text, &name)
}

/// Parses and validates envelope scenario text; `name` labels errors.
pub fn job_from_toml(text: &str, name: &str) -> Result<EnvelopeJob, ScenarioError> {
    let parse = |message: String| ScenarioError::Parse {
        path: name.to_string(),
        message: message.replace('\n', " ").trim().to_string(),
    };
    let mut table: toml::Table = toml::from_str(text).map_err(|e| parse(e.to_string()))?;
    let section = table.remove("envelope").ok_or_else(|| {
        invalid(
            name,
            Error::field("envelope", "the [envelope] table is missing"),
        )
    })?;
    let section: EnvelopeSection = section
        .try_into()
        .map_err(|e: toml::de::Error| parse(format!("envelope: {e}")))?;
    for key in ["terminal", "duration", "initial", "strategy", "max_time"] {
        if table.contains_key(key) {
            let hint = if key == "max_time" {
                " (set envelope.max_time)"
            } else {
                ""
            };
            return Err(invalid(
                name,
                Error::field(key, format!("is not used by `envelope`{hint}")),
            ));
        }
    }
    let rest = toml::to_string(&table).map_err(|e| parse(e.to_string()))?;
    let scenario = Scenario::from_toml(&rest, name)?;
    if let Some(m) = &scenario.model {
        if m != "standard" {
            return Err(invalid(
                name,
                Error::field(
                    "model",
                    format!("an envelope is of the standard model, got '{m}'"),
                ),
            ));
        }
    }
    let o = Overrides::default();
    let params = scenario.params_with(&o);
    let mut play = scenario.engage_options_with(&o);
    let d = EnvelopeOptions::default();
    play.dt = scenario.dt.unwrap_or(d.play.dt);
    let mut shoot = d.shoot;
    shoot.limits = play.limits;
    let options = EnvelopeOptions {
        shoot,
        play,
        laws: section.laws.clone().unwrap_or(d.laws),
        play_optimal: section.play_optimal.unwrap_or(d.play_optimal),
        seed_stride: section.seed_stride.unwrap_or(d.seed_stride),
        verify_samples: section.verify_samples.unwrap_or(d.verify_samples),
        loss_samples: section.loss_samples.unwrap_or(d.loss_samples),
        late_margin: section.late_margin.unwrap_or(d.late_margin),
        seed: section.seed.unwrap_or(d.seed),
    };
    let axis = |a: AxisSection| Axis {
        min: a.min,
        max: a.max,
        n: a.n,
    };
    let problem = EnvelopeProblem::new(
        params,
        PursuerStart {
            v: section.pursuer.v,
            gamma: section.pursuer.gamma,
        },
        EvaderStart {
            v: section.evader.v,
            gamma: section.evader.gamma,
            chi: section.evader.chi,
            dz: section.evader.dz,
        },
        axis(section.x),
        axis(section.y),
        section.max_time,
        options,
    )
    .map_err(|e| invalid(name, e))?;
    Ok(EnvelopeJob {
        problem,
        verify_plays: section.verify_plays.unwrap_or(true),
        source: name.to_string(),
    })
}

/// A solved job: the envelope, its verification, the threads and the verification's time.
#[derive(Debug, Clone)]
pub struct Solved {
    /// The envelope.
    pub solution: EnvelopeSolution,
    /// Its verification.
    pub verification: Verification,
    /// Threads of the pool.
    pub threads: usize,
    /// Seconds of the verification (not part of the results).
    pub verify_seconds: f64,
}

/// A pool of `threads` (default: all cores).
pub fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool, PoolError> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        pool = pool.num_threads(n);
    }
    pool.build().map_err(|e| PoolError(e.to_string()))
}

/// Solves and verifies `job` on a pool of `threads` (default: all cores); the results do
/// not depend on it.
pub fn solve_job(job: &EnvelopeJob, threads: Option<usize>) -> Result<Solved, PoolError> {
    let pool = pool(threads)?;
    let solution = pool.install(|| job.problem.solve());
    Ok(verify_job(job, solution, &pool))
}

/// The envelope from the Value field and every cell's plays (one run's or the shards'
/// journals'), with its losses played and verified on `pool`.
pub fn finish_job(
    job: &EnvelopeJob,
    field: &ValueField,
    plays: Vec<CellPlays>,
    plays_seconds: f64,
    pool: &rayon::ThreadPool,
) -> Solved {
    let mut solution = assemble(&job.problem, field, plays);
    solution.timings.plays = plays_seconds;
    pool.install(|| play_losses(&job.problem, &mut solution));
    verify_job(job, solution, pool)
}

fn verify_job(job: &EnvelopeJob, solution: EnvelopeSolution, pool: &rayon::ThreadPool) -> Solved {
    pool.install(|| {
        let clock = std::time::Instant::now();
        let verification = verify(&job.problem, &solution, job.verify_plays);
        Solved {
            solution,
            verification,
            threads: pool.current_num_threads(),
            verify_seconds: clock.elapsed().as_secs_f64(),
        }
    })
}

/// The thread pool could not be built.
#[derive(Debug, thiserror::Error)]
#[error("thread pool: {0}")]
pub struct PoolError(pub String);

fn num(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v}"))
}

/// The CSV's header: `x, y, class, value, folds, s1..s7, method`, then `wave`, `reason`,
/// `capturing_law`, each comparison law's capture time (`law_NAME`), `vectogram` and
/// `vectogram_minus_value`, then each law's losses against the optimal opponent
/// ([`dogfight_core::study::envelope::LawLoss`]) at the cells of the loss subsample, empty
/// elsewhere: `pursuer_loss_NAME` (t_P - Value, the law pursuing the optimal evader; empty
/// where sampled but not captured within max_time: see `pursuer_time_NAME`) and
/// `evader_loss_NAME` (Value - t_E, the optimal pursuer against the law evading), and the
/// capture times behind them, `pursuer_time_NAME` and `evader_time_NAME`, and the share of
/// the optimal side's updates that fell back to the pseudo law in each play,
/// `pursuer_fallback_NAME` and `evader_fallback_NAME` ([`LawLoss::pursuer_fallback`]).
pub fn csv_header(s: &EnvelopeSolution) -> Vec<String> {
    let mut h: Vec<String> = [
        "x",
        "y",
        "class",
        "value",
        "folds",
        "s1",
        "s2",
        "s3",
        "s4",
        "s5",
        "s6",
        "s7",
        "method",
        "wave",
        "reason",
        "capturing_law",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    h.extend(s.laws.iter().map(|l| format!("law_{l}")));
    h.push("vectogram".into());
    h.push("vectogram_minus_value".into());
    for l in &s.laws {
        for c in LOSS_COLUMNS {
            h.push(format!("{c}_{l}"));
        }
    }
    h
}

fn csv_row(c: &Cell) -> Vec<String> {
    let e = c.extremal;
    let mut r = vec![
        format!("{}", c.x),
        format!("{}", c.y),
        c.class.name().to_string(),
        num(e.map(|e| e.value)),
        e.map_or(String::new(), |e| e.folds.to_string()),
    ];
    for k in 0..7 {
        r.push(num(e.map(|e| e.terminal[k])));
    }
    r.push(e.map_or(String::new(), |e| e.method.name().to_string()));
    r.push(e.map_or(String::new(), |e| e.wave.to_string()));
    r.push(c.reason.clone().unwrap_or_default());
    r.push(
        c.evidence
            .as_ref()
            .and_then(|v| v.capturing.as_ref())
            .map_or(String::new(), |(l, _)| l.clone()),
    );
    r.extend(c.laws.iter().map(|t| num(*t)));
    r.push(num(c.vectogram));
    r.push(num(match (c.vectogram, c.value()) {
        (Some(a), Some(b)) => Some(a - b),
        _ => None,
    }));
    for l in &c.losses {
        r.push(num(l.and_then(|l| l.pursuer_loss)));
        r.push(num(l.and_then(|l| l.evader_loss)));
        r.push(num(l.and_then(|l| l.pursuer_time)));
        r.push(num(l.and_then(|l| l.evader_time)));
        r.push(num(l.map(|l| l.pursuer_fallback)));
        r.push(num(l.map(|l| l.evader_fallback)));
    }
    r
}

/// Writes `envelope.csv` (cells in order, x fastest).
pub fn write_csv<W: Write>(w: W, s: &EnvelopeSolution) -> Result<(), csv::Error> {
    let mut out = csv::Writer::from_writer(w);
    out.write_record(csv_header(s))?;
    for c in &s.cells {
        out.write_record(csv_row(c))?;
    }
    out.flush()?;
    Ok(())
}

/// The per-law loss columns of the CSV, each followed by `_NAME`.
pub const LOSS_COLUMNS: [&str; 6] = [
    "pursuer_loss",
    "evader_loss",
    "pursuer_time",
    "evader_time",
    "pursuer_fallback",
    "evader_fallback",
];

/// `summary.json` of a finished run: [`summary`] with the run's timings (threads, the
/// Value field's and the plays' seconds, thread-seconds of warm and cold attempts found and
/// failed, verification), as the command line and the Python package write it.
pub fn summary_with_timings(job: &EnvelopeJob, run: &Solved) -> Value {
    let (sol, ver) = (&run.solution, &run.verification);
    let mut doc = summary(job, sol, ver);
    doc["timings"] = serde_json::json!({
        "threads": run.threads,
        "value_seconds": sol.timings.value,
        "plays_seconds": sol.timings.plays,
        "losses_seconds": sol.timings.losses,
        "warm_found_thread_seconds": sol.timings.warm_found,
        "warm_failed_thread_seconds": sol.timings.warm_failed,
        "cold_found_thread_seconds": sol.timings.cold_found,
        "cold_failed_thread_seconds": sol.timings.cold_failed,
        "verification_seconds": run.verify_seconds,
    });
    doc
}

/// The line `dogfight envelope` prints: the share of each class and the verification.
pub fn console_line(s: &EnvelopeSolution, v: &Verification) -> String {
    use dogfight_core::study::envelope::Class;
    let pct = |c: Class| 100.0 * s.share(c);
    format!(
        "envelope: {} starts: captured {:.1} %, late {:.1} %, inside {:.1} %, not captured {:.1} %, \
         undetermined {:.1} %; verified {}/{} landings, {}/{} cold solves",
        s.cells.len(),
        pct(Class::Captured),
        pct(Class::Late),
        pct(Class::Inside),
        pct(Class::NotCaptured),
        pct(Class::Undetermined),
        v.landed_within_tol,
        v.checks.len(),
        v.cold_same,
        v.checks.len(),
    )
}

/// `summary.json`: the problem, class shares and counts, methods, work, the verification;
/// timings apart under `timings` (the only part that depends on the machine).
pub fn summary(job: &EnvelopeJob, s: &EnvelopeSolution, v: &Verification) -> Value {
    let p = &job.problem;
    let mut classes = BTreeMap::new();
    for c in Class::ALL {
        classes.insert(
            c.name(),
            json!({ "count": s.count(c), "share": s.share(c) }),
        );
    }
    let mut methods = BTreeMap::new();
    for m in dogfight_core::study::envelope::CellMethod::ALL {
        methods.insert(m.name(), s.method_count(m));
    }
    let mut reasons: BTreeMap<String, usize> = BTreeMap::new();
    for c in &s.cells {
        if c.class == Class::Undetermined || c.class == Class::NotCaptured {
            let key = format!("{}: {}", c.class.name(), c.reason.as_deref().unwrap_or(""));
            *reasons.entry(key).or_default() += 1;
        }
    }
    let value = |k: usize| s.cells[k].value().unwrap_or(f64::NAN);
    let checks: Vec<Value> = v
        .checks
        .iter()
        .map(|c| {
            let t = value(c.cell);
            json!({
                "cell": c.cell, "x": s.cells[c.cell].x, "y": s.cells[c.cell].y,
                "value": t, "landing": c.landing, "landed": c.landed,
                "cold_same": c.cold_same, "cold_value": c.cold_value, "cold_folds": c.cold_folds,
                "optimal": c.optimal, "optimal_ok": c.optimal_ok(t),
                "pseudo_pursuer": c.pseudo_pursuer, "pseudo_pursuer_ok": c.pseudo_pursuer_ok(t),
                "pseudo_evader": c.pseudo_evader, "pseudo_evader_ok": c.pseudo_evader_ok(t),
            })
        })
        .collect();
    let o = p.options();
    // Each law's losses over the loss subsample.
    let sampled: Vec<usize> = (0..s.cells.len())
        .filter(|&k| s.cells[k].losses.iter().any(Option::is_some))
        .collect();
    let losses: Vec<Value> = s
        .laws
        .iter()
        .enumerate()
        .map(|(l, name)| {
            let of = |f: fn(&LawLoss) -> Option<f64>| -> Vec<f64> {
                s.law_losses(l).filter_map(f).collect()
            };
            let stats = |v: Vec<f64>| {
                let n = v.len();
                let mean = (n > 0).then(|| v.iter().sum::<f64>() / n as f64);
                let max = v.iter().copied().reduce(f64::max);
                let min = v.iter().copied().reduce(f64::min);
                json!({ "captured": n, "mean": mean, "min": min, "max": max })
            };
            // The plays without (`clean`) or with a fallback of the optimal side.
            let clean = |f: fn(&LawLoss) -> Option<f64>, side: fn(&LawLoss) -> f64| -> Vec<f64> {
                s.law_losses(l)
                    .filter(|x| side(x) == 0.0)
                    .filter_map(f)
                    .collect()
            };
            let fell_back =
                |side: fn(&LawLoss) -> f64| s.law_losses(l).filter(|x| side(x) > 0.0).count();
            json!({
                "law": name,
                "pursuer_loss": stats(of(|x| x.pursuer_loss)),
                "evader_loss": stats(of(|x| x.evader_loss)),
                "opponent_fell_back": {
                    "as_pursuer": fell_back(|x| x.pursuer_fallback),
                    "as_evader": fell_back(|x| x.evader_fallback),
                },
                "without_fallback": {
                    "pursuer_loss": stats(clean(|x| x.pursuer_loss, |x| x.pursuer_fallback)),
                    "evader_loss": stats(clean(|x| x.evader_loss, |x| x.evader_fallback)),
                },
            })
        })
        .collect();
    json!({
        "scenario": job.source,
        "grid": { "x": p.x(), "y": p.y(), "cells": p.cells() },
        "pursuer": p.pursuer(), "evader": p.evader(),
        "game": p.params(),
        "max_time": p.max_time(),
        "laws": s.laws, "evidence_laws": s.evidence_laws,
        "seed_stride": o.seed_stride, "play_dt": o.play.dt,
        "rule": s.rule,
        "classes": classes,
        "methods": methods,
        "gaps": reasons,
        "work": s.work,
        "losses": {
            "samples": sampled.len(),
            "requested": o.loss_samples,
            "seed": o.seed,
            "drawn": "of the captured starts, without replacement from stream 0 of the seed (the verification's draw, so the verified starts come first)",
            "cells": sampled,
            "pursuer_loss": "t_P - Value: the law pursuing the optimal evader (captured counts the plays that captured within max_time)",
            "evader_loss": "Value - t_E: the optimal pursuer against the law evading",
            "opponent_fell_back": "plays in which the optimal side fell back to the pseudo law at some update (no extremal found from the state); without_fallback: the losses of the other plays, where the opponent was optimal throughout",
            "laws": losses,
        },
        "late_margin": o.late_margin,
        "verification": {
            "seed": v.seed, "samples": v.checks.len(),
            "plays": job.verify_plays,
            "landing_tol": LANDING_TOL, "play_tol": PLAY_TOL,
            "max_landing": v.max_landing,
            "landed_within_tol": v.landed_within_tol,
            "cold_same": v.cold_same,
            "optimal_ok": v.optimal_ok,
            "pseudo_pursuer_ok": v.pseudo_pursuer_ok,
            "pseudo_evader_ok": v.pseudo_evader_ok,
            "checks": checks,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
[pursuer]
k_t = 20.0
[envelope]
pursuer = { v = 1000.0, gamma = 0.0 }
evader = { v = 900.0, gamma = 0.0, chi = 2.5, dz = 500.0 }
x = { min = 6000.0, max = 24000.0, n = 3 }
y = { min = -9000.0, max = 9000.0, n = 3 }
max_time = 20.0
"#;

    #[test]
    fn the_table_is_parsed_with_the_scenario_s_aircraft() {
        let j = job_from_toml(GOOD, "t.toml").unwrap();
        assert_eq!(j.problem.params().pursuer.k_t, 20.0);
        assert_eq!(j.problem.x().n, 3);
        assert_eq!(j.problem.options().laws, ["pseudo", "pure-pursuit"]);
        assert!(j.verify_plays);
    }

    #[test]
    fn unknown_keys_and_bad_values_are_errors_naming_the_field() {
        let err = |t: &str| job_from_toml(t, "t.toml").unwrap_err().to_string();
        let e = err(&GOOD.replace("max_time = 20.0", "max_time = 20.0\nbogus = 1"));
        assert!(e.contains("bogus"), "{e}");
        let e = err(&GOOD.replace("dz = 500.0", "dz = 500.0, w = 1"));
        assert!(e.contains("w"), "{e}");
        let e = err(&GOOD.replace("n = 3 }\ny", "n = 0 }\ny"));
        assert!(e.contains("envelope.x.n"), "{e}");
        let e = err(&GOOD.replace("max_time = 20.0", "max_time = 20.0\nlaws = [\"nope\"]"));
        assert!(e.contains("envelope.laws[0]"), "{e}");
        let e = err(&format!("max_time = 3.0\n{GOOD}"));
        assert!(e.contains("max_time: is not used"), "{e}");
        let e = err(&format!("model = \"vectogram\"\n{GOOD}"));
        assert!(e.contains("model"), "{e}");
        let e = err("[game]\ng = 32.0\n");
        assert!(e.contains("[envelope] table is missing"), "{e}");
        let e = err(&GOOD.replace("[pursuer]\nk_t = 20.0", "[pursuer]\nk_tt = 20.0"));
        assert!(e.contains("k_tt"), "{e}");
    }
}
