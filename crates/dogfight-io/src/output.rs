//! Results as JSON; the CSV writers live in [`crate::table`] (re-exported here).

use dogfight_core::model::{Flight, Model};
use dogfight_core::solve::backward::{BackwardOptions, BackwardSolution, Sample};
use dogfight_core::solve::engage::{EngageSolution, Fallbacks, Outcome};
use dogfight_core::{GameParams, Player, TerminalParams};
use serde_json::{json, Value};

pub use crate::table::{
    backward_csv_header, write_backward_csv, write_engage_csv, write_engage_csv_with,
};

/// An aircraft as the JSON contract has it: position, velocity components, speed, angles.
pub fn aircraft_json(f: &Flight) -> Value {
    let v = f.velocity();
    json!({
        "x": f.pos[0], "y": f.pos[1], "z": f.pos[2],
        "vx": v[0], "vy": v[1], "vz": v[2],
        "v": f.speed, "gamma": f.gamma, "chi": f.chi,
    })
}

fn players_json<const N: usize, M: Model<N>>(model: &M, s: &Sample<N>) -> Value {
    json!({
        "pursuer": aircraft_json(&model.flight(Player::Pursuer, s.state(Player::Pursuer))),
        "evader": aircraft_json(&model.flight(Player::Evader, s.state(Player::Evader))),
    })
}

/// The `backward --json` object: `model`, `duration` (integrated), `stop`, `start`,
/// `invariants`, plus `stop_detail`, `terminal` (S1..S7 when given), `terminal_state` and
/// integrator `stats`.
pub fn backward_json<const N: usize, M: Model<N>>(
    model: &M,
    terminal: Option<&TerminalParams>,
    sol: &BackwardSolution<N>,
) -> Value {
    json!({
        "model": M::NAME,
        "duration": sol.duration,
        "stop": sol.stop.name(),
        "stop_detail": sol.stop.to_string(),
        "entered_capture_sphere": sol.entered_capture_sphere,
        "terminal": terminal.map(|t| t.to_array().to_vec()),
        "start": players_json(model, &sol.start),
        "terminal_state": players_json(model, &sol.terminal),
        "invariants": {
            "hamiltonian_max_abs": sol.invariants.hamiltonian_max_abs,
            "pursuer_hamiltonian_drift": sol.invariants.pursuer_hamiltonian_drift,
            "evader_hamiltonian_drift": sol.invariants.evader_hamiltonian_drift,
        },
        "stats": {
            "rhs_evaluations": sol.stats.n_rhs,
            "accepted_steps": sol.stats.n_accepted,
            "rejected_steps": sol.stats.n_rejected,
        },
    })
}

/// Adds to a `backward --json` object what replaying it needs (`simulate --initial`): the
/// game and aircraft constants (`game`: g, capture_radius; `pursuer`, `evader`: k_t, k_d,
/// k_0, k_i, cl_max and force when set), the `integrator` tolerances and the `limits`
/// (max_abs_gamma_deg in degrees), under the keys of a scenario file.
pub fn add_replay_settings(v: &mut Value, params: &GameParams, options: &BackwardOptions) {
    let l = &options.limits;
    let extra = json!({
        "game": { "g": params.g, "capture_radius": params.capture_radius },
        "pursuer": params.pursuer,
        "evader": params.evader,
        "integrator": {
            "rtol": options.ode.rtol,
            "atol": options.ode.atol,
            "max_steps": options.ode.max_steps,
        },
        "limits": {
            "max_speed": l.max_speed,
            "min_speed": l.min_speed,
            "max_abs_gamma_deg": l.max_abs_gamma.to_degrees(),
        },
    });
    if let (Value::Object(v), Value::Object(extra)) = (v, extra) {
        v.extend(extra);
    }
}

/// What [`add_replay_settings`] adds, as an object of its own (for front ends that build the
/// rest of the `backward --json` object themselves, such as the Python package).
pub fn replay_settings(params: &GameParams, options: &BackwardOptions) -> Value {
    let mut v = json!({});
    add_replay_settings(&mut v, params, options);
    v
}

/// The `simulate --json` object: `outcome`, `capture_time` (null unless captured),
/// `min_range`, `min_range_time`, plus `end_time`, `started_inside`, `stop_detail`, the
/// strategy names, and `fallbacks`: for each law the number of updates at which it used its
/// fallback and the time of the first (null when none).
pub fn engage_json<const N: usize>(
    sol: &EngageSolution<N>,
    model: &str,
    pursuer: &str,
    evader: &str,
    dt: f64,
) -> Value {
    json!({
        "outcome": sol.outcome.name(),
        "capture_time": sol.capture_time,
        "min_range": sol.min_range,
        "min_range_time": sol.min_range_time,
        "end_time": sol.end_time,
        "started_inside": sol.started_inside,
        "stop_detail": sol.stop_detail,
        "model": model,
        "pursuer": pursuer,
        "evader": evader,
        "dt": dt,
        "fallbacks": {
            "pursuer": fallbacks_json(&sol.fallbacks[0]),
            "evader": fallbacks_json(&sol.fallbacks[1]),
        },
    })
}

fn fallbacks_json(f: &Fallbacks) -> Value {
    json!({ "updates": f.updates, "first": f.first })
}

/// The one-line summary of a backward path: the model, S, the stop reason, the duration and
/// the invariants.
pub fn backward_summary<const N: usize>(
    model: &str,
    t: &TerminalParams,
    sol: &BackwardSolution<N>,
) -> String {
    format!(
        "{model:<10} S = {:?}: {} after {:.4} s backward; max|H| = {:.2e}, H_P drift {:.2e}, \
         H_E drift {:.2e} ({} steps)",
        t.to_array(),
        sol.stop,
        sol.duration,
        sol.invariants.hamiltonian_max_abs,
        sol.invariants.pursuer_hamiltonian_drift,
        sol.invariants.evader_hamiltonian_drift,
        sol.stats.n_accepted,
    )
}

/// The one-line summary of an engagement: the laws, the model and dt, the outcome and when,
/// the least range, and each law's fallbacks ("0", or "12 updates from 3.2100 s").
pub fn engage_summary<const N: usize>(
    sol: &EngageSolution<N>,
    model: &str,
    pursuer: &str,
    evader: &str,
    dt: f64,
) -> String {
    let fell = |f: &Fallbacks| match f.first {
        Some(t) if f.updates > 0 => format!("{} updates from {t:.4} s", f.updates),
        _ => "0".to_string(),
    };
    format!(
        "{pursuer} vs {evader} ({model} model, dt {dt}): {} at {:.4} s; min range {:.1} ft at \
         {:.4} s; fallbacks: pursuer {}, evader {}",
        match (&sol.stop_detail, sol.outcome) {
            (Some(why), Outcome::Stopped) => format!("stopped ({why})"),
            _ => sol.outcome.name().to_string(),
        },
        sol.capture_time.unwrap_or(sol.end_time),
        sol.min_range,
        sol.min_range_time,
        fell(&sol.fallbacks[0]),
        fell(&sol.fallbacks[1]),
    )
}
