//! The studies of the report (src/study/) as library values: the science asserted on the
//! values themselves, not through the command line.

mod capture_region;
mod chapter7;
mod optimal_play;
mod random_starts;
