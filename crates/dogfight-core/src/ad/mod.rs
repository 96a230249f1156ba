//! Automatic differentiation: forward-mode dual numbers ([`Dual`]) and the scalar trait
//! [`Real`] over which the physics is written once for values and derivatives.

pub mod dual;
pub mod real;

pub use dual::Dual;
pub use real::Real;
