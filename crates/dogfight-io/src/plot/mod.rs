//! Figures in the style of the thesis's Appendix C (Calcomp 3-D plots): both aircraft's paths
//! projected to 2-D, their ground tracks, lines from path to ground track every 0.4 s, each
//! axis drawn between that coordinate's minimum and maximum with the values printed, a label
//! block (space, model, S1..S7 or any `KEY = VALUE`), a legend, the start and capture points
//! marked, and a caption such as "Capture takes 10.1 secs". The pursuer is red and solid, the
//! evader blue and dashed ([`crate::style`]), and the legend says so.
//!
//! - [`read_trajectory_csv`] reads the CSV of `dogfight backward --csv` (t <= 0 from capture,
//!   costates, H) or `dogfight simulate --csv` (t >= 0 from the start, range, time-to-go),
//!   tells which from the header, and reports anything else as a [`PlotError`] naming the
//!   file, the line and the column.
//! - [`render_svg`] lays the figure out ([`Figure`]) and writes it as SVG by hand:
//!   deterministic (fixed number formatting, no timestamps), every element of the picture
//!   tagged with a `class` (`path pursuer`, `drop evader`, `ground pursuer`, `start evader`,
//!   `capture pursuer`, `origin pursuer`, `axis x`, `caption`, ...) so that tests can check
//!   structure.
//! - [`render_png`] rasterises that SVG with `resvg` and a bundled font (DejaVu Sans Mono, from
//!   the `dejavu` crate), so text renders the same on every machine whatever fonts it has.
//!   It needs the `png` cargo feature (on by default).
//! - [`appendix`] is the table of the thesis's Figs 3-30 (titles, captions, sources).
//!
//! **Text on the canvas.** Every text is measured in the font (monospaced: 1233/2048 em a
//! glyph) and kept on the page: the caption is centred on one line of 18 px where it fits,
//! else broken into two (at a sentence's end where it can), set smaller (down to 12 px) only
//! if two lines of 18 px are not enough; lines of the label block wrap inside the panel, and a
//! block too long for it ends "... N MORE LINES"; axis labels are kept off the panel and the
//! page's edges. The tests lay every text out with resvg and the bundled font to check it.
//!
//! Geometry ([`figure`], with the projection and the interpolated tracks beside it):
//! - **Projection**: orthographic, seen from azimuth `az` (measured in the x-y plane from +x
//!   toward +y) and elevation `el` above that plane; defaults -60 and 25 degrees (the viewer
//!   sits on the +x, -y side, a little above). z is up on the page.
//! - **Box**: each coordinate from its minimum to its maximum over what is drawn. An axis whose
//!   range is under 20 % of the largest (a path in a plane, or a vertical line) is widened
//!   symmetrically to 20 % of it (and every range to at least 1 ft), so nothing divides by zero
//!   and the figure keeps its depth. The header prints the data's XMAX..ZMIN (ft, as its note
//!   says); the axis ends print the box's, which are the same numbers unless the axis was
//!   widened: then its end values carry a star and the header names the widened axes and why
//!   ([`Figure::widened_axes`]). Every axis is named with its unit, `X (ft)`. By default the
//!   three axes share one scale ([`Axes::Equal`], shapes true); [`Axes::Fill`] stretches each
//!   axis to a cube instead.
//! - **Ground track**: each path's (x, y) at z = the box's minimum z (the floor of the
//!   figure). The thesis's frame has z = 0 at the pursuer's terminal altitude with paths above
//!   and below it, so z = 0 is no ground; the floor keeps every drop line pointing down.
//! - **Drop lines**: at t_0 + k 0.4 s for k = 0..=floor(span / 0.4) (a relative tolerance of
//!   1e-9 absorbs rounding), positions interpolated in t: cubic Hermite with the CSV's
//!   velocity columns (both CSVs have them), linear without. The drawn curve uses the same
//!   interpolation, refined to 0.05 s, so a backward CSV with one row per integrator step
//!   still draws smooth.
//! - **Capture**: a backward CSV ends at capture (t = 0) by construction. A simulate CSV has a
//!   row per control update, the last one just before capture; the capture time is found by
//!   extrapolating the last row's relative motion to the capture radius (5000 ft unless
//!   [`PlotOptions::capture_radius`]); where that takes more than two update intervals (or
//!   the range is opening) the engagement is taken as not captured, and the caption says
//!   "No capture: T secs, final range D ft".
//! - **Relative space**: the evader's path is r_E - r_P; the pursuer is one marker at the
//!   origin, with a line to the floor.

