//! `escape` (the game of kind's escape law, `kind::escape`): from a start of the escape region
//! (capture margin G < 0) the range never falls below R + |G|, whatever the pursuer does.

use super::vectogram::vectogram_pair;
use super::R;
use dogfight_core::geom::sub;
use dogfight_core::kind::escape::EscapeLaw;
use dogfight_core::kind::play::{play, roster, PlayOptions};
use dogfight_core::kind::{capture_margin, classify_class, reduce, KindParams};
use dogfight_core::model::{Flight, Vectogram};
use dogfight_core::solve::engage::{simulate, EngageOptions, EngageProblem, Outcome};
use dogfight_core::strategy::pure_pursuit::PurePursuitForce;
use dogfight_core::strategy::vectogram::VectogramLaw;
use dogfight_core::strategy::Strategy;
use dogfight_core::Player;

/// The evader's force the larger (D = -20 ft/s^2), closing fast on a crossing course from
/// 15,000 ft: in the escape region, and the range first closes for seconds.
#[test]
fn escape_law_keeps_the_range_above_r_plus_g_in_an_engagement() {
    let (fp, fe) = (160.0, 180.0);
    let (pv, ev, chi) = (1000.0f64, 1100.0f64, 2.5f64);
    let flight = |pos, speed, chi| Flight {
        pos,
        speed,
        gamma: 0.0,
        chi,
    };
    let start = [
        flight([0.0; 3], pv, 0.0),
        flight([12_000.0, 9_000.0, 0.0], ev, chi),
    ];
    let r = [12_000.0, 9_000.0, 0.0];
    let v = sub(&start[1].velocity(), &start[0].velocity());
    let p = KindParams::from_forces(R, fp, fe).unwrap();
    let s = reduce(r, v);
    assert!(
        !classify_class(&p, &s).captured(),
        "the start is in the escape region"
    );
    let g = capture_margin(&p, &s);
    assert!(g < 0.0, "G = {g}");
    let m = Vectogram::new([fp, fe]);
    let opts = EngageOptions {
        max_time: 30.0,
        ..Default::default()
    };
    let ep = EngageProblem::new(m, start, R, opts).unwrap();
    let pursuers: [Box<dyn Strategy<Vectogram, 6>>; 2] =
        [Box::new(VectogramLaw), Box::new(PurePursuitForce)];
    for mut pursuer in pursuers {
        let run = simulate(&ep, pursuer.as_mut(), &mut EscapeLaw);
        let who = pursuer.name();
        assert_ne!(run.outcome, Outcome::Captured, "{who}");
        // The range closed for seconds before it opened: not decided at t = 0.
        assert!(run.min_range_time > 2.0, "{who}: {}", run.min_range_time);
        assert!(
            run.min_range >= R + g.abs() - 1.0,
            "{who}: min range {}, R + |G| = {}",
            run.min_range,
            R + g.abs()
        );
    }
}

/// Exact play (held controls, no integrator) from random escape-region starts against every
/// pursuer of the verification roster (laws, a fixed direction, a random one).
#[test]
fn escape_law_keeps_the_range_above_r_plus_g_against_the_roster() {
    let forces = [150.0, 170.0];
    let m = Vectogram::new(forces);
    let p = KindParams::from_forces(R, forces[0], forces[1]).unwrap();
    let mut n = 0;
    for i in 0..200 {
        let x = vectogram_pair(0xe5c, i);
        let part = |s: &[f64; 6], k: usize| [s[k], s[k + 1], s[k + 2]];
        let (r, v) = (
            sub(&part(&x[1], 0), &part(&x[0], 0)),
            sub(&part(&x[1], 3), &part(&x[0], 3)),
        );
        let s = reduce(r, v);
        let g = capture_margin(&p, &s);
        // escape region, with the range closing at first (the interesting case)
        if !(g < -100.0 && s.v_r < 0.0) {
            continue;
        }
        n += 1;
        let opts = PlayOptions {
            dt: 0.01,
            horizon: 60.0,
        };
        for mut pursuer in roster(Player::Pursuer, &x) {
            let res = play(&m, R, x, pursuer.as_mut(), &mut EscapeLaw, opts);
            assert!(res.capture_time.is_none(), "{i}: {}", pursuer.name());
            assert!(
                res.min_range >= R + g.abs() - 1e-6 * (R + g.abs()),
                "{i} {}: min range {} < R + |G| = {}",
                pursuer.name(),
                res.min_range,
                R + g.abs()
            );
        }
    }
    assert!(n >= 10, "only {n} escape-region starts");
}
