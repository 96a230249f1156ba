//! The `optimal` law (src/solve/optimal.rs): the first update started from a given
//! extremal, and the bounded retry policy where no extremal is found.

use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::{Lift, Standard};
use dogfight_core::registry;
use dogfight_core::solve::backward::{self, BackwardOptions, BackwardProblem, Record, Stop};
use dogfight_core::solve::engage::{simulate, EngageOptions, EngageProblem};
use dogfight_core::solve::optimal::{ColdRetry, Optimal};
use dogfight_core::solve::shoot::{Method, ShootOptions, Shooter};
use dogfight_core::strategy::{Decision, Observation, Strategy};
use dogfight_core::{GameParams, TerminalParams};

fn model() -> Standard {
    Standard::new(&GameParams::default())
}

fn start_of(s: [f64; 7], duration: f64) -> [[f64; 6]; 2] {
    let t = TerminalParams::new(s).terminal_state(5000.0);
    let o = BackwardOptions {
        record: Record::Ends,
        ..Default::default()
    };
    let p = BackwardProblem::new(model(), t, 5000.0, duration, o).unwrap();
    let sol = backward::solve(&p);
    assert_eq!(sol.stop, Stop::Completed);
    [sol.start.y[0], sol.start.y[2]]
}

/// Records, per update, its time, whether it fell back and the failed tries so far; and
/// how the first update's extremal was found.
struct Recorded(Optimal, Vec<(f64, bool, usize)>, Option<Method>);

impl Strategy<Standard, 6> for Recorded {
    fn name(&self) -> &'static str {
        "optimal"
    }
    fn decide(&mut self, obs: &Observation<'_, Standard, 6>) -> Decision<Lift> {
        let d = self.0.decide(obs);
        if self.1.is_empty() {
            self.2 = self.0.last().map(|(_, x)| x.method);
        }
        self.1
            .push((obs.t, d.diagnostics.fallback, self.0.stats.failed_tries));
        d
    }
}

fn play(
    start: [[f64; 6]; 2],
    max_time: f64,
    pursuer: &str,
    evader: Optimal,
) -> (Option<f64>, Recorded) {
    let opts = EngageOptions {
        dt: 0.05,
        max_time,
        ..EngageOptions::default()
    };
    let ep = EngageProblem::from_states(model(), start, 5000.0, opts).unwrap();
    let mut p = registry::standard_law(pursuer, "pursuer").unwrap();
    let mut e = Recorded(evader, Vec::new(), None);
    let sol = simulate(&ep, p.as_mut(), &mut e);
    (sol.capture_time, e)
}

#[test]
fn a_guessed_first_update_follows_the_given_extremal() {
    let shooter = Shooter::new(model(), 5000.0, ShootOptions::default()).unwrap();
    for (run, s) in THESIS_RUNS.iter().enumerate() {
        let start = start_of(*s, 10.0);
        let e = shooter.solve(&start).unwrap();
        // A guess off by 1e-4 relative in every unknown: Newton returns to the extremal.
        let mut guess = e.unknowns();
        for g in guess.iter_mut() {
            *g *= 1.0 + 1e-4;
        }
        let opts = EngageOptions {
            dt: 0.05,
            max_time: 12.0,
            ..EngageOptions::default()
        };
        let ep = EngageProblem::from_states(model(), start, 5000.0, opts).unwrap();
        let mut p = Recorded(Optimal::new().with_guess(guess), Vec::new(), None);
        let mut q = Optimal::new().with_guess(guess);
        let sol = simulate(&ep, &mut p, &mut q);
        // Newton from the guess (the cold solve's extremal would be marked by its stage).
        assert_eq!(p.2, Some(Method::Warm), "run {}", run + 1);
        let tc = sol.capture_time.expect("captured");
        assert!(
            (tc - e.duration).abs() <= 0.02,
            "run {}: {tc} vs {}",
            run + 1,
            e.duration
        );
        assert_eq!(p.0.stats.fallback + q.stats.fallback, 0, "run {}", run + 1);
        // The first update's extremal was the given one: its T is the solved T less the
        // time since (the updates of a shared extremal shift it).
        let (t0, x) = p.0.last().unwrap();
        assert!(
            (x.duration + t0 - e.duration).abs() < 0.02,
            "run {}",
            run + 1
        );
    }
}

/// The times of the failed tries in each streak of fallback updates.
fn streaks(rec: &[(f64, bool, usize)]) -> Vec<Vec<f64>> {
    let (mut out, mut cur, mut tries): (Vec<Vec<f64>>, Vec<f64>, usize) = (vec![], vec![], 0);
    for &(t, fallback, n) in rec {
        if fallback && n > tries {
            cur.push(t);
        }
        if !fallback && !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
        tries = n;
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

#[test]
fn bounded_retries_back_off_where_no_extremal_is_found() {
    // From Run 2's 10 s start a pure-pursuit pursuer takes the game, within a second, to
    // where the optimal evader's solves fail: every later update is a fallback.
    let start = start_of(THESIS_RUNS[1], 10.0);
    let (_, legacy) = play(start, 20.0, "pure-pursuit", Optimal::new());
    assert!(legacy.0.stats.fallback > 100, "{:?}", legacy.0.stats);
    // By default a failed update tries again at the next.
    assert_eq!(legacy.0.stats.failed_tries, legacy.0.stats.fallback);
    let retry = ColdRetry::default();
    let (_, bounded) = play(
        start,
        20.0,
        "pure-pursuit",
        Optimal::new().with_retry(retry),
    );
    let stats = bounded.0.stats;
    assert!(stats.fallback > 100, "{stats:?}");
    assert!(stats.failed_tries <= 8, "{stats:?}");
    let s = streaks(&bounded.1);
    assert!(!s.is_empty());
    for tries in &s {
        // The n-th gap is the interval times growth^n, to one update interval.
        for (n, w) in tries.windows(2).enumerate() {
            let gap = w[1] - w[0];
            let due = retry.interval * retry.growth.powi(n as i32);
            assert!((due - 1e-9..due + 0.05 + 1e-9).contains(&gap), "{tries:?}");
        }
    }
    // A growth of 1 is a fixed interval; a growth below 1 or a bad interval is clamped.
    let fixed = ColdRetry {
        growth: 0.5,
        interval: f64::NAN,
        ..retry
    };
    let (_, f) = play(
        start,
        20.0,
        "pure-pursuit",
        Optimal::new().with_retry(fixed),
    );
    for tries in streaks(&f.1) {
        for w in tries.windows(2) {
            let gap = w[1] - w[0];
            let due = Optimal::COLD_RETRY;
            assert!((due - 1e-9..due + 0.05 + 1e-9).contains(&gap), "{tries:?}");
        }
    }
}
