//! Fuzzing the parse-validate-solve path with generated scenario files (proptest, stable
//! Rust): whatever the file says, parsing and validation never panic, a validated job never
//! holds a setting outside its bounds, and what it solves (with a bounded budget) has finite
//! numbers wherever the outputs print one.
//!
//! Deterministic: a fixed seed, and `DOGFIGHT_FUZZ_CASES` cases (default 200, under a second);
//! a longer run: `DOGFIGHT_FUZZ_CASES=2000 cargo test --release -p dogfight-io --test fuzz`.
//! Cases it finds become regression tests (the `found_*` tests below).

use dogfight_core::registry::Laws;
use dogfight_core::solve::backward::{self, BackwardProblem, Record};
use dogfight_core::solve::engage::{self, EngageProblem, MAX_UPDATES};
use dogfight_core::solve::limits::{MAX_SAMPLES, MAX_STEPS};
use dogfight_core::with_model;
use dogfight_io::initial::read_initial;
use dogfight_io::{Overrides, Scenario};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

fn cases(default: u32) -> u32 {
    std::env::var("DOGFIGHT_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn runner(n: u32) -> TestRunner {
    let config = Config {
        cases: n,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha))
}

/// A TOML value: mostly numbers near the valid ranges, some extreme, some of the wrong type.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (-2000.0f64..2000.0).prop_map(|x| format!("{x:?}")),
        2 => (-1.0f64..1.0).prop_map(|x| format!("{x:?}")),
        2 => prop::sample::select(vec![
            "0.0", "-0.0", "1e308", "-1e308", "1e-308", "5e-324", "1e154", "inf", "-inf", "nan",
            "1e-9", "1e9", "9.2e18", "0.001", "10.0", "1200.0", "1100.0", "89.9", "90.0", "-1",
        ])
        .prop_map(String::from),
        1 => prop::sample::select(vec![
            "\"standard\"", "\"zero-g\"", "\"vectogram\"", "\"pseudo\"", "\"x\"", "true", "[]",
            "18446744073709551615", "100000000", "7", "\"\\r\"",
        ])
        .prop_map(String::from),
    ]
}

/// S1..S7 (sometimes the wrong length or type).
fn terminal() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (700.0f64..1400.0, -0.3f64..0.3, -0.3f64..0.3, -0.5f64..0.5, 700.0f64..1400.0,
              -0.3f64..0.3, -0.5f64..0.5)
            .prop_map(|(a, b, c, d, e, f, g)| format!("[{a:?}, {b:?}, {c:?}, {d:?}, {e:?}, {f:?}, {g:?}]")),
        1 => prop::collection::vec(value(), 0..9).prop_map(|v| format!("[{}]", v.join(", "))),
        1 => value(),
    ]
}

const TOP: [&str; 4] = ["model", "duration", "dt", "max_time"];
const SECTIONS: [(&str, &[&str]); 9] = [
    ("game", &["g", "capture_radius"]),
    ("pursuer", &["k_t", "k_d", "k_0", "k_i", "cl_max", "force"]),
    ("evader", &["k_t", "k_d", "k_0", "k_i", "cl_max", "force"]),
    ("integrator", &["rtol", "atol", "max_steps"]),
    ("limits", &["max_speed", "min_speed", "max_abs_gamma_deg"]),
    ("strategy", &["pursuer", "evader"]),
    ("initial.pursuer", &["x", "y", "z", "v", "gamma", "chi"]),
    ("initial.evader", &["x", "y", "z", "v", "gamma", "chi"]),
    ("bogus", &["key"]),
];

/// A scenario file: a random subset of the keys, each with a generated value; the model,
/// duration and terminal parameters most of the time, so that validation goes deep.
fn scenario() -> impl Strategy<Value = String> {
    let keys: Vec<(String, String)> = TOP
        .iter()
        .map(|k| (String::new(), k.to_string()))
        .chain(
            SECTIONS
                .iter()
                .flat_map(|(s, ks)| ks.iter().map(move |k| (s.to_string(), k.to_string()))),
        )
        .collect();
    let n = keys.len();
    (
        prop::collection::vec((0..n, value()), 0..6),
        prop::sample::select(vec!["standard", "zero-g", "vectogram"]),
        0.5f64..12.0,
        terminal(),
        any::<bool>(),
    )
        .prop_map(move |(picked, model, duration, term, whole_initial)| {
            let mut top: Vec<String> = vec![
                format!("model = \"{model}\""),
                format!("duration = {duration:?}"),
                format!("terminal = {term}"),
            ];
            let mut sections: Vec<(String, Vec<String>)> = Vec::new();
            if whole_initial {
                for who in ["pursuer", "evader"] {
                    let x = if who == "pursuer" { 0.0 } else { 9000.0 };
                    sections.push((
                        format!("initial.{who}"),
                        vec![
                            format!("x = {x:?}"),
                            "y = 0.0".into(),
                            "z = 0.0".into(),
                            "v = 1000.0".into(),
                            "gamma = 0.0".into(),
                            "chi = 0.0".into(),
                        ],
                    ));
                }
                sections.push((
                    "strategy".into(),
                    vec!["pursuer = \"pseudo\"".into(), "evader = \"pseudo\"".into()],
                ));
            }
            for (i, v) in picked {
                let (sec, key) = &keys[i];
                let line = format!("{key} = {v}");
                if sec.is_empty() {
                    top.retain(|l| !l.starts_with(&format!("{key} =")));
                    top.push(line);
                } else {
                    match sections.iter_mut().find(|(s, _)| s == sec) {
                        Some((_, lines)) => {
                            lines.retain(|l| !l.starts_with(&format!("{key} =")));
                            lines.push(line);
                        }
                        None => sections.push((sec.clone(), vec![line])),
                    }
                }
            }
            let mut text = top.join("\n") + "\n";
            for (s, lines) in sections {
                text.push_str(&format!("[{s}]\n{}\n", lines.join("\n")));
            }
            text
        })
}

