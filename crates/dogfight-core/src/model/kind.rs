//! The three models by name, and a model built from its kind in one place.
//!
//! [`ModelKind::build`] is the only constructor that turns a kind into a model, and
//! [`with_model!`](crate::with_model) the only place that dispatches on the result. The one
//! choice a caller has to make is where the zero-g model's constant speeds (Ch. V) and the
//! vectogram model's forces F = k_D V^2 C_Lmax (Eq. 6-99) take their speed V from; the standard
//! model has no such constant and ignores it. [`SpeedsFrom`] names the two sources:
//!
//! - [`SpeedsFrom::Terminal`]: the speeds at t_f of a terminal state. Every backward problem
//!   (`backward`, `runs`, `reproduce`, `sweep backward`) uses it, and so does a forward
//!   engagement whose start came from a backward solution with known S1..S7 (`simulate
//!   --initial` on the JSON of `backward --json`): the forward model is then the one the start
//!   was computed with.
//! - [`SpeedsFrom::Start`]: the speeds of the initial flight conditions, for forward
//!   engagements from a state alone (`simulate` on a scenario TOML, and every `sweep engage`
//!   row, even those drawn by backward integration).
//!
//! An aircraft's explicit `force` (scenario `[pursuer] force = ...`) overrides the vectogram
//! force either way.

use super::{Flight, Model, Standard, Vectogram, ZeroG};
use crate::game::TerminalState;
use crate::params::GameParams;

/// The three models, by name (for the command line and scenario files).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelKind {
    /// [`Standard`].
    Standard,
    /// [`ZeroG`].
    ZeroG,
    /// [`Vectogram`].
    Vectogram,
}

/// Where the zero-g speeds and the vectogram forces come from (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpeedsFrom<'a> {
    /// The pursuer's and evader's speeds at t_f of this terminal state.
    Terminal(&'a TerminalState),
    /// The speeds of these initial flight conditions `[pursuer, evader]`.
    Start(&'a [Flight; 2]),
}

impl SpeedsFrom<'_> {
    /// `[V_P, V_E]`, ft/s.
    pub fn speeds(&self) -> [f64; 2] {
        match self {
            SpeedsFrom::Terminal(t) => [t.pursuer.speed, t.evader.speed],
            SpeedsFrom::Start(f) => [f[0].speed, f[1].speed],
        }
    }
}

/// One of the three models, chosen at run time. Dispatch on it with
/// [`with_model!`](crate::with_model), which hands the concrete model to generic code.
#[derive(Debug, Clone, PartialEq)]
pub enum AnyModel {
    /// The standard model (Ch. IV).
    Standard(Standard),
    /// The zero-g model (Ch. V).
    ZeroG(ZeroG),
    /// The vectogram model (Ch. VI).
    Vectogram(Vectogram),
}

impl AnyModel {
    /// Which model this is.
    pub fn kind(&self) -> ModelKind {
        match self {
            AnyModel::Standard(_) => ModelKind::Standard,
            AnyModel::ZeroG(_) => ModelKind::ZeroG,
            AnyModel::Vectogram(_) => ModelKind::Vectogram,
        }
    }
}

/// Runs `$body` with `$m` bound to the concrete model inside an [`AnyModel`]: the one
/// dispatch point from a model chosen at run time to code generic over [`Model`].
///
/// ```
/// use dogfight_core::model::{ModelKind, SpeedsFrom};
/// use dogfight_core::{with_model, GameParams, Model, TerminalParams};
///
/// let params = GameParams::default();
/// let t = TerminalParams::new([1200.0, 0.001, 0.001, 0.001, 1100.0, -0.001, -0.001])
///     .terminal_state(params.capture_radius);
/// fn dimension<const N: usize, M: Model<N>>(_: &M) -> usize {
///     N
/// }
/// let any = ModelKind::ZeroG.build(&params, SpeedsFrom::Terminal(&t));
/// assert_eq!(with_model!(any, m => dimension(&m)), 5);
/// ```
#[macro_export]
macro_rules! with_model {
    ($any:expr, $m:ident => $body:expr) => {
        match $any {
            $crate::model::AnyModel::Standard($m) => $body,
            $crate::model::AnyModel::ZeroG($m) => $body,
            $crate::model::AnyModel::Vectogram($m) => $body,
        }
    };
}

