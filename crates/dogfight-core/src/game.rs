//! The game apart from the aircraft models (Ch. II and IV): the capture sphere, the terminal
//! parameters S1..S7, the transversality conditions and the usable part.

use serde::{Deserialize, Serialize};

use crate::ad::Real;
use crate::error::{finite, positive, Error};
use crate::flight::Flight;
use crate::geom::{dot, rotate_z, sub};
use crate::pair::Pair;
// The players live in their own module (crate::player), re-exported here and at the crate
// root.
pub use crate::player::Player;

/// The seven terminal parameters of Fig. 2 (Eqs 4-82..4-93). The frame has its origin at the
/// pursuer's terminal position, z up, and the x axis turned so that the pursuer's terminal
/// heading is 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TerminalParams {
    /// S1: the pursuer's terminal speed V_P(t_f), ft/s (Eq. 4-85).
    pub s1: f64,
    /// S2: the pursuer's terminal flight-path angle gamma_P(t_f), rad (Eq. 4-86).
    pub s2: f64,
    /// S3: elevation of the evader seen from the pursuer at t_f, rad (Eqs 4-88..4-90).
    pub s3: f64,
    /// S4: azimuth of the evader seen from the pursuer at t_f, rad (Eqs 4-88, 4-89).
    pub s4: f64,
    /// S5: the evader's terminal speed V_E(t_f), ft/s (Eq. 4-91).
    pub s5: f64,
    /// S6: the evader's terminal flight-path angle gamma_E(t_f), rad (Eq. 4-92).
    pub s6: f64,
    /// S7: the evader's terminal heading chi_E(t_f), rad (Eq. 4-93, read as chi_E = S7).
    pub s7: f64,
}

impl TerminalParams {
    /// From `[S1, .., S7]`.
    pub fn new(s: [f64; 7]) -> Self {
        TerminalParams {
            s1: s[0],
            s2: s[1],
            s3: s[2],
            s4: s[3],
            s5: s[4],
            s6: s[5],
            s7: s[6],
        }
    }

    /// `[S1, .., S7]`.
    pub fn to_array(&self) -> [f64; 7] {
        [
            self.s1, self.s2, self.s3, self.s4, self.s5, self.s6, self.s7,
        ]
    }

