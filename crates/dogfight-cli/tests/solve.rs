//! `dogfight solve` on the command line: the JSON contract on Run 4's 10 s start, classified
//! answers for starts without a solution, and bad input.

mod common;

use common::{assert_bad_input, dogfight, stderr};

#[test]
fn solve_json_recovers_run4() {
    let dir = tempfile::tempdir().unwrap();
    let o = dogfight(&[
        "backward",
        "--model",
        "standard",
        "--terminal",
        "900,0.1,0.1,0.1,700,-0.1,-0.1",
        "--duration",
        "10",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let init = dir.path().join("run4.json");
    std::fs::write(&init, &o.stdout).unwrap();
    let o = dogfight(&["solve", "--initial", init.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["converged"], true);
    let s: Vec<f64> = v["terminal"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let want = [900.0, 0.1, 0.1, 0.1, 700.0, -0.1, -0.1];
    for k in 0..7 {
        assert!((s[k] - want[k]).abs() <= 1e-6, "S{}: {}", k + 1, s[k]);
    }
    assert!((v["duration"].as_f64().unwrap() - 10.0).abs() <= 1e-6);
    assert!(v["residual"].as_f64().unwrap() <= 1e-8);
    assert!(v["iterations"].as_u64().unwrap() >= 1);
    assert_eq!(v["verification"]["passed"], true);
    assert_eq!(v["folds"], 0);
    assert!(!v["extremals"].as_array().unwrap().is_empty());
}

#[test]
fn solve_all_lists_run3s_thesis_extremal_past_its_fold() {
    // Run 3's 10 s extremal has passed a fold: the cold solve answers with the fold-free
    // extremal through the same start; --all lists the thesis one as well (S and T within
    // 1e-6), with its fold, and names the fold-free one as the saddle point.
    let dir = tempfile::tempdir().unwrap();
    let init = dir.path().join("run3.json");
    let o = dogfight(&["backward", "--scenario", "examples/run3.toml", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(&init, &o.stdout).unwrap();
    let o = dogfight(&[
        "solve",
        "--initial",
        init.to_str().unwrap(),
        "--json",
        "--all",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let list = v["extremals"].as_array().unwrap();
    assert!(list.len() >= 2, "{list:?}");
    let unknowns = |e: &serde_json::Value| -> Vec<f64> {
        let mut x: Vec<f64> = e["terminal"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        x.push(e["duration"].as_f64().unwrap());
        x
    };
    let want = [1200.0, 0.1, 0.1, 0.1, 1100.0, -0.1, -0.1, 10.0];
    let thesis: Vec<&serde_json::Value> = list
        .iter()
        .filter(|e| {
            unknowns(e)
                .iter()
                .zip(&want)
                .all(|(a, b)| (a - b).abs() <= 1e-6)
        })
        .collect();
    assert_eq!(thesis.len(), 1, "{list:?}");
    let t = thesis[0];
    assert_eq!(t["folds"], 1);
    assert_eq!(t["method"], "branch");
    assert_eq!(t["verification"]["passed"], true);
    assert!(t["residual"].as_f64().unwrap() <= 1e-8);
    assert!(t["conjugate_points"]["pursuer"].is_u64());
    // The saddle point: fold-free, and the answer printed at the top level.
    let k = v["saddle"].as_u64().unwrap() as usize;
    assert_eq!(list[k]["folds"], 0);
    assert_eq!(unknowns(&list[k]), unknowns(&v));
    assert!((v["duration"].as_f64().unwrap() - 10.0).abs() > 1e-3);
    assert!(v["saddle_rule"].as_str().unwrap().contains("fold"));
}

#[test]
fn solve_says_why_there_is_no_solution() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, p: [f64; 4], e: [f64; 4]| {
        let text = format!(
            "[initial.pursuer]\nx = {}\ny = 0.0\nz = 0.0\nv = {}\ngamma = {}\nchi = {}\n\n\
             [initial.evader]\nx = {}\ny = 0.0\nz = 0.0\nv = {}\ngamma = {}\nchi = {}\n",
            p[0], p[1], p[2], p[3], e[0], e[1], e[2], e[3]
        );
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path
    };
    for (file, p, e, reason) in [
        (
            "inside.toml",
            [0.0, 900.0, 0.0, 0.0],
            [3000.0, 800.0, 0.0, 0.0],
            "start_inside_sphere",
        ),
        (
            "away.toml",
            [0.0, 600.0, 0.0, 0.0],
            [30000.0, 1290.0, 0.0, 0.0],
            "no_capture",
        ),
    ] {
        let path = write(file, p, e);
        let o = dogfight(&["solve", "--initial", path.to_str().unwrap(), "--json"]);
        assert_eq!(o.status.code(), Some(1), "{file}: {}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["converged"], false, "{file}");
        assert_eq!(v["reason"], reason, "{file}");
        assert!(!stderr(&o).contains("panicked"));
    }
    let path = write(
        "vertical.toml",
        [0.0, 900.0, 1.6, 0.0],
        [20000.0, 800.0, 0.0, 0.0],
    );
    assert_bad_input(&["solve", "--initial", path.to_str().unwrap()], "gamma");
    assert_bad_input(&["solve", "--initial", "no/such/file.json"], "no/such");
    let path = write(
        "ok.toml",
        [0.0, 900.0, 0.0, 0.0],
        [20000.0, 800.0, 0.0, 0.0],
    );
    assert_bad_input(
        &[
            "solve",
            "--initial",
            path.to_str().unwrap(),
            "--deadline",
            "-1",
        ],
        "deadline",
    );
}

#[test]
fn simulate_optimal_vs_optimal_captures_at_the_solved_time() {
    let dir = tempfile::tempdir().unwrap();
    let o = dogfight(&[
        "backward",
        "--model",
        "standard",
        "--terminal",
        "900,0.1,0.1,0.1,700,-0.1,-0.1",
        "--duration",
        "6",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let init = dir.path().join("run4_6s.json");
    std::fs::write(&init, &o.stdout).unwrap();
    let o = dogfight(&[
        "simulate",
        "--initial",
        init.to_str().unwrap(),
        "--pursuer",
        "optimal",
        "--evader",
        "optimal",
        "--max-time",
        "10",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["outcome"], "captured");
    let tc = v["capture_time"].as_f64().unwrap();
    assert!((tc - 6.0).abs() <= 0.01, "{tc}");
}
