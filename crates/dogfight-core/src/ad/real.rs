//! [`Real`]: the scalar the physics is written over, `f64` for values and [`Dual`] for
//! values with derivatives, so that the f64 right-hand side and its exact Jacobian are one
//! code path (the standard model's minimax rates, the terminal state, the invariants of
//! the shooting).
//!
//! Generic code writes the constants on the right (`x * 2.0`, not `2.0 * x`: a bound
//! `f64: Mul<R>` would not be implied) and builds constants with [`Real::cst`]. IEEE
//! multiplication and addition are commutative, so `x * k` has the bits of `k * x`.

use core::fmt::Debug;
use core::ops::{Add, Div, Mul, Neg, Sub};

use super::Dual;

/// A real scalar: `f64`, or a dual number carrying derivatives.
pub trait Real:
    Copy
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// A constant.
    fn cst(v: f64) -> Self;
    /// The value (the real part).
    fn re(self) -> f64;
    /// sin and cos, by the `libm` crate (platform-independent bits; model/standard.rs).
    fn sin_cos(self) -> (Self, Self);
    /// cos, by the `libm` crate.
    fn cos(self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// |x|.
    fn abs(self) -> Self;
    /// The smaller by value (f64: `f64::min`).
    fn min(self, other: Self) -> Self;
    /// atan2(self, x) (std's, as the f64 code).
    fn atan2(self, x: Self) -> Self;
}

impl Real for f64 {
    #[inline]
    fn cst(v: f64) -> Self {
        v
    }
    #[inline]
    fn re(self) -> f64 {
        self
    }
    #[inline]
    fn sin_cos(self) -> (f64, f64) {
        libm::sincos(self)
    }
    #[inline]
    fn cos(self) -> f64 {
        libm::cos(self)
    }
    #[inline]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline]
    fn min(self, other: f64) -> f64 {
        f64::min(self, other)
    }
    #[inline]
    fn atan2(self, x: f64) -> f64 {
        f64::atan2(self, x)
    }
}

impl<const K: usize> Real for Dual<K> {
    #[inline]
    fn cst(v: f64) -> Self {
        Dual::cst(v)
    }
    #[inline]
    fn re(self) -> f64 {
        self.re
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        Dual::sin_cos(self)
    }
    #[inline]
    fn cos(self) -> Self {
        Dual::cos(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        Dual::sqrt(self)
    }
    #[inline]
    fn abs(self) -> Self {
        Dual::abs(self)
    }
    #[inline]
    fn min(self, other: Self) -> Self {
        Dual::min(self, other)
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        Dual::atan2(self, x)
    }
}
