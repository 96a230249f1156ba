//! Tests of the feedback laws, one module per law (`src/strategy/`, and for the laws built on a
//! solver or on the game of kind `src/solve/open_loop.rs` and `src/kind/escape.rs`), each
//! checking the law against what the thesis says it does, computed independently of its code.

#[path = "../common/mod.rs"]
mod common;

mod app_b;
mod escape;
mod open_loop;
mod pseudo;
mod pure_pursuit;
mod vectogram;

use common::Rng;
use dogfight_core::geom::{dot, flight_frame, norm, sub};
use dogfight_core::model::{Lift, Model, Standard};
use dogfight_core::strategy::Observation;
use dogfight_core::{GameParams, Player};

/// Capture radius R, ft.
pub const R: f64 = 5000.0;

/// A standard-model pair `[x_P, x_E]` (`[x, y, z, V, gamma, chi]`) drawn from stream `i` of
/// `seed`: ranges 6,000-40,000 ft in any direction, speeds 500-1500 ft/s. Even `i`: any
/// headings with |gamma| < 1.2 rad; odd `i`: both flying within about 0.3 rad of the line of
/// sight from P to E (near a tail chase, where lifts below C_Lmax occur).
pub fn standard_pair(seed: u64, i: u64) -> [[f64; 6]; 2] {
    let mut g = Rng::stream(seed, i);
    let d = g.uniform(6000.0, 40000.0);
    let u = g.unit_vector();
    let (gamma_los, chi_los) = (u[2].asin(), u[1].atan2(u[0]));
    let mut flight = |pos: [f64; 3]| {
        let (gamma, chi) = if i.is_multiple_of(2) {
            (g.uniform(-1.2, 1.2), g.uniform(-3.1, 3.1))
        } else {
            let gamma = (gamma_los + g.uniform(-0.3, 0.3)).clamp(-1.2, 1.2);
            (gamma, chi_los + g.uniform(-0.3, 0.3))
        };
        [pos[0], pos[1], pos[2], g.uniform(500.0, 1500.0), gamma, chi]
    };
    let p = flight([0.0, 0.0, 20000.0]);
    let e = flight([d * u[0], d * u[1], 20000.0 + d * u[2]]);
    [p, e]
}

/// The observation of `who` in the pair `x`.
pub fn observe<'a, M: Model<6>>(
    model: &'a M,
    x: &'a [[f64; 6]; 2],
    who: Player,
) -> Observation<'a, M, 6> {
    let i = who.index();
    Observation {
        t: 0.0,
        me: who,
        own: &x[i],
        opponent: &x[1 - i],
        model,
        capture_radius: R,
        kinematics: None,
    }
}

/// The standard model of the default game.
pub fn standard() -> Standard {
    Standard::new(&GameParams::default())
}

/// The lift as a vector in units of C_L: C_L (cos mu n_up + sin mu n_side) (Eqs 3-18, 3-19),
/// from the thesis's frame, not from the laws' helpers.
pub fn lift_vector(x: &[f64; 6], u: &Lift) -> [f64; 3] {
    let [_, up, side] = flight_frame(x[4], x[5]);
    let (s, c) = u.mu.sin_cos();
    std::array::from_fn(|k| u.cl * (c * up[k] + s * side[k]))
}

/// The inertial acceleration of `who` under control `u`, from the model's rates:
/// a = V' V^ + V gamma' n_up + V cos(gamma) chi' n_side.
pub fn acceleration(m: &Standard, who: Player, x: &[f64; 6], u: &Lift) -> [f64; 3] {
    let f = m.dynamics(who, x, u);
    let [vhat, up, side] = flight_frame(x[4], x[5]);
    let (v, cg) = (x[3], x[4].cos());
    std::array::from_fn(|k| f[3] * vhat[k] + v * f[4] * up[k] + v * cg * f[5] * side[k])
}

/// The unit line of sight from P to E, r^ = (r_E - r_P) / |r_E - r_P|.
pub fn line_of_sight(x: &[[f64; 6]; 2]) -> [f64; 3] {
    let r = sub(&[x[1][0], x[1][1], x[1][2]], &[x[0][0], x[0][1], x[0][2]]);
    let n = norm(&r);
    std::array::from_fn(|k| r[k] / n)
}

/// The part of `a` normal to the unit vector `n`.
pub fn normal_part(a: &[f64; 3], n: &[f64; 3]) -> [f64; 3] {
    let s = dot(a, n);
    std::array::from_fn(|k| a[k] - s * n[k])
}
