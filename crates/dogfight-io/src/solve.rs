//! `solve` at the edge: the validated job turned into the shooting problem, and its answer
//! rendered as the JSON object and the text lines the command prints.

use dogfight_core::model::{Model, Standard};
use dogfight_core::solve::shoot::{saddle_index, Extremal, ShootOptions, Shooter, SADDLE_RULE};
use dogfight_core::study::optimal_play::ExtremalSummary;
use dogfight_core::Player;
use serde_json::{json, Value};

use crate::initial::SolveJob;
use dogfight_core::Error;

impl SolveJob {
    /// The shooter (standard model, R, limits, budget, optional deadline) and the start
    /// states `[pursuer, evader]` it solves from.
    pub fn shooter(&self) -> Result<(Shooter, [[f64; 6]; 2]), Error> {
        let mut opts = ShootOptions {
            limits: self.limits,
            ..ShootOptions::default()
        };
        opts.deadline = self.deadline.map(std::time::Duration::from_secs_f64);
        if let Some(n) = self.max_iterations {
            opts.budget.max_iterations = n;
        }
        let model = Standard::new(&self.params);
        let mut states = [[0.0; 6]; 2];
        for who in Player::BOTH {
            let i = who.index();
            states[i] = model.state(who, &self.flights[i], who.name())?;
        }
        Ok((
            Shooter::new(model, self.params.capture_radius, opts)?,
            states,
        ))
    }
}

/// One extremal as JSON (the fields of [`ExtremalSummary`]).
pub fn extremal_json(e: &Extremal) -> Value {
    json!(ExtremalSummary::from(e))
}

/// The answer of `solve --json`: the saddle point by the rule (or the first extremal when
/// every one has passed a fold: `saddle` null), every extremal found, the rule, `seconds`.
pub fn solution_json(found: &[Extremal], seconds: f64) -> Value {
    let saddle = saddle_index(found);
    let mut v = extremal_json(&found[saddle.unwrap_or(0)]);
    v["converged"] = json!(true);
    v["seconds"] = json!(seconds);
    v["saddle"] = json!(saddle);
    v["saddle_rule"] = json!(SADDLE_RULE);
    v["extremals"] = Value::Array(found.iter().map(extremal_json).collect());
    v
}

/// The JSON of a solve that found nothing.
pub fn failure_json(reason: &str, message: &str, seconds: f64) -> Value {
    json!({ "converged": false, "reason": reason, "message": message, "seconds": seconds })
}

fn folds(e: &Extremal) -> String {
    e.folds.map_or("-".into(), |f| f.to_string())
}

/// The text answer of `solve`: the chosen extremal on one line, a warning when it has passed
/// a fold, and every extremal when there are several.
pub fn solution_text(found: &[Extremal], seconds: f64) -> String {
    let saddle = saddle_index(found);
    let k = saddle.unwrap_or(0);
    let e = &found[k];
    let s = e.terminal.to_array();
    let mut out = format!(
        "converged: S = {:.9}, {:.9}, {:.9}, {:.9}, {:.9}, {:.9}, {:.9}; T = {:.9} s; \
         residual {:.2e}; {} iterations ({:?}); folds {}; {:.3} s\n",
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
        folds(e),
        seconds
    );
    if saddle.is_none() {
        out.push_str(
            "warning: this extremal has passed a fold of the field of extremals and is not a \
             saddle point by the Jacobi condition; no fold-free extremal was found\n",
        );
    }
    if found.len() > 1 {
        out.push_str(&format!(
            "{} extremals through this start (saddle point: #{k}):\n",
            found.len()
        ));
        for (i, x) in found.iter().enumerate() {
            out.push_str(&format!(
                "  #{i}: T = {:.9} s, folds {}, conjugate points (pursuer, evader) {}, S = {:?} \
                 ({:?})\n",
                x.duration,
                folds(x),
                x.conjugate
                    .map_or("-".into(), |c| format!("({}, {})", c.pursuer, c.evader)),
                x.terminal.to_array(),
                x.method
            ));
        }
        out.push_str(&format!("  rule: {SADDLE_RULE}\n"));
    }
    out
}
