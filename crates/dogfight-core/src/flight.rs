//! An aircraft's flight condition (Fig. 1) and its kinematics, model-independent. A module
//! of its own so that the game ([`crate::game`]) and the models ([`crate::model`], which
//! re-exports both types) use it without importing each other.

use crate::geom::velocity;

/// Position and velocity of one aircraft in the flat-earth inertial frame (ft, ft/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kinematics {
    /// x, y, z in ft (z up).
    pub pos: [f64; 3],
    /// Velocity components in ft/s.
    pub vel: [f64; 3],
}

/// An aircraft's flight condition in the thesis's variables (Fig. 1): position, speed V,
/// flight-path angle gamma and heading chi. This is the model-independent way to give a state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Flight {
    /// x, y, z in ft.
    pub pos: [f64; 3],
    /// Speed V in ft/s.
    pub speed: f64,
    /// Flight-path angle gamma in rad (positive climbing).
    pub gamma: f64,
    /// Heading chi in rad, from the x axis towards the y axis.
    pub chi: f64,
}

impl Flight {
    /// The velocity vector V (cos g cos c, cos g sin c, sin g) (Eqs 3-1..3-3).
    ///
    /// ```
    /// use dogfight_core::Flight;
    /// let f = Flight { pos: [0.0; 3], speed: 1000.0, gamma: 0.3, chi: -2.0 };
    /// let v = f.velocity();
    /// let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    /// assert!((speed - 1000.0).abs() < 1e-9);
    /// assert!((v[2] - 1000.0 * 0.3f64.sin()).abs() < 1e-9); // climbing at gamma
    /// // and back: the flight condition of its kinematics is itself
    /// let back = Flight::from_kinematics(&f.kinematics());
    /// assert!((back.gamma - f.gamma).abs() < 1e-12 && (back.chi - f.chi).abs() < 1e-12);
    /// ```
    pub fn velocity(&self) -> [f64; 3] {
        velocity(self.speed, self.gamma, self.chi)
    }

    /// Position and velocity.
    pub fn kinematics(&self) -> Kinematics {
        Kinematics {
            pos: self.pos,
            vel: self.velocity(),
        }
    }

    /// The flight condition of a position and velocity. At zero speed gamma and chi are 0.
    pub fn from_kinematics(k: &Kinematics) -> Flight {
        let [vx, vy, vz] = k.vel;
        let horizontal = vx.hypot(vy);
        Flight {
            pos: k.pos,
            speed: horizontal.hypot(vz),
            gamma: vz.atan2(horizontal),
            chi: vy.atan2(vx),
        }
    }
}