pub mod appendix;
pub mod envelope;
pub mod figure;
mod labels;
mod project;
mod raster;
mod read;
pub mod region;
mod svg;
mod track;

pub use figure::{default_caption, Figure};
pub use raster::{render_png, render_png_scaled};
pub use read::read_trajectory_csv;

use std::fmt;

/// Which command wrote a CSV (told from its header).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CsvKind {
    /// `dogfight backward --csv`: t <= 0 measured from capture; ends at capture.
    Backward,
    /// `dogfight simulate --csv`: t >= 0 from the start, one row per control update.
    Simulate,
}

impl CsvKind {
    /// `backward` or `simulate`.
    pub fn name(self) -> &'static str {
        match self {
            CsvKind::Backward => "backward",
            CsvKind::Simulate => "simulate",
        }
    }
}

impl fmt::Display for CsvKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The space a figure is drawn in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Space {
    /// Both aircraft in the thesis's frame.
    #[default]
    Real,
    /// The evader relative to the pursuer (r_E - r_P); the pursuer at the origin.
    Relative,
}

impl Space {
    /// `real` or `relative`.
    pub fn name(self) -> &'static str {
        match self {
            Space::Real => "real",
            Space::Relative => "relative",
        }
    }
}

impl std::str::FromStr for Space {
    type Err = PlotError;
    fn from_str(s: &str) -> Result<Self, PlotError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "real" => Ok(Space::Real),
            "relative" => Ok(Space::Relative),
            _ => Err(PlotError::Option(format!(
                "space: '{s}' is neither real nor relative"
            ))),
        }
    }
}

/// How the three axes are scaled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Axes {
    /// One scale for x, y and z: shapes and angles as they are.
    #[default]
    Equal,
    /// Each axis stretched to the same length (a cube).
    Fill,
}

impl std::str::FromStr for Axes {
    type Err = PlotError;
    fn from_str(s: &str) -> Result<Self, PlotError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "equal" => Ok(Axes::Equal),
            "fill" => Ok(Axes::Fill),
            _ => Err(PlotError::Option(format!(
                "axes: '{s}' is neither equal nor fill"
            ))),
        }
    }
}

/// What to draw and how. `Default` is the thesis's style: real space, azimuth -60 deg,
/// elevation 25 deg, drop lines every 0.4 s, capture radius 5000 ft.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotOptions {
    /// Real or relative space.
    pub space: Space,
    /// Viewing azimuth, degrees, in the x-y plane from +x toward +y.
    pub azimuth_deg: f64,
    /// Viewing elevation above the x-y plane, degrees, in [-90, 90].
    pub elevation_deg: f64,
    /// Replaces the computed caption ("Capture takes 10.1 secs") when given.
    pub title: Option<String>,
    /// Lines of the label block after the space and the model, printed `KEY = VALUE` in
    /// order (e.g. S1..S7). A key `model` (any case) replaces the model read from the CSV.
    pub labels: Vec<(String, String)>,
    /// Equal scales or each axis filling the box.
    pub axes: Axes,
    /// Capture radius R, ft: decides whether a simulate CSV ends in capture.
    pub capture_radius: f64,
    /// Seconds between the lines from path to ground track.
    pub drop_interval: f64,
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions {
            space: Space::Real,
            azimuth_deg: -60.0,
            elevation_deg: 25.0,
            title: None,
            labels: Vec::new(),
            axes: Axes::Equal,
            capture_radius: 5000.0,
            drop_interval: 0.4,
        }
    }
}

impl PlotOptions {
    /// Checks the numbers: finite angles, |elevation| <= 90, positive capture radius and
    /// drop interval, label keys not empty. ([`render_svg`] never fails: it falls back to the
    /// defaults for anything this rejects.)
    pub fn validate(&self) -> Result<(), PlotError> {
        let bad = |m: String| Err(PlotError::Option(m));
        if !self.azimuth_deg.is_finite() {
            return bad(format!("azimuth: {} is not finite", self.azimuth_deg));
        }
        if !(self.elevation_deg.is_finite() && self.elevation_deg.abs() <= 90.0) {
            return bad(format!(
                "elevation: {} is not in [-90, 90] degrees",
                self.elevation_deg
            ));
        }
        if !(self.capture_radius.is_finite() && self.capture_radius > 0.0) {
            return bad(format!(
                "capture-radius: {} is not a positive number",
                self.capture_radius
            ));
        }
        if !(self.drop_interval.is_finite() && self.drop_interval > 0.0) {
            return bad(format!(
                "drop-interval: {} is not a positive number",
                self.drop_interval
            ));
        }
        if let Some((k, v)) = self.labels.iter().find(|(k, _)| k.trim().is_empty()) {
            return bad(format!("label '{k}={v}': empty key"));
        }
        Ok(())
    }
}

