//! What the envelope gives per start: the class, the extremal and how it was found, the
//! evidence of play; and the whole solution with its work counts.

use serde::{Deserialize, Serialize};

use crate::solve::shoot::NX;

/// The class of a start (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Class {
    /// An extremal with T <= max_time.
    Captured,
    /// An extremal with T > max_time.
    Late,
    /// The start is inside the capture sphere.
    Inside,
    /// No extremal, and no law played captures (evidence by play).
    NotCaptured,
    /// No extremal although some law captures.
    Undetermined,
}

impl Class {
    /// Every class, in the order of the summary.
    pub const ALL: [Class; 5] = [
        Class::Captured,
        Class::Late,
        Class::Inside,
        Class::NotCaptured,
        Class::Undetermined,
    ];

    /// snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            Class::Captured => "captured",
            Class::Late => "late",
            Class::Inside => "inside",
            Class::NotCaptured => "not_captured",
            Class::Undetermined => "undetermined",
        }
    }
}

/// How a start's extremal was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CellMethod {
    /// The cold solve at a seed of the lattice.
    Seed,
    /// Newton from a solved neighbour's (S, T).
    Warm,
    /// Continuation in the target from a solved neighbour.
    Continuation,
    /// The cold solve where the warm attempts failed.
    Cold,
    /// The cold solve at a start the front had not reached, where a law captured.
    ColdAfterPlay,
}

impl CellMethod {
    /// Every method, in the order of the summary.
    pub const ALL: [CellMethod; 5] = [
        CellMethod::Seed,
        CellMethod::Warm,
        CellMethod::Continuation,
        CellMethod::Cold,
        CellMethod::ColdAfterPlay,
    ];

    /// snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            CellMethod::Seed => "seed",
            CellMethod::Warm => "warm",
            CellMethod::Continuation => "continuation",
            CellMethod::Cold => "cold",
            CellMethod::ColdAfterPlay => "cold_after_play",
        }
    }
}

/// A start's extremal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CellExtremal {
    /// S1..S7.
    pub terminal: [f64; 7],
    /// T, s: the Value.
    pub value: f64,
    /// Folds along it (0: the rule takes only fold-free extremals).
    pub folds: usize,
    /// How it was found.
    pub method: CellMethod,
    /// The wave that found it (0: a cold solve).
    pub wave: usize,
    /// The scaled residual.
    pub residual: f64,
}

impl CellExtremal {
    /// `[S1..S7, T]`.
    pub fn unknowns(&self) -> [f64; NX] {
        let s = self.terminal;
        [s[0], s[1], s[2], s[3], s[4], s[5], s[6], self.value]
    }
}

/// The evidence of play at a start without an extremal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evidence {
    /// The first pursuer law that captured against every evader law, and its longest
    /// capture time among them, s.
    pub capturing: Option<(String, f64)>,
    /// For each pursuer law played, the first evader law that kept it from capturing
    /// within max_time (None: it captured against all), the pursuer's own law tried first.
    pub escapes: Vec<(String, Option<String>)>,
}

/// One start of the slice.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cell {
    /// x of the evader relative to the pursuer, ft.
    pub x: f64,
    /// y, ft.
    pub y: f64,
    /// The class.
    pub class: Class,
    /// The extremal, where found.
    pub extremal: Option<CellExtremal>,
    /// Why no extremal: the cold solve's reason ([`SolveError::reason`](crate::solve::shoot::SolveError::reason), or
    /// `only_extremals_with_folds`), or `not_cold_solved` where it was not tried.
    pub reason: Option<String>,
    /// The evidence of play, where no extremal was found.
    pub evidence: Option<Evidence>,
    /// Each comparison law's capture time with both sides on it, s (None: no capture
    /// within max_time).
    pub laws: Vec<Option<f64>>,
    /// The vectogram model's closed-form Value from the start (Eq. 6-95, F = k_D V^2
    /// C_Lmax at the start speeds), s.
    pub vectogram: Option<f64>,
    /// Each comparison law's losses against the optimal opponent, in the order of
    /// [`Cell::laws`], at the cells of the loss subsample
    /// ([`EnvelopeOptions::loss_samples`](super::EnvelopeOptions::loss_samples)); `None`
    /// elsewhere.
    pub losses: Vec<Option<LawLoss>>,
}

