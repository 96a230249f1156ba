//! study::envelope: the Value over a slice of starts. The extremals found by the sweep front
//! are checked by independent means (backward integration from the listed S1..S7, the cold
//! solve), the map is the same whatever the thread count, mirroring the slice in y mirrors
//! the map, the classes follow their definitions, and bad problems name their field.

use dogfight_core::error::Error;
use dogfight_core::geom::wrap_angle;
use dogfight_core::params::Aircraft;
use dogfight_core::study::envelope::{
    self, Axis, Class, EnvelopeOptions, EnvelopeProblem, EvaderStart, PursuerStart, LANDING_TOL,
};
use dogfight_core::GameParams;

/// A pursuer with more thrust and lift than the evader (the thesis's aircraft otherwise).
fn better_pursuer() -> GameParams {
    GameParams {
        pursuer: Aircraft {
            k_t: 20.0,
            cl_max: 1.0,
            ..Aircraft::default()
        },
        ..GameParams::default()
    }
}

fn options() -> EnvelopeOptions {
    EnvelopeOptions {
        laws: vec!["pseudo".to_string(), "pure-pursuit".to_string()],
        play_optimal: false,
        seed_stride: 3,
        verify_samples: 8,
        loss_samples: 0,
        ..EnvelopeOptions::default()
    }
}

/// A 7 x 7 slice: the evader crossing in front of the pursuer, heading chi.
fn problem(chi: f64, options: EnvelopeOptions) -> EnvelopeProblem {
    EnvelopeProblem::new(
        better_pursuer(),
        PursuerStart {
            v: 1000.0,
            gamma: 0.0,
        },
        EvaderStart {
            v: 900.0,
            gamma: 0.0,
            chi,
            dz: 500.0,
        },
        Axis {
            min: 6000.0,
            max: 24000.0,
            n: 7,
        },
        Axis {
            min: -9000.0,
            max: 9000.0,
            n: 7,
        },
        20.0,
        options,
    )
    .unwrap()
}

#[test]
fn captured_starts_are_verified_by_backward_integration_and_the_cold_solve() {
    let p = problem(2.5, options());
    let s = p.solve();
    assert_eq!(s.cells.len(), 49);
    let captured = s.count(Class::Captured);
    assert!(captured >= 20, "only {captured} of 49 captured");
    // warm starts did part of the work
    assert!(
        s.method_count(envelope::CellMethod::Warm)
            + s.method_count(envelope::CellMethod::Continuation)
            > 0
    );
    for c in &s.cells {
        match c.class {
            Class::Captured | Class::Late => {
                let e = c.extremal.unwrap();
                assert_eq!(e.folds, 0);
                assert!(e.value > 0.0);
                assert_eq!(c.class == Class::Captured, e.value <= p.max_time());
                assert!(e.residual <= 1e-8);
            }
            Class::Inside => panic!("no start of this slice is inside the sphere"),
            Class::NotCaptured => {
                assert!(c.extremal.is_none());
                assert!(c.evidence.as_ref().unwrap().capturing.is_none());
            }
            Class::Undetermined => {
                assert!(c.extremal.is_none());
                assert!(c.evidence.as_ref().unwrap().capturing.is_some());
                assert!(c.reason.is_some());
            }
        }
        assert_eq!(c.laws.len(), 2);
    }
    let v = envelope::verify(&p, &s, false);
    assert_eq!(v.checks.len(), 8);
    for c in &v.checks {
        assert!(
            c.landed,
            "cell {}: the backward path did not complete",
            c.cell
        );
        assert!(
            c.landing <= LANDING_TOL,
            "cell {}: landing differs by {:e}",
            c.cell,
            c.landing
        );
        assert!(
            c.cold_same,
            "cell {}: cold solve T {:?} vs {}",
            c.cell,
            c.cold_value,
            s.cells[c.cell].value().unwrap()
        );
    }
    assert_eq!(v.landed_within_tol, 8);
    assert_eq!(v.cold_same, 8);
    // the subsample is drawn from the seed only
    assert_eq!(
        envelope::subsample(&s, 8, 1971),
        v.checks.iter().map(|c| c.cell).collect::<Vec<_>>()
    );
}

