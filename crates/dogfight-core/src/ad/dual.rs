//! Forward-mode dual numbers with a fixed number `K` of derivative directions: the value
//! and its derivatives with respect to `K` seeds, carried through every arithmetic
//! operation. Used to differentiate the standard model's minimax right-hand side exactly
//! (the variational equations of the shooting method) and the terminal-state and residual
//! maps, through the same generic code as the f64 values ([`super::Real`]).
//!
//! The value part of every operation is the f64 operation itself (a quotient is `a / b`,
//! sin and cos are libm's, atan2 is std's, as in the f64 code), so a dual evaluation's
//! values have exactly the bits of the f64 evaluation. Written here rather than taken from
//! `num-dual`: num-dual's values go through std's sin/cos (glibc's, whose bits differ from
//! libm's in a few percent of arguments, so the dual values would not reproduce the f64
//! path) and its fixed-size directions are nalgebra vectors (the nalgebra/simba dependency
//! tree in the core); these 250 lines are stack arrays with no dependency.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// A value `re` and its derivatives `eps[k]` with respect to `K` seeds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const K: usize> {
    /// The value.
    pub re: f64,
    /// The derivatives.
    pub eps: [f64; K],
}

impl<const K: usize> Dual<K> {
    /// A constant (zero derivatives).
    #[inline]
    pub const fn cst(re: f64) -> Self {
        Dual { re, eps: [0.0; K] }
    }

    /// The seed `k`: value `re`, derivative 1 in direction `k`.
    #[inline]
    pub fn var(re: f64, k: usize) -> Self {
        let mut eps = [0.0; K];
        eps[k] = 1.0;
        Dual { re, eps }
    }

    /// The chain rule for a scalar function with value `f` and derivative `df` at `re`.
    #[inline]
    fn chain(&self, f: f64, df: f64) -> Self {
        let mut eps = self.eps;
        for e in &mut eps {
            *e *= df;
        }
        Dual { re: f, eps }
    }

    /// sin and cos (by the libm crate, as the f64 standard model: platform-independent bits).
    #[inline]
    pub fn sin_cos(self) -> (Self, Self) {
        let (s, c) = libm::sincos(self.re);
        (self.chain(s, c), self.chain(c, -s))
    }

    /// cos (by the libm crate).
    #[inline]
    pub fn cos(self) -> Self {
        let (s, c) = (libm::sin(self.re), libm::cos(self.re));
        self.chain(c, -s)
    }

    /// Square root (derivative infinite at 0).
    #[inline]
    pub fn sqrt(self) -> Self {
        let s = self.re.sqrt();
        self.chain(s, 0.5 / s)
    }

    /// |x| (derivative sign(x); 0 at 0 is taken as +).
    #[inline]
    pub fn abs(self) -> Self {
        if self.re < 0.0 {
            -self
        } else {
            self
        }
    }

    /// The smaller by value (ties: `self`).
    #[inline]
    pub fn min(self, other: Self) -> Self {
        if other.re < self.re {
            other
        } else {
            self
        }
    }

    /// asin.
    #[inline]
    pub fn asin(self) -> Self {
        self.chain(self.re.asin(), 1.0 / (1.0 - self.re * self.re).sqrt())
    }

    /// atan2(self, x).
    #[inline]
    pub fn atan2(self, x: Self) -> Self {
        let (y, xr) = (self.re, x.re);
        let d = y * y + xr * xr;
        let mut eps = [0.0; K];
        for (k, e) in eps.iter_mut().enumerate() {
            *e = (xr * self.eps[k] - y * x.eps[k]) / d;
        }
        Dual {
            re: y.atan2(xr),
            eps,
        }
    }
}

impl<const K: usize> Add for Dual<K> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        self.re += o.re;
        for (a, b) in self.eps.iter_mut().zip(o.eps) {
            *a += b;
        }
        self
    }
}

impl<const K: usize> Sub for Dual<K> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: Self) -> Self {
        self.re -= o.re;
        for (a, b) in self.eps.iter_mut().zip(o.eps) {
            *a -= b;
        }
        self
    }
}