/// One comparison law's capture-time losses against the optimal opponent at a captured
/// start of Value V (both plays with the envelope's play options and max_time; `optimal`
/// is the receding-horizon re-solve of [`crate::solve::optimal`] with the envelope's own
/// cold-solve options, [`EnvelopeOptions::shoot`](super::EnvelopeOptions::shoot), whose
/// homotopy allowance is a fifth of the default's: a play against a law that does not
/// capture repeats the optimal side's failing cold solve every half second).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LawLoss {
    /// The law as pursuer against the optimal evader: its capture time t_P, s (`None`: no
    /// capture within max_time).
    pub pursuer_time: Option<f64>,
    /// The optimal pursuer against the law as evader: its capture time t_E, s (`None`: no
    /// capture within max_time).
    pub evader_time: Option<f64>,
    /// The pursuer's loss t_P - V, s: what the law gives away as pursuer (at least 0 at a
    /// saddle point, to the plays' tolerance); `None` where it did not capture (the loss
    /// is then above max_time - V).
    pub pursuer_loss: Option<f64>,
    /// The evader's loss V - t_E, s: how much sooner the law is caught as evader (at least
    /// 0 at a saddle point); `None` where the optimal pursuer did not capture it.
    pub evader_loss: Option<f64>,
    /// The share of the optimal evader's updates that fell back to the pseudo law in the
    /// play of the law as pursuer (no extremal found from the state: an opponent off the
    /// optimal path can take the game there); where it is not 0 the evader was not optimal
    /// throughout, and a negative pursuer loss is the fallback's, not a gap in the Value.
    pub pursuer_fallback: f64,
    /// The share of the optimal pursuer's updates that fell back, in the play of the law as
    /// evader.
    pub evader_fallback: f64,
}

impl LawLoss {
    /// The losses at Value `value` from the play of the law as pursuer (its capture time
    /// and the optimal evader's fallback share) and as evader.
    pub fn new(value: f64, as_pursuer: (Option<f64>, f64), as_evader: (Option<f64>, f64)) -> Self {
        let (pursuer_time, pursuer_fallback) = as_pursuer;
        let (evader_time, evader_fallback) = as_evader;
        LawLoss {
            pursuer_time,
            evader_time,
            pursuer_loss: pursuer_time.map(|t| t - value),
            evader_loss: evader_time.map(|t| value - t),
            pursuer_fallback,
            evader_fallback,
        }
    }
}

impl Cell {
    /// The Value, where an extremal was found.
    pub fn value(&self) -> Option<f64> {
        self.extremal.map(|e| e.value)
    }
}

/// Wall-clock times of the phases, s (not part of the results).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Timings {
    /// The Value field: seeds, warm waves and cold solves.
    pub value: f64,
    /// The plays of the evidence (and the cold solves they trigger).
    pub evidence: f64,
    /// The comparison laws' plays and the vectogram Value.
    pub comparison: f64,
    /// The per-cell plays (comparison laws, evidence, cold solves after play) together:
    /// when they run as one parallel map only this total is measured.
    pub plays: f64,
    /// The losses' plays ([`super::play_losses`]).
    pub losses: f64,
    /// Summed over threads: time in successful warm attempts.
    pub warm_found: f64,
    /// Summed over threads: time in failed warm attempts.
    pub warm_failed: f64,
    /// Summed over threads: time in successful cold solves.
    pub cold_found: f64,
    /// Summed over threads: time in failed cold solves.
    pub cold_failed: f64,
}

/// Counts of the work done (deterministic: the same whatever the thread count).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Work {
    /// Cold solves.
    pub cold_solves: usize,
    /// Warm attempts (one per donor tried).
    pub warm_attempts: usize,
    /// Warm waves.
    pub waves: usize,
    /// Plays of the evidence.
    pub plays: usize,
    /// Cold solves that found a fold-free extremal.
    pub cold_found: usize,
    /// Backward path evaluations (with or without sensitivities) of the cold solves.
    pub cold_evaluations: usize,
    /// Warm attempts that found a fold-free extremal.
    pub warm_found: usize,
    /// Evaluations of the warm attempts (the fold counts included).
    pub warm_evaluations: usize,
    /// Evaluations of the failed warm attempts.
    pub warm_failed_evaluations: usize,
    /// Cells where two distinct fold-free extremals were found (cold-solved to choose
    /// by `solve`'s rule).
    pub ambiguous: usize,
    /// Plays of the losses (law against optimal, both ways).
    pub loss_plays: usize,
}

/// The envelope.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvelopeSolution {
    /// Every start, in cell order.
    pub cells: Vec<Cell>,
    /// The comparison laws, in the order of [`Cell::laws`].
    pub laws: Vec<String>,
    /// The pursuer laws of the evidence of play (also its evader laws).
    pub evidence_laws: Vec<String>,
    /// The saddle-point rule.
    pub rule: &'static str,
    /// The work done.
    pub work: Work,
    /// Timings (not part of the results).
    #[serde(skip)]
    pub timings: Timings,
}

impl EnvelopeSolution {
    /// Number of cells of `class`.
    pub fn count(&self, class: Class) -> usize {
        self.cells.iter().filter(|c| c.class == class).count()
    }

    /// The share of `class` among all cells.
    pub fn share(&self, class: Class) -> f64 {
        self.count(class) as f64 / self.cells.len().max(1) as f64
    }

    /// The losses of comparison law `l` at the cells of the loss subsample, in cell order.
    pub fn law_losses(&self, l: usize) -> impl Iterator<Item = &LawLoss> + '_ {
        self.cells
            .iter()
            .filter_map(move |c| c.losses.get(l).and_then(Option::as_ref))
    }

    /// Number of extremals found by `method`.
    pub fn method_count(&self, method: CellMethod) -> usize {
        self.cells
            .iter()
            .filter(|c| c.extremal.is_some_and(|e| e.method == method))
            .count()
    }
}
