//! The Tacview recordings the commands write (`backward --acmi`, `simulate --acmi`,
//! `reproduce --acmi`), each checked against the ACMI 2.2 rules by the conformance checker of
//! dogfight-io's tests (written from the format's description, independently of the writer):
//! escaped text values, frames in increasing time, yaw in [0, 360), property names from the
//! spec; and the range at capture recomputed from the recorded coordinates.

mod common;

#[path = "../../dogfight-io/tests/conformance/mod.rs"]
mod conformance;

use std::path::Path;

use common::{assert_bad_input, dogfight, stderr};

fn check(path: &Path) -> conformance::Recording {
    let text = std::fs::read_to_string(path).unwrap();
    conformance::check(&text).unwrap_or_else(|e| panic!("{}: not ACMI 2.2: {e}", path.display()))
}

/// The range between objects `p` and `e` at the last frame, m.
fn final_range(rec: &conformance::Recording, p: u64, e: u64) -> f64 {
    let last = rec.frames.len() - 1;
    conformance::distance(
        &rec.state_at(last, p).unwrap(),
        &rec.state_at(last, e).unwrap(),
    )
}

#[test]
fn backward_recordings_conform_and_end_at_r() {
    let dir = tempfile::tempdir().unwrap();
    for (model, terminal) in [
        ("standard", "1200,.001,.001,.001,1100,.1,.1"),
        ("vectogram", "1200,.1,.1,.1,1100,-.1,-.1"),
    ] {
        let path = dir.path().join(format!("{model}.acmi"));
        let o = dogfight(&[
            "backward",
            "--model",
            model,
            "--terminal",
            terminal,
            "--duration",
            "10",
            "--acmi",
            path.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let rec = check(&path);
        // The title holds the terminal parameters, commas and all, read back whole.
        let title = &rec.globals["Title"];
        assert!(title.contains("S = [1200.0, "), "{title}");
        assert_eq!(rec.objects[&1]["Color"], "Red");
        assert_eq!(rec.objects[&2]["Color"], "Blue");
        let r = final_range(&rec, 1, 2);
        assert!((r - 1524.0).abs() < 0.05, "{model}: range at capture {r} m");
        assert_eq!(rec.events.len(), 1);
    }
}

#[test]
#[ignore = "needs `backward --acmi` to record with dogfight_io::acmi::backward_track (the CLI's \
            wiring, not yet done); today the vectogram path gets one frame per integrator step"]
fn backward_recordings_are_sampled_at_10_hz() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("v.acmi");
    let o = dogfight(&[
        "backward",
        "--model",
        "vectogram",
        "--terminal",
        "1200,.1,.1,.1,1100,-.1,-.1",
        "--duration",
        "10",
        "--acmi",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rec = check(&path);
    assert_eq!(rec.frames.len(), 101, "frames every 0.1 s over 10 s");
    for w in rec.frames.windows(2) {
        assert!((w[1].0 - w[0].0 - 0.1).abs() < 1e-9);
    }
}

#[test]
fn simulate_recordings_conform() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("run1.json");
    let o = dogfight(&["backward", "--scenario", "examples/run1.toml", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(&json, &o.stdout).unwrap();
    let path = dir.path().join("s.acmi");
    let o = dogfight(&[
        "simulate",
        "--initial",
        json.to_str().unwrap(),
        "--pursuer",
        "pseudo",
        "--evader",
        "pseudo",
        "--acmi",
        path.to_str().unwrap(),
        "--acmi-latitude",
        "-45.5",
        "--acmi-longitude",
        "179.99",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rec = check(&path);
    assert!(rec.frames.len() > 100);
    let r = final_range(&rec, 1, 2);
    assert!(
        (r - 1524.0).abs() < 1.0,
        "range at capture {r} m (the last control update, just before capture)"
    );
}

#[test]
fn reproduce_recording_conforms() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ch7.acmi");
    let out = dir.path().join("repro");
    let o = dogfight(&[
        "reproduce",
        "--out",
        out.to_str().unwrap(),
        "--acmi",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rec = check(&path);
    assert!(rec.globals["Title"].contains("Runs 1-4, pseudo"));
    // Four engagements, pursuers red and evaders blue.
    for k in 0..4u64 {
        assert_eq!(rec.objects[&(2 * k + 1)]["Color"], "Red");
        assert_eq!(rec.objects[&(2 * k + 2)]["Color"], "Blue");
    }
}

#[test]
fn an_underground_origin_is_refused() {
    let args = [
        "backward",
        "--scenario",
        "examples/run1.toml",
        "--acmi",
        "/nonexistent/never-written.acmi",
        "--acmi-altitude",
        "-1000",
    ];
    assert_bad_input(&args, "acmi.altitude_offset");
    assert_bad_input(&args, "--acmi-altitude");
}
