//! Hostile input (issue 13), continued from harden.rs: meaningless settings are refused,
//! nothing is silently ignored, errors are one short line, resumption checks its rows, and
//! failures keep their work. One test per defect of the issue, named by its number.

mod common;

use std::path::Path;

use common::{assert_bad_input, assert_fails, dogfight, s, stderr, write};

const HEAD_ON: &str = "examples/head_on.toml";
const RUN1: &str = "examples/run1.toml";

const TERMINAL: &str = "model = \"standard\"\nduration = 5.0\n\
    terminal = [1200.0, 0.1, 0.1, 0.1, 1100.0, -0.1, -0.1]\n";

#[test]
fn d06_meaningless_tolerances_and_constants_are_refused() {
    let d = tempfile::tempdir().unwrap();
    for (extra, needle) in [
        (
            "[integrator]\natol = 1e308\n",
            "integrator.atol: must be in [0, 1e-2], got 1e308",
        ),
        (
            "[integrator]\nrtol = 1e3\n",
            "integrator.rtol: must be in [1e-14, 1e-2], got 1000",
        ),
        (
            "[pursuer]\nk_t = 9.2e18\n",
            "pursuer.k_t: must be at most 1000",
        ),
        (
            "[evader]\nk_d = 1e308\n",
            "evader.k_d: must be at most 1 1/ft, got 1e308",
        ),
        ("[game]\ng = 1e300\n", "g: must be at most 1000"),
        (
            "[limits]\nmax_speed = 1e300\n",
            "limits.max_speed: must be at most 100000 ft/s",
        ),
        // The user's key, in the user's units.
        (
            "[limits]\nmax_abs_gamma_deg = -1\n",
            "limits.max_abs_gamma_deg: must be between 0 and 90 degrees",
        ),
        ("[limits]\nmax_abs_gamma_deg = 95\n", "got 95 degrees"),
    ] {
        let f = write(d.path(), "s.toml", &format!("{TERMINAL}{extra}"));
        assert_bad_input(&["backward", "--scenario", s(&f)], needle);
    }
    // Numbers in messages: exponent form for extremes, not a 309-digit integer.
    let o = dogfight(&["backward", "--scenario", RUN1, "--clmax", "1e308"]);
    assert_fails(&o, 2, "got 1e308");
}