    /// Checks that the parameters describe a regular terminal state: all finite, speeds
    /// positive, flight-path angles inside (-90, 90) degrees. Closing is checked separately by
    /// [`TerminalState::check_usable`].
    pub fn validate(&self) -> Result<(), Error> {
        for (i, v) in self.to_array().iter().enumerate() {
            finite(&format!("terminal.s{}", i + 1), *v)?;
        }
        positive("terminal.s1", self.s1)?;
        positive("terminal.s5", self.s5)?;
        for (name, g) in [("terminal.s2", self.s2), ("terminal.s6", self.s6)] {
            if g.abs() >= core::f64::consts::FRAC_PI_2 {
                return Err(Error::field(
                    name,
                    format!(
                        "a flight-path angle must be inside (-90, 90) degrees (vertical flight is \
                         singular), got {g} rad"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The terminal state on the capture sphere of radius `r` (Eqs 4-82..4-93), with
    /// std's sin and cos of S3, S4 ([`terminal_position`]).
    ///
    /// ```
    /// use dogfight_core::game::{TerminalParams, THESIS_RUNS};
    ///
    /// let s = TerminalParams::new(THESIS_RUNS[2]);
    /// let t = s.terminal_state(5000.0);
    /// // On the sphere |r_E - r_P| = R (Eq. 2-13), the pursuer at the origin heading 0.
    /// assert!((t.range() - 5000.0).abs() < 1e-9);
    /// assert_eq!((t.pursuer.pos, t.pursuer.chi), ([0.0; 3], 0.0));
    /// assert_eq!((t.evader.speed, t.evader.chi), (s.s5, s.s7));
    /// // Eq. 4-97's margin is -dr/dt at t_f: positive on the usable part.
    /// assert!((s.closing_speed() + t.range_rate()).abs() < 1e-9);
    /// assert!(t.check_usable().is_ok());
    /// ```
    pub fn terminal_state(&self, r: f64) -> TerminalState {
        TerminalState {
            pursuer: Flight {
                pos: [0.0, 0.0, 0.0],
                speed: self.s1,
                gamma: self.s2,
                chi: 0.0,
            },
            evader: Flight {
                pos: terminal_position(self.s3.sin_cos(), self.s4.sin_cos(), r),
                speed: self.s5,
                gamma: self.s6,
                chi: self.s7,
            },
        }
    }

    /// The terminal augmented state `[(x_P, lambda_P), (x_E, lambda_E)]` of S = `s` over any
    /// [`Real`] (dual numbers seeded in S give its derivatives): the states of
    /// [`TerminalParams::terminal_state`] (pursuer at the origin, heading 0; Eqs 4-82..4-93)
    /// and the transversality costates ([`position_costate`]; the other costates vanish,
    /// Eqs 4-61..4-63). Sin and cos are [`Real::sin_cos`]'s (libm's for f64, as the models');
    /// `None` when the state is not closing.
    pub fn terminal_augmented<R: Real>(s: &[R; 7], r: f64) -> Option<[[R; 12]; 2]> {
        let z = R::cst(0.0);
        let pos_e = terminal_position(s[2].sin_cos(), s[3].sin_cos(), r);
        let vel = |speed: R, gamma: R, chi: R| {
            let (sg, cg) = gamma.sin_cos();
            let (sc, cc) = chi.sin_cos();
            [speed * cg * cc, speed * cg * sc, speed * sg]
        };
        let vp = vel(s[0], s[1], z);
        let ve = vel(s[4], s[5], s[6]);
        let v = [ve[0] - vp[0], ve[1] - vp[1], ve[2] - vp[2]];
        let lp = position_costate(&pos_e, &v)?;
        Some([
            [z, z, z, s[0], s[1], z, lp[0], lp[1], lp[2], z, z, z],
            [
                pos_e[0], pos_e[1], pos_e[2], s[4], s[5], s[6], -lp[0], -lp[1], -lp[2], z, z, z,
            ],
        ])
    }

    /// Margin of the usable part, S1 [sin S2 sin S3 + cos S2 cos S3 cos S4] -
    /// S5 [sin S3 sin S6 + cos S3 cos S6 cos(S7 - S4)] = -dr/dt at t_f; its zero set is the
    /// boundary of the usable part (Eq. 4-97), and it must be positive for capture.
    pub fn closing_speed(&self) -> f64 {
        let p = self.s2.sin() * self.s3.sin() + self.s2.cos() * self.s3.cos() * self.s4.cos();
        let e = self.s3.sin() * self.s6.sin()
            + self.s3.cos() * self.s6.cos() * (self.s7 - self.s4).cos();
        self.s1 * p - self.s5 * e
    }
}

/// Both aircraft's flight conditions at t_f, in any frame (z up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TerminalState {
    /// The pursuer at t_f.
    pub pursuer: Flight,
    /// The evader at t_f.
    pub evader: Flight,
}

impl From<Pair<Flight>> for TerminalState {
    fn from(p: Pair<Flight>) -> Self {
        TerminalState {
            pursuer: p.pursuer,
            evader: p.evader,
        }
    }
}

impl From<TerminalState> for Pair<Flight> {
    fn from(t: TerminalState) -> Self {
        Pair::new(t.pursuer, t.evader)
    }
}

impl TerminalState {
    /// Both flight conditions, named.
    pub fn flights(&self) -> Pair<Flight> {
        (*self).into()
    }

    /// The flight condition of `who`.
    pub fn flight(&self, who: Player) -> &Flight {
        match who {
            Player::Pursuer => &self.pursuer,
            Player::Evader => &self.evader,
        }
    }

    /// r = r_E - r_P (Eq. 6-73).
    pub fn relative_position(&self) -> [f64; 3] {
        sub(&self.evader.pos, &self.pursuer.pos)
    }

    /// v = v_E - v_P (Eq. 6-74).
    pub fn relative_velocity(&self) -> [f64; 3] {
        sub(&self.evader.velocity(), &self.pursuer.velocity())
    }

    /// |r_E - r_P|.
    pub fn range(&self) -> f64 {
        let r = self.relative_position();
        dot(&r, &r).sqrt()
    }

    /// dr/dt = (r . v) / |r| (Eq. 6-75); independent of the controls (Ch. IV).
    pub fn range_rate(&self) -> f64 {
        dot(&self.relative_position(), &self.relative_velocity()) / self.range()
    }

    /// Checks that the state lies on the capture sphere |r| = R to 1e-9 relative (Eq. 2-13).
    pub fn check_on_sphere(&self, capture_radius: f64) -> Result<(), Error> {
        positive("capture_radius", capture_radius)?;
        let range = self.range();
        if !range.is_finite() || (range - capture_radius).abs() > 1e-9 * capture_radius {
            return Err(Error::field(
                "terminal",
                format!(
                    "the terminal range must equal the capture radius {capture_radius} ft, got \
                     {range} ft"
                ),
            ));
        }
        Ok(())
    }

    /// The usable part (Eqs 4-94..4-97): dr/dt < 0 at t_f.
    pub fn check_usable(&self) -> Result<(), Error> {
        let range_rate = self.range_rate();
        if range_rate.is_nan() || range_rate >= 0.0 {
            return Err(Error::NotClosing { range_rate });
        }
        Ok(())
    }

    /// The transversality conditions for the position costates (Eqs 4-58..4-60, 4-69):
    /// lambda_rP(t_f) = 2 nu (r_P - r_E) = -lambda_rE(t_f), with 2 nu = -1 / (r . v) chosen so
    /// that H(t_f) = 0 (Eq. 4-57). Returns `[lambda_rP, lambda_rE]`; the other costates vanish
    /// at t_f (Eqs 4-61..4-63). Requires a closing state (`r . v < 0`, so nu > 0).
    pub fn position_costates(&self) -> Result<[[f64; 3]; 2], Error> {
        self.check_usable()?;
        let lp = position_costate(&self.relative_position(), &self.relative_velocity()).ok_or(
            Error::NotClosing {
                range_rate: self.range_rate(),
            },
        )?;
        Ok([lp, [-lp[0], -lp[1], -lp[2]]])
    }

    /// The same state seen in a frame turned by `angle` about the vertical and then shifted
    /// by `shift` (the game's symmetries).
    pub fn rotated_translated(&self, angle: f64, shift: [f64; 3]) -> TerminalState {
        let f = |a: &Flight| {
            let p = rotate_z(&a.pos, angle);
            Flight {
                pos: [p[0] + shift[0], p[1] + shift[1], p[2] + shift[2]],
                speed: a.speed,
                gamma: a.gamma,
                chi: a.chi + angle,
            }
        };
        TerminalState {
            pursuer: f(&self.pursuer),
            evader: f(&self.evader),
        }
    }
}

/// The evader's terminal position r_E(t_f) = R (cos S3 cos S4, cos S3 sin S4, sin S3) with
/// the pursuer at the origin (Eqs 4-88..4-90), from (sin, cos) of S3 and of S4, over any
/// [`Real`].
#[inline]
pub fn terminal_position<R: Real>((s3s, s3c): (R, R), (s4s, s4c): (R, R), r: f64) -> [R; 3] {
    [s3c * r * s4c, s3c * r * s4s, s3s * r]
}

/// The pursuer's position costates at t_f from the relative position r and velocity v
/// there (Eqs 4-58..4-60, 4-69): lambda_rP = 2 nu (r_P - r_E) = -2 nu r with
/// 2 nu = -1 / (r . v), so that H(t_f) = 0 (Eq. 4-57); lambda_rE = -lambda_rP. Over any
/// [`Real`]; `None` unless the state is closing (r . v < 0, so nu > 0).
#[inline]
pub fn position_costate<R: Real>(r: &[R; 3], v: &[R; 3]) -> Option<[R; 3]> {
    let rv = r[0] * v[0] + r[1] * v[1] + r[2] * v[2];
    if rv.re() >= 0.0 || rv.re().is_nan() {
        return None;
    }
    let two_nu = R::cst(-1.0) / rv;
    Some([-two_nu * r[0], -two_nu * r[1], -two_nu * r[2]])
}

/// The four terminal states of the thesis's Runs 1-4 (Appendix C), as `[S1, .., S7]`.
pub const THESIS_RUNS: [[f64; 7]; 4] = [
    [1200.0, 0.001, 0.001, 0.001, 1100.0, -0.001, -0.001],
    [1200.0, 0.001, 0.001, 0.001, 1100.0, 0.1, 0.1],
    [1200.0, 0.1, 0.1, 0.1, 1100.0, -0.1, -0.1],
    [900.0, 0.1, 0.1, 0.1, 700.0, -0.1, -0.1],
];
