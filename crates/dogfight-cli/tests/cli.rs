//! The command line itself: the JSON contract, scenario files, and bad input (one-line error
//! naming the field, non-zero exit, no panic).

mod common;

use common::{assert_bad_input, dogfight, stderr};

const RUN2: &str = "1200,.001,.001,.001,1100,.1,.1";

#[test]
fn backward_json_contract() {
    let o = dogfight(&[
        "backward",
        "--model",
        "standard",
        "--terminal",
        RUN2,
        "--duration",
        "10",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    assert_eq!(v["model"], "standard");
    assert_eq!(v["stop"], "completed");
    assert!((v["duration"].as_f64().unwrap() - 10.0).abs() < 1e-12);
    for who in ["pursuer", "evader"] {
        let a = &v["start"][who];
        for k in ["x", "y", "z", "vx", "vy", "vz", "v", "gamma", "chi"] {
            assert!(a[k].as_f64().unwrap().is_finite(), "start.{who}.{k}");
        }
        let speed = (a["vx"].as_f64().unwrap().powi(2)
            + a["vy"].as_f64().unwrap().powi(2)
            + a["vz"].as_f64().unwrap().powi(2))
        .sqrt();
        assert!((speed - a["v"].as_f64().unwrap()).abs() < 1e-9 * speed);
    }
    // 10 s before capture the pursuer is well behind its terminal point (x < 0).
    assert!(v["start"]["pursuer"]["x"].as_f64().unwrap() < -5000.0);
    let inv = &v["invariants"];
    assert!(inv["hamiltonian_max_abs"].as_f64().unwrap() <= 1e-8);
    assert!(inv["pursuer_hamiltonian_drift"].as_f64().unwrap() <= 1e-8);
    assert!(inv["evader_hamiltonian_drift"].as_f64().unwrap() <= 1e-8);
}

#[test]
fn scenario_file_and_flag_override() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.toml");
    std::fs::write(
        &path,
        "model = \"zero-g\"\nduration = 4.0\nterminal = [1200, 0.1, 0.1, 0.1, 1100, -0.1, -0.1]\n\
         [evader]\ncl_max = 0.7\n[integrator]\nrtol = 1e-9\n",
    )
    .unwrap();
    let p = path.to_str().unwrap();
    let o = dogfight(&["backward", "--scenario", p, "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["model"], "zero-g");
    assert!((v["duration"].as_f64().unwrap() - 4.0).abs() < 1e-12);
    // The flag wins over the file.
    let o = dogfight(&[
        "backward",
        "--scenario",
        p,
        "--duration",
        "2",
        "--model",
        "vectogram",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["model"], "vectogram");
    assert!((v["duration"].as_f64().unwrap() - 2.0).abs() < 1e-12);
}

#[test]
fn csv_output_has_header_and_rows() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("p.csv");
    let o = dogfight(&[
        "backward",
        "--model",
        "vectogram",
        "--terminal",
        RUN2,
        "--duration",
        "3",
        "--csv",
        csv.to_str().unwrap(),
        "--sample-dt",
        "0.5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "t",
        "p_x",
        "e_vz",
        "p_lambda_vx",
        "p_l1",
        "e_l3",
        "h",
        "h_p",
        "h_e",
    ] {
        assert!(header.contains(&col), "missing column {col}");
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    // t = 0, -0.5, ..., -3.0
    assert_eq!(rows.len(), 7);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), header.len());
        assert!(
            (r[0] + 0.5 * k as f64).abs() < 1e-12,
            "row {k}: t = {}",
            r[0]
        );
    }
}

#[test]
fn bad_input_gives_one_line_errors() {
    let base = ["backward", "--model", "standard", "--duration", "10"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        let mut v: Vec<&'static str> = base.to_vec();
        v.extend_from_slice(extra);
        v
    };
    assert_bad_input(
        &with(&["--terminal", "1200,nan,.001,.001,1100,.1,.1"]),
        "terminal.s2",
    );
    assert_bad_input(
        &with(&["--terminal", "1200,inf,.001,.001,1100,.1,.1"]),
        "terminal.s2",
    );
    assert_bad_input(
        &with(&["--terminal", "-1200,.001,.001,.001,1100,.1,.1"]),
        "terminal.s1",
    );
    assert_bad_input(
        &with(&["--terminal", "1200,.001,.001,.001,0,.1,.1"]),
        "terminal.s5",
    );
    assert_bad_input(
        &with(&["--terminal", "1200,1.5708,.001,.001,1100,.1,.1"]),
        "terminal.s2",
    );
    assert_bad_input(
        &with(&["--terminal", "1200,.001,.001,.001,1100,.1"]),
        "seven numbers",
    );
    assert_bad_input(
        &with(&["--terminal", "1200,abc,.001,.001,1100,.1,.1"]),
        "terminal.s2",
    );
    // Not closing: the evader is faster and flies straight away.
    assert_bad_input(
        &with(&["--terminal", "1000,0,.001,0,1100,0,0"]),
        "usable part",
    );
    assert_bad_input(&with(&["--terminal", RUN2, "--clmax", "-1"]), "cl_max");
    assert_bad_input(
        &[
            "backward",
            "--model",
            "warp",
            "--terminal",
            RUN2,
            "--duration",
            "1",
        ],
        "unknown model",
    );
    assert_bad_input(
        &[
            "backward",
            "--model",
            "standard",
            "--terminal",
            RUN2,
            "--duration",
            "nan",
        ],
        "duration",
    );
    assert_bad_input(
        &[
            "backward",
            "--model",
            "standard",
            "--terminal",
            RUN2,
            "--duration",
            "-3",
        ],
        "duration",
    );
    assert_bad_input(
        &["backward", "--model", "standard", "--duration", "1"],
        "terminal",
    );
    assert_bad_input(&["backward", "--frobnicate"], "frobnicate");
}

#[test]
fn bad_scenario_files_give_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("malformed.toml", "model = \"standard\"\nduration = [", "malformed.toml"),
        ("unknown.toml", "model = \"standard\"\nspeed_of_light = 1\n", "speed_of_light"),
        ("unknown_nested.toml", "[pursuer]\nthrust = 3\n", "thrust"),
        (
            "nan.toml",
            "model = \"standard\"\nduration = 10\nterminal = [1200, nan, 0.001, 0.001, 1100, 0.1, 0.1]\n",
            "terminal.s2",
        ),
        (
            "inf.toml",
            "model = \"standard\"\nduration = 10\nterminal = [1200, 0.001, 0.001, 0.001, 1100, 0.1, 0.1]\n[game]\ng = inf\n",
            "g:",
        ),
        (
            "type.toml",
            "model = \"standard\"\nduration = \"ten\"\n",
            "duration",
        ),
        (
            "radius.toml",
            "model = \"standard\"\nduration = 10\nterminal = [1200, 0.001, 0.001, 0.001, 1100, 0.1, 0.1]\n[game]\ncapture_radius = 0\n",
            "capture_radius",
        ),
        (
            "gamma.toml",
            "model = \"standard\"\nduration = 10\nterminal = [1200, 0.001, 0.001, 0.001, 1100, 0.1, 0.1]\n[limits]\nmax_abs_gamma_deg = 95\n",
            "max_abs_gamma",
        ),
    ];
    for (name, text, needle) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        assert_bad_input(
            &["backward", "--scenario", path.to_str().unwrap(), "--json"],
            needle,
        );
    }
    assert_bad_input(
        &["backward", "--scenario", "/nonexistent/dir/x.toml"],
        "/nonexistent/dir/x.toml",
    );
}

