//! Three-vector helpers (ft, ft/s, rad), one copy each for the whole workspace.
//!
//! The flat-earth inertial frame of the thesis (Fig. 1): x and y horizontal, z up. Headings
//! chi are measured from the x axis towards the y axis, flight-path angles gamma from the
//! horizontal, positive climbing.
//!
//! ```
//! use dogfight_core::geom::{cross, dot, norm, rotate_z, unit};
//! let a = [3.0, 4.0, 0.0];
//! assert_eq!(norm(&a), 5.0);
//! assert_eq!(unit(&a), Some([0.6, 0.8, 0.0]));
//! assert_eq!(dot(&a, &cross(&a, &[0.0, 0.0, 1.0])), 0.0);
//! let r = rotate_z(&[1.0, 0.0, 2.0], core::f64::consts::FRAC_PI_2);
//! assert!((r[0]).abs() < 1e-15 && (r[1] - 1.0).abs() < 1e-15 && r[2] == 2.0);
//! ```

/// The largest admissible |coordinate| of a position, ft (about 190,000 miles): far beyond
/// any engagement, and small enough that ranges, their squares and the products the models
/// and the quartic (6-95) form stay finite.
pub const MAX_POSITION: f64 = 1e9;

/// a . b.
#[inline]
pub fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// a - b.
#[inline]
pub fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// a + b.
#[inline]
pub fn add(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// s a.
#[inline]
pub fn scale(s: f64, a: &[f64; 3]) -> [f64; 3] {
    [s * a[0], s * a[1], s * a[2]]
}

/// a + s b.
#[inline]
pub fn axpy(a: &[f64; 3], s: f64, b: &[f64; 3]) -> [f64; 3] {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

/// a x b.
#[inline]
pub fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// |a|, as sqrt(a . a) (overflows to infinity beyond about 1e154; use [`norm_scaled`] where
/// that can happen).
#[inline]
pub fn norm(a: &[f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// |a| without intermediate overflow or underflow (hypot-style scaling).
#[inline]
pub fn norm_scaled(a: &[f64; 3]) -> f64 {
    a[0].hypot(a[1]).hypot(a[2])
}

/// a / |a|, or `None` for a zero or non-finite length.
#[inline]
pub fn unit(a: &[f64; 3]) -> Option<[f64; 3]> {
    let n = norm(a);
    (n > 0.0 && n.is_finite()).then(|| [a[0] / n, a[1] / n, a[2] / n])
}

/// a / |a|, or `fallback` for a zero or non-finite length.
#[inline]
pub fn unit_or(a: &[f64; 3], fallback: &[f64; 3]) -> [f64; 3] {
    unit(a).unwrap_or(*fallback)
}

/// Rotation of `p` by `angle` about the z axis.
#[inline]
pub fn rotate_z(p: &[f64; 3], angle: f64) -> [f64; 3] {
    let (s, c) = angle.sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1], p[2]]
}

/// The velocity vector of speed `v` at flight-path angle `gamma` and heading `chi`,
/// V (cos g cos c, cos g sin c, sin g) (Eqs 3-1..3-3).
#[inline]
pub fn velocity(v: f64, gamma: f64, chi: f64) -> [f64; 3] {
    let (sg, cg) = gamma.sin_cos();
    let (sc, cc) = chi.sin_cos();
    [v * cg * cc, v * cg * sc, v * sg]
}

/// The flight-path frame of a velocity direction (gamma, chi): the unit velocity V^, the
/// lift direction at zero bank n_up = (-sin g cos c, -sin g sin c, cos g), and the side
/// direction n_side = (-sin c, cos c, 0). A lift C_L at bank mu points along
/// cos mu n_up + sin mu n_side (Eqs 3-18, 3-19; the components of Eq. 7-3).
#[inline]
pub fn flight_frame(gamma: f64, chi: f64) -> [[f64; 3]; 3] {
    let (sg, cg) = gamma.sin_cos();
    let (sc, cc) = chi.sin_cos();
    [
        [cg * cc, cg * sc, sg],
        [-sg * cc, -sg * sc, cg],
        [-sc, cc, 0.0],
    ]
}

/// The angle wrapped into (-pi, pi].
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = core::f64::consts::TAU;
    let w = a - two_pi * (a / two_pi).round();
    if w <= -core::f64::consts::PI {
        w + two_pi
    } else {
        w
    }
}
