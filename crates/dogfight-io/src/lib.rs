//! dogfight-io: the edge of the toolkit. Scenario files are parsed strictly and validated into
//! the typed values of `dogfight-core` before any work starts; results are written as CSV and
//! JSON. Nothing numeric lives here.

pub mod acmi;
pub mod initial;
pub mod markup;
pub mod output;
pub mod plot;
pub mod scenario;
pub mod style;
pub mod sweep;

pub use scenario::{BackwardScenario, Scenario, ScenarioError};
