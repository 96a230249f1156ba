//! The command line's settings as parsed ([`Overrides`]: every field optional, nothing
//! validated) and the validated jobs they make with a scenario file ([`BackwardJob`],
//! [`PlotJob`]); the recording's and the figure's options.

use std::path::PathBuf;

use dogfight_core::model::{AnyModel, ModelKind, SpeedsFrom};
use dogfight_core::solve::backward::BackwardOptions;
use dogfight_core::{Error, GameParams, TerminalParams, TerminalState};

use crate::acmi::{AcmiError, AcmiOptions};
use crate::plot::{PlotError, PlotOptions, Space};

/// Command-line settings as parsed, ripgrep's "low-level arguments": every field optional,
/// nothing validated. Each one given wins over the scenario file. [`Scenario::resolve_backward`](crate::scenario::Scenario::resolve_backward),
/// [`Initial::resolve_engage`](crate::initial::Initial::resolve_engage),
/// [`Initial::resolve_solve`](crate::initial::Initial::resolve_solve) and
/// [`SweepJob::resolve`](crate::sweep::SweepJob::resolve) merge them with the file (through [`Scenario::params_with`](crate::scenario::Scenario::params_with) and
/// [`Scenario::engage_options_with`](crate::scenario::Scenario::engage_options_with), the only places where flags meet the file) and validate
/// the result into a job, once, before any work. No command edits a [`Scenario`](crate::scenario::Scenario).
#[derive(Debug, Clone, Default)]
pub struct Overrides {
    /// `--model`.
    pub model: Option<String>,
    /// `--terminal S1,...,S7` (ft/s, rad).
    pub terminal: Option<Vec<f64>>,
    /// `--duration`, s of backward integration.
    pub duration: Option<f64>,
    /// `--clmax`: C_Lmax of both aircraft.
    pub clmax: Option<f64>,
    /// `--sample-dt`: record the backward path every DT s instead of at every step.
    pub sample_dt: Option<f64>,
    /// `--through-capture-sphere`.
    pub through_capture_sphere: bool,
    /// `--pursuer`: the pursuer's law.
    pub pursuer: Option<String>,
    /// `--evader`: the evader's law.
    pub evader: Option<String>,
    /// `--dt`: s between control updates.
    pub dt: Option<f64>,
    /// `--max-time`: longest engagement (or solve), s.
    pub max_time: Option<f64>,
    /// `--fallback` of `simulate`: "default" or "none".
    pub fallback: Option<String>,
    /// `--max-iterations` of `solve`.
    pub max_iterations: Option<usize>,
    /// `--deadline` of `solve`: an optional wall-clock guard, s.
    pub deadline: Option<f64>,
    /// `--ranges FILE` of a sweep.
    pub ranges: Option<PathBuf>,
    /// `--shard i/n` of a sweep.
    pub shard: Option<String>,
    /// `--random N` of a sweep.
    pub random: Option<u64>,
    /// `--seed` of a sweep (default 1).
    pub seed: Option<u64>,
    /// `--threads` of a sweep.
    pub threads: Option<usize>,
    /// `--out` of a sweep.
    pub out: Option<PathBuf>,
    /// `--resume` of a sweep.
    pub resume: bool,
    /// `--acmi` and its reference point.
    pub acmi: AcmiOverrides,
}

/// `--terminal S1,...,S7` as typed: seven numbers (checked with the job).
pub fn parse_terminal(cells: &[String]) -> Result<Vec<f64>, Error> {
    let number = |(i, v): (usize, &String)| {
        v.trim().parse::<f64>().map_err(|_| {
            Error::field(
                format!("terminal.s{}", i + 1),
                format!("'{v}' is not a number (expected --terminal S1,...,S7)"),
            )
        })
    };
    cells.iter().enumerate().map(number).collect()
}

/// `--acmi FILE` (whether one is given) and `--acmi-latitude/-longitude/-altitude`.
#[derive(Debug, Clone, Copy, Default)]
pub struct AcmiOverrides {
    /// Whether a recording is asked for.
    pub file: bool,
    /// Degrees north.
    pub latitude_deg: Option<f64>,
    /// Degrees east.
    pub longitude_deg: Option<f64>,
    /// ft.
    pub altitude_ft: Option<f64>,
}

