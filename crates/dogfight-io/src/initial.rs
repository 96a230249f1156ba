//! The `--initial FILE` of `simulate`: either the JSON that `backward --json` prints (its
//! `start` object is the initial state; `model`, `terminal` and `duration` come along, for
//! open-loop replay and the vectogram force), or a scenario TOML with `[initial.pursuer]` and
//! `[initial.evader]`.

use std::path::Path;

use dogfight_core::model::ModelKind;
use dogfight_core::{Error, Flight, TerminalParams};
use serde_json::Value;

use crate::scenario::{Scenario, ScenarioError};

/// What an initial-state file says.
#[derive(Debug, Clone)]
pub struct Initial {
    /// `[pursuer, evader]` at t = 0.
    pub flights: [Flight; 2],
    /// The model named in the file.
    pub model: Option<ModelKind>,
    /// The terminal parameters of the backward run the state came from.
    pub terminal: Option<TerminalParams>,
    /// The duration of that backward run.
    pub duration: Option<f64>,
    /// The scenario (TOML input), for its parameters and settings; default for JSON.
    pub scenario: Scenario,
}

/// Reads `path` (JSON if it ends in `.json` or starts with `{`, else TOML).
pub fn read_initial(path: &Path) -> Result<Initial, ScenarioError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
        path: name.clone(),
        source,
    })?;
    let is_json =
        path.extension().is_some_and(|e| e == "json") || text.trim_start().starts_with('{');
    let invalid = |source: Error| ScenarioError::Invalid {
        path: name.clone(),
        source,
    };
    if is_json {
        let v: Value = serde_json::from_str(&text).map_err(|e| ScenarioError::Parse {
            path: name.clone(),
            message: e.to_string(),
        })?;
        from_backward_json(&v).map_err(invalid)
    } else {
        let scenario = Scenario::from_toml(&text, &name)?;
        let init = scenario.initial.as_ref().ok_or_else(|| {
            invalid(Error::field(
                "initial",
                "missing [initial.pursuer] and [initial.evader]",
            ))
        })?;
        let model = match &scenario.model {
            Some(m) => Some(m.parse().map_err(invalid)?),
            None => None,
        };
        Ok(Initial {
            flights: [init.pursuer.flight(), init.evader.flight()],
            model,
            terminal: None,
            duration: None,
            scenario,
        })
    }
}

fn number(v: &Value, field: &str) -> Result<f64, Error> {
    v.as_f64()
        .ok_or_else(|| Error::field(field, format!("must be a number, got {v}")))
}

fn from_backward_json(v: &Value) -> Result<Initial, Error> {
    let start = v.get("start").ok_or_else(|| {
        Error::field(
            "start",
            "missing (expected the JSON of `dogfight backward --json`)",
        )
    })?;
    let mut flights = [Flight::default(); 2];
    for (i, who) in ["pursuer", "evader"].iter().enumerate() {
        let a = start
            .get(*who)
            .ok_or_else(|| Error::field(format!("start.{who}"), "missing"))?;
        let get = |k: &str| {
            let f = format!("start.{who}.{k}");
            number(a.get(k).ok_or_else(|| Error::field(&f, "missing"))?, &f)
        };
        flights[i] = Flight {
            pos: [get("x")?, get("y")?, get("z")?],
            speed: get("v")?,
            gamma: get("gamma")?,
            chi: get("chi")?,
        };
    }
    let model = match v.get("model").and_then(Value::as_str) {
        Some(m) => Some(m.parse()?),
        None => None,
    };
    let terminal = match v.get("terminal") {
        Some(Value::Array(a)) => {
            let s: Result<Vec<f64>, Error> = a
                .iter()
                .enumerate()
                .map(|(i, x)| number(x, &format!("terminal.s{}", i + 1)))
                .collect();
            let s: [f64; 7] = s?
                .try_into()
                .map_err(|_| Error::field("terminal", "needs seven numbers S1..S7"))?;
            Some(TerminalParams::new(s))
        }
        _ => None,
    };
    let duration = match v.get("duration") {
        Some(d) => Some(number(d, "duration")?),
        None => None,
    };
    Ok(Initial {
        flights,
        model,
        terminal,
        duration,
        scenario: Scenario::default(),
    })
}
