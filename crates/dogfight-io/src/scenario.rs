//! Scenario TOML files: parsed strictly (unknown keys are errors), then validated.
//!
//! ```toml
//! model = "standard"            # standard | zero-g | vectogram
//! duration = 10.0               # s of backward integration
//! terminal = [1200.0, 0.001, 0.001, 0.001, 1100.0, -0.001, -0.001]   # S1..S7 (ft/s, rad)
//!
//! [game]
//! g = 32.174                    # ft/s^2
//! capture_radius = 5000.0       # ft
//!
//! [pursuer]                     # any subset; defaults are Appendix C's with C_Lmax = 0.75
//! k_t = 13.416
//! k_d = 0.0002
//! k_0 = 0.04
//! k_i = 0.2
//! cl_max = 0.75
//! force = 216.0                 # vectogram F; default k_D S1^2 C_Lmax (Eq. 6-99)
//!
//! [evader]
//! cl_max = 0.75
//!
//! [integrator]
//! rtol = 1e-10
//! atol = 1e-12
//! max_steps = 100000
//!
//! [limits]
//! max_speed = 3000.0            # ft/s
//! min_speed = 10.0              # ft/s
//! max_abs_gamma_deg = 89.9      # degrees
//! ```
//!
//! For `simulate`, a scenario holds the initial state instead of (or beside) the terminal one:
//!
//! ```toml
//! model = "standard"
//! dt = 0.01                     # s between control updates
//! max_time = 60.0               # s
//! [strategy]
//! pursuer = "pseudo"
//! evader = "pseudo"
//! [initial.pursuer]             # ft, ft/s, radians
//! x = 0.0
//! y = 0.0
//! z = 0.0
//! v = 1200.0
//! gamma = 0.0
//! chi = 0.0
//! [initial.evader]
//! x = 9000.0
//! y = 2000.0
//! z = 500.0
//! v = 1100.0
//! gamma = 0.0
//! chi = 0.5
//! ```

use std::path::Path;

use dogfight_core::model::ModelKind;
use dogfight_core::ode;
use dogfight_core::solve::backward::{BackwardOptions, Limits};
use dogfight_core::{Aircraft, Error, Flight, GameParams, TerminalParams};
use serde::Deserialize;

/// Why a scenario could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not valid TOML or has unknown or mistyped keys.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: String,
        /// toml's message, folded onto one line.
        message: String,
    },
    /// A value is out of range.
    #[error("{path}: {source}")]
    Invalid {
        /// The file.
        path: String,
        /// The field and reason.
        source: Error,
    },
}

/// The raw file: every key optional, unknown keys rejected.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Model name.
    pub model: Option<String>,
    /// Backward duration, s.
    pub duration: Option<f64>,
    /// S1..S7.
    pub terminal: Option<Vec<f64>>,
    /// g and R.
    pub game: Option<GameSection>,
    /// Pursuer constants.
    pub pursuer: Option<AircraftSection>,
    /// Evader constants.
    pub evader: Option<AircraftSection>,
    /// Integrator settings.
    pub integrator: Option<IntegratorSection>,
    /// Domain limits of paths.
    pub limits: Option<LimitsSection>,
    /// `simulate`: both aircraft's initial flight conditions.
    pub initial: Option<InitialSection>,
    /// `simulate`: the strategies by name.
    pub strategy: Option<StrategySection>,
    /// `simulate`: control update interval, s.
    pub dt: Option<f64>,
    /// `simulate`: longest engagement, s.
    pub max_time: Option<f64>,
}

/// `[initial]`: `[initial.pursuer]` and `[initial.evader]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSection {
    /// The pursuer at t = 0.
    pub pursuer: FlightSection,
    /// The evader at t = 0.
    pub evader: FlightSection,
}

/// One aircraft's flight condition: ft, ft/s, radians.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlightSection {
    /// ft.
    pub x: f64,
    /// ft.
    pub y: f64,
    /// ft (up).
    pub z: f64,
    /// Speed, ft/s.
    pub v: f64,
    /// Flight-path angle, rad.
    pub gamma: f64,
    /// Heading, rad.
    pub chi: f64,
}

impl FlightSection {
    /// As a core flight condition.
    pub fn flight(&self) -> Flight {
        Flight {
            pos: [self.x, self.y, self.z],
            speed: self.v,
            gamma: self.gamma,
            chi: self.chi,
        }
    }
}

/// `[strategy]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrategySection {
    /// The pursuer's law.
    pub pursuer: Option<String>,
    /// The evader's law.
    pub evader: Option<String>,
}

/// `[game]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameSection {
    /// ft/s^2.
    pub g: Option<f64>,
    /// ft.
    pub capture_radius: Option<f64>,
}

/// `[pursuer]` / `[evader]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AircraftSection {
    /// k_T.
    pub k_t: Option<f64>,
    /// k_D.
    pub k_d: Option<f64>,
    /// k_0.
    pub k_0: Option<f64>,
    /// k_I.
    pub k_i: Option<f64>,
    /// C_Lmax.
    pub cl_max: Option<f64>,
    /// Vectogram F.
    pub force: Option<f64>,
}