#[test]
fn the_map_does_not_depend_on_the_thread_count() {
    let p = problem(2.5, options());
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| p.solve())
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.cells, two.cells);
    assert_eq!(one.work, two.work);
}

#[test]
fn mirroring_the_slice_in_y_mirrors_the_map() {
    let p = problem(2.5, options());
    let m = p.mirrored();
    let (a, b) = (p.solve(), m.solve());
    let (nx, ny) = (p.x().n, p.y().n);
    for j in 0..ny {
        for i in 0..nx {
            let (ca, cb) = (&a.cells[j * nx + i], &b.cells[(ny - 1 - j) * nx + i]);
            assert_eq!(ca.x, cb.x);
            assert!((ca.y + cb.y).abs() < 1e-9);
            assert_eq!(ca.class, cb.class, "cell ({i}, {j})");
            if let (Some(ea), Some(eb)) = (ca.extremal, cb.extremal) {
                assert!((ea.value - eb.value).abs() < 1e-6, "T at ({i}, {j})");
                let (sa, sb) = (ea.terminal, eb.terminal);
                // speeds, flight-path angles and the elevation of the line of sight are
                // unchanged; its azimuth S4 and the relative heading S7 change sign
                for k in [0, 1, 2, 4, 5] {
                    assert!((sa[k] - sb[k]).abs() < 1e-6, "S{} at ({i}, {j})", k + 1);
                }
                for k in [3, 6] {
                    assert!(
                        wrap_angle(sa[k] + sb[k]).abs() < 1e-6,
                        "S{} at ({i}, {j})",
                        k + 1
                    );
                }
            }
            for (ta, tb) in ca.laws.iter().zip(&cb.laws) {
                match (ta, tb) {
                    (Some(ta), Some(tb)) => assert!((ta - tb).abs() < 1e-6),
                    (None, None) => {}
                    _ => panic!("law capture differs at ({i}, {j})"),
                }
            }
            match (ca.vectogram, cb.vectogram) {
                (Some(ta), Some(tb)) => assert!((ta - tb).abs() < 1e-9),
                (None, None) => {}
                _ => panic!("vectogram differs at ({i}, {j})"),
            }
        }
    }
}

#[test]
fn a_start_inside_the_sphere_is_classed_inside() {
    let p = EnvelopeProblem::new(
        better_pursuer(),
        PursuerStart {
            v: 1000.0,
            gamma: 0.0,
        },
        EvaderStart {
            v: 900.0,
            gamma: 0.0,
            chi: 3.0,
            dz: 0.0,
        },
        Axis {
            min: -4000.0,
            max: 4000.0,
            n: 3,
        },
        Axis {
            min: 0.0,
            max: 0.0,
            n: 1,
        },
        10.0,
        EnvelopeOptions {
            laws: vec![],
            play_optimal: false,
            ..EnvelopeOptions::default()
        },
    )
    .unwrap();
    let s = p.solve();
    assert!(s.cells.iter().all(|c| c.class == Class::Inside));
    assert_eq!(s.work.cold_solves, 0);
}

fn field_of(e: Error) -> String {
    match e {
        Error::InvalidField { field, .. } => field,
        other => panic!("not a field error: {other}"),
    }
}

