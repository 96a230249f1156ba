//! Results as CSV and JSON.

use std::io::Write;

use dogfight_core::model::{Control, Flight, Model};
use dogfight_core::solve::backward::{BackwardSolution, Sample};
use dogfight_core::{Player, TerminalParams};
use serde_json::{json, Value};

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

/// The CSV header of a backward path: t (from t_f, <= 0), each aircraft's position,
/// velocity, V, gamma, chi, its costates, its controls, then H, H_P, H_E.
pub fn backward_csv_header<const N: usize, M: Model<N>>(controls: &[Control; 2]) -> Vec<String> {
    let mut h = vec!["t".to_string()];
    for who in Player::BOTH {
        let p = &who.name()[..1];
        for c in ["x", "y", "z", "vx", "vy", "vz", "v", "gamma", "chi"] {
            h.push(format!("{p}_{c}"));
        }
        for c in M::STATE_NAMES {
            h.push(format!("{p}_lambda_{c}"));
        }
        match controls[who.index()] {
            Control::Lift { .. } => h.extend([format!("{p}_cl"), format!("{p}_mu")]),
            Control::Direction(_) => h.extend((1..=3).map(|i| format!("{p}_l{i}"))),
        }
    }
    h.extend(["h".into(), "h_p".into(), "h_e".into()]);
    h
}

/// Writes a backward path as CSV (numbers in Rust's shortest round-trip form).
pub fn write_backward_csv<const N: usize, M: Model<N>, W: Write>(
    out: W,
    model: &M,
    sol: &BackwardSolution<N>,
) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record(backward_csv_header::<N, M>(&sol.terminal.controls))?;
    let mut row: Vec<String> = Vec::new();
    for s in &sol.samples {
        row.clear();
        row.push(s.t.to_string());
        for who in Player::BOTH {
            let f = model.flight(who, s.state(who));
            let v = f.velocity();
            row.extend(
                [
                    f.pos[0], f.pos[1], f.pos[2], v[0], v[1], v[2], f.speed, f.gamma, f.chi,
                ]
                .iter()
                .map(|x| x.to_string()),
            );
            row.extend(s.costate(who).iter().map(|x| x.to_string()));
            match s.controls[who.index()] {
                Control::Lift { cl, mu } => row.extend([cl.to_string(), mu.to_string()]),
                Control::Direction(l) => row.extend(l.iter().map(|x| x.to_string())),
            }
        }
        row.extend(
            [s.hamiltonian(), s.h_p, s.h_e]
                .iter()
                .map(|x| x.to_string()),
        );
        w.write_record(&row)?;
    }
    w.flush()?;
    Ok(())
}

/// The `simulate --json` object: `outcome`, `capture_time` (null unless captured),
/// `min_range`, `min_range_time`, plus `end_time`, `started_inside`, `stop_detail` and the
/// strategy names.
pub fn engage_json<const N: usize>(
    sol: &dogfight_core::solve::engage::EngageSolution<N>,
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
    })
}

/// Writes an engagement as CSV: one row per control update with t, both aircraft's
/// position, velocity, V, gamma, chi and controls, the range, and each law's time-to-go and
/// every real root of its quartic (6-95) (empty cells where a law has none), so that root
/// jumps are visible.
pub fn write_engage_csv<const N: usize, M: Model<N>, W: Write>(
    out: W,
    model: &M,
    sol: &dogfight_core::solve::engage::EngageSolution<N>,
) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_writer(out);
    let mut header = vec!["t".to_string()];
    let first = sol.updates.first().map(|u| u.controls);
    for who in Player::BOTH {
        let p = &who.name()[..1];
        for c in ["x", "y", "z", "vx", "vy", "vz", "v", "gamma", "chi"] {
            header.push(format!("{p}_{c}"));
        }
        match first.map(|c| c[who.index()]) {
            Some(Control::Direction(_)) => header.extend((1..=3).map(|i| format!("{p}_l{i}"))),
            _ => header.extend([format!("{p}_cl"), format!("{p}_mu")]),
        }
    }
    header.push("range".into());
    for who in Player::BOTH {
        let p = &who.name()[..1];
        header.push(format!("{p}_time_to_go"));
        header.extend((1..=4).map(|i| format!("{p}_root{i}")));
    }
    w.write_record(&header)?;
    let mut row: Vec<String> = Vec::new();
    for u in &sol.updates {
        row.clear();
        row.push(u.t.to_string());
        for who in Player::BOTH {
            let f = model.flight(who, &u.state[who.index()]);
            let v = f.velocity();
            row.extend(
                [
                    f.pos[0], f.pos[1], f.pos[2], v[0], v[1], v[2], f.speed, f.gamma, f.chi,
                ]
                .iter()
                .map(|x| x.to_string()),
            );
            match u.controls[who.index()] {
                Control::Lift { cl, mu } => row.extend([cl.to_string(), mu.to_string()]),
                Control::Direction(l) => row.extend(l.iter().map(|x| x.to_string())),
            }
        }
        row.push(u.range.to_string());
        for who in Player::BOTH {
            let d = &u.diagnostics[who.index()];
            row.push(d.time_to_go.map_or(String::new(), |x| x.to_string()));
            let roots = d.roots.map(|r| r.as_slice().to_vec()).unwrap_or_default();
            for k in 0..4 {
                row.push(roots.get(k).map_or(String::new(), |x| x.to_string()));
            }
        }
        w.write_record(&row)?;
    }
    w.flush()?;
    Ok(())
}