/// `[integrator]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegratorSection {
    /// Relative tolerance.
    pub rtol: Option<f64>,
    /// Absolute tolerance.
    pub atol: Option<f64>,
    /// Step limit.
    pub max_steps: Option<usize>,
}

/// `[limits]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsSection {
    /// ft/s.
    pub max_speed: Option<f64>,
    /// ft/s.
    pub min_speed: Option<f64>,
    /// Degrees.
    pub max_abs_gamma_deg: Option<f64>,
}

/// A validated backward job.
#[derive(Debug, Clone)]
pub struct BackwardScenario {
    /// Which model.
    pub model: ModelKind,
    /// Aircraft and game constants.
    pub params: GameParams,
    /// S1..S7.
    pub terminal: TerminalParams,
    /// Backward duration, s.
    pub duration: f64,
    /// Integration settings.
    pub options: BackwardOptions,
}

impl Scenario {
    /// Reads and parses a file.
    pub fn from_file(path: &Path) -> Result<Scenario, ScenarioError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: name.clone(),
            source,
        })?;
        Scenario::from_toml(&text, &name)
    }

    /// Parses TOML text; `name` labels errors.
    pub fn from_toml(text: &str, name: &str) -> Result<Scenario, ScenarioError> {
        toml::from_str(text).map_err(|e| ScenarioError::Parse {
            path: name.to_string(),
            message: one_line(&e.to_string()),
        })
    }

    /// Validates into a backward job. `name` labels errors.
    pub fn backward(&self, name: &str) -> Result<BackwardScenario, ScenarioError> {
        self.validate_backward()
            .map_err(|source| ScenarioError::Invalid {
                path: name.to_string(),
                source,
            })
    }

    fn validate_backward(&self) -> Result<BackwardScenario, Error> {
        let model: ModelKind = match &self.model {
            Some(m) => m.parse()?,
            None => {
                return Err(Error::field(
                    "model",
                    "missing (standard, zero-g or vectogram)",
                ))
            }
        };
        let duration = self
            .duration
            .ok_or_else(|| Error::field("duration", "missing"))?;
        let s = self
            .terminal
            .as_ref()
            .ok_or_else(|| Error::field("terminal", "missing (seven numbers S1..S7)"))?;
        let s: [f64; 7] = s.as_slice().try_into().map_err(|_| {
            Error::field(
                "terminal",
                format!("needs exactly seven numbers S1..S7, got {}", s.len()),
            )
        })?;
        let terminal = TerminalParams::new(s);
        terminal.validate()?;
        let params = self.game_params();
        params.validate()?;
        let options = self.backward_options();
        options.ode.validate()?;
        options.limits.validate()?;
        Ok(BackwardScenario {
            model,
            params,
            terminal,
            duration,
            options,
        })
    }

    /// The game constants, defaults where absent (not yet validated).
    pub fn game_params(&self) -> GameParams {
        let mut p = GameParams::default();
        if let Some(g) = &self.game {
            p.g = g.g.unwrap_or(p.g);
            p.capture_radius = g.capture_radius.unwrap_or(p.capture_radius);
        }
        apply_aircraft(&mut p.pursuer, self.pursuer.as_ref());
        apply_aircraft(&mut p.evader, self.evader.as_ref());
        p
    }

    /// The integration options, defaults where absent (not yet validated).
    pub fn backward_options(&self) -> BackwardOptions {
        let mut o = BackwardOptions::default();
        if let Some(i) = &self.integrator {
            o.ode = ode::Options {
                rtol: i.rtol.unwrap_or(o.ode.rtol),
                atol: i.atol.unwrap_or(o.ode.atol),
                max_steps: i.max_steps.unwrap_or(o.ode.max_steps),
                ..o.ode
            };
        }
        if let Some(l) = &self.limits {
            o.limits = Limits {
                max_speed: l.max_speed.unwrap_or(o.limits.max_speed),
                min_speed: l.min_speed.unwrap_or(o.limits.min_speed),
                max_abs_gamma: l
                    .max_abs_gamma_deg
                    .map(f64::to_radians)
                    .unwrap_or(o.limits.max_abs_gamma),
            };
        }
        o
    }
}

fn apply_aircraft(a: &mut Aircraft, s: Option<&AircraftSection>) {
    if let Some(s) = s {
        a.k_t = s.k_t.unwrap_or(a.k_t);
        a.k_d = s.k_d.unwrap_or(a.k_d);
        a.k_0 = s.k_0.unwrap_or(a.k_0);
        a.k_i = s.k_i.unwrap_or(a.k_i);
        a.cl_max = s.cl_max.unwrap_or(a.cl_max);
        a.force = s.force.or(a.force);
    }
}

/// Folds a multi-line message (toml's errors quote the offending line) onto one line.
fn one_line(s: &str) -> String {
    s.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && *l != "|")
        .collect::<Vec<_>>()
        .join(" ")
}