#[test]
fn bad_problems_name_their_field() {
    let pursuer = PursuerStart {
        v: 1000.0,
        gamma: 0.0,
    };
    let evader = EvaderStart {
        v: 900.0,
        gamma: 0.0,
        chi: 3.0,
        dz: 0.0,
    };
    let axis = Axis {
        min: -1000.0,
        max: 1000.0,
        n: 5,
    };
    let build = |pursuer, evader, x, y, t, o| {
        EnvelopeProblem::new(GameParams::default(), pursuer, evader, x, y, t, o)
            .map(|_| ())
            .map_err(field_of)
    };
    let o = EnvelopeOptions::default;
    assert_eq!(build(pursuer, evader, axis, axis, 10.0, o()), Ok(()));
    let big = Axis { n: 1002, ..axis };
    assert_eq!(
        build(pursuer, evader, big, axis, 10.0, o()).unwrap_err(),
        "envelope.x.n"
    );
    let wide = Axis { n: 600, ..axis };
    assert_eq!(
        build(pursuer, evader, wide, wide, 10.0, o()).unwrap_err(),
        "envelope.y.n"
    );
    let flat = Axis {
        max: -1000.0,
        ..axis
    };
    assert_eq!(
        build(pursuer, evader, axis, flat, 10.0, o()).unwrap_err(),
        "envelope.y.max"
    );
    let slow = PursuerStart { v: 5.0, ..pursuer };
    assert_eq!(
        build(slow, evader, axis, axis, 10.0, o()).unwrap_err(),
        "envelope.pursuer.v"
    );
    let steep = EvaderStart {
        gamma: 1.6,
        ..evader
    };
    assert_eq!(
        build(pursuer, steep, axis, axis, 10.0, o()).unwrap_err(),
        "envelope.evader.gamma"
    );
    assert_eq!(
        build(pursuer, evader, axis, axis, -1.0, o()).unwrap_err(),
        "envelope.max_time"
    );
    let laws = EnvelopeOptions {
        laws: vec!["pseudo".into(), "nope".into()],
        ..o()
    };
    assert_eq!(
        build(pursuer, evader, axis, axis, 10.0, laws).unwrap_err(),
        "envelope.laws[1]"
    );
    let twice = EnvelopeOptions {
        laws: vec!["pseudo".into(), "pseudo".into()],
        ..o()
    };
    assert_eq!(
        build(pursuer, evader, axis, axis, 10.0, twice).unwrap_err(),
        "envelope.laws[1]"
    );
    let margin = EnvelopeOptions {
        late_margin: -1.0,
        ..o()
    };
    assert_eq!(
        build(pursuer, evader, axis, axis, 10.0, margin).unwrap_err(),
        "envelope.late_margin"
    );
    let many = EnvelopeOptions {
        loss_samples: 1001,
        ..o()
    };
    assert_eq!(
        build(pursuer, evader, axis, axis, 10.0, many).unwrap_err(),
        "envelope.loss_samples"
    );
}

#[test]
fn the_plays_of_each_cell_assemble_to_the_same_envelope_in_any_order() {
    // The split of sharded runs: the Value field is global, the plays are per cell.
    let p = problem(2.5, options());
    let whole = p.solve();
    let field = p.value_field();
    let mut order: Vec<usize> = (0..p.cells()).collect();
    order.reverse();
    let mut plays: Vec<_> = order
        .iter()
        .map(|&k| (k, p.cell_plays(&field, k)))
        .collect();
    plays.sort_by_key(|(k, _)| *k);
    let mut parts = envelope::assemble(&p, &field, plays.into_iter().map(|(_, c)| c).collect());
    envelope::play_losses(&p, &mut parts);
    assert_eq!(parts.cells, whole.cells);
    assert_eq!(parts.work, whole.work);
}