impl<const K: usize> Mul for Dual<K> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let mut eps = [0.0; K];
        for (k, e) in eps.iter_mut().enumerate() {
            *e = self.eps[k] * o.re + self.re * o.eps[k];
        }
        Dual {
            re: self.re * o.re,
            eps,
        }
    }
}

impl<const K: usize> Div for Dual<K> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.re;
        let q = self.re / o.re;
        let mut eps = [0.0; K];
        for (k, e) in eps.iter_mut().enumerate() {
            *e = (self.eps[k] - q * o.eps[k]) * inv;
        }
        Dual { re: q, eps }
    }
}

impl<const K: usize> Neg for Dual<K> {
    type Output = Self;
    #[inline]
    fn neg(mut self) -> Self {
        self.re = -self.re;
        for e in &mut self.eps {
            *e = -*e;
        }
        self
    }
}

impl<const K: usize> Add<f64> for Dual<K> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: f64) -> Self {
        self.re += o;
        self
    }
}

impl<const K: usize> Sub<f64> for Dual<K> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: f64) -> Self {
        self.re -= o;
        self
    }
}

impl<const K: usize> Mul<f64> for Dual<K> {
    type Output = Self;
    #[inline]
    fn mul(self, o: f64) -> Self {
        self.chain(self.re * o, o)
    }
}

impl<const K: usize> Div<f64> for Dual<K> {
    type Output = Self;
    #[inline]
    fn div(self, o: f64) -> Self {
        let inv = 1.0 / o;
        let mut eps = self.eps;
        for e in &mut eps {
            *e *= inv;
        }
        Dual {
            re: self.re / o,
            eps,
        }
    }
}

impl<const K: usize> Add<Dual<K>> for f64 {
    type Output = Dual<K>;
    #[inline]
    fn add(self, o: Dual<K>) -> Dual<K> {
        o + self
    }
}

impl<const K: usize> Sub<Dual<K>> for f64 {
    type Output = Dual<K>;
    #[inline]
    fn sub(self, o: Dual<K>) -> Dual<K> {
        -o + self
    }
}

impl<const K: usize> Mul<Dual<K>> for f64 {
    type Output = Dual<K>;
    #[inline]
    fn mul(self, o: Dual<K>) -> Dual<K> {
        o * self
    }
}

impl<const K: usize> Div<Dual<K>> for f64 {
    type Output = Dual<K>;
    #[inline]
    fn div(self, o: Dual<K>) -> Dual<K> {
        let inv = 1.0 / o.re;
        o.chain(self / o.re, -self * inv * inv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_of_a_composite_match_the_closed_form() {
        // f(x, y) = sin(x) y / sqrt(x^2 + y^2) - atan2(y, x) + asin(x / 3)
        let (x, y) = (0.7, -1.3);
        let (dx, dy) = (Dual::<2>::var(x, 0), Dual::<2>::var(y, 1));
        let (s, _) = dx.sin_cos();
        let f = s * dy / (dx * dx + dy * dy).sqrt() - dy.atan2(dx) + (dx / 3.0).asin();
        let r2: f64 = x * x + y * y;
        let r = r2.sqrt();
        let fx = x.cos() * y / r - x.sin() * y * x / (r2 * r)
            + y / r2
            + 1.0 / (3.0 * (1.0 - x * x / 9.0).sqrt());
        let fy = x.sin() / r - x.sin() * y * y / (r2 * r) - x / r2;
        assert!((f.eps[0] - fx).abs() < 1e-14, "{} vs {fx}", f.eps[0]);
        assert!((f.eps[1] - fy).abs() < 1e-14, "{} vs {fy}", f.eps[1]);
        let g = 2.0 / dx - 1.0 - dy + (-dx).abs() * 3.0;
        assert!((g.eps[0] - (-2.0 / (x * x) + 3.0)).abs() < 1e-14);
        assert_eq!(g.eps[1], -1.0);
    }
}
