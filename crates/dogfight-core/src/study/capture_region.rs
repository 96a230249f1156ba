//! The game of kind of the vectogram model (Ch. VI; the thesis's Ch. VIII recommendation 2)
//! over a grid of reduced starts (rho, v_r, v_t): each start classified by the valid
//! positive roots of the quartic (6-95) ([`crate::kind::classify`]), the surfaces where the
//! smallest valid root is double in closed form ([`crate::kind::barrier`]), verified by play
//! and by a level set ([`crate::kind::verify`]); and the Ch. VII pseudo-law engagements of
//! Runs 2 and 3 in these coordinates ([`crate::kind::path`]), with the local
//! D = k_D (V_P^2 - V_E^2) C_Lmax of Eq. 7-6.
//!
//! ```
//! use dogfight_core::kind::Axis;
//! use dogfight_core::study::capture_region::{region, RegionConfig};
//! let cfg = RegionConfig {
//!     forces: [0.9 * 181.5, 181.5],
//!     radius: 5000.0,
//!     axes: [
//!         Axis::new("rho", 8000.0, 8000.0, 1).unwrap(),
//!         Axis::new("vr", -2500.0, 500.0, 11).unwrap(),
//!         Axis::new("vt", 0.0, 2000.0, 11).unwrap(),
//!     ],
//!     per_rho: 0,
//!     offsets: vec![],
//!     dt: 0.01,
//! };
//! let r = region(&cfg).unwrap();
//! // a slower pursuer (D < 0): escape and capture (two roots) only
//! assert_eq!(r.counts.escape + r.counts.two, 121);
//! assert!(r.counts.escape > 0 && r.counts.two > 0);
//! ```

use serde::Serialize;

use super::map;
use crate::error::Error;
use crate::game::THESIS_RUNS;
use crate::kind::barrier::{double_root_curve, DoubleRoot};
use crate::kind::level_set::{Agreement, LevelSet};
use crate::kind::path::{reduce_engagement, roots_at, Crossing, ReducedPath, RootsAt};
use crate::kind::verify::{level_set_check, verify, Verification};
use crate::kind::{capture_margin, classify, Axis, Class, Classification, KindParams, Reduced};
use crate::model::Standard;
use crate::solve::engage::EngageSolution;
use crate::GameParams;

/// The pictures' range of speeds for the surface curves, ft/s.
pub const CURVE_V_MAX: f64 = 20_000.0;
/// Points per surface curve.
pub const CURVE_POINTS: usize = 400;
/// Play checks within this of the Value pass, s.
pub const PLAY_SLACK: f64 = 1e-9;

/// F = k_D V(t_f)^2 C_Lmax of each aircraft for thesis run `run` (0-based).
pub fn run_forces(params: &GameParams, run: usize) -> [f64; 2] {
    let s = THESIS_RUNS[run];
    let f = |a: &crate::Aircraft, v: f64| a.k_d * v * v * a.cl_max;
    [f(&params.pursuer, s[0]), f(&params.evader, s[4])]
}

/// What to classify and verify.
#[derive(Debug, Clone, PartialEq)]
pub struct RegionConfig {
    /// [F_P, F_E], ft/s^2.
    pub forces: [f64; 2],
    /// R, ft.
    pub radius: f64,
    /// rho, v_r, v_t.
    pub axes: [Axis; 3],
    /// Surface points verified by play per range.
    pub per_rho: usize,
    /// v_t displacements from the surface of the plays, ft/s.
    pub offsets: Vec<f64>,
    /// Update interval of the plays, s.
    pub dt: f64,
}

/// The most starts of one grid (each is held, with its roots, until it is rendered).
pub const MAX_CELLS: u64 = 2_000_000;
/// The range of the plays' update interval `dt`, s.
pub const DT_RANGE: (f64, f64) = (1e-3, 1.0);
/// The most surface points verified by play per side and range (`verify`).
pub const MAX_VERIFY: usize = 100;
/// The most starts verified by play in one region.
pub const MAX_CHECKS: u64 = 2000;
/// The most `offsets`.
pub const MAX_OFFSETS: usize = 10;

