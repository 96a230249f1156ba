//! Aircraft and game parameters (thesis Eqs 3-8..3-13 and Appendix C, Eqs C-1..C-4).

use serde::{Deserialize, Serialize};

use crate::error::{at_most, non_negative, positive, Error};
use crate::player::Player;

/// Standard gravity in ft/s^2. The thesis does not print g; this is the value we use.
pub const G_DEFAULT: f64 = 32.174;
/// Capture radius R in ft (Ch. II, Eq. 2-13).
pub const CAPTURE_RADIUS_DEFAULT: f64 = 5000.0;
/// Maximum lift coefficient. Not printed in the thesis; 0.75 is inferred from Ch. VII (the
/// open-loop evader's C_L at the start of Run 2 is 0.75 while saturated).
pub const CL_MAX_DEFAULT: f64 = 0.75;

/// Performance constants of one aircraft (Eqs 3-8..3-10, Appendix C).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Aircraft {
    /// k_T = T g / W, specific thrust in ft/s^2 (Eq. 3-9).
    pub k_t: f64,
    /// k_D = rho A g / (2 W), in 1/ft (Eq. 3-10).
    pub k_d: f64,
    /// k_0, zero-lift drag coefficient (Eq. 3-8).
    pub k_0: f64,
    /// k_I, induced drag factor (Eq. 3-8).
    pub k_i: f64,
    /// C_Lmax, the bound on |C_L| (Eq. 3-13).
    pub cl_max: f64,
    /// Vectogram model only: the specific excess force F in ft/s^2. `None` means
    /// F = k_D V(t_f)^2 C_Lmax (Eqs 6-99, 6-100).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force: Option<f64>,
}

impl Default for Aircraft {
    /// Appendix C: k_T = 13.416, k_D = 0.0002, k_0 = 0.04, k_I = 0.2; C_Lmax = 0.75.
    fn default() -> Self {
        Aircraft {
            k_t: 13.416,
            k_d: 0.0002,
            k_0: 0.04,
            k_i: 0.2,
            cl_max: CL_MAX_DEFAULT,
            force: None,
        }
    }
}

impl Aircraft {
    /// The aircraft's maximum specific lift force at speed `v`, F = k_D V^2 C_Lmax, ft/s^2
    /// (Eqs 6-99, 7-6): the maneuvering force the vectogram model and the vectogram-based
    /// laws attribute to it.
    ///
    /// ```
    /// use dogfight_core::Aircraft;
    /// // Appendix C's aircraft at Run 1's terminal speeds: 0.0002 * V^2 * 0.75.
    /// let a = Aircraft::default();
    /// assert!((a.max_lift_force(1200.0) - 216.0).abs() < 1e-12);
    /// assert!((a.max_lift_force(1100.0) - 181.5).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn max_lift_force(&self, v: f64) -> f64 {
        self.k_d * v * v * self.cl_max
    }

    /// The largest admissible k_T (ft/s^2), k_D (1/ft), k_0, k_I, C_Lmax and F (ft/s^2): far
    /// beyond any aircraft (Appendix C: 13.416, 0.0002, 0.04, 0.2, 0.75), and small enough
    /// that the products the models form stay finite.
    pub const BOUNDS: [f64; 6] = [1000.0, 1.0, 10.0, 100.0, 10.0, 1e5];

    /// Checks every constant; `prefix` names the aircraft in the error (`pursuer`/`evader`).
    pub fn validate(&self, prefix: &str) -> Result<(), Error> {
        let f = |name: &str| format!("{prefix}.{name}");
        non_negative(&f("k_t"), self.k_t)?;
        positive(&f("k_d"), self.k_d)?;
        non_negative(&f("k_0"), self.k_0)?;
        positive(&f("k_i"), self.k_i)?;
        positive(&f("cl_max"), self.cl_max)?;
        if let Some(force) = self.force {
            positive(&f("force"), force)?;
        }
        // Beyond these the models mean nothing (and speeds, ranges and invariants overflow):
        // [`Aircraft::BOUNDS`].
        let [kt, kd, k0, ki, cl, force] = Aircraft::BOUNDS;
        at_most(
            &f("k_t"),
            self.k_t,
            kt,
            "ft/s^2 (specific thrust of about 30 g)",
        )?;
        at_most(&f("k_d"), self.k_d, kd, "1/ft")?;
        at_most(&f("k_0"), self.k_0, k0, "(zero-lift drag coefficient)")?;
        at_most(&f("k_i"), self.k_i, ki, "(induced drag factor)")?;
        at_most(&f("cl_max"), self.cl_max, cl, "(lift coefficient)")?;
        if let Some(v) = self.force {
            at_most(&f("force"), v, force, "ft/s^2 (about 3000 g)")?;
        }
        Ok(())
    }
}

/// Everything that defines the game apart from the state: both aircraft, g and R.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameParams {
    /// Acceleration of gravity in ft/s^2.
    pub g: f64,
    /// Radius R of the capture sphere in ft.
    pub capture_radius: f64,
    /// The pursuer's constants.
    pub pursuer: Aircraft,
    /// The evader's constants.
    pub evader: Aircraft,
}

impl Default for GameParams {
    fn default() -> Self {
        GameParams {
            g: G_DEFAULT,
            capture_radius: CAPTURE_RADIUS_DEFAULT,
            pursuer: Aircraft::default(),
            evader: Aircraft::default(),
        }
    }
}

impl GameParams {
    /// The aircraft of `who`.
    pub fn aircraft(&self, who: Player) -> &Aircraft {
        match who {
            Player::Pursuer => &self.pursuer,
            Player::Evader => &self.evader,
        }
    }

    /// The largest admissible g, ft/s^2.
    pub const MAX_G: f64 = 1000.0;
    /// The largest admissible capture radius, ft (a tenth of [`crate::geom::MAX_POSITION`]).
    pub const MAX_CAPTURE_RADIUS: f64 = 1e8;

    /// Checks every field.
    pub fn validate(&self) -> Result<(), Error> {
        non_negative("g", self.g)?;
        positive("capture_radius", self.capture_radius)?;
        at_most("g", self.g, Self::MAX_G, "ft/s^2 (about 30 Earth g)")?;
        at_most(
            "capture_radius",
            self.capture_radius,
            Self::MAX_CAPTURE_RADIUS,
            "ft",
        )?;
        self.pursuer.validate("pursuer")?;
        self.evader.validate("evader")?;
        Ok(())
    }

    /// Sets C_Lmax of both aircraft.
    pub fn with_cl_max(mut self, cl_max: f64) -> Self {
        self.pursuer.cl_max = cl_max;
        self.evader.cl_max = cl_max;
        self
    }
}
