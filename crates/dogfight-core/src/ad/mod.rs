//! Automatic differentiation: forward-mode dual numbers ([`Dual`]).

pub mod dual;

pub use dual::Dual;
