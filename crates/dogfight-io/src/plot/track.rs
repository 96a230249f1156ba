//! The paths a figure draws: each aircraft's samples (or the evader's relative to the pursuer)
//! interpolated in time, cubic Hermite with velocities and linear without, and how the
//! engagement ends (capture or not) as far as the samples tell.

use dogfight_core::geom::{dot, norm, sub};

use super::{CsvKind, Trajectory, Who};

/// Time step of the drawn curve when velocities allow Hermite interpolation, s.
const CURVE_DT: f64 = 0.05;

/// A path to draw: one aircraft in real space, or the evader relative to the pursuer.
pub(crate) struct Track {
    t: Vec<f64>,
    pos: Vec<[f64; 3]>,
    vel: Option<Vec<[f64; 3]>>,
}

impl Track {
    pub(crate) fn real(traj: &Trajectory, who: Who) -> Track {
        Track {
            t: traj.t().to_vec(),
            pos: traj.positions(who).to_vec(),
            vel: traj.velocities(who).map(<[_]>::to_vec),
        }
    }

    pub(crate) fn relative(traj: &Trajectory) -> Track {
        let diff = |a: &[[f64; 3]], b: &[[f64; 3]]| -> Vec<[f64; 3]> {
            a.iter().zip(b).map(|(a, b)| sub(a, b)).collect()
        };
        let vel = match (traj.velocities(Who::Evader), traj.velocities(Who::Pursuer)) {
            (Some(ve), Some(vp)) => Some(diff(ve, vp)),
            _ => None,
        };
        Track {
            t: traj.t().to_vec(),
            pos: diff(traj.positions(Who::Evader), traj.positions(Who::Pursuer)),
            vel,
        }
    }

    /// Position in interval i (t[i] < t[i+1]) at fraction s.
    fn eval(&self, i: usize, s: f64) -> [f64; 3] {
        let (p0, p1) = (self.pos[i], self.pos[i + 1]);
        match &self.vel {
            Some(v) => {
                let dt = self.t[i + 1] - self.t[i];
                let (v0, v1) = (v[i], v[i + 1]);
                let s2 = s * s;
                let s3 = s2 * s;
                let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
                let h10 = s3 - 2.0 * s2 + s;
                let h01 = -2.0 * s3 + 3.0 * s2;
                let h11 = s3 - s2;
                std::array::from_fn(|k| {
                    h00 * p0[k] + h10 * dt * v0[k] + h01 * p1[k] + h11 * dt * v1[k]
                })
            }
            None => std::array::from_fn(|k| p0[k] + s * (p1[k] - p0[k])),
        }
    }

    /// Position at time `time`: interpolated inside the samples, held before the first,
    /// extrapolated with the last velocity (held without one) after the last.
    pub(crate) fn at(&self, time: f64) -> [f64; 3] {
        let n = self.t.len();
        let last = n - 1;
        if time >= self.t[last] {
            let p = self.pos[last];
            return match &self.vel {
                Some(v) => {
                    let d = time - self.t[last];
                    std::array::from_fn(|k| p[k] + d * v[last][k])
                }
                None => p,
            };
        }
        if time <= self.t[0] {
            return self.pos[0];
        }
        let i = self.t.partition_point(|&x| x <= time) - 1;
        let dt = self.t[i + 1] - self.t[i];
        self.eval(i, (time - self.t[i]) / dt)
    }

    /// The curve to draw, from the first sample to `t_end` (>= the last sample's time).
    pub(crate) fn curve(&self, t_end: f64) -> Vec<[f64; 3]> {
        let n = self.t.len();
        let mut out = Vec::with_capacity(n);
        for i in 0..n.saturating_sub(1) {
            let dt = self.t[i + 1] - self.t[i];
            if dt <= 0.0 {
                continue;
            }
            let k = if self.vel.is_some() {
                (dt / CURVE_DT).ceil().clamp(1.0, 200.0) as usize
            } else {
                1
            };
            for j in 0..k {
                out.push(self.eval(i, j as f64 / k as f64));
            }
        }
        out.push(self.pos[n - 1]);
        if t_end > self.t[n - 1] {
            out.push(self.at(t_end));
        }
        out
    }
}

/// How an engagement ends, as far as the CSV tells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ending {
    /// Whether the last point is capture.
    pub captured: bool,
    /// Time of the last point drawn (the capture time where captured), s.
    pub t_end: f64,
    /// Range there, ft.
    pub range: f64,
}

/// How the trajectory ends: a backward CSV at capture (its last row, t = 0); a simulate CSV
/// at capture when the last row's relative motion, extrapolated, reaches the capture radius
/// within two update intervals (or the last row is inside it already).
pub fn ending(traj: &Trajectory, capture_radius: f64) -> Ending {
    let n = traj.len();
    let last = n - 1;
    let t_last = traj.t()[last];
    let d = sub(
        &traj.positions(Who::Evader)[last],
        &traj.positions(Who::Pursuer)[last],
    );
    let r = norm(&d);
    let no = Ending {
        captured: false,
        t_end: t_last,
        range: r,
    };
    let at_last = Ending {
        captured: true,
        ..no
    };
    let radius = if capture_radius.is_finite() && capture_radius > 0.0 {
        capture_radius
    } else {
        5000.0
    };
    if traj.kind() == CsvKind::Backward || r <= radius {
        return at_last;
    }
    match (traj.velocities(Who::Evader), traj.velocities(Who::Pursuer)) {
        (Some(ve), Some(vp)) => {
            let w = sub(&ve[last], &vp[last]);
            let (a, b, c) = (dot(&w, &w), 2.0 * dot(&d, &w), r * r - radius * radius);
            let disc = b * b - 4.0 * a * c;
            let limit = if n >= 2 {
                2.0 * (t_last - traj.t()[n - 2])
            } else {
                0.0
            };
            if a > 0.0 && b < 0.0 && disc >= 0.0 {
                // The smaller root, written without cancellation.
                let tau = 2.0 * c / (-b + disc.sqrt());
                if tau <= limit {
                    return Ending {
                        captured: true,
                        t_end: t_last + tau,
                        range: radius,
                    };
                }
            }
            no
        }
        _ if r <= radius * 1.001 => at_last,
        _ => no,
    }
}
