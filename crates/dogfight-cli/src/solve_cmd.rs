//! `dogfight solve`: the open-loop minimax trajectory of the standard model from a given
//! initial state of both aircraft (`dogfight_core::solve::shoot`).

use std::path::PathBuf;

use anyhow::Result;
use dogfight_core::model::{Model, ModelKind, Standard};
use dogfight_core::solve::shoot::{
    saddle_index, Extremal, ShootOptions, Shooter, SolveError, SADDLE_RULE,
};
use dogfight_core::study::optimal_play::ExtremalSummary;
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
    #[arg(long, allow_hyphen_values = true)]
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

/// One extremal as JSON (the fields of [`ExtremalSummary`]).
pub fn extremal_json(e: &Extremal) -> Value {
    json!(ExtremalSummary::from(e))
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
