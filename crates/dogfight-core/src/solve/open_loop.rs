//! Open-loop replay of a backward minimax solution: each player's control as a function of
//! time only, u(t) = u*(x(t), lambda(t)) along the stored path. The path's states and
//! costates are interpolated between samples by cubic Hermite interpolation with their
//! exact rates (the minimax system's right-hand side), so the replay is accurate to the
//! integrator's tolerance for samples a few hundredths of a second apart.

use crate::model::Model;
use crate::ode::OdeSystem;
use crate::solve::backward::{Augmented, BackwardSolution, MinimaxSystem};
use crate::strategy::{Decision, Observation, Strategy};

/// `open-loop`: replays the controls of a backward path. Forward time t = 0 is the path's
/// start (t_f - duration); after t_f the terminal controls are held.
#[derive(Debug, Clone)]
pub struct OpenLoop<M, const N: usize> {
    model: M,
    duration: f64,
    /// (t - t_f, y, dy/dt), increasing in t.
    knots: Vec<(f64, Augmented<N>, Augmented<N>)>,
}

impl<M: Model<N>, const N: usize> OpenLoop<M, N> {
    /// From a backward solution of `model` (record it densely, e.g. `Record::Every(0.01)`).
    pub fn new(model: M, sol: &BackwardSolution<N>) -> Self {
        let mut sys = MinimaxSystem::new(&model);
        let mut knots: Vec<(f64, Augmented<N>, Augmented<N>)> = sol
            .samples
            .iter()
            .map(|s| {
                let mut dy = [[0.0; N]; 4];
                sys.rhs(s.t, &s.y, &mut dy);
                (s.t, s.y, dy)
            })
            .collect();
        knots.sort_by(|a, b| a.0.total_cmp(&b.0));
        knots.dedup_by(|a, b| a.0 == b.0);
        OpenLoop {
            model,
            duration: sol.duration,
            knots,
        }
    }

    /// The path's state and costates at forward time `t` (Hermite interpolation).
    pub fn path_at(&self, t: f64) -> Augmented<N> {
        let tb = t - self.duration;
        let k = &self.knots;
        if tb <= k[0].0 {
            return k[0].1;
        }
        if tb >= k[k.len() - 1].0 {
            return k[k.len() - 1].1;
        }
        let j = k.partition_point(|kn| kn.0 <= tb).clamp(1, k.len() - 1);
        let (t0, y0, d0) = &k[j - 1];
        let (t1, y1, d1) = &k[j];
        let h = t1 - t0;
        let s = (tb - t0) / h;
        let (h00, h10, h01, h11) = (
            (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s),
            s * (1.0 - s) * (1.0 - s),
            s * s * (3.0 - 2.0 * s),
            s * s * (s - 1.0),
        );
        let mut y = [[0.0; N]; 4];
        for r in 0..4 {
            for c in 0..N {
                y[r][c] = h00 * y0[r][c] + h10 * h * d0[r][c] + h01 * y1[r][c] + h11 * h * d1[r][c];
            }
        }
        y
    }
}

impl<M: Model<N>, const N: usize> Strategy<M, N> for OpenLoop<M, N> {
    fn name(&self) -> &'static str {
        "open-loop"
    }

    fn decide(&mut self, obs: &Observation<'_, M, N>) -> Decision<M::Control> {
        let y = self.path_at(obs.t);
        let i = obs.me.index();
        let u = self
            .model
            .optimal_control_limit(obs.me, &y[2 * i], &y[2 * i + 1])
            .unwrap_or_default();
        Decision::plain(u)
    }

    fn is_open_loop(&self) -> bool {
        true
    }
}