fn fly<const N: usize, M: Laws<N>>(
    m: M,
    job: &dogfight_io::EngageJob,
    opts: dogfight_core::solve::engage::EngageOptions,
    text: &str,
) -> Result<(), TestCaseError> {
    let Ok(p) = EngageProblem::new(m, job.flights, job.params.capture_radius, opts) else {
        return Ok(());
    };
    let (Ok(mut pu), Ok(mut e)) = (
        M::law(&job.laws[0], "pursuer"),
        M::law(&job.laws[1], "evader"),
    ) else {
        return Ok(());
    };
    let sol = engage::simulate_summary(&p, pu.as_mut(), e.as_mut());
    prop_assert!(
        sol.min_range.is_finite() && sol.end_time.is_finite(),
        "{text}"
    );
    prop_assert!(
        sol.final_state.iter().flatten().all(|x| x.is_finite()),
        "{text}"
    );
    Ok(())
}

static DEEP: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// The property: no panic; a job's settings within their bounds; finite results.
fn check(text: &str) -> Result<(), TestCaseError> {
    let Ok(s) = Scenario::from_toml(text, "fuzz.toml") else {
        return Ok(());
    };
    if let Ok(job) = s.resolve_backward("fuzz.toml", &Overrides::default()) {
        DEEP.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let o = &job.options;
        prop_assert!(o.ode.max_steps <= MAX_STEPS);
        prop_assert!(o.ode.rtol.is_finite() && o.ode.atol.is_finite());
        prop_assert!(job.params.g.is_finite() && job.params.capture_radius <= 1e8);
        if let Record::Every(dt) = o.record {
            prop_assert!(job.duration / dt <= MAX_SAMPLES);
        }
        let t = job.terminal_state();
        let mut opts = job.options;
        opts.ode.max_steps = opts.ode.max_steps.min(5000);
        with_model!(job.build_model(&t), m => {
            if let Ok(p) = BackwardProblem::new(m, t, job.params.capture_radius, job.duration, opts) {
                let sol = backward::solve(&p);
                prop_assert!(sol.duration.is_finite(), "{text}");
                prop_assert!(sol.start.y.iter().flatten().all(|x| x.is_finite()), "{text}");
                let inv = sol.invariants;
                prop_assert!(
                    inv.hamiltonian_max_abs.is_finite()
                        && inv.pursuer_hamiltonian_drift.is_finite()
                        && inv.evader_hamiltonian_drift.is_finite(),
                    "{text}: {inv:?}"
                );
            }
        });
    }
    // The same file as simulate's --initial.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fuzz.toml");
    std::fs::write(&path, text).unwrap();
    let Ok(init) = read_initial(&path) else {
        return Ok(());
    };
    if let Ok(job) = init.resolve_engage(&Overrides::default()) {
        let o = job.options;
        prop_assert!(o.max_time / o.dt <= MAX_UPDATES && o.dt <= o.max_time);
        // A bounded budget: at most 500 updates of the fuzzed engagement.
        let mut opts = o;
        opts.max_time = o.max_time.min(500.0 * o.dt);
        with_model!(job.build_model(), m => fly(m, &job, opts, text)?);
    }
    Ok(())
}

#[test]
fn generated_scenarios_never_panic_and_stay_finite() {
    let n = cases(200);
    runner(n).run(&scenario(), |text| check(&text)).unwrap();
    let deep = DEEP.load(std::sync::atomic::Ordering::Relaxed);
    eprintln!("{deep} of {n} generated files were valid backward jobs and solved");
}

/// Found by the fuzzer before the bounds of issue 13: tolerances and constants that made
/// start speeds negative or invariants null, now refused by validation.
#[test]
fn found_meaningless_settings_are_refused() {
    for extra in [
        "[integrator]\natol = 1e308\n",
        "[integrator]\nrtol = 1000.0\n",
        "[pursuer]\nk_t = 9.2e18\n",
        "[evader]\nk_d = 1e308\n",
        "[limits]\nmax_abs_gamma_deg = -1\n",
        "[initial.pursuer]\nx = 1e154\ny = 0.0\nz = 0.0\nv = 1.0\ngamma = 0.0\nchi = 0.0\n\
         [initial.evader]\nx = 0.0\ny = 0.0\nz = 0.0\nv = 1.0\ngamma = 0.0\nchi = 0.0\n",
    ] {
        let text = format!(
            "model = \"standard\"\nduration = 5.0\n\
             terminal = [1200.0, 0.1, 0.1, 0.1, 1100.0, -0.1, -0.1]\n{extra}"
        );
        let s = Scenario::from_toml(&text, "f.toml").unwrap();
        assert!(
            s.resolve_backward("f.toml", &Overrides::default()).is_err(),
            "{text}"
        );
        check(&text).unwrap();
    }
}
