//! Solutions in memory as the figures' input ([`Trajectory`]), so that a figure is drawn
//! from the solver's values, not from a CSV file written a moment earlier. The positions
//! and velocities are the ones the CSV writers of [`crate::output`] print, so a figure drawn
//! from memory and one drawn from the CSV (`dogfight plot`, [`crate::plot::read_trajectory_csv`])
//! are the same.

use dogfight_core::model::Model;
use dogfight_core::solve::backward::BackwardSolution;
use dogfight_core::solve::engage::EngageSolution;
use dogfight_core::Player;

use crate::plot::{CsvKind, PlotError, Trajectory};

/// A backward minimax path of `model` (t <= 0 from capture), in increasing time, with both
/// aircraft's velocities and the model's name.
pub fn from_backward<const N: usize, M: Model<N>>(
    model: &M,
    sol: &BackwardSolution<N>,
) -> Result<Trajectory, PlotError> {
    let mut samples: Vec<_> = sol.samples.iter().collect();
    // The path runs from t_f back to the start; the figure wants increasing time.
    if samples.len() > 1 && samples[0].t > samples[samples.len() - 1].t {
        samples.reverse();
    }
    let t = samples.iter().map(|s| s.t).collect();
    let [pos, vel] = columns(
        samples
            .iter()
            .map(|s| [*s.state(Player::Pursuer), *s.state(Player::Evader)]),
        model,
    );
    let [pp, pe] = pos;
    let [vp, ve] = vel;
    Ok(Trajectory::new(CsvKind::Backward, t, pp, pe)?
        .with_velocities(vp, ve)?
        .with_model(M::NAME))
}

/// A forward engagement of `model` (one sample per control update), with both aircraft's
/// velocities and the model's name.
pub fn from_engage<const N: usize, M: Model<N>>(
    model: &M,
    sol: &EngageSolution<N>,
) -> Result<Trajectory, PlotError> {
    let t = sol.updates.iter().map(|u| u.t).collect();
    let [pos, vel] = columns(sol.updates.iter().map(|u| u.state), model);
    let [pp, pe] = pos;
    let [vp, ve] = vel;
    Ok(Trajectory::new(CsvKind::Simulate, t, pp, pe)?
        .with_velocities(vp, ve)?
        .with_model(M::NAME))
}

type Columns = [[Vec<[f64; 3]>; 2]; 2];

/// [positions, velocities] of [pursuer, evader] of every state pair.
fn columns<const N: usize, M: Model<N>>(
    states: impl Iterator<Item = [[f64; N]; 2]>,
    model: &M,
) -> Columns {
    let mut out: Columns = Default::default();
    for pair in states {
        for who in Player::BOTH {
            let i = who.index();
            let f = model.flight(who, &pair[i]);
            out[0][i].push(f.pos);
            out[1][i].push(f.velocity());
        }
    }
    out
}
