//! The feedback laws by name: which laws exist, which models each fits, and a boxed
//! [`Strategy`] for a name.
//!
//! The [`Strategy`] trait and the laws live in [`crate::strategy`]; this module only looks
//! them up (it is the one place that knows every law, including
//! [`Optimal`], which needs the shooting solver). Nothing
//! in the crate imports it, so it closes no import cycle. Its errors name the offending
//! setting (`field`) and carry the data; front ends word them.
//!
//! ```
//! use dogfight_core::model::ModelKind;
//! use dogfight_core::registry;
//! assert_eq!(
//!     registry::names(ModelKind::Vectogram).collect::<Vec<_>>(),
//!     ["vectogram", "escape", "pure-pursuit", "open-loop"]
//! );
//! let law = registry::vectogram_law("vectogram", "pursuer").unwrap();
//! assert_eq!(law.name(), "vectogram");
//! assert!(registry::standard_law("vectogram", "pursuer").is_err()); // does not fit
//! ```

use crate::kind::escape::EscapeLaw;
use crate::model::{ModelKind, Standard, Vectogram, ZeroG};
use crate::solve::optimal::Optimal;
use crate::strategy::pseudo::{Pseudo, Variant};
use crate::strategy::pure_pursuit::{PurePursuit, PurePursuitForce};
use crate::strategy::vectogram::VectogramLaw;
use crate::strategy::{app_b, Strategy};
use crate::Error;

/// A law of the registry: its name, the models it fits, and a one-line description.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Entry {
    /// The law's name.
    pub name: &'static str,
    /// The models it fits.
    pub models: &'static [ModelKind],
    /// What it does, with the thesis equations.
    pub description: &'static str,
    /// Whether it replays a backward solution and so cannot be built from a name alone
    /// ([`Error::NeedsPath`]; build [`crate::solve::open_loop::OpenLoop`] directly).
    pub needs_path: bool,
}

impl Entry {
    /// Whether the law fits `model`.
    pub fn fits(&self, model: ModelKind) -> bool {
        self.models.contains(&model)
    }
}

const ALL_MODELS: &[ModelKind] = &[ModelKind::Standard, ModelKind::ZeroG, ModelKind::Vectogram];

const fn entry(
    name: &'static str,
    models: &'static [ModelKind],
    description: &'static str,
) -> Entry {
    Entry {
        name,
        models,
        description,
        needs_path: false,
    }
}

/// The strategies by name, with the models each fits.
pub const STRATEGIES: [Entry; 12] = [
    entry(
        "vectogram",
        &[ModelKind::Vectogram],
        "closed-loop optimal law of the vectogram model (Eqs 6-95..6-98)",
    ),
    entry(
        "escape",
        &[ModelKind::Vectogram],
        "game-of-kind escape law: push along (r + v tau)^ at the smallest valid root of 6-95, else at the most dangerous time (kind::escape)",
    ),
    entry(
        "pseudo",
        &[ModelKind::Standard],
        "Ch. VII pseudo-optimal law as printed: l = (r + v tau)/(R + D tau^2/2) at the smallest positive root of 6-95, sign kept (Eqs 6-96..6-98); F = k_D V^2 C_Lmax, lift in the plane of F and V (Eqs 7-1..7-9)",
    ),
    entry(
        "pseudo-bang",
        &[ModelKind::Standard],
        "Ch. VII first variation, as printed: bank as pseudo, |C_L| = C_Lmax or 0 (zero-g model's bang-bang lift)",
    ),
    entry(
        "pseudo-energy",
        &[ModelKind::Standard],
        "Ch. VII second variation, as printed: F from total energy (Eqs 7-10, 7-11)",
    ),
    entry(
        "pseudo-valid",
        &[ModelKind::Standard],
        "pseudo under the validity rule: roots of 6-95 with R + D tau^2/2 <= 0 skipped (not captures of the vectogram game); line of sight where none is left",
    ),
    entry(
        "pseudo-bang-valid",
        &[ModelKind::Standard],
        "pseudo-bang under the validity rule (roots with R + D tau^2/2 <= 0 skipped)",
    ),
    entry(
        "pseudo-energy-valid",
        &[ModelKind::Standard],
        "pseudo-energy under the validity rule (roots with R + D tau^2/2 <= 0 skipped)",
    ),
    entry(
        "app-b",
        &[ModelKind::Standard],
        "Appendix B: instantaneous range acceleration min/max (Eqs B-13, B-14)",
    ),
    entry(
        "optimal",
        &[ModelKind::Standard],
        "receding-horizon minimax: the open-loop minimax trajectory re-solved at every update, its initial controls applied",
    ),
    entry(
        "pure-pursuit",
        ALL_MODELS,
        "full lift (force) toward the line of sight: at the evader (pursuer), directly away (evader)",
    ),
    Entry {
        needs_path: true,
        ..entry(
            "open-loop",
            ALL_MODELS,
            "replay of a backward solution's control history",
        )
    },
];

/// The entry of `name`, if there is one.
pub fn describe(name: &str) -> Option<&'static Entry> {
    STRATEGIES.iter().find(|e| e.name == name)
}

/// The names of the laws that fit `model`, in registry order (for help texts and menus).
pub fn names(model: ModelKind) -> impl Iterator<Item = &'static str> {
    STRATEGIES
        .iter()
        .filter(move |e| e.fits(model))
        .map(|e| e.name)
}