/// Checks a grid of reduced starts (field `grid`, axes `grid.rho`, `grid.vr`, `grid.vt`):
/// rho > 0, v_t >= 0 and at most [`MAX_CELLS`] starts (counted without overflow).
pub fn check_axes(axes: &[Axis; 3]) -> Result<(), Error> {
    let [rho, vr, vt] = axes;
    if rho.min <= 0.0 {
        return Err(Error::field(
            "grid.rho",
            format!("must be positive, got {}", crate::error::num(rho.min)),
        ));
    }
    if vt.min < 0.0 {
        return Err(Error::field(
            "grid.vt",
            format!(
                "the transverse speed is |v - v_r r^| >= 0, got {}",
                crate::error::num(vt.min)
            ),
        ));
    }
    let cells = (rho.n as u64)
        .checked_mul(vr.n as u64)
        .and_then(|c| c.checked_mul(vt.n as u64));
    match cells {
        Some(c) if c <= MAX_CELLS => Ok(()),
        _ => {
            let shown = cells.map_or_else(
                || format!("{} x {} x {}", rho.n, vr.n, vt.n),
                |c| c.to_string(),
            );
            Err(Error::field(
                "grid",
                format!(
                    "{shown} starts is more than {MAX_CELLS}; split the rho range over several runs"
                ),
            ))
        }
    }
}

impl RegionConfig {
    /// Checks every field before any work (fields `forces`, `radius`, `grid`, `dt`,
    /// `verify`, `offsets`); [`region`] calls it.
    pub fn validate(&self) -> Result<(), Error> {
        KindParams::from_forces(self.radius, self.forces[0], self.forces[1])?;
        check_axes(&self.axes)?;
        let (lo, hi) = DT_RANGE;
        if !(self.dt.is_finite() && self.dt >= lo && self.dt <= hi) {
            return Err(Error::field(
                "dt",
                format!(
                    "must be between {lo} and {hi} s (the plays' control update interval), got {}",
                    crate::error::num(self.dt)
                ),
            ));
        }
        if self.per_rho > MAX_VERIFY {
            return Err(Error::field(
                "verify",
                format!(
                    "at most {MAX_VERIFY} starts per side and range, got {}",
                    self.per_rho
                ),
            ));
        }
        if self.offsets.len() > MAX_OFFSETS {
            return Err(Error::field(
                "offsets",
                format!("at most {MAX_OFFSETS} offsets, got {}", self.offsets.len()),
            ));
        }
        if self.offsets.iter().any(|o| !(o.is_finite() && *o > 0.0)) {
            return Err(Error::field(
                "offsets",
                "every offset must be a positive number",
            ));
        }
        // Starts verified by play: up to this many per range, side and offset.
        let checks = (self.axes[0].n as u64)
            .saturating_mul(self.per_rho as u64)
            .saturating_mul(self.offsets.len() as u64)
            .saturating_mul(2);
        if checks > MAX_CHECKS {
            return Err(Error::field(
                "verify",
                format!(
                    "{} ranges x {} starts x {} offsets x 2 sides = {checks} verification \
                     starts, more than {MAX_CHECKS}; use fewer (0 skips the plays)",
                    self.axes[0].n,
                    self.per_rho,
                    self.offsets.len()
                ),
            ));
        }
        Ok(())
    }
}

/// Starts per class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct ClassCounts {
    /// Inside R.
    pub inside: usize,
    /// No valid root.
    pub escape: usize,
    /// One valid root.
    pub one: usize,
    /// Two.
    pub two: usize,
    /// Three.
    pub three: usize,
    /// Non-finite.
    pub undefined: usize,
}

impl ClassCounts {
    /// The count of `class`.
    pub fn get(&self, class: Class) -> usize {
        match class {
            Class::Inside => self.inside,
            Class::Escape => self.escape,
            Class::One => self.one,
            Class::Two => self.two,
            Class::Three => self.three,
            Class::Undefined => self.undefined,
        }
    }

    fn add(&mut self, class: Class) {
        *match class {
            Class::Inside => &mut self.inside,
            Class::Escape => &mut self.escape,
            Class::One => &mut self.one,
            Class::Two => &mut self.two,
            Class::Three => &mut self.three,
            Class::Undefined => &mut self.undefined,
        } += 1;
    }

