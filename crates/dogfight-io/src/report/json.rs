//! The JSON files of `reproduce`, from the study values: `results.json` (Chapter VII) and
//! `optimal.json` (optimal play and the random starts). Their fields are a contract read by
//! other programs; measured timings sit under `provenance` (and the historical `seconds`
//! keys), apart from the results.

use dogfight_core::study::chapter7::Chapter7;
use dogfight_core::study::optimal_play::{OptimalPlay, RunPlay, Solved, ThesisExtremal};
use dogfight_core::study::random_starts::RandomStarts;
use serde_json::{json, Value};

/// results.json: g, C_Lmax, R, the runs and the sensitivity tables.
pub fn results(ch7: &Chapter7) -> Value {
    let p = &ch7.settings.params;
    json!({
        "g": p.g,
        "cl_max": p.pursuer.cl_max,
        "capture_radius": p.capture_radius,
        "runs": ch7.runs,
        "sensitivity": ch7.sensitivity,
    })
}

/// How `optimal.json` names where the thesis extremal was found.
pub fn thesis_extremal_name(t: ThesisExtremal) -> &'static str {
    match t {
        ThesisExtremal::Answer => "the answer",
        ThesisExtremal::Listed => "listed by --all",
        ThesisExtremal::NotFound => "not found",
    }
}

fn run_json(r: &RunPlay) -> Value {
    json!({
        "run": r.run,
        "solve": match &r.solve {
            Solved::Found(e) => json!(e),
            Solved::Failed { reason, .. } => json!({"reason": reason}),
        },
        "optimal_vs_optimal": r.times[0],
        "pseudo_vs_optimal": r.times[1],
        "optimal_vs_pseudo": r.times[2],
        "extremals": r.extremals.iter().map(|l| json!(l.extremal)).collect::<Vec<_>>(),
        "thesis_extremal": thesis_extremal_name(r.thesis_extremal),
    })
}

/// optimal.json: the Runs 1-4 solves and plays, the random starts, and the measured
/// timings (`seconds`, `provenance`).
pub fn optimal(play: &OptimalPlay, random: &RandomStarts, seconds: f64) -> Value {
    let t = &random.solve_times;
    json!({
        "seconds": seconds,
        "provenance": {
            "seconds": seconds,
            "solve_seconds": {"median": t.median, "p90": t.p90, "max": t.max},
        },
        "runs": play.runs.iter().map(run_json).collect::<Vec<_>>(),
        "random": {
            "seed": random.seed,
            "starts": random.starts,
            "rejected": random.rejected,
            "right": random.right,
            "fold_free": random.fold_free,
            "right_fold_free": random.right_fold_free,
            "listed": random.listed,
            "listed_past_a_fold": random.listed_past_a_fold,
            "not_listed": random.not_listed,
            "failures": random.failures,
            "median_solve_seconds": t.median,
            "plays": random.plays.plays.iter().map(|p| json!({
                "terminal": p.terminal, "duration": p.duration,
                "optimal_vs_optimal": p.times[0],
                "pseudo_vs_optimal": p.times[1],
                "optimal_vs_pseudo": p.times[2],
            })).collect::<Vec<_>>(),
        },
    })
}
