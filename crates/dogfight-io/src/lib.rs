//! dogfight-io: the edge of the toolkit. Scenario files are parsed strictly and validated into
//! the typed values of `dogfight-core` before any work starts; results are written as CSV and
//! JSON. Nothing numeric lives here.

pub mod acmi;
pub mod initial;
pub mod output;
pub mod plot;
pub mod scenario;
pub mod sweep;
pub mod table;

pub use initial::{EngageJob, Initial, SolveJob};
pub use scenario::{AcmiOverrides, BackwardJob, Overrides, Scenario, ScenarioError};
pub use sweep::SweepJob;