    /// Every class with its count, in the order inside, escape, one, two, three, undefined.
    pub fn all(&self) -> [(Class, usize); 6] {
        [
            Class::Inside,
            Class::Escape,
            Class::One,
            Class::Two,
            Class::Three,
            Class::Undefined,
        ]
        .map(|c| (c, self.get(c)))
    }
}

/// One start of the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// The start.
    pub state: Reduced,
    /// Its classification.
    pub class: Classification,
    /// Its capture margin G, ft (D <= 0 only).
    pub margin: Option<f64>,
}

/// One range of the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Slice {
    /// rho, ft.
    pub rho: f64,
    /// Every (v_r, v_t) of the grid, v_t outer, v_r inner.
    pub cells: Vec<Cell>,
    /// The double-root curve at this range ([`double_root_curve`], [`CURVE_POINTS`] points
    /// up to [`CURVE_V_MAX`]).
    pub surface: Vec<DoubleRoot>,
}

/// The game of kind for one pair of forces over a grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Region {
    /// [F_P, F_E], ft/s^2.
    pub forces: [f64; 2],
    /// R, ft.
    pub radius: f64,
    /// D = F_P - F_E, ft/s^2.
    pub d: f64,
    /// (min, max, n) of rho, v_r, v_t.
    pub grid: [(f64, f64, usize); 3],
    /// Starts per class.
    pub counts: ClassCounts,
    /// The verification by play.
    pub verification: Verification,
    /// The grid, range by range (not serialised).
    #[serde(skip)]
    pub slices: Vec<Slice>,
}

impl Region {
    /// The axes.
    pub fn axes(&self) -> [Axis; 3] {
        self.grid.map(|(min, max, n)| Axis { min, max, n })
    }

    /// R and D.
    pub fn params(&self) -> KindParams {
        KindParams {
            capture_radius: self.radius,
            d: self.d,
        }
    }
}

/// Classifies every start of the grid and verifies the surfaces by play.
pub fn region(cfg: &RegionConfig) -> Result<Region, Error> {
    cfg.validate()?;
    let p = KindParams::from_forces(cfg.radius, cfg.forces[0], cfg.forces[1])?;
    let [ra, va, ta] = &cfg.axes;
    let rhos: Vec<f64> = ra.values().collect();
    let slices = map(&rhos, |&rho| {
        let mut cells = Vec::with_capacity(va.n * ta.n);
        for vt in ta.values() {
            for vr in va.values() {
                let s = Reduced::new(rho, vr, vt);
                cells.push(Cell {
                    state: s,
                    class: classify(&p, &s),
                    margin: (p.d <= 0.0).then(|| capture_margin(&p, &s)),
                });
            }
        }
        Slice {
            rho,
            cells,
            surface: double_root_curve(&p, rho, CURVE_V_MAX, CURVE_POINTS),
        }
    });
    let mut counts = ClassCounts::default();
    for c in slices.iter().flat_map(|s| &s.cells) {
        counts.add(c.class.class);
    }
    let verification = verify(cfg.forces, &p, &rhos, va, cfg.per_rho, &cfg.offsets, cfg.dt);
    Ok(Region {
        forces: cfg.forces,
        radius: cfg.radius,
        d: p.d,
        grid: cfg.axes.map(|a| (a.min, a.max, a.n)),
        counts,
        verification,
        slices,
    })
}

/// [`Agreement`] as data, with the grid it was computed on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LevelSetAgreement {
    /// Nodes per axis (rho, v_r, v_t).
    pub grid: [usize; 3],
    /// Time step, s.
    pub dt: f64,
    /// Horizon, s.
    pub horizon: f64,
    /// Nodes compared.
    pub nodes: usize,
    /// Nodes that agree.
    pub agree: usize,
    /// (rho, v_r) columns compared.
    pub columns: usize,
    /// Median surface error, ft/s.
    pub median_surface_error: f64,
    /// Largest, ft/s.
    pub max_surface_error: f64,
    /// The v_t spacing, ft/s.
    pub vt_spacing: f64,
}

