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
use dogfight_core::solve::backward::{BackwardOptions, Limits, Record};
use dogfight_core::solve::engage::EngageOptions;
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
    /// A command-line setting is out of range.
    #[error("{0}")]
    Flag(Error),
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
    /// What a law does where it has no answer (`optimal` without a converged solve, the
    /// vectogram-based laws without a valid root of 6-95): "default", its documented
    /// fallback (flagged in the outputs), or "none", which stops the engagement there.
    pub fallback: Option<String>,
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

pub use crate::overrides::{
    parse_terminal, AcmiOverrides, BackwardJob, Overrides, PlotJob, PlotOverrides,
};

impl Scenario {
    /// Reads and parses a file.
    pub fn from_file(path: &Path) -> Result<Scenario, ScenarioError> {
        let name = path.display().to_string();
        let text =
            crate::input::read_text(path, crate::input::MAX_INPUT_BYTES).map_err(|source| {
                ScenarioError::Io {
                    path: name.clone(),
                    source,
                }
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

    /// Validates the file merged with `o` into a backward job; `source` labels errors (the
    /// file's name, or "command line").
    pub fn resolve_backward(
        &self,
        source: &str,
        o: &Overrides,
    ) -> Result<BackwardJob, ScenarioError> {
        let mut job = self
            .validate_backward(o)
            .map_err(|e| ScenarioError::Invalid {
                path: source.to_string(),
                source: e,
            })?;
        job.acmi = o.acmi.resolve().map_err(ScenarioError::Flag)?;
        Ok(job)
    }

    fn validate_backward(&self, o: &Overrides) -> Result<BackwardJob, Error> {
        self.check()?;
        let model: ModelKind = match o.model.as_ref().or(self.model.as_ref()) {
            Some(m) => m.parse()?,
            None => {
                return Err(Error::field(
                    "model",
                    "missing (standard, zero-g or vectogram)",
                ))
            }
        };
        let duration = o
            .duration
            .or(self.duration)
            .ok_or_else(|| Error::field("duration", "missing"))?;
        let s = o
            .terminal
            .as_ref()
            .or(self.terminal.as_ref())
            .ok_or_else(|| Error::field("terminal", "missing (seven numbers S1..S7)"))?;
        let s: [f64; 7] = s.as_slice().try_into().map_err(|_| {
            Error::field(
                "terminal",
                format!("needs exactly seven numbers S1..S7, got {}", s.len()),
            )
        })?;
        let terminal = TerminalParams::new(s);
        terminal.validate()?;
        let params = self.params_with(o);
        params.validate()?;
        let mut options = self.backward_options();
        options.ode.validate()?;
        options.limits.validate()?;
        if let Some(dt) = o.sample_dt {
            use dogfight_core::error::num;
            use dogfight_core::solve::limits::MAX_SAMPLES;
            if !(dt.is_finite() && dt > 0.0) {
                return Err(Error::field(
                    "--sample-dt",
                    format!("must be a positive number of seconds, got {}", num(dt)),
                ));
            }
            let n = duration / dt;
            if n > MAX_SAMPLES {
                return Err(Error::field(
                    "--sample-dt",
                    format!(
                        "duration / sample-dt = {} s / {} s = {} samples, more than \
                         {MAX_SAMPLES:e}; use a larger --sample-dt or a shorter --duration",
                        num(duration),
                        num(dt),
                        num(n.ceil())
                    ),
                ));
            }
            options.record = Record::Every(dt);
        }
        options.through_capture_sphere |= o.through_capture_sphere;
        Ok(BackwardJob {
            model,
            params,
            terminal,
            duration,
            options,
            acmi: None,
        })
    }

    /// Checks what the file says in its own terms, before it is merged with the flags and
    /// converted: `limits.max_abs_gamma_deg` in degrees, the `[integrator]` tolerances in the
    /// ranges where they mean something, and `[initial]` (finite numbers, positions within
    /// [`dogfight_core::geom::MAX_POSITION`], positive speeds, |gamma| below 90 degrees)
    /// whichever command reads the file.
    pub fn check(&self) -> Result<(), Error> {
        if let Some(g) = self.limits.as_ref().and_then(|l| l.max_abs_gamma_deg) {
            if !(g.is_finite() && g > 0.0 && g < 90.0) {
                return Err(Error::field(
                    "limits.max_abs_gamma_deg",
                    format!(
                        "must be between 0 and 90 degrees (exclusive), got {} degrees",
                        dogfight_core::error::num(g)
                    ),
                ));
            }
        }
        dogfight_core::solve::limits::check_tolerances(&self.backward_options().ode)?;
        if let Some(init) = &self.initial {
            for (who, f) in [("pursuer", &init.pursuer), ("evader", &init.evader)] {
                check_flight_section(who, f)?;
            }
        }
        Ok(())
    }

    /// The game constants with `--clmax` for both aircraft (not yet validated).
    pub fn params_with(&self, o: &Overrides) -> GameParams {
        let p = self.game_params();
        match o.clmax {
            Some(c) => p.with_cl_max(c),
            None => p,
        }
    }

    /// The engagement options: `--dt` and `--max-time`, else the file's `dt` and `max_time`,
    /// else the defaults; the file's limits and integrator tolerances (its step limit is not
    /// used). Not yet validated.
    pub fn engage_options_with(&self, o: &Overrides) -> EngageOptions {
        let d = EngageOptions::default();
        let b = self.backward_options();
        let mut e = EngageOptions {
            dt: o.dt.or(self.dt).unwrap_or(d.dt),
            max_time: o.max_time.or(self.max_time).unwrap_or(d.max_time),
            limits: b.limits,
            ..d
        };
        e.ode.rtol = b.ode.rtol;
        e.ode.atol = b.ode.atol;
        e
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

/// `[initial.WHO]` checked key by key (ft, ft/s, radians).
fn check_flight_section(who: &str, f: &FlightSection) -> Result<(), Error> {
    use dogfight_core::error::num;
    let max = dogfight_core::geom::MAX_POSITION;
    for (k, v) in [("x", f.x), ("y", f.y), ("z", f.z)] {
        if !(v.is_finite() && v.abs() <= max) {
            return Err(Error::field(
                format!("initial.{who}.{k}"),
                format!(
                    "must be a number of ft within +-{}, got {}",
                    num(max),
                    num(v)
                ),
            ));
        }
    }
    if !(f.v.is_finite() && f.v > 0.0) {
        return Err(Error::field(
            format!("initial.{who}.v"),
            format!("must be a positive speed in ft/s, got {}", num(f.v)),
        ));
    }
    if !(f.gamma.is_finite() && f.gamma.abs() < std::f64::consts::FRAC_PI_2) {
        return Err(Error::field(
            format!("initial.{who}.gamma"),
            format!(
                "must be below 90 degrees in magnitude (radians, |gamma| < 1.5708), got {}",
                num(f.gamma)
            ),
        ));
    }
    if !f.chi.is_finite() {
        return Err(Error::field(
            format!("initial.{who}.chi"),
            format!("must be a finite number of radians, got {}", num(f.chi)),
        ));
    }
    Ok(())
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
    let s = s
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && *l != "|")
        .collect::<Vec<_>>()
        .join(" ");
    // toml quotes the offending line: cut it (a 50 MB string is not echoed).
    crate::input::clip(&s, 200)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::acmi::AcmiOptions;

    const FILE: &str = "model = \"zero-g\"\nduration = 4.0\ndt = 0.05\n\
        terminal = [1200, 0.1, 0.1, 0.1, 1100, -0.1, -0.1]\n[evader]\ncl_max = 0.7\n\
        [integrator]\nrtol = 1e-9\nmax_steps = 7\n";

    #[test]
    fn flags_win_over_the_file() {
        let s = Scenario::from_toml(FILE, "s.toml").unwrap();
        let job = s.resolve_backward("s.toml", &Overrides::default()).unwrap();
        assert_eq!(job.model, ModelKind::ZeroG);
        assert_eq!((job.duration, job.params.evader.cl_max), (4.0, 0.7));
        assert_eq!(
            job.params.pursuer.cl_max,
            GameParams::default().pursuer.cl_max
        );
        assert_eq!(job.options.ode.rtol, 1e-9);
        let o = Overrides {
            model: Some("vectogram".into()),
            duration: Some(2.0),
            clmax: Some(0.8),
            sample_dt: Some(0.5),
            ..Overrides::default()
        };
        let job = s.resolve_backward("s.toml", &o).unwrap();
        assert_eq!(job.model, ModelKind::Vectogram);
        assert_eq!(job.duration, 2.0);
        assert_eq!(
            [job.params.pursuer.cl_max, job.params.evader.cl_max],
            [0.8; 2]
        );
        assert_eq!(job.options.record, Record::Every(0.5));
        // A bad flag is named, with the source it was merged into.
        let o = Overrides {
            clmax: Some(-1.0),
            ..Overrides::default()
        };
        let e = s.resolve_backward("s.toml", &o).unwrap_err().to_string();
        assert!(e.starts_with("s.toml: pursuer.cl_max"), "{e}");
    }

    #[test]
    fn engage_options_take_the_file_s_settings_under_the_flags() {
        let s = Scenario::from_toml(FILE, "s.toml").unwrap();
        let e = s.engage_options_with(&Overrides::default());
        assert_eq!(
            (e.dt, e.max_time),
            (0.05, EngageOptions::default().max_time)
        );
        assert_eq!(e.ode.rtol, 1e-9);
        // The file's step limit is for backward paths only.
        assert_eq!(e.ode.max_steps, EngageOptions::default().ode.max_steps);
        let o = Overrides {
            dt: Some(0.2),
            max_time: Some(9.0),
            ..Overrides::default()
        };
        let e = s.engage_options_with(&o);
        assert_eq!((e.dt, e.max_time), (0.2, 9.0));
    }

    #[test]
    fn the_acmi_reference_point_needs_a_recording() {
        let none = AcmiOverrides::default();
        assert_eq!(none.resolve(), Ok(None));
        let file = AcmiOverrides { file: true, ..none };
        assert_eq!(file.resolve(), Ok(Some(AcmiOptions::default())));
        let placed = AcmiOverrides {
            latitude_deg: Some(10.0),
            ..none
        };
        assert!(placed
            .resolve()
            .unwrap_err()
            .to_string()
            .contains("need --acmi FILE"));
        let bad = AcmiOverrides {
            latitude_deg: Some(95.0),
            ..file
        };
        assert!(bad
            .resolve()
            .unwrap_err()
            .to_string()
            .starts_with("acmi.latitude"));
    }
}
