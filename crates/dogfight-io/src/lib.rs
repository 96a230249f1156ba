//! dogfight-io: the edge of the toolkit. Scenario files are parsed strictly and validated into
//! the typed values of `dogfight-core` before any work starts; results are written as CSV and
//! JSON; the studies of `dogfight_core::study` are rendered as Markdown, HTML and figures
//! ([`report`]). Nothing numeric lives here.

pub mod acmi;
pub mod envelope;
pub mod envelope_parquet;
pub mod files;
pub mod initial;
pub mod input;
pub mod markup;
pub mod output;
pub mod overrides;
pub mod plot;
pub mod region;
pub mod report;
pub mod scenario;
pub mod solve;
pub mod style;
pub mod sweep;
pub mod table;
pub mod trajectory;

pub use initial::{EngageJob, Initial, SolveJob};
pub use scenario::{AcmiOverrides, BackwardJob, Overrides, Scenario, ScenarioError};
pub use sweep::SweepJob;