/// One of the two aircraft.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Who {
    /// The pursuer (columns p_*).
    Pursuer,
    /// The evader (columns e_*).
    Evader,
}

impl Who {
    /// Both, pursuer first.
    pub const BOTH: [Who; 2] = [Who::Pursuer, Who::Evader];

    /// `pursuer` or `evader` (also the SVG class).
    pub fn name(self) -> &'static str {
        match self {
            Who::Pursuer => "pursuer",
            Who::Evader => "evader",
        }
    }

    fn index(self) -> usize {
        self.player().index()
    }

    /// The same aircraft as the core's [`Player`](dogfight_core::Player).
    pub fn player(self) -> dogfight_core::Player {
        match self {
            Who::Pursuer => dogfight_core::Player::Pursuer,
            Who::Evader => dogfight_core::Player::Evader,
        }
    }
}

/// Both aircraft's positions (ft) against time (s), in increasing time, as read from a CSV
/// or built by hand. Validated on construction: same lengths, at least one row, finite
/// numbers, t non-decreasing.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    kind: CsvKind,
    model: Option<String>,
    t: Vec<f64>,
    pos: [Vec<[f64; 3]>; 2],
    vel: Option<[Vec<[f64; 3]>; 2]>,
}

impl Trajectory {
    /// A trajectory from times and both aircraft's positions (no velocities: the figure
    /// interpolates linearly).
    pub fn new(
        kind: CsvKind,
        t: Vec<f64>,
        pursuer: Vec<[f64; 3]>,
        evader: Vec<[f64; 3]>,
    ) -> Result<Self, PlotError> {
        let bad = |m: String| Err(PlotError::Invalid(m));
        if t.is_empty() {
            return bad("no samples".into());
        }
        if pursuer.len() != t.len() || evader.len() != t.len() {
            return bad(format!(
                "{} times but {} pursuer and {} evader positions",
                t.len(),
                pursuer.len(),
                evader.len()
            ));
        }
        if let Some(i) = t.iter().position(|x| !x.is_finite()) {
            return bad(format!("t[{i}] = {} is not finite", t[i]));
        }
        if let Some(i) = t.windows(2).position(|w| w[1] < w[0]) {
            return bad(format!(
                "t decreases at sample {}: {} after {}",
                i + 1,
                t[i + 1],
                t[i]
            ));
        }
        for (who, p) in [("pursuer", &pursuer), ("evader", &evader)] {
            if let Some(i) = p.iter().position(|x| x.iter().any(|c| !c.is_finite())) {
                return bad(format!(
                    "{who} position {i} is not finite: {}",
                    triple(&p[i])
                ));
            }
        }
        Ok(Trajectory {
            kind,
            model: None,
            t,
            pos: [pursuer, evader],
            vel: None,
        })
    }

    /// Adds both aircraft's velocities (ft/s, d/dt of the positions): the figure then
    /// interpolates with cubic Hermite polynomials and extrapolates a simulate CSV to
    /// capture.
    pub fn with_velocities(
        mut self,
        pursuer: Vec<[f64; 3]>,
        evader: Vec<[f64; 3]>,
    ) -> Result<Self, PlotError> {
        for (who, v) in [("pursuer", &pursuer), ("evader", &evader)] {
            if v.len() != self.t.len() {
                return Err(PlotError::Invalid(format!(
                    "{} times but {} {who} velocities",
                    self.t.len(),
                    v.len()
                )));
            }
            if let Some(i) = v.iter().position(|x| x.iter().any(|c| !c.is_finite())) {
                return Err(PlotError::Invalid(format!(
                    "{who} velocity {i} is not finite: {}",
                    triple(&v[i])
                )));
            }
        }
        self.vel = Some([pursuer, evader]);
        Ok(self)
    }

    /// Sets the model's name (printed in the label block).
    pub fn with_model(mut self, model: impl Into<String>) -> Self {
        self.model = Some(model.into());
        self
    }

    /// Which command's CSV this is (or is taken to be).
    pub fn kind(&self) -> CsvKind {
        self.kind
    }

    /// The model, where the CSV tells it (a backward CSV always does, by its costate
    /// columns; a simulate CSV only for the vectogram model, by its controls).
    pub fn model(&self) -> Option<&str> {
        self.model.as_deref()
    }