impl AcmiOverrides {
    /// The validated reference point when a recording is asked for, `None` otherwise; a
    /// reference point without a recording is an error.
    pub fn resolve(&self) -> Result<Option<AcmiOptions>, Error> {
        let d = AcmiOptions::default();
        let o = AcmiOptions {
            latitude_deg: self.latitude_deg.unwrap_or(d.latitude_deg),
            longitude_deg: self.longitude_deg.unwrap_or(d.longitude_deg),
            altitude_offset_ft: self.altitude_ft.unwrap_or(d.altitude_offset_ft),
        };
        o.validate().map_err(|e| match e {
            AcmiError::InvalidField { field, reason } => Error::field(field, reason),
            other => Error::field("acmi", other.to_string()),
        })?;
        let placed = self.latitude_deg.is_some()
            || self.longitude_deg.is_some()
            || self.altitude_ft.is_some();
        match (self.file, placed) {
            (true, _) => Ok(Some(o)),
            (false, false) => Ok(None),
            (false, true) => Err(Error::field(
                "acmi",
                "--acmi-latitude/--acmi-longitude/--acmi-altitude need --acmi FILE",
            )),
        }
    }
}

/// `dogfight plot`'s flags as parsed.
#[derive(Debug, Clone, Default)]
pub struct PlotOverrides {
    /// The CSV of `backward --csv` or `simulate --csv`.
    pub file: PathBuf,
    /// `--out`: .svg or .png (default beside `file`, `FILE_real.svg` or `FILE_relative.svg`).
    pub out: Option<PathBuf>,
    /// `--space`: real or relative.
    pub space: String,
    /// `--axes`: equal or fill.
    pub axes: String,
    /// `--azimuth`, degrees.
    pub azimuth_deg: Option<f64>,
    /// `--elevation`, degrees.
    pub elevation_deg: Option<f64>,
    /// `--title`.
    pub title: Option<String>,
    /// `--label KEY=VALUE`, each.
    pub labels: Vec<String>,
    /// `--capture-radius`, ft.
    pub capture_radius: Option<f64>,
}

/// A validated figure: the CSV to read, the file to write and how to draw it.
#[derive(Debug, Clone)]
pub struct PlotJob {
    /// The CSV.
    pub file: PathBuf,
    /// The figure's file.
    pub out: PathBuf,
    /// PNG (else SVG), from `out`'s extension.
    pub png: bool,
    /// The drawing options.
    pub options: PlotOptions,
}

impl PlotOverrides {
    /// Validates the flags into a figure job; errors name the flag.
    pub fn resolve(&self) -> Result<PlotJob, PlotError> {
        let flag = |e: PlotError| PlotError::Option(format!("--{e}"));
        let space: Space = self.space.parse().map_err(flag)?;
        let mut labels = Vec::with_capacity(self.labels.len());
        for l in &self.labels {
            match l.split_once('=') {
                Some((k, v)) if !k.trim().is_empty() => {
                    labels.push((k.trim().to_string(), v.trim().to_string()))
                }
                _ => {
                    return Err(PlotError::Option(format!(
                        "--label: '{l}' is not KEY=VALUE (e.g. --label S1=1200)"
                    )))
                }
            }
        }
        let d = PlotOptions::default();
        let options = PlotOptions {
            space,
            azimuth_deg: self.azimuth_deg.unwrap_or(d.azimuth_deg),
            elevation_deg: self.elevation_deg.unwrap_or(d.elevation_deg),
            title: self.title.clone(),
            labels,
            axes: self.axes.parse().map_err(flag)?,
            capture_radius: self.capture_radius.unwrap_or(d.capture_radius),
            ..d
        };
        options.validate().map_err(flag)?;
        let out = self.out.clone().unwrap_or_else(|| {
            let stem = self.file.file_stem().map(|s| s.to_string_lossy());
            let stem = stem.unwrap_or_else(|| "plot".into());
            self.file
                .with_file_name(format!("{stem}_{}.svg", space.name()))
        });
        let png = match out.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("svg") => false,
            Some(e) if e.eq_ignore_ascii_case("png") => true,
            _ => {
                return Err(PlotError::Option(format!(
                    "--out: '{}' does not end in .svg or .png",
                    out.display()
                )))
            }
        };
        Ok(PlotJob {
            file: self.file.clone(),
            out,
            png,
            options,
        })
    }
}

/// A validated backward job (`backward`, `runs`): the minimax path from S1..S7.
#[derive(Debug, Clone)]
pub struct BackwardJob {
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
    /// The ACMI reference point, when a recording is asked for.
    pub acmi: Option<AcmiOptions>,
}

impl BackwardJob {
    /// The terminal state of S1..S7 on the capture sphere (Eqs 4-82..4-93).
    pub fn terminal_state(&self) -> TerminalState {
        self.terminal.terminal_state(self.params.capture_radius)
    }

    /// The model, its zero-g speeds and vectogram forces taken from the terminal state `t`
    /// (the rule of [`dogfight_core::model::kind`]).
    pub fn build_model(&self, t: &TerminalState) -> AnyModel {
        self.model.build(&self.params, SpeedsFrom::Terminal(t))
    }
}
