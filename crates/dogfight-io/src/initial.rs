//! The `--initial FILE` of `simulate`: either the JSON that `backward --json` prints (its
//! `start` object is the initial state; `model`, `terminal` and `duration` come along, for
//! open-loop replay and the vectogram force), or a scenario TOML with `[initial.pursuer]` and
//! `[initial.evader]`.

use std::path::Path;

use dogfight_core::model::{AnyModel, ModelKind, SpeedsFrom};
use dogfight_core::registry;
use dogfight_core::solve::backward::{BackwardOptions, Limits, Record};
use dogfight_core::solve::engage::EngageOptions;
use dogfight_core::{Error, Flight, GameParams, TerminalParams, TerminalState};
use serde_json::Value;

use crate::acmi::AcmiOptions;
use crate::scenario::{Overrides, Scenario, ScenarioError};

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
    let text = crate::input::read_text(path, crate::input::MAX_INPUT_BYTES).map_err(|source| {
        ScenarioError::Io {
            path: name.clone(),
            source,
        }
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
    let model = match v.get("model") {
        Some(Value::String(m)) => Some(m.parse()?),
        None | Some(Value::Null) => None,
        Some(other) => {
            return Err(Error::field(
                "model",
                format!(
                    "must be a model name (standard, zero-g or vectogram), got {}",
                    crate::input::clip(&other.to_string(), 60)
                ),
            ))
        }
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
        None | Some(Value::Null) => None,
        Some(other) => {
            return Err(Error::field(
                "terminal",
                format!(
                    "must be the seven numbers S1..S7, got {}",
                    crate::input::clip(&other.to_string(), 60)
                ),
            ))
        }
    };
    let duration = match v.get("duration") {
        None | Some(Value::Null) => None,
        Some(d) => Some(number(d, "duration")?),
    };
    // What the backward run was made with (`output::add_replay_settings`), under a
    // scenario's keys: the replay flies the same game.
    fn section<T: serde::de::DeserializeOwned>(v: &Value, key: &str) -> Result<Option<T>, Error> {
        match v.get(key) {
            None | Some(Value::Null) => Ok(None),
            Some(s) => serde_json::from_value(s.clone())
                .map(Some)
                .map_err(|e| Error::field(key, crate::input::clip(&e.to_string(), 120))),
        }
    }
    let scenario = Scenario {
        game: section(v, "game")?,
        pursuer: section(v, "pursuer")?,
        evader: section(v, "evader")?,
        integrator: section(v, "integrator")?,
        limits: section(v, "limits")?,
        ..Scenario::default()
    };
    Ok(Initial {
        flights,
        model,
        terminal,
        duration,
        scenario,
    })
}

/// A validated forward engagement (`simulate`).
#[derive(Debug, Clone)]
pub struct EngageJob {
    /// Which model.
    pub model: ModelKind,
    /// Aircraft and game constants.
    pub params: GameParams,
    /// `[pursuer, evader]` at t = 0 (checked against the model when the problem is built).
    pub flights: [Flight; 2],
    /// The pursuer's and the evader's laws, each one that fits the model.
    pub laws: [String; 2],
    /// Update interval, duration, integrator and limits.
    pub options: EngageOptions,
    /// The integrator settings and limits of the backward run an `open-loop` law replays
    /// (the file's).
    pub backward: BackwardOptions,
    /// S1..S7 of the backward run the start came from (`backward --json`).
    pub terminal: Option<TerminalParams>,
    /// The duration of that run, s.
    pub duration: Option<f64>,
    /// The ACMI reference point, when a recording is asked for.
    pub acmi: Option<AcmiOptions>,
    /// `fallback = "none"`: stop the engagement at the first update where a law needs its
    /// fallback, instead of flying it.
    pub stop_on_fallback: bool,
}

impl EngageJob {
    /// The terminal state of the backward run the start came from, if known.
    pub fn terminal_state(&self) -> Option<TerminalState> {
        self.terminal
            .map(|t| t.terminal_state(self.params.capture_radius))
    }

    /// The model. Its zero-g speeds and vectogram forces come from the terminal state when the
    /// start came from a backward run with known S1..S7 (so that the engagement flies the
    /// model the start was computed with), else from the start (the rule of
    /// [`dogfight_core::model::kind`]).
    pub fn build_model(&self) -> AnyModel {
        match self.terminal_state() {
            Some(t) => self.model.build(&self.params, SpeedsFrom::Terminal(&t)),
            None => self
                .model
                .build(&self.params, SpeedsFrom::Start(&self.flights)),
        }
    }

    /// For an `open-loop` law: the terminal state, duration and options of the backward run
    /// it replays (both known: checked when the job was built), recorded every 0.01 s and
    /// through the capture sphere so that the replay covers the whole engagement.
    pub fn replay(&self) -> Option<(TerminalState, f64, BackwardOptions)> {
        let opts = BackwardOptions {
            record: Record::Every(0.01),
            through_capture_sphere: true,
            ..self.backward
        };
        Some((self.terminal_state()?, self.duration?, opts))
    }
}

/// A validated shooting job (`solve`, standard model only).
#[derive(Debug, Clone)]
pub struct SolveJob {
    /// Aircraft and game constants.
    pub params: GameParams,
    /// `[pursuer, evader]` at t = 0.
    pub flights: [Flight; 2],
    /// Domain limits of the paths.
    pub limits: Limits,
    /// `--deadline`: the optional wall-clock guard, s (positive, finite; at most an hour).
    pub deadline: Option<f64>,
    /// `--max-iterations` (at least 1).
    pub max_iterations: Option<usize>,
}

impl Initial {
    /// Validates the file merged with `o` into an engagement: the model (`--model`, else the
    /// file's, else standard), both laws (flags, else `[strategy]`) fitting it, the options,
    /// and the backward run an `open-loop` law replays.
    pub fn resolve_engage(&self, o: &Overrides) -> Result<EngageJob, Error> {
        let s = &self.scenario;
        s.check()?;
        let params = s.params_with(o);
        params.validate()?;
        let model: ModelKind = match &o.model {
            Some(m) => m.parse()?,
            None => self.model.unwrap_or(ModelKind::Standard),
        };
        self.check_replay_flags(o, model)?;
        let strat = s.strategy.clone().unwrap_or_default();
        let mut laws = [String::new(), String::new()];
        for (slot, (flag, file, field)) in laws.iter_mut().zip([
            (&o.pursuer, strat.pursuer, "pursuer"),
            (&o.evader, strat.evader, "evader"),
        ]) {
            *slot = flag.clone().or(file).ok_or_else(|| {
                Error::field(
                    field,
                    format!("no strategy given (--{field} NAME or [strategy] {field})"),
                )
            })?;
        }
        for (name, field) in laws.iter().zip(["pursuer", "evader"]) {
            registry::check_fits(name, model, field)?;
        }
        let options = s.engage_options_with(o);
        options.validate()?;
        let acmi = o.acmi.resolve()?;
        let stop_on_fallback = match o.fallback.as_deref().or(strat.fallback.as_deref()) {
            None | Some("default") => false,
            Some("none") => true,
            Some(other) => {
                return Err(Error::field(
                    "fallback",
                    format!("'{}' is not default or none", crate::input::clip(other, 40)),
                ))
            }
        };
        for (name, field) in laws.iter().zip(["pursuer", "evader"]) {
            if name == "open-loop" && (self.terminal.is_none() || self.duration.is_none()) {
                return Err(Error::field(
                    field,
                    "open-loop replays a backward solution: give --initial the JSON of \
                     `dogfight backward --json` (its terminal parameters and duration are used)",
                ));
            }
        }
        Ok(EngageJob {
            model,
            params,
            flights: self.flights,
            laws,
            options,
            backward: s.backward_options(),
            terminal: self.terminal,
            duration: self.duration,
            acmi,
            stop_on_fallback,
        })
    }

    /// A flag that contradicts the backward run the start came from (`backward --json`) is
    /// refused rather than silently flying another game: `--model` other than the run's, and
    /// `--clmax` other than the run's C_Lmax (when the file records it).
    fn check_replay_flags(&self, o: &Overrides, model: ModelKind) -> Result<(), Error> {
        if self.terminal.is_none() {
            return Ok(());
        }
        if let (Some(m), Some(run)) = (&o.model, self.model) {
            if model != run {
                return Err(Error::field(
                    "--model",
                    format!(
                        "{m} contradicts the backward run's model ({run}) the start comes from; \
                         drop --model, or compute the start with that model"
                    ),
                ));
            }
        }
        if let Some(c) = o.clmax {
            let file = [&self.scenario.pursuer, &self.scenario.evader]
                .map(|a| a.as_ref().and_then(|a| a.cl_max));
            if let [Some(p), Some(e)] = file {
                if c != p || c != e {
                    return Err(Error::field(
                        "--clmax",
                        format!(
                            "{} contradicts the backward run's C_Lmax (pursuer {}, evader {}); \
                             drop --clmax, or compute the start with it",
                            dogfight_core::error::num(c),
                            dogfight_core::error::num(p),
                            dogfight_core::error::num(e)
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Validates the file merged with `o` into a shooting job (the standard model only).
    pub fn resolve_solve(&self, o: &Overrides) -> Result<SolveJob, Error> {
        let named = match &o.model {
            Some(m) => Some(m.parse()?),
            None => self.model,
        };
        if let Some(m) = named.filter(|m| *m != ModelKind::Standard) {
            return Err(Error::field(
                "model",
                format!("solve is for the standard model, the file names {m}"),
            ));
        }
        self.scenario.check()?;
        let params = self.scenario.params_with(o);
        params.validate()?;
        if let Some(t) = o.deadline.filter(|t| !(t.is_finite() && *t > 0.0)) {
            return Err(Error::field(
                "deadline",
                format!("must be positive, got {}", dogfight_core::error::num(t)),
            ));
        }
        if o.max_iterations == Some(0) {
            return Err(Error::field("max_iterations", "must be at least 1"));
        }
        Ok(SolveJob {
            params,
            flights: self.flights,
            limits: self.scenario.backward_options().limits,
            deadline: o.deadline.map(|t| t.min(3600.0)),
            max_iterations: o.max_iterations,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn initial(terminal: Option<TerminalParams>) -> Initial {
        let f = |x: f64, speed: f64| Flight {
            pos: [x, 0.0, 0.0],
            speed,
            gamma: 0.0,
            chi: 0.0,
        };
        Initial {
            flights: [f(0.0, 900.0), f(9000.0, 800.0)],
            model: Some(ModelKind::Vectogram),
            terminal,
            duration: terminal.map(|_| 10.0),
            scenario: Scenario::default(),
        }
    }

    fn laws(names: [&str; 2]) -> Overrides {
        Overrides {
            pursuer: Some(names[0].into()),
            evader: Some(names[1].into()),
            ..Overrides::default()
        }
    }

    #[test]
    fn the_vectogram_force_comes_from_t_f_when_s_is_known_else_from_the_start() {
        let run1 = TerminalParams::new([1200.0, 0.001, 0.001, 0.001, 1100.0, -0.001, -0.001]);
        let o = laws(["vectogram", "vectogram"]);
        let force = |i: &Initial| match i.resolve_engage(&o).unwrap().build_model() {
            AnyModel::Vectogram(v) => v.force,
            other => panic!("{other:?}"),
        };
        let a = GameParams::default().pursuer;
        let k = a.k_d * a.cl_max;
        // F = k_D V^2 C_Lmax (Eq. 6-99): at S1, S5 = 1200, 1100 ft/s, or at 900, 800 ft/s.
        let f = force(&initial(Some(run1)));
        assert!(
            (f[0] - k * 1200.0 * 1200.0).abs() < 1e-9 && (f[1] - k * 1100.0 * 1100.0).abs() < 1e-9
        );
        let f = force(&initial(None));
        assert!((f[0] - k * 900.0 * 900.0).abs() < 1e-9 && (f[1] - k * 800.0 * 800.0).abs() < 1e-9);
    }

    #[test]
    fn laws_are_checked_against_the_model_and_open_loop_needs_a_backward_run() {
        let i = initial(None);
        let e = i
            .resolve_engage(&laws(["pseudo", "vectogram"]))
            .unwrap_err();
        assert!(
            e.to_string()
                .starts_with("pursuer: strategy 'pseudo' does not fit"),
            "{e}"
        );
        let e = i
            .resolve_engage(&laws(["vectogram", "open-loop"]))
            .unwrap_err();
        assert!(
            e.to_string().starts_with("evader: open-loop replays"),
            "{e}"
        );
        let run = initial(Some(TerminalParams::new([
            1200.0, 0.0, 0.0, 0.0, 1100.0, 0.0, 0.0,
        ])));
        let job = run
            .resolve_engage(&laws(["open-loop", "open-loop"]))
            .unwrap();
        assert_eq!(job.replay().map(|r| r.1), Some(10.0));
        assert_eq!(job.replay().map(|r| r.2.record), Some(Record::Every(0.01)));
        let e = i.resolve_engage(&Overrides::default()).unwrap_err();
        assert!(e.to_string().contains("--pursuer NAME"), "{e}");
    }
}