#[test]
fn d07_positions_beyond_the_bound_are_refused_and_no_inf_is_written() {
    let d = tempfile::tempdir().unwrap();
    for x in ["1e154", "-1e154", "2e9"] {
        let f = write(
            d.path(),
            "i.toml",
            &format!(
                "[strategy]\npursuer = \"pseudo\"\nevader = \"pseudo\"\n\
                 [initial.pursuer]\nx = {x}\ny = 0.0\nz = 0.0\nv = 1200.0\ngamma = 0.0\nchi = 0.0\n\
                 [initial.evader]\nx = 9000.0\ny = 0.0\nz = 0.0\nv = 1100.0\ngamma = 0.0\nchi = 0.0\n"
            ),
        );
        assert_bad_input(
            &["simulate", "--initial", s(&f), "--json"],
            "initial.pursuer.x: must be a number of ft within +-1e9",
        );
    }
    // The same start in a --from file is an invalid start, not inf cells.
    let head = "p_x,p_y,p_z,p_v,p_gamma,p_chi,e_x,e_y,e_z,e_v,e_gamma,e_chi";
    let from = write(
        d.path(),
        "from.csv",
        &format!("{head}\n1e154,0,0,1200,0,0,9000,0,0,1100,0,0\n"),
    );
    let out = d.path().join("e.csv");
    let o = dogfight(&[
        "sweep",
        "engage",
        "--from",
        s(&from),
        "--pursuer",
        "pseudo",
        "--evader",
        "pseudo",
        "--out",
        s(&out),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("invalid_start"), "{text}");
    assert!(!text.contains("inf") && !text.contains("NaN"), "{text}");
    // verify.csv of a D > 0 run: no inf margin.
    let cr = d.path().join("cr");
    let o = dogfight(&[
        "capture-region",
        "--fp",
        "300",
        "--fe",
        "200",
        "--grid",
        "6000:30000:2,-3000:1000:5,0:3000:5",
        "--verify",
        "1",
        "--offsets",
        "10",
        "--no-png",
        "--out",
        s(&cr),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = std::fs::read_to_string(cr.join("verify.csv")).unwrap();
    assert!(v.lines().count() > 1, "plays were verified: {v}");
    assert!(!v.contains("inf") && !v.contains("NaN"), "{v}");
}

#[test]
fn d10_integrator_failure_keeps_the_work_counts() {
    let d = tempfile::tempdir().unwrap();
    let f = write(
        d.path(),
        "s.toml",
        &format!("{TERMINAL}[integrator]\nmax_steps = 3\n"),
    );
    let o = dogfight(&["backward", "--scenario", s(&f), "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["stop"], "integrator_failure", "{v}");
    let steps = v["stats"]["accepted_steps"].as_u64().unwrap();
    let rejected = v["stats"]["rejected_steps"].as_u64().unwrap();
    let evals = v["stats"]["rhs_evaluations"].as_u64().unwrap();
    // The failed segment alone made max_steps attempts: all counted, each with evaluations
    // (before the fix they were 0).
    assert!(steps + rejected >= 3, "{v}");
    assert!(evals >= 12 * 3, "{v}");
}

#[test]
fn d12_duplicate_laws_are_refused_and_the_summary_says_capture_time() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("e.csv");
    let o = dogfight(&[
        "sweep",
        "engage",
        "--random",
        "2",
        "--pursuer",
        "pseudo,pseudo",
        "--evader",
        "pseudo",
        "--out",
        s(&out),
    ]);
    assert_fails(&o, 2, "--pursuer: 'pseudo' is given twice");
    let o = dogfight(&[
        "sweep",
        "engage",
        "--random",
        "2",
        "--durations",
        "2:3",
        "--pursuer",
        "pseudo",
        "--evader",
        "pseudo",
        "--out",
        s(&out),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let t = String::from_utf8(o.stdout).unwrap();
    assert!(
        t.contains("mean capture time (s)") && !t.contains("mean Value"),
        "{t}"
    );
}

#[test]
fn d14_input_is_never_silently_ignored() {
    let d = tempfile::tempdir().unwrap();
    // sweep --scenario model = "zero-g" runs the zero-g model.
    let zg = write(d.path(), "zg.toml", "model = \"zero-g\"\n");
    let out = d.path().join("b.csv");
    let o = dogfight(&[
        "sweep",
        "backward",
        "--random",
        "2",
        "--scenario",
        s(&zg),
        "--out",
        s(&out),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("b.csv.meta.json")).unwrap())
            .unwrap();
    assert_eq!(meta["identity"]["model"], "zero-g", "{meta}");
    // Keys a sweep does not use are refused.
    let t = write(d.path(), "t.toml", TERMINAL);
    let o = dogfight(&[
        "sweep",
        "backward",
        "--random",
        "2",
        "--scenario",
        s(&t),
        "--out",
        s(&d.path().join("c.csv")),
    ]);
    assert_fails(&o, 2, "terminal: a sweep does not use it");
    // backward validates [initial].
    let f = write(d.path(), "bi.toml", &format!("{TERMINAL}[initial.pursuer]\nx = 0.0\ny = 0.0\nz = 0.0\nv = -5.0\ngamma = 0.0\nchi = 0.0\n[initial.evader]\nx = 9000.0\ny = 0.0\nz = 0.0\nv = 1100.0\ngamma = 0.0\nchi = 0.0\n"));
    assert_bad_input(
        &["backward", "--scenario", s(&f)],
        "initial.pursuer.v: must be a positive speed",
    );
    // JSON "model": 7.
    let j = write(d.path(), "m.json", "{\"model\": 7, \"start\": {\"pursuer\": {\"x\":0,\"y\":0,\"z\":0,\"v\":1200,\"gamma\":0,\"chi\":0}, \"evader\": {\"x\":9000,\"y\":0,\"z\":0,\"v\":1100,\"gamma\":0,\"chi\":0}}}");
    assert_bad_input(
        &[
            "simulate",
            "--initial",
            s(&j),
            "--pursuer",
            "pseudo",
            "--evader",
            "pseudo",
        ],
        "model: must be a model name",
    );
    // A non-numeric s1..s7 cell in --from.
    let head = "s1,s2,s3,s4,s5,s6,s7,p_x,p_y,p_z,p_v,p_gamma,p_chi,e_x,e_y,e_z,e_v,e_gamma,e_chi";
    let from = write(
        d.path(),
        "from.csv",
        &format!("{head}\nfast,0.1,0.1,0.1,1100,0,0,0,0,0,1200,0,0,9000,0,0,1100,0,0\n"),
    );
    let o = dogfight(&[
        "sweep",
        "engage",
        "--from",
        s(&from),
        "--pursuer",
        "pseudo",
        "--evader",
        "pseudo",
        "--out",
        s(&d.path().join("e.csv")),
    ]);
    assert_fails(&o, 2, "column s1: 'fast' is not a number");
    // simulate --dt longer than max_time.
    assert_bad_input(
        &[
            "simulate",
            "--initial",
            HEAD_ON,
            "--dt",
            "100",
            "--max-time",
            "10",
        ],
        "dt: 100 s is longer than max_time = 10 s",
    );
}

#[test]
fn d13_messages_are_one_clear_line() {
    let d = tempfile::tempdir().unwrap();
    // A 5 MB string is not echoed whole.
    let big = write(
        d.path(),
        "big.toml",
        &format!("model = \"{}\n", "x".repeat(5_000_000)),
    );
    let o = dogfight(&["backward", "--scenario", s(&big)]);
    assert_fails(&o, 2, "big.toml");
    // Raw CR bytes are escaped.
    let o = dogfight(&["backward", "--scenario", RUN1, "--model", "std\rard"]);
    assert_fails(&o, 2, "std\\rard");
    assert!(!stderr(&o).contains('\r'));
    // A JSON BOM is accepted like a TOML BOM.
    let o = dogfight(&["backward", "--scenario", RUN1, "--json"]);
    let mut bom = "\u{feff}".as_bytes().to_vec();
    bom.extend(&o.stdout);
    let j = d.path().join("run.json");
    std::fs::write(&j, bom).unwrap();
    let o = dogfight(&[
        "simulate",
        "--initial",
        s(&j),
        "--pursuer",
        "pseudo",
        "--evader",
        "pseudo",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let t = write(d.path(), "bom.toml", &format!("\u{feff}{TERMINAL}"));
    let o = dogfight(&["backward", "--scenario", s(&t)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // Negative numbers reach the validation of every numeric flag (not clap's "unexpected
    // argument").
    let out = d.path().join("n.csv");
    for (args, flag) in [
        (
            vec!["sweep", "backward", "--random", "-1", "--out", s(&out)],
            "--random",
        ),
        (
            vec![
                "sweep",
                "backward",
                "--random",
                "2",
                "--threads",
                "-1",
                "--out",
                s(&out),
            ],
            "--threads",
        ),
        (
            vec![
                "sweep",
                "backward",
                "--random",
                "2",
                "--seed",
                "-1",
                "--out",
                s(&out),
            ],
            "--seed",
        ),
        (
            vec!["capture-region", "--run", "-1", "--out", s(&out)],
            "--run",
        ),
        (
            vec![
                "capture-region",
                "--run",
                "2",
                "--verify",
                "-1",
                "--out",
                s(&out),
            ],
            "--verify",
        ),
    ] {
        let o = dogfight(&args);
        assert_fails(&o, 2, flag);
        assert!(
            !stderr(&o).contains("unexpected argument"),
            "{}",
            stderr(&o)
        );
    }
    // reproduce --acmi DIR is refused before the work, and nothing is left behind.
    let rep = d.path().join("rep");
    let o = dogfight(&["reproduce", "--out", s(&rep), "--acmi", s(d.path())]);
    assert_fails(&o, 2, "--acmi");
    assert!(!rep.exists());
}

/// A damaged middle row of a journal is found on --resume, and it and the rows after it are
/// computed again: the result is byte-identical to an uninterrupted run.
#[test]
fn d08_resume_checks_every_row() {
    let d = tempfile::tempdir().unwrap();
    let a = d.path().join("a.csv");
    let args = |out: &Path| -> Vec<String> {
        [
            "sweep",
            "backward",
            "--random",
            "12",
            "--threads",
            "1",
            "--duration",
            "2",
            "--out",
            s(out),
        ]
        .map(String::from)
        .to_vec()
    };
    let run = |extra: &[&str], out: &Path| {
        let mut v = args(out);
        v.extend(extra.iter().map(|x| x.to_string()));
        let v: Vec<&str> = v.iter().map(String::as_str).collect();
        dogfight(&v)
    };
    let o = run(&[], &a);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let whole = std::fs::read_to_string(&a).unwrap();
    let b = d.path().join("b.csv");
    std::fs::copy(
        d.path().join("a.csv.meta.json"),
        d.path().join("b.csv.meta.json"),
    )
    .unwrap();
    let lines: Vec<&str> = whole.lines().collect();
    // A digit turned into a letter, a cell lost, a wrong index, a line torn in two.
    let damages: [fn(&str) -> String; 4] = [
        |l: &str| l.replacen(['1', '2', '3'], "x", 1),
        |l: &str| l.replacen(',', "", 1),
        |l: &str| format!("9{l}"),
        |l: &str| l[..l.len() / 2].to_string(),
    ];
    for damage in damages {
        let mut v: Vec<String> = lines[..10].iter().map(|l| l.to_string()).collect();
        v[5] = damage(v[5].as_str());
        std::fs::write(&b, v.join("\n") + "\n").unwrap();
        let o = run(&["--resume"], &b);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(stderr(&o).contains("row 4 is damaged"), "{}", stderr(&o));
        assert_eq!(std::fs::read_to_string(&b).unwrap(), whole);
    }
}

#[test]
fn d11_io_failures_exit_1_with_one_line_and_a_lost_sidecar_recovers() {
    // A full disk while writing an output: exit 1, one line, the cause once.
    let o = dogfight(&["backward", "--scenario", RUN1, "--csv", "/dev/full"]);
    assert_fails(&o, 1, "No space left on device");
    let err = stderr(&o);
    assert_eq!(err.matches("/dev/full").count(), 1, "{err}");
    // A sweep whose sidecar was never written (disk full at the start): --resume starts it.
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("s.csv");
    let args = [
        "sweep",
        "backward",
        "--random",
        "3",
        "--duration",
        "2",
        "--out",
        s(&out),
    ];
    let o = dogfight(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let whole = std::fs::read_to_string(&out).unwrap();
    let header = whole.lines().next().unwrap().to_string();
    std::fs::remove_file(d.path().join("s.csv.meta.json")).unwrap();
    std::fs::write(&out, format!("{header}\n")).unwrap();
    let mut resume = args.to_vec();
    resume.push("--resume");
    let o = dogfight(&resume);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), whole);
}

/// The backward JSON carries the game it was computed in: a path made with g = 20 and
/// C_Lmax = 1.2 replays (open loop against open loop) to capture at its own duration, and a
/// flag that contradicts the run is refused.
#[test]
fn d05_open_loop_replay_flies_the_backward_run_s_game() {
    let d = tempfile::tempdir().unwrap();
    let f = write(
        d.path(),
        "g20.toml",
        "model = \"standard\"\nduration = 10.0\n\
         terminal = [1200.0, 0.001, 0.001, 0.001, 1100.0, -0.001, -0.001]\n\
         [game]\ng = 20.0\n[pursuer]\ncl_max = 1.2\n[evader]\ncl_max = 1.2\n",
    );
    let o = dogfight(&["backward", "--scenario", s(&f), "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let run = d.path().join("run.json");
    std::fs::write(&run, &o.stdout).unwrap();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        (v["game"]["g"].as_f64(), v["pursuer"]["cl_max"].as_f64()),
        (Some(20.0), Some(1.2))
    );
    assert_eq!(v["stop"], "completed", "{v}");
    let o = dogfight(&[
        "simulate",
        "--initial",
        s(&run),
        "--pursuer",
        "open-loop",
        "--evader",
        "open-loop",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let sim: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(sim["outcome"], "captured", "{sim}");
    let t = sim["capture_time"].as_f64().unwrap();
    assert!(
        (t - 10.0).abs() < 5e-4,
        "captures at {t}, not at the run's 10 s"
    );
    // Flags that contradict the run.
    for (flag, v, needle) in [
        (
            "--model",
            "vectogram",
            "--model: vectogram contradicts the backward run's model",
        ),
        (
            "--clmax",
            "0.75",
            "--clmax: 0.75 contradicts the backward run's C_Lmax",
        ),
    ] {
        assert_bad_input(
            &[
                "simulate",
                "--initial",
                s(&run),
                "--pursuer",
                "pseudo",
                "--evader",
                "pseudo",
                flag,
                v,
            ],
            needle,
        );
    }
}

/// `fallback = "none"` stops the engagement where a law needs its fallback, with the reason
/// on the summary line and in the JSON; by default the fallbacks are counted there.
#[test]
fn d16_fallback_none_stops_loudly() {
    let base = [
        "simulate",
        "--initial",
        HEAD_ON,
        "--pursuer",
        "optimal",
        "--evader",
        "pseudo",
        "--max-time",
        "0.5",
        "--json",
    ];
    let o = dogfight(&base);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let n = v["fallbacks"]["pursuer"]["updates"].as_u64().unwrap();
    assert!(n > 0, "the default flies the fallback and counts it: {v}");
    let mut strict = base.to_vec();
    strict.extend(["--fallback", "none"]);
    let o = dogfight(&strict);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["outcome"], "stopped", "{v}");
    assert!(
        v["stop_detail"]
            .as_str()
            .unwrap()
            .contains("fallback = \"none\""),
        "{v}"
    );
    let t0 = v["fallbacks"]["pursuer"]["first"].as_f64().unwrap();
    assert_eq!(
        v["end_time"].as_f64(),
        Some(t0),
        "stops at the first fallback: {v}"
    );
    strict.pop();
    strict.push("maybe");
    assert_bad_input(&strict, "fallback: 'maybe' is not default or none");
}

/// The example a new user runs first ends in capture under its own laws, and a stopped
/// engagement says why on the summary line.
#[test]
fn new_user_example_captures_and_stopped_says_why() {
    let o = dogfight(&["simulate", "--initial", "examples/tail_chase.toml"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let line = String::from_utf8(o.stdout).unwrap();
    assert!(line.contains(": captured at "), "{line}");
    let o = dogfight(&[
        "simulate",
        "--initial",
        HEAD_ON,
        "--pursuer",
        "optimal",
        "--evader",
        "pseudo",
        "--max-time",
        "0.5",
        "--fallback",
        "none",
    ]);
    let line = String::from_utf8(o.stdout).unwrap();
    assert!(
        line.contains("stopped (the pursuer's law needed its fallback"),
        "{line}"
    );
    let help = String::from_utf8(dogfight(&["simulate", "--help"]).stdout).unwrap();
    for name in dogfight_names() {
        assert!(help.contains(name), "--help lacks {name}");
    }
    assert!(
        help.contains("else 0.01") && help.contains("else 60"),
        "{help}"
    );
}

fn dogfight_names() -> [&'static str; 3] {
    ["optimal", "escape", "pseudo"]
}