impl LevelSetAgreement {
    fn new(a: &Agreement, ls: &LevelSet) -> Self {
        LevelSetAgreement {
            grid: ls.axes.map(|x| x.2),
            dt: ls.dt,
            horizon: ls.steps as f64 * ls.dt,
            nodes: a.nodes,
            agree: a.agree,
            columns: a.columns,
            median_surface_error: a.median_surface_error,
            max_surface_error: a.max_surface_error,
            vt_spacing: a.vt_spacing,
        }
    }

    /// Percentage of nodes that agree.
    pub fn share(&self) -> f64 {
        100.0 * self.agree as f64 / self.nodes.max(1) as f64
    }
}

/// The level-set check of a region ([`level_set_check`]) over rho up to `rho_max` and the
/// given speed ranges with `n` nodes: the agreement and the level set itself.
pub fn level_set(
    region: &Region,
    rho_max: f64,
    vr: (f64, f64),
    vt: (f64, f64),
    n: [usize; 3],
) -> (LevelSetAgreement, LevelSet) {
    let (a, ls) = level_set_check(&region.params(), rho_max, vr, vt, n);
    (LevelSetAgreement::new(&a, &ls), ls)
}

/// One pseudo-law engagement in reduced coordinates, with its crossings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OverlayRun {
    /// The thesis run, 1..=4.
    pub run: usize,
    /// Every update.
    pub path: ReducedPath,
    /// The jumps of the Value with the surfaces crossed.
    pub crossings: Vec<Crossing>,
    /// The roots at the start.
    pub start: Option<RootsAt>,
    /// (t, v_t of the surface minus v_t of the path) at every update (NaN: no surface).
    pub gaps: Vec<(f64, f64)>,
    /// The update closest to the surface: (t, gap).
    pub closest: Option<(f64, f64)>,
    /// Every finite gap is positive and no jump occurred: the path stays below the surface.
    pub stays_below: bool,
    /// For each crossing, the double-root curve at its rho and D (for pictures).
    #[serde(skip)]
    pub crossing_surfaces: Vec<Vec<DoubleRoot>>,
}

/// The engagements of `flights` ((run, 1-based; its pseudo-law engagement of the standard
/// `model`)) in reduced coordinates.
pub fn overlay(
    model: &Standard,
    capture_radius: f64,
    flights: &[(usize, &EngageSolution<6>)],
) -> Vec<OverlayRun> {
    flights
        .iter()
        .map(|&(run, sol)| {
            let path = reduce_engagement(model, capture_radius, sol);
            let gaps = path.surface_gaps(capture_radius);
            let closest = gaps
                .iter()
                .filter(|x| x.1.is_finite())
                .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
                .copied();
            let stays_below =
                path.jumps.is_empty() && gaps.iter().all(|g| !g.1.is_finite() || g.1 > 0.0);
            let crossings = path.crossings(capture_radius);
            let crossing_surfaces = crossings
                .iter()
                .map(|c| {
                    let p = c.after.params(capture_radius);
                    double_root_curve(&p, c.after.rho, CURVE_V_MAX, CURVE_POINTS)
                })
                .collect();
            OverlayRun {
                run,
                crossings,
                crossing_surfaces,
                start: path.points.first().map(|q| roots_at(q, capture_radius)),
                gaps,
                closest,
                stays_below,
                path,
            }
        })
        .collect()
}

/// Which forces a case of the report has.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CaseForces {
    /// The terminal speeds of thesis runs `first..=last`.
    Runs {
        /// First run, 1-based.
        first: usize,
        /// Last run.
        last: usize,
        /// V_P(t_f), ft/s.
        v_p: f64,
        /// V_E(t_f), ft/s.
        v_e: f64,
    },
    /// F_P = ratio F_E with the evader of Runs 1-3 (a contrast).
    Ratio(f64),
}

/// One case of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReportCase {
    /// Its forces.
    pub forces: CaseForces,
    /// The region.
    pub region: Region,
    /// The level-set check (D <= 0).
    pub level_set: Option<LevelSetAgreement>,
}