    /// Times, increasing.
    pub fn t(&self) -> &[f64] {
        &self.t
    }

    /// One aircraft's positions.
    pub fn positions(&self, who: Who) -> &[[f64; 3]] {
        &self.pos[who.index()]
    }

    /// One aircraft's velocities, if known.
    pub fn velocities(&self, who: Who) -> Option<&[[f64; 3]]> {
        self.vel.as_ref().map(|v| v[who.index()].as_slice())
    }

    /// Number of samples (rows).
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Never true: a trajectory has at least one sample.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Time from the first sample to the last, s.
    pub fn span(&self) -> f64 {
        self.t[self.t.len() - 1] - self.t[0]
    }
}

/// Everything that can go wrong reading a CSV or making a figure. Messages are one line and
/// name the file, the line (1 = the header) and the column.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The file could not be read.
    #[error("{file}: {source}")]
    Io {
        /// The file.
        file: String,
        /// The reason.
        source: std::io::Error,
    },
    /// Nothing in the file.
    #[error(
        "{file}: empty file (expected the CSV of `dogfight backward --csv` or `dogfight \
         simulate --csv`)"
    )]
    Empty {
        /// The file.
        file: String,
    },
    /// The header is not one this project writes.
    #[error("{file} line 1: not a dogfight CSV: {reason}")]
    NotOurs {
        /// The file.
        file: String,
        /// What is wrong with the header.
        reason: String,
    },
    /// One of the columns the figure needs is not in the header.
    #[error("{file} line 1: missing column '{column}' (a {kind} CSV has it)")]
    MissingColumn {
        /// The file.
        file: String,
        /// The column's name.
        column: String,
        /// The kind told by the header.
        kind: CsvKind,
    },
    /// A header and no rows.
    #[error("{file}: no data rows after the header (line 1)")]
    NoRows {
        /// The file.
        file: String,
    },
    /// A row with fewer cells than the header (a file cut short, for one).
    #[error("{file} line {line}: truncated row: {found} fields, the header has {expected}")]
    ShortRow {
        /// The file.
        file: String,
        /// Line number (1 = the header).
        line: u64,
        /// Cells in the row.
        found: usize,
        /// Cells in the header.
        expected: usize,
    },
    /// A row with more cells than the header.
    #[error("{file} line {line}: {found} fields, the header has {expected}")]
    LongRow {
        /// The file.
        file: String,
        /// Line number.
        line: u64,
        /// Cells in the row.
        found: usize,
        /// Cells in the header.
        expected: usize,
    },
    /// A cell that should hold a number does not (or holds NaN or an infinity where the
    /// figure needs a finite number, or nothing).
    #[error("{file} line {line}, column {column} ({name}): {problem}")]
    BadCell {
        /// The file.
        file: String,
        /// Line number.
        line: u64,
        /// Column number, 1-based.
        column: usize,
        /// Column name.
        name: String,
        /// What is wrong, with the cell's text.
        problem: String,
    },
    /// The rows are not in time order (either way).
    #[error("{file} line {line}: t = {t} is out of time order (rows must be ordered by t)")]
    TimeOrder {
        /// The file.
        file: String,
        /// Line number.
        line: u64,
        /// The offending time.
        t: f64,
    },
    /// The CSV reader's own error (invalid UTF-8, for one).
    #[error("{file} line {line}: {message}")]
    Csv {
        /// The file.
        file: String,
        /// Line number (0 where unknown).
        line: u64,
        /// The reader's message.
        message: String,
    },
    /// A trajectory built by hand that does not hold together.
    #[error("invalid trajectory: {0}")]
    Invalid(String),
    /// A plot option out of range.
    #[error("{0}")]
    Option(String),
    /// The SVG could not be rasterised or the PNG encoded.
    #[error("PNG: {0}")]
    Png(String),
    /// Built without the `png` feature.
    #[error("PNG output is not available: dogfight-io was built without its `png` feature")]
    PngUnsupported,
}

/// The figure as SVG text: [`Figure::new`] then [`Figure::to_svg`]. Deterministic: the same
/// trajectory and options give the same bytes.
pub fn render_svg(traj: &Trajectory, opts: &PlotOptions) -> String {
    Figure::new(traj, opts).to_svg()
}

/// `(x, y, z)` with each number as the error messages write them (no Rust debug output).
fn triple(v: &[f64; 3]) -> String {
    let [x, y, z] = v.map(dogfight_core::error::num);
    format!("({x}, {y}, {z})")
}
