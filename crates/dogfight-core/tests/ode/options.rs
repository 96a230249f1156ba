//! Invalid options and intervals, and the integrator's errors.

use super::*;

// ------------------------------------------------------------------------------------
// Errors
// ------------------------------------------------------------------------------------

#[test]
fn invalid_options_name_the_field() {
    let d = Options::default();
    let cases: Vec<(&str, Options)> = vec![
        ("rtol", Options { rtol: 0.0, ..d }),
        (
            "rtol",
            Options {
                rtol: f64::NAN,
                ..d
            },
        ),
        (
            "rtol",
            Options {
                rtol: f64::INFINITY,
                ..d
            },
        ),
        ("atol", Options { atol: -1.0, ..d }),
        (
            "atol",
            Options {
                atol: f64::INFINITY,
                ..d
            },
        ),
        (
            "h_init",
            Options {
                h_init: Some(0.0),
                ..d
            },
        ),
        (
            "h_init",
            Options {
                h_init: Some(f64::NAN),
                ..d
            },
        ),
        ("h_max", Options { h_max: 0.0, ..d }),
        (
            "h_max",
            Options {
                h_max: f64::NAN,
                ..d
            },
        ),
        ("max_steps", Options { max_steps: 0, ..d }),
        ("safety", Options { safety: 0.0, ..d }),
        ("safety", Options { safety: 1.5, ..d }),
        ("fac_min", Options { fac_min: 0.0, ..d }),
        ("fac_min", Options { fac_min: 2.0, ..d }),
        ("fac_max", Options { fac_max: 0.5, ..d }),
        (
            "fac_max",
            Options {
                fac_max: f64::INFINITY,
                ..d
            },
        ),
        (
            "fixed_step",
            Options {
                fixed_step: Some(-0.1),
                ..d
            },
        ),
    ];
    assert!(d.validate().is_ok());
    for (field, o) in cases {
        match o.validate() {
            Err(OdeError::InvalidOption { field: f, reason }) => {
                assert_eq!(f, field, "{o:?}");
                assert!(!reason.is_empty());
            }
            other => panic!("{field}: expected InvalidOption, got {other:?}"),
        }
        let r = Dop853::new(&mut osc, 0.0, [0.0, 1.0], 1.0, &o);
        assert!(matches!(r, Err(OdeError::InvalidOption { field: f, .. }) if f == field));
    }
    let msg = Options { atol: -1.0, ..d }
        .validate()
        .unwrap_err()
        .to_string();
    assert!(msg.contains("atol"), "{msg}");
}

#[test]
fn invalid_interval_and_non_finite_start() {
    let d = Options::default();
    assert!(matches!(
        Dop853::new(&mut osc, f64::NAN, [0.0, 1.0], 1.0, &d),
        Err(OdeError::InvalidInterval { .. })
    ));
    assert!(matches!(
        Dop853::new(&mut osc, 0.0, [0.0, 1.0], f64::INFINITY, &d),
        Err(OdeError::InvalidInterval { .. })
    ));
    assert!(matches!(
        Dop853::new(&mut osc, 0.0, [f64::NAN, 1.0], 1.0, &d),
        Err(OdeError::NonFinite { t }) if t == 0.0
    ));
    let mut bad = |_t: f64, _y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = f64::NAN;
    assert!(matches!(
        Dop853::new(&mut bad, 0.0, [1.0], 1.0, &d),
        Err(OdeError::NonFinite { .. })
    ));
}

#[test]
fn blow_up_gives_error_not_hang() {
    // y' = y^2, y(0) = 1: y = 1 / (1 - t) blows up at t = 1.
    for opts in [Options::default(), tol(1e-6, 1e-6)] {
        let mut calls = 0usize;
        let mut sys = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| {
            calls += 1;
            dy[0] = y[0] * y[0];
        };
        let r = run_to_end(&mut sys, 0.0, [1.0], 2.0, &opts);
        match r {
            Err(OdeError::StepSizeTooSmall { t, .. }) => assert!((t - 1.0).abs() < 1e-6, "{t}"),
            Err(e) => panic!("unexpected error kind {e:?}"),
            Ok(s) => panic!("blow-up integrated to {} with y = {:?}", s.t(), s.y()),
        }
        assert!(calls < 100_000, "{calls} evaluations");
    }
    // Backward blow-up: y' = -y^2 from 0 to -2, y = 1/(1+t), singular at t = -1.
    let mut sys = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = -y[0] * y[0];
    let r = run_to_end(&mut sys, 0.0, [1.0], -2.0, &Options::default());
    assert!(matches!(r, Err(OdeError::StepSizeTooSmall { t, .. }) if (t + 1.0).abs() < 1e-6));
}

#[test]
fn non_finite_rhs_mid_way() {
    // f becomes NaN for t > 1 (adaptive: rejected, shrinks, then StepSizeTooSmall).
    let mut sys = |t: f64, y: &[f64; 1], dy: &mut [f64; 1]| {
        dy[0] = if t > 1.0 { f64::NAN } else { -y[0] };
    };
    let r = run_to_end(&mut sys, 0.0, [1.0], 2.0, &Options::default());
    assert!(matches!(r, Err(OdeError::StepSizeTooSmall { .. })), "{r:?}");
    // Fixed step: immediately NonFinite.
    let r = run_to_end(&mut sys, 0.0, [1.0], 2.0, &fixed(0.3));
    assert!(
        matches!(r, Err(OdeError::NonFinite { t }) if t > 1.0),
        "{r:?}"
    );
}

#[test]
fn too_many_steps() {
    let opts = Options {
        max_steps: 10,
        ..Options::default()
    };
    let r = run_to_end(&mut osc, 0.0, [0.0, 1.0], 1000.0, &opts);
    match r {
        Err(OdeError::TooManySteps { steps, t }) => {
            assert_eq!(steps, 10);
            assert!(t > 0.0 && t < 1000.0);
        }
        other => panic!("{other:?}"),
    }
}