impl ModelKind {
    /// All models.
    pub const ALL: [ModelKind; 3] = [ModelKind::Standard, ModelKind::ZeroG, ModelKind::Vectogram];

    /// The command-line name: `standard`, `zero-g`, `vectogram`.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Standard => Standard::NAME,
            ModelKind::ZeroG => ZeroG::NAME,
            ModelKind::Vectogram => Vectogram::NAME,
        }
    }

    /// The model of this kind for `params`, with the zero-g speeds and the vectogram forces
    /// taken from `speeds` (module docs): the standard model as [`Standard::new`], the zero-g
    /// model with the constant speeds `speeds`, the vectogram model with F = k_D V^2 C_Lmax at
    /// those speeds (Eq. 6-99) unless an aircraft's `force` is set.
    pub fn build(self, params: &GameParams, speeds: SpeedsFrom<'_>) -> AnyModel {
        let v = speeds.speeds();
        match self {
            ModelKind::Standard => AnyModel::Standard(Standard::new(params)),
            ModelKind::ZeroG => AnyModel::ZeroG(ZeroG::new([params.pursuer, params.evader], v)),
            ModelKind::Vectogram => AnyModel::Vectogram(Vectogram::from_speeds(params, v)),
        }
    }
}

impl core::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

impl core::str::FromStr for ModelKind {
    type Err = crate::Error;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "standard" => Ok(ModelKind::Standard),
            "zero-g" | "zero_g" => Ok(ModelKind::ZeroG),
            "vectogram" => Ok(ModelKind::Vectogram),
            other => Err(crate::Error::field(
                "model",
                format!("unknown model '{other}' (expected standard, zero-g or vectogram)"),
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TerminalParams;

    fn run1() -> (GameParams, TerminalState, [Flight; 2]) {
        let p = GameParams::default();
        let t = TerminalParams::new([1200.0, 0.001, 0.001, 0.001, 1100.0, -0.001, -0.001])
            .terminal_state(p.capture_radius);
        let start = [
            Flight {
                speed: 900.0,
                ..t.pursuer
            },
            Flight {
                speed: 1000.0,
                ..t.evader
            },
        ];
        (p, t, start)
    }

    #[test]
    fn build_agrees_with_the_model_constructors() {
        let (p, t, start) = run1();
        let at_tf = SpeedsFrom::Terminal(&t);
        assert_eq!(
            ModelKind::ZeroG.build(&p, at_tf),
            AnyModel::ZeroG(ZeroG::from_terminal(&p, &t))
        );
        assert_eq!(
            ModelKind::Vectogram.build(&p, at_tf),
            AnyModel::Vectogram(Vectogram::from_terminal(&p, &t))
        );
        assert_eq!(
            ModelKind::Vectogram.build(&p, SpeedsFrom::Start(&start)),
            AnyModel::Vectogram(Vectogram::from_speeds(&p, [900.0, 1000.0]))
        );
        assert_eq!(
            ModelKind::Standard.build(&p, SpeedsFrom::Start(&start)),
            AnyModel::Standard(Standard::new(&p))
        );
        for k in ModelKind::ALL {
            assert_eq!(k.build(&p, at_tf).kind(), k);
            assert_eq!(k.name().parse::<ModelKind>().unwrap(), k);
        }
    }

    #[test]
    fn the_speed_source_decides_the_vectogram_force() {
        // F = k_D V^2 C_Lmax (Eq. 6-99) at the chosen speeds: 1200 ft/s at t_f, 900 at the start.
        let (p, t, start) = run1();
        let force = |s| match ModelKind::Vectogram.build(&p, s) {
            AnyModel::Vectogram(v) => v.force[0],
            other => panic!("{other:?}"),
        };
        let k = p.pursuer.k_d * p.pursuer.cl_max;
        assert!((force(SpeedsFrom::Terminal(&t)) - k * 1200.0 * 1200.0).abs() < 1e-9);
        assert!((force(SpeedsFrom::Start(&start)) - k * 900.0 * 900.0).abs() < 1e-9);
    }
}