/// Checks that `name` is a strategy that fits `model`; `field` names the setting in errors.
pub fn check_fits(name: &str, model: ModelKind, field: &str) -> Result<(), Error> {
    match describe(name) {
        None => Err(Error::field(
            field,
            format!(
                "unknown strategy '{name}' (expected one of: {})",
                STRATEGIES.map(|s| s.name).join(", ")
            ),
        )),
        Some(e) if !e.fits(model) => Err(Error::field(
            field,
            format!(
                "strategy '{name}' does not fit the {model} model (it fits: {})",
                e.models
                    .iter()
                    .map(|m| m.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )),
        Some(_) => Ok(()),
    }
}

/// A feedback law of the standard model by name (`open-loop` gives [`Error::NeedsPath`]:
/// build [`crate::solve::open_loop::OpenLoop`] directly). `field` names the setting in
/// errors.
pub fn standard_law(name: &str, field: &str) -> Result<Box<dyn Strategy<Standard, 6>>, Error> {
    check_fits(name, ModelKind::Standard, field)?;
    Ok(match name {
        "pseudo" => Box::new(Pseudo::new(Variant::Pseudo)),
        "pseudo-bang" => Box::new(Pseudo::new(Variant::Bang)),
        "pseudo-energy" => Box::new(Pseudo::new(Variant::Energy)),
        "pseudo-valid" => Box::new(Pseudo::valid(Variant::Pseudo)),
        "pseudo-bang-valid" => Box::new(Pseudo::valid(Variant::Bang)),
        "pseudo-energy-valid" => Box::new(Pseudo::valid(Variant::Energy)),
        "app-b" => Box::new(app_b::RangeAcceleration),
        "optimal" => Box::new(Optimal::new()),
        "pure-pursuit" => Box::new(PurePursuit),
        _ => return Err(needs_path(name, field)),
    })
}

/// A feedback law of the zero-g model by name (see [`standard_law`]).
pub fn zero_g_law(name: &str, field: &str) -> Result<Box<dyn Strategy<ZeroG, 5>>, Error> {
    check_fits(name, ModelKind::ZeroG, field)?;
    match name {
        "pure-pursuit" => Ok(Box::new(PurePursuit)),
        _ => Err(needs_path(name, field)),
    }
}

/// A feedback law of the vectogram model by name (see [`standard_law`]).
pub fn vectogram_law(name: &str, field: &str) -> Result<Box<dyn Strategy<Vectogram, 6>>, Error> {
    check_fits(name, ModelKind::Vectogram, field)?;
    match name {
        "vectogram" => Ok(Box::new(VectogramLaw)),
        "escape" => Ok(Box::new(EscapeLaw)),
        "pure-pursuit" => Ok(Box::new(PurePursuitForce)),
        _ => Err(needs_path(name, field)),
    }
}

/// The error for a law that fits but has no by-name constructor: only the path replay.
fn needs_path(name: &str, field: &str) -> Error {
    debug_assert!(describe(name).is_some_and(|e| e.needs_path), "{name}");
    Error::NeedsPath {
        field: field.to_string(),
        strategy: describe(name).map_or("open-loop", |e| e.name),
    }
}

/// A boxed feedback law of model `M`.
pub type Law<M, const N: usize> = Box<dyn Strategy<M, N>>;

/// The link from a model type to its laws by name, so that code generic over the model
/// (under [`crate::with_model!`]) can build laws from names.
pub trait Laws<const N: usize>: crate::Model<N> + 'static {
    /// The law `name` for the setting `field` (`pursuer` or `evader`); see [`standard_law`].
    fn law(name: &str, field: &str) -> Result<Law<Self, N>, Error>;
}

impl Laws<6> for Standard {
    fn law(name: &str, field: &str) -> Result<Law<Self, 6>, Error> {
        standard_law(name, field)
    }
}

impl Laws<5> for ZeroG {
    fn law(name: &str, field: &str) -> Result<Law<Self, 5>, Error> {
        zero_g_law(name, field)
    }
}

impl Laws<6> for Vectogram {
    fn law(name: &str, field: &str) -> Result<Law<Self, 6>, Error> {
        vectogram_law(name, field)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every fitting name builds (or needs a path), and the built law carries its name.
    #[test]
    fn every_entry_builds_for_each_model_it_fits() {
        for e in &STRATEGIES {
            for &m in e.models {
                let built = match m {
                    ModelKind::Standard => standard_law(e.name, "f").map(|l| l.name()),
                    ModelKind::ZeroG => zero_g_law(e.name, "f").map(|l| l.name()),
                    ModelKind::Vectogram => vectogram_law(e.name, "f").map(|l| l.name()),
                };
                match built {
                    Ok(n) => {
                        assert!(!e.needs_path, "{}", e.name);
                        assert_eq!(n, e.name);
                    }
                    Err(Error::NeedsPath { field, strategy }) => {
                        assert!(e.needs_path, "{}", e.name);
                        assert_eq!((field.as_str(), strategy), ("f", e.name));
                    }
                    Err(other) => panic!("{} on {m}: {other}", e.name),
                }
            }
        }
    }

    #[test]
    fn misfits_and_unknown_names_are_field_errors() {
        let e = vectogram_law("pseudo", "evader").err().unwrap();
        assert!(
            matches!(&e, Error::InvalidField { field, .. } if field == "evader"),
            "{e}"
        );
        assert!(
            e.to_string().contains("does not fit the vectogram model"),
            "{e}"
        );
        let e = zero_g_law("nope", "pursuer").err().unwrap();
        assert!(e.to_string().contains("unknown strategy 'nope'"), "{e}");
        assert_eq!(
            names(ModelKind::ZeroG).collect::<Vec<_>>(),
            ["pure-pursuit", "open-loop"]
        );
    }
}