/// The grid of the report's cases: rho 6000..30000 ft (3), v_r -3000..1000 ft/s (81), v_t
/// 0..3000 ft/s (61).
pub fn report_axes() -> [Axis; 3] {
    [
        Axis {
            min: 6000.0,
            max: 30000.0,
            n: 3,
        },
        Axis {
            min: -3000.0,
            max: 1000.0,
            n: 81,
        },
        Axis {
            min: 0.0,
            max: 3000.0,
            n: 61,
        },
    ]
}
/// Surface points verified per range in the report.
pub const REPORT_PER_RHO: usize = 2;
/// v_t offsets of the report's plays, ft/s.
pub const REPORT_OFFSETS: [f64; 2] = [10.0, 1.0];
/// Update interval of the report's plays, s.
pub const REPORT_DT: f64 = 0.01;
/// The report's level-set grid: rho up to this, ft.
pub const REPORT_LEVEL_SET_RHO: f64 = 20000.0;
/// Its v_r range, ft/s.
pub const REPORT_LEVEL_SET_VR: (f64, f64) = (-3000.0, 1000.0);
/// Its v_t range, ft/s.
pub const REPORT_LEVEL_SET_VT: (f64, f64) = (0.0, 2000.0);
/// Its nodes.
pub const REPORT_LEVEL_SET_NODES: [usize; 3] = [31, 41, 31];
/// The contrast ratios F_P / F_E of the report.
pub const CONTRASTS: [f64; 2] = [0.9, 1.0];

/// The capture-region study of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaptureRegion {
    /// The cases: the speeds of the thesis runs, then the contrasts.
    pub cases: Vec<ReportCase>,
    /// Runs 2 and 3 in reduced coordinates.
    pub overlay: Vec<OverlayRun>,
    /// Verification settings: surface points per range.
    pub per_rho: usize,
    /// v_t offsets, ft/s.
    pub offsets: Vec<f64>,
    /// Update interval, s.
    pub dt: f64,
}

/// The report's study: the forces of the thesis runs (runs with the same terminal speeds
/// together) and the [`CONTRASTS`], each over [`report_axes`], with the level set for
/// D <= 0; and `flights` ((run, its pseudo-law engagement)) in reduced coordinates.
pub fn run(
    params: &GameParams,
    flights: &[(usize, &EngageSolution<6>)],
) -> Result<CaptureRegion, Error> {
    let r = params.capture_radius;
    let mut forces: Vec<(CaseForces, [f64; 2])> = Vec::new();
    for (k, s) in THESIS_RUNS.iter().enumerate() {
        match forces.last_mut() {
            Some((CaseForces::Runs { last, v_p, v_e, .. }, _)) if *v_p == s[0] && *v_e == s[4] => {
                *last = k + 1
            }
            _ => forces.push((
                CaseForces::Runs {
                    first: k + 1,
                    last: k + 1,
                    v_p: s[0],
                    v_e: s[4],
                },
                run_forces(params, k),
            )),
        }
    }
    let fe = run_forces(params, 0)[1];
    for k in CONTRASTS {
        forces.push((CaseForces::Ratio(k), [k * fe, fe]));
    }
    let cases = map(&forces, |(label, f)| -> Result<ReportCase, Error> {
        let region = region(&RegionConfig {
            forces: *f,
            radius: r,
            axes: report_axes(),
            per_rho: REPORT_PER_RHO,
            offsets: REPORT_OFFSETS.to_vec(),
            dt: REPORT_DT,
        })?;
        let level_set = (f[0] <= f[1]).then(|| {
            level_set(
                &region,
                REPORT_LEVEL_SET_RHO,
                REPORT_LEVEL_SET_VR,
                REPORT_LEVEL_SET_VT,
                REPORT_LEVEL_SET_NODES,
            )
            .0
        });
        Ok(ReportCase {
            forces: label.clone(),
            region,
            level_set,
        })
    })
    .into_iter()
    .collect::<Result<Vec<_>, _>>()?;
    Ok(CaptureRegion {
        cases,
        overlay: overlay(&Standard::new(params), r, flights),
        per_rho: REPORT_PER_RHO,
        offsets: REPORT_OFFSETS.to_vec(),
        dt: REPORT_DT,
    })
}