#[test]
fn runs_command_covers_all_thesis_runs() {
    let dir = tempfile::tempdir().unwrap();
    let o = dogfight(&["runs", "--out", dir.path().to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(s.as_array().unwrap().len(), 12);
    for run in 1..=4 {
        for model in ["standard", "zero-g", "vectogram"] {
            assert!(dir.path().join(format!("run{run}_{model}.csv")).exists());
        }
    }
}

#[test]
fn capture_sphere_reentry_is_reported() {
    let run1 = "1200,.001,.001,.001,1100,-.001,-.001";
    let base = [
        "backward",
        "--model",
        "vectogram",
        "--terminal",
        run1,
        "--duration",
        "10",
        "--json",
    ];
    let o = dogfight(&base);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["stop"], "entered_capture_sphere");
    let d = v["duration"].as_f64().unwrap();
    assert!((d - 5.798).abs() < 1e-3, "{d}");
    let mut through = base.to_vec();
    through.push("--through-capture-sphere");
    let o = dogfight(&through);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["stop"], "completed");
    let e = v["entered_capture_sphere"].as_f64().unwrap();
    assert!((e + d).abs() < 1e-9, "{e} vs {d}");
}

#[test]
fn acmi_export_from_backward_and_simulate() {
    let dir = tempfile::tempdir().unwrap();
    let b = dir.path().join("b.acmi");
    let json = dir.path().join("run1.json");
    let o = dogfight(&[
        "backward",
        "--scenario",
        "examples/run1.toml",
        "--json",
        "--acmi",
        b.to_str().unwrap(),
        "--acmi-latitude",
        "-45.5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(&json, &o.stdout).unwrap();
    let text = std::fs::read_to_string(&b).unwrap();
    assert!(text.starts_with("FileType=text/acmi/tacview\nFileVersion=2.2\n"));
    assert!(text.contains("0,ReferenceLatitude=-45.5\n"));
    // Played forwards from the start: the first frame is 0, the last the capture at 10 s.
    let frames: Vec<&str> = text.lines().filter(|l| l.starts_with('#')).collect();
    assert_eq!(frames.first(), Some(&"#0"));
    assert_eq!(frames.last(), Some(&"#10"));
    assert!(text.contains("0,Event=Bookmark|1|2|standard backward: capture at 10.0000 s"));

    let s = dir.path().join("s.acmi");
    let o = dogfight(&[
        "simulate",
        "--initial",
        json.to_str().unwrap(),
        "--pursuer",
        "pseudo",
        "--evader",
        "pseudo",
        "--json",
        "--acmi",
        s.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let tc = v["capture_time"].as_f64().unwrap();
    let text = std::fs::read_to_string(&s).unwrap();
    assert!(
        text.contains(&format!("pseudo vs pseudo: capture at {tc:.4} s")),
        "capture event at {tc}"
    );
    assert!(text.contains("Name=pseudo vs pseudo Pursuer,"));

    let out = b.to_str().unwrap();
    let run1 = ["backward", "--scenario", "examples/run1.toml"];
    let with = |extra: &[&'static str]| -> Vec<String> {
        run1.iter().chain(extra).map(|s| s.to_string()).collect()
    };
    for (extra, needle) in [
        (vec!["--acmi-latitude", "95"], "acmi.latitude"),
        (vec!["--acmi-longitude", "nan"], "acmi.longitude"),
        (vec!["--acmi-altitude", "inf"], "acmi.altitude_offset"),
    ] {
        let mut args = with(&extra);
        args.extend(["--acmi".to_string(), out.to_string()]);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_bad_input(&args, needle);
    }
    let args = with(&["--acmi-latitude", "10"]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    assert_bad_input(&args, "need --acmi FILE");
}