#[test]
fn no_law_beats_the_optimal_opponent_at_the_loss_subsample() {
    let p = problem(
        2.5,
        EnvelopeOptions {
            loss_samples: 3,
            ..options()
        },
    );
    let s = p.solve();
    let sampled: Vec<usize> = (0..s.cells.len())
        .filter(|&k| s.cells[k].losses.iter().any(Option::is_some))
        .collect();
    assert_eq!(sampled.len(), 3);
    // drawn as the verification draws, from the captured cells
    assert_eq!(sampled, envelope::subsample(&s, 3, 1971));
    for &k in &sampled {
        let c = &s.cells[k];
        let v = c.value().unwrap();
        assert_eq!(c.losses.len(), 2);
        for l in c.losses.iter().map(|l| l.unwrap()) {
            // at a saddle point neither side gains by leaving it, to the plays' tolerance
            if let Some(d) = l.pursuer_loss {
                assert!(d >= -envelope::PLAY_TOL, "cell {k}: pursuer gains {d}");
                assert_eq!(Some(d + v), l.pursuer_time);
            }
            let d = l.evader_loss.expect("the optimal pursuer captures");
            assert!(d >= -envelope::PLAY_TOL, "cell {k}: evader gains {d}");
            for share in [l.pursuer_fallback, l.evader_fallback] {
                assert!((0.0..=1.0).contains(&share), "cell {k}: {share}");
            }
        }
    }
    for c in s.cells.iter().filter(|c| c.class != Class::Captured) {
        assert!(c.losses.iter().all(Option::is_none));
    }
}

#[test]
fn seeds_are_cold_solved_only_where_the_pseudo_flight_captures() {
    use dogfight_core::registry;
    use dogfight_core::solve::engage::{simulate, EngageOptions, EngageProblem};
    // The thesis's aircraft head-on, every cell a lattice seed (stride 1): ahead of the
    // pursuer the vectogram says capture within max_time where the pseudo flight does not.
    let p = EnvelopeProblem::new(
        GameParams::default(),
        PursuerStart {
            v: 1200.0,
            gamma: 0.0,
        },
        EvaderStart {
            v: 1100.0,
            gamma: 0.0,
            chi: std::f64::consts::PI,
            dz: 0.0,
        },
        Axis {
            min: 20000.0,
            max: 30000.0,
            n: 5,
        },
        Axis {
            min: -4000.0,
            max: 4000.0,
            n: 5,
        },
        12.0,
        EnvelopeOptions {
            seed_stride: 1,
            late_margin: 0.0,
            laws: vec![],
            ..options()
        },
    )
    .unwrap();
    let field = p.value_field();
    let pseudo_captures = |k: usize| {
        let opts = EngageOptions {
            max_time: p.max_time() + p.options().late_margin,
            ..p.options().play
        };
        let ep = EngageProblem::from_states(
            p.model().clone(),
            p.states(k),
            p.params().capture_radius,
            opts,
        )
        .unwrap();
        let mut a = registry::standard_law(envelope::SEED_FLIGHT[0], "p").unwrap();
        let mut b = registry::standard_law(envelope::SEED_FLIGHT[1], "e").unwrap();
        simulate(&ep, a.as_mut(), b.as_mut())
            .capture_time
            .is_some_and(|t| t <= p.max_time() + p.options().late_margin)
    };
    let (mut seeded, mut skipped) = (0, 0);
    for k in 0..p.cells() {
        if field.inside[k] || !field.vectogram[k].is_some_and(|t| t <= p.max_time()) {
            continue;
        }
        // with stride 1 every such cell is a lattice seed: cold-solved iff the flight
        // captures (or reached by the front first: then it has a warm extremal)
        let warm = field.extremals[k].is_some_and(|e| e.method != envelope::CellMethod::Seed);
        if pseudo_captures(k) {
            seeded += 1;
            assert!(
                field.cold_tried[k],
                "cell {k}: a seed whose flight captures"
            );
        } else if !warm {
            skipped += 1;
            assert!(
                !field.cold_tried[k] || field.extremals[k].is_none(),
                "cell {k}"
            );
            assert!(
                field.extremals[k].is_none_or(|e| e.method != envelope::CellMethod::Seed),
                "cell {k}: seeded without a capturing flight"
            );
        }
    }
    assert!(
        seeded > 0 && skipped > 0,
        "seeded {seeded}, skipped {skipped}"
    );
}
