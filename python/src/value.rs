//! The minimax Value of a start given by its backward path (the environments' fixed starts).

use dogfight_core::model::Standard;
use dogfight_core::solve::backward::{self, BackwardOptions, BackwardProblem, Record, Stop};
use dogfight_core::solve::shoot::{ShootOptions, Shooter};
use dogfight_core::{GameParams, TerminalParams};

/// The Value of a given backward start: its T when the path completes without entering the
/// capture sphere and has no fold (as `dogfight_core::episode`), else NaN.
pub(crate) fn fixed_value(params: &GameParams, t: TerminalParams, d: f64) -> f64 {
    let r = params.capture_radius;
    let m = Standard::new(params);
    let o = BackwardOptions {
        record: Record::Ends,
        ..BackwardOptions::default()
    };
    let Ok(bp) = BackwardProblem::new(m.clone(), t.terminal_state(r), r, d, o) else {
        return f64::NAN;
    };
    let sol = backward::solve(&bp);
    if sol.stop != Stop::Completed || sol.entered_capture_sphere.is_some() {
        return f64::NAN;
    }
    let Ok(sh) = Shooter::new(m, r, ShootOptions::default()) else {
        return f64::NAN;
    };
    let s = t.to_array();
    match sh.count_folds(&[s[0], s[1], s[2], s[3], s[4], s[5], s[6], d]) {
        Some(0) => sol.duration,
        _ => f64::NAN,
    }
}
