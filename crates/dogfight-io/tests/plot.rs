//! Figures: the SVG's structure and numbers (parsed from its text, not pixels), the PNG's size
//! and content, reading the project's CSVs, bad input, and degenerate paths.

use std::path::{Path, PathBuf};

use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::{Model, Standard, Vectogram, ZeroG};
use dogfight_core::solve::backward::{self, BackwardOptions, BackwardProblem, Record};
use dogfight_core::{GameParams, Player, TerminalParams};
use dogfight_io::output;
use dogfight_io::plot::{
    self, read_trajectory_csv, Axes, CsvKind, Figure, PlotError, PlotOptions, Space, Trajectory,
    Who,
};

// ---------------------------------------------------------------------------------------
// Helpers

fn count(svg: &str, needle: &str) -> usize {
    svg.matches(needle).count()
}

/// The value of attribute `name` in the first element that contains `marker`.
fn attr_of(svg: &str, marker: &str, name: &str) -> Option<String> {
    let start = svg.find(marker)?;
    let elem_start = svg[..start].rfind('<')?;
    let elem_end = start + svg[start..].find('>')?;
    let elem = &svg[elem_start..elem_end];
    let key = format!(" {name}=\"");
    let i = elem.find(&key)? + key.len();
    let j = elem[i..].find('"')?;
    Some(elem[i..i + j].to_string())
}

/// Every element containing `marker`, as its text.
fn elements<'a>(svg: &'a str, marker: &str) -> Vec<&'a str> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(k) = svg[from..].find(marker) {
        let at = from + k;
        let s = svg[..at].rfind('<').unwrap();
        let e = at + svg[at..].find('>').unwrap();
        out.push(&svg[s..=e]);
        from = e;
    }
    out
}

fn num_attr(elem: &str, name: &str) -> f64 {
    let key = format!(" {name}=\"");
    let i = elem
        .find(&key)
        .unwrap_or_else(|| panic!("{name} in {elem}"))
        + key.len();
    let j = elem[i..].find('"').unwrap();
    elem[i..i + j].parse().unwrap()
}

fn points(s: &str) -> Vec<[f64; 2]> {
    s.split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap();
            [x.parse().unwrap(), y.parse().unwrap()]
        })
        .collect()
}

/// The text content of the first `<text>` with class `class`.
fn text_of(svg: &str, class: &str) -> String {
    let marker = format!("class=\"{class}\"");
    let at = svg.find(&marker).unwrap_or_else(|| panic!("no {class}"));
    let s = at + svg[at..].find('>').unwrap() + 1;
    let e = s + svg[s..].find('<').unwrap();
    svg[s..e].to_string()
}

fn close(a: [f64; 2], b: [f64; 2], tol: f64) -> bool {
    (a[0] - b[0]).abs() <= tol && (a[1] - b[1]).abs() <= tol
}

/// Every number in the SVG's attributes is finite, and no NaN or infinity is written.
fn assert_finite_svg(svg: &str) {
    for bad in ["NaN", "nan", "inf", "-0.00\""] {
        assert!(!svg.contains(bad), "SVG contains {bad}");
    }
    let mut rest = svg;
    while let Some(i) = rest.find("=\"") {
        rest = &rest[i + 2..];
        let j = rest.find('"').unwrap();
        for tok in rest[..j].split([' ', ',']) {
            if let Ok(v) = tok.parse::<f64>() {
                assert!(v.is_finite(), "non-finite {tok}");
            }
        }
        rest = &rest[j..];
    }
}

const N_STRAIGHT: usize = 102;
const DT: f64 = 0.1;

fn lerp3(a: [f64; 3], b: [f64; 3], s: f64) -> [f64; 3] {
    std::array::from_fn(|k| a[k] + s * (b[k] - a[k]))
}

const P0: [f64; 3] = [-4000.0, 0.0, 0.0];
const P1: [f64; 3] = [5000.0, 500.0, 2000.0];
const E0: [f64; 3] = [4000.0, 3000.0, 4000.0];
const E1: [f64; 3] = [0.0, -1000.0, 1000.0];

/// Straight lines over t in [-10.1, 0] (102 samples), as a backward CSV would hold them:
/// extents X -4000..5000, Y -1000..3000, Z 0..4000.
fn straight(kind: CsvKind) -> Trajectory {
    let n = N_STRAIGHT;
    let t: Vec<f64> = (0..n).map(|k| (k as f64 - (n - 1) as f64) * DT).collect();
    let s = |k: usize| k as f64 / (n - 1) as f64;
    let p = (0..n).map(|k| lerp3(P0, P1, s(k))).collect();
    let e = (0..n).map(|k| lerp3(E0, E1, s(k))).collect();
    Trajectory::new(kind, t, p, e).unwrap()
}

fn expected_drops(traj: &Trajectory) -> usize {
    (traj.span() / 0.4).floor() as usize + 1
}

// ---------------------------------------------------------------------------------------
// SVG structure and numbers

#[test]
fn svg_has_paths_extents_legend_drops_and_caption() {
    let traj = straight(CsvKind::Backward);
    let opts = PlotOptions {
        labels: vec![
            ("model".into(), "standard".into()),
            ("S1".into(), "1200".into()),
            ("S7".into(), "-0.1".into()),
        ],
        ..Default::default()
    };
    let svg = plot::render_svg(&traj, &opts);
    assert!(svg.starts_with("<?xml"));
    assert!(svg.trim_end().ends_with("</svg>"));
    assert_finite_svg(&svg);
    for who in ["pursuer", "evader"] {
        assert_eq!(count(&svg, &format!("<polyline class=\"path {who}\"")), 1);
        assert_eq!(count(&svg, &format!("<polyline class=\"ground {who}\"")), 1);
        assert_eq!(count(&svg, &format!("<circle class=\"start {who}\"")), 1);
        assert_eq!(count(&svg, &format!("class=\"capture {who}\"")), 1);
        // span 10.1 s: drop lines at -10.1, -9.7, ..., -0.5 -> floor(10.1 / 0.4) + 1 = 26.
        assert_eq!(
            count(&svg, &format!("<line class=\"drop {who}\"")),
            expected_drops(&traj)
        );
    }
    assert_eq!(expected_drops(&traj), 26);
    for t in [
        "XMAX 5000.0",
        "XMIN -4000.0",
        "YMAX 3000.0",
        "YMIN -1000.0",
        "ZMAX 4000.0",
        "ZMIN 0.0",
    ] {
        assert_eq!(count(&svg, &format!(">{t}</text>")), 1, "{t}");
    }
    // Each axis drawn between its minimum and maximum, the values printed at its ends.
    for (axis, lo, hi) in [
        ("x", "-4000.0", "5000.0"),
        ("y", "-1000.0", "3000.0"),
        ("z", "0.0", "4000.0"),
    ] {
        assert_eq!(count(&svg, &format!("<line class=\"axis {axis}\"")), 1);
        assert_eq!(text_of(&svg, &format!("axis-value {axis} min")), lo);
        assert_eq!(text_of(&svg, &format!("axis-value {axis} max")), hi);
    }
    for t in [">Pursuer<", ">Evader<", ">Start<", ">Capture<", ">LEGEND<"] {
        assert!(svg.contains(t), "legend lacks {t}");
    }
    for t in [
        ">REAL SPACE<",
        ">MODEL standard<",
        ">S1 = 1200<",
        ">S7 = -0.1<",
    ] {
        assert!(svg.contains(t), "label block lacks {t}");
    }
    assert_eq!(text_of(&svg, "caption"), "Capture takes 10.1 secs");
    // Pursuer and evader differ in colour and line style.
    let pc = attr_of(&svg, "class=\"path pursuer\"", "stroke").unwrap();
    let ec = attr_of(&svg, "class=\"path evader\"", "stroke").unwrap();
    assert_ne!(pc, ec);
    assert!(attr_of(&svg, "class=\"path pursuer\"", "stroke-dasharray").is_none());
    assert!(attr_of(&svg, "class=\"path evader\"", "stroke-dasharray").is_some());
}

#[test]
fn drop_lines_every_0_4_s_from_path_to_ground_track() {
    let traj = straight(CsvKind::Backward);
    let opts = PlotOptions::default();
    let fig = Figure::new(&traj, &opts);
    let svg = fig.to_svg();
    let span = traj.span();
    let zfloor = fig.box_bounds().min[2];
    for (who, a, b) in [("pursuer", P0, P1), ("evader", E0, E1)] {
        let lines = elements(&svg, &format!("class=\"drop {who}\""));
        assert_eq!(lines.len(), 26);
        for (k, l) in lines.iter().enumerate() {
            // t_k = t_0 + 0.4 k, linearly interpolated between the samples.
            let p = lerp3(a, b, 0.4 * k as f64 / span);
            let top = fig.project(p);
            let bottom = fig.project([p[0], p[1], zfloor]);
            let got_top = [num_attr(l, "x1"), num_attr(l, "y1")];
            let got_bottom = [num_attr(l, "x2"), num_attr(l, "y2")];
            assert!(
                close(got_top, top, 0.006),
                "{who} {k}: {got_top:?} vs {top:?}"
            );
            assert!(close(got_bottom, bottom, 0.006), "{who} {k}");
            assert!(
                got_bottom[1] >= got_top[1],
                "drop lines point down the page"
            );
        }
        // The path starts and ends where the aircraft does.
        let pts = points(&attr_of(&svg, &format!("class=\"path {who}\""), "points").unwrap());
        assert!(close(pts[0], fig.project(a), 0.006));
        assert!(close(*pts.last().unwrap(), fig.project(b), 0.006));
        let ground = points(&attr_of(&svg, &format!("class=\"ground {who}\""), "points").unwrap());
        assert!(close(ground[0], fig.project([a[0], a[1], zfloor]), 0.006));
    }
    assert_eq!(fig.drop_times().len(), 26);
    assert!((fig.drop_times()[1] - fig.drop_times()[0] - 0.4).abs() < 1e-12);
}

#[test]
fn relative_space_puts_the_pursuer_at_the_origin() {
    let traj = straight(CsvKind::Backward);
    let opts = PlotOptions {
        space: Space::Relative,
        ..Default::default()
    };
    let fig = Figure::new(&traj, &opts);
    let svg = fig.to_svg();
    assert_finite_svg(&svg);
    assert_eq!(count(&svg, "class=\"path pursuer\""), 0);
    assert_eq!(count(&svg, "class=\"drop pursuer\""), 0);
    assert_eq!(count(&svg, "<polyline class=\"path evader\""), 1);
    assert_eq!(count(&svg, "<line class=\"drop evader\""), 26);
    let origin = elements(&svg, "<circle class=\"origin pursuer\"");
    assert_eq!(origin.len(), 1);
    let o = [num_attr(origin[0], "cx"), num_attr(origin[0], "cy")];
    assert!(close(o, fig.project([0.0; 3]), 0.006));
    // The evader's path is r_E - r_P: from E0 - P0 to E1 - P1.
    let d0: [f64; 3] = std::array::from_fn(|k| E0[k] - P0[k]);
    let d1: [f64; 3] = std::array::from_fn(|k| E1[k] - P1[k]);
    let pts = points(&attr_of(&svg, "class=\"path evader\"", "points").unwrap());
    assert!(close(pts[0], fig.project(d0), 0.006));
    assert!(close(*pts.last().unwrap(), fig.project(d1), 0.006));
    // d0 = (8000, 3000, 4000), d1 = (-5000, -1500, -1000).
    for t in [
        "XMAX 8000.0",
        "XMIN -5000.0",
        "YMAX 3000.0",
        "YMIN -1500.0",
        "ZMAX 4000.0",
        "ZMIN -1000.0",
    ] {
        assert!(svg.contains(&format!(">{t}</text>")), "{t}");
    }
    assert!(svg.contains(">RELATIVE SPACE<"));
    assert!(svg.contains(">Pursuer (origin)<"));
}

#[test]
fn svg_is_deterministic_and_the_view_moves_with_the_angles() {
    let traj = straight(CsvKind::Backward);
    let a = plot::render_svg(&traj, &PlotOptions::default());
    let b = plot::render_svg(&traj, &PlotOptions::default());
    assert_eq!(a, b);
    let other = PlotOptions {
        azimuth_deg: 30.0,
        elevation_deg: 60.0,
        ..Default::default()
    };
    let c = plot::render_svg(&traj, &other);
    assert_ne!(a, c);
    assert!(c.contains(">AZ 30.0  EL 60.0 DEG<"));
    // The extents do not depend on the view.
    assert!(c.contains(">XMAX 5000.0<"));
}

#[test]
fn captions_from_the_csv_or_the_title() {
    // Backward: the time span.
    let traj = straight(CsvKind::Backward);
    assert_eq!(
        plot::default_caption(&traj, 5000.0),
        "Capture takes 10.1 secs"
    );
    let titled = PlotOptions {
        title: Some("Fig. 5 <Run 2> & more".into()),
        ..Default::default()
    };
    let svg = plot::render_svg(&traj, &titled);
    assert_eq!(text_of(&svg, "caption"), "Fig. 5 &lt;Run 2&gt; &amp; more");

    // Simulate: the evader closes at 1000 ft/s on a pursuer at rest; the last row (t = 9.99)
    // is at 5010 ft, capture (5000 ft) at t = 10.0, found from the last row's velocities.
    let n = 1000;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
    let p = vec![[0.0, 0.0, 0.0]; n];
    let e: Vec<[f64; 3]> = t.iter().map(|t| [15000.0 - 1000.0 * t, 0.0, 0.0]).collect();
    let sim = Trajectory::new(CsvKind::Simulate, t.clone(), p.clone(), e.clone()).unwrap();
    let with_v = sim
        .clone()
        .with_velocities(vec![[0.0; 3]; n], vec![[-1000.0, 0.0, 0.0]; n])
        .unwrap();
    assert_eq!(
        plot::default_caption(&with_v, 5000.0),
        "Capture takes 10.0 secs"
    );
    let fig = Figure::new(&with_v, &PlotOptions::default());
    assert!(fig.captured());
    assert!((fig.time_range()[1] - 10.0).abs() < 1e-9);
    assert_eq!(
        count(&fig.to_svg(), "class=\"drop evader\""),
        (10.0_f64 / 0.4 + 1e-9).floor() as usize + 1
    );
    // Without velocities the last row, 10 ft outside, is no capture.
    assert_eq!(
        plot::default_caption(&sim, 5000.0),
        "No capture: 10.0 secs, final range 5010 ft"
    );
    let svg = plot::render_svg(&sim, &PlotOptions::default());
    assert_eq!(count(&svg, "class=\"capture"), 0);
    assert_eq!(count(&svg, "<rect class=\"end evader\""), 1);
    assert!(svg.contains(">End (no capture)<"));
    // Nor is a range opening at the end.
    let away = sim
        .with_velocities(vec![[0.0; 3]; n], vec![[1000.0, 0.0, 0.0]; n])
        .unwrap();
    assert!(plot::default_caption(&away, 5000.0).starts_with("No capture"));
    // A larger capture radius makes it a capture at the last row.
    assert_eq!(
        plot::default_caption(&away, 6000.0),
        "Capture takes 10.0 secs"
    );
}

#[test]
fn hermite_interpolation_with_velocities() {
    // A turn of radius 5000 ft at 0.5 rad/s sampled once a second: the drop lines (at 0.4 s
    // steps, between samples) lie on the circle with velocities, on its chords without.
    let (r, w) = (5000.0, 0.5);
    let t: Vec<f64> = (0..5).map(f64::from).collect();
    let p: Vec<[f64; 3]> = t
        .iter()
        .map(|t| [r * (w * t).cos(), r * (w * t).sin(), 100.0 * t])
        .collect();
    let v: Vec<[f64; 3]> = t
        .iter()
        .map(|t| [-r * w * (w * t).sin(), r * w * (w * t).cos(), 100.0])
        .collect();
    let e = vec![[0.0, 0.0, 0.0]; 5];
    let chords = Trajectory::new(CsvKind::Backward, t.clone(), p.clone(), e.clone()).unwrap();
    let smooth = chords
        .clone()
        .with_velocities(v, vec![[0.0; 3]; 5])
        .unwrap();
    let opts = PlotOptions::default();
    for (traj, on_circle) in [(&smooth, true), (&chords, false)] {
        let fig = Figure::new(traj, &opts);
        let svg = fig.to_svg();
        let drops = elements(&svg, "class=\"drop pursuer\"");
        assert_eq!(drops.len(), 11);
        let mut worst: f64 = 0.0;
        for (k, l) in drops.iter().enumerate() {
            let tk = 0.4 * k as f64;
            let exact = fig.project([r * (w * tk).cos(), r * (w * tk).sin(), 100.0 * tk]);
            let got = [num_attr(l, "x1"), num_attr(l, "y1")];
            worst = worst.max((got[0] - exact[0]).hypot(got[1] - exact[1]));
        }
        if on_circle {
            assert!(worst < 0.5, "Hermite: {worst} px off the circle");
        } else {
            assert!(worst > 3.0, "chords: only {worst} px off the circle");
        }
    }
}

// ---------------------------------------------------------------------------------------
// Degenerate paths

fn check_degenerate(traj: &Trajectory, what: &str) {
    for space in [Space::Real, Space::Relative] {
        for axes in [Axes::Equal, Axes::Fill] {
            for (az, el) in [(-60.0, 25.0), (0.0, 0.0), (45.0, 90.0), (200.0, -90.0)] {
                let opts = PlotOptions {
                    space,
                    axes,
                    azimuth_deg: az,
                    elevation_deg: el,
                    ..Default::default()
                };
                let fig = Figure::new(traj, &opts);
                let b = fig.box_bounds();
                for i in 0..3 {
                    assert!(b.max[i] - b.min[i] >= 1.0, "{what}: axis {i} collapsed");
                }
                let svg = fig.to_svg();
                assert_finite_svg(&svg);
                let who = if space == Space::Real {
                    "pursuer"
                } else {
                    "evader"
                };
                assert_eq!(
                    count(&svg, &format!("<line class=\"drop {who}\"")),
                    fig.drop_times().len(),
                    "{what}"
                );
                assert_eq!(count(&svg, &format!("<polyline class=\"path {who}\"")), 1);
            }
        }
    }
}

#[test]
fn vertical_planar_and_single_point_paths_render_without_nan() {
    let n = 51;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.1).collect();
    // Both climbing straight up, one above the other.
    let up_p: Vec<[f64; 3]> = t.iter().map(|t| [0.0, 0.0, 1000.0 * t]).collect();
    let up_e: Vec<[f64; 3]> = t.iter().map(|t| [0.0, 0.0, 6000.0 + 1000.0 * t]).collect();
    let vertical = Trajectory::new(CsvKind::Simulate, t.clone(), up_p, up_e).unwrap();
    check_degenerate(&vertical, "vertical");
    let svg = plot::render_svg(&vertical, &PlotOptions::default());
    // The data's own extents are printed, x and y of zero range.
    assert!(svg.contains(">XMAX 0.0<") && svg.contains(">XMIN 0.0<"));
    assert!(svg.contains(">ZMAX 11000.0<"));

    // Level flight at one altitude: a plane.
    let lv_p: Vec<[f64; 3]> = t.iter().map(|t| [1200.0 * t, 0.0, 1000.0]).collect();
    let lv_e: Vec<[f64; 3]> = t
        .iter()
        .map(|t| [9000.0 + 1000.0 * t, 300.0 * t, 1000.0])
        .collect();
    let planar = Trajectory::new(CsvKind::Backward, t.clone(), lv_p, lv_e).unwrap();
    check_degenerate(&planar, "planar");

    // A straight line along x: two degenerate axes.
    let line_p: Vec<[f64; 3]> = t.iter().map(|t| [1000.0 * t, 0.0, 0.0]).collect();
    let line = Trajectory::new(CsvKind::Backward, t.clone(), line_p.clone(), line_p).unwrap();
    check_degenerate(&line, "line");

    // One row; and two rows at the same time and place.
    let one =
        Trajectory::new(CsvKind::Backward, vec![0.0], vec![[1.0; 3]], vec![[2.0; 3]]).unwrap();
    check_degenerate(&one, "one point");
    let fig = Figure::new(&one, &PlotOptions::default());
    assert_eq!(fig.drop_times().len(), 1);
    assert_eq!(fig.caption(), "Capture takes 0.0 secs");
    let same = Trajectory::new(
        CsvKind::Simulate,
        vec![3.0, 3.0],
        vec![[0.0; 3]; 2],
        vec![[0.0; 3]; 2],
    )
    .unwrap();
    check_degenerate(&same, "same point");

    // Options out of range fall back to defaults rather than writing NaN.
    let silly = PlotOptions {
        azimuth_deg: f64::NAN,
        elevation_deg: 1e9,
        capture_radius: -1.0,
        drop_interval: 0.0,
        ..Default::default()
    };
    assert!(silly.validate().is_err());
    assert_finite_svg(&plot::render_svg(&planar, &silly));
}

#[test]
fn invalid_trajectories_and_options_are_errors() {
    let ok = |t: Vec<f64>| {
        let n = t.len();
        Trajectory::new(CsvKind::Backward, t, vec![[0.0; 3]; n], vec![[0.0; 3]; n])
    };
    assert!(ok(vec![]).is_err());
    assert!(ok(vec![0.0, 1.0]).is_ok());
    assert!(ok(vec![1.0, 0.0]).is_err());
    assert!(ok(vec![0.0, f64::NAN]).is_err());
    assert!(Trajectory::new(
        CsvKind::Backward,
        vec![0.0],
        vec![[f64::INFINITY; 3]],
        vec![[0.0; 3]]
    )
    .is_err());
    assert!(Trajectory::new(CsvKind::Backward, vec![0.0], vec![], vec![[0.0; 3]]).is_err());
    assert!(ok(vec![0.0])
        .unwrap()
        .with_velocities(vec![], vec![])
        .is_err());
    assert!(PlotOptions::default().validate().is_ok());
    for bad in [
        PlotOptions {
            elevation_deg: 91.0,
            ..Default::default()
        },
        PlotOptions {
            azimuth_deg: f64::INFINITY,
            ..Default::default()
        },
        PlotOptions {
            capture_radius: 0.0,
            ..Default::default()
        },
        PlotOptions {
            labels: vec![(" ".into(), "x".into())],
            ..Default::default()
        },
    ] {
        assert!(matches!(bad.validate(), Err(PlotError::Option(_))));
    }
    assert!("relative".parse::<Space>().is_ok());
    assert!("sideways".parse::<Space>().is_err());
}

// ---------------------------------------------------------------------------------------
// Reading the project's CSVs

fn backward_csv<const N: usize, M: Model<N>>(model: M, run: usize, path: &Path) -> usize {
    let params = GameParams::default();
    let terminal = TerminalParams::new(THESIS_RUNS[run]).terminal_state(params.capture_radius);
    let opts = BackwardOptions {
        record: Record::Every(0.1),
        ..Default::default()
    };
    let problem = BackwardProblem::new(model, terminal, params.capture_radius, 10.0, opts).unwrap();
    let sol = backward::solve(&problem);
    let f = std::fs::File::create(path).unwrap();
    output::write_backward_csv(f, problem.model(), &sol).unwrap();
    // The first sample is t_f; check the reader puts it last.
    let first = problem
        .model()
        .flight(Player::Evader, sol.samples[0].state(Player::Evader))
        .pos;
    let traj = read_trajectory_csv(path).unwrap();
    assert_eq!(*traj.positions(Who::Evader).last().unwrap(), first);
    sol.samples.len()
}

#[test]
fn reads_backward_csvs_of_every_model() {
    let dir = tempfile::tempdir().unwrap();
    let params = GameParams::default();
    let ts = TerminalParams::new(THESIS_RUNS[1]).terminal_state(params.capture_radius);
    let cases: [(&str, PathBuf, usize); 3] = [
        (
            "standard",
            dir.path().join("s.csv"),
            backward_csv(Standard::new(&params), 1, &dir.path().join("s.csv")),
        ),
        (
            "zero-g",
            dir.path().join("z.csv"),
            backward_csv(
                ZeroG::from_terminal(&params, &ts),
                1,
                &dir.path().join("z.csv"),
            ),
        ),
        (
            "vectogram",
            dir.path().join("v.csv"),
            backward_csv(
                Vectogram::from_terminal(&params, &ts),
                1,
                &dir.path().join("v.csv"),
            ),
        ),
    ];
    for (model, path, rows) in &cases {
        let traj = read_trajectory_csv(path).unwrap();
        assert_eq!(traj.kind(), CsvKind::Backward);
        assert_eq!(traj.model(), Some(*model));
        assert_eq!(traj.len(), *rows);
        assert!(traj.velocities(Who::Pursuer).is_some());
        // Increasing time, ending at capture.
        assert_eq!(*traj.t().last().unwrap(), 0.0);
        assert!(traj.t().windows(2).all(|w| w[0] <= w[1]));
        assert!(traj.span() > 0.0 && traj.span() <= 10.0 + 1e-9);
        let fig = Figure::new(&traj, &PlotOptions::default());
        assert!(fig.captured());
        let svg = fig.to_svg();
        assert_finite_svg(&svg);
        assert!(svg.contains(&format!(">MODEL {model}<")), "{model}");
    }
}

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

#[test]
fn reads_a_simulate_csv_and_finds_capture() {
    // Every 25th row of `reproduce`'s forward Run 2 with the pseudo law, and its last two
    // rows (t = 5.24, 5.25; range 5004.7 ft); results.json has capture at 5.2556 s.
    let traj = read_trajectory_csv(data("run2_pseudo_sparse.csv")).unwrap();
    assert_eq!(traj.kind(), CsvKind::Simulate);
    assert_eq!(traj.model(), None);
    assert_eq!(traj.len(), 23);
    assert_eq!(traj.t()[0], 0.0);
    let fig = Figure::new(&traj, &PlotOptions::default());
    assert!(fig.captured());
    let t_end = fig.time_range()[1];
    assert!((t_end - 5.2556).abs() < 5e-4, "capture at {t_end}");
    assert_eq!(fig.caption(), "Capture takes 5.3 secs");
    let svg = fig.to_svg();
    assert_eq!(count(&svg, "<line class=\"drop pursuer\""), 14);
    assert!(svg.contains(">SIMULATE CSV<"));
    let labelled = PlotOptions {
        labels: vec![("Model".into(), "standard".into())],
        ..Default::default()
    };
    assert!(plot::render_svg(&traj, &labelled).contains(">MODEL standard<"));
}

const HEADER: &str = "t,p_x,p_y,p_z,p_vx,p_vy,p_vz,e_x,e_y,e_z,e_vx,e_vy,e_vz,range";
const ROW0: &str = "0,0,0,0,1,0,0,9000,0,0,-1,0,0,9000";
const ROW1: &str = "0.1,0.1,0,0,1,0,0,8999.9,0,0,-1,0,0,8999.8";

fn read_text(dir: &Path, name: &str, text: &[u8]) -> Result<Trajectory, PlotError> {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    read_trajectory_csv(&p)
}

#[test]
fn bad_csvs_are_named_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    assert!(read_text(
        d,
        "ok.csv",
        format!("{HEADER}\n{ROW0}\n{ROW1}\n").as_bytes()
    )
    .is_ok());
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        ("empty.csv", String::new(), vec!["empty.csv", "empty file"]),
        ("blank.csv", "\n\n  \n".into(), vec!["empty file"]),
        (
            "header.csv",
            format!("{HEADER}\n"),
            vec!["header.csv", "no data rows"],
        ),
        (
            "short.csv",
            format!("{HEADER}\n{ROW0}\n0.1,0.1,0,0,1\n"),
            vec!["short.csv line 3", "truncated row", "5 fields", "14"],
        ),
        (
            "long.csv",
            format!("{HEADER}\n{ROW0},7\n"),
            vec!["long.csv line 2", "15 fields, the header has 14"],
        ),
        (
            "missing.csv",
            format!("{}\n{}\n", HEADER.replace(",e_z,", ",e_w,"), ROW0),
            vec!["missing.csv line 1", "missing column 'e_z'", "simulate"],
        ),
        (
            "word.csv",
            format!("{HEADER}\n{ROW0}\n0.1,0.1,abc,0,1,0,0,8999.9,0,0,-1,0,0,1\n"),
            vec!["word.csv line 3, column 3 (p_y)", "'abc' is not a number"],
        ),
        (
            "wordrange.csv",
            format!("{HEADER}\n{ROW0}\n0.1,0.1,0,0,1,0,0,8999.9,0,0,-1,0,0,far\n"),
            vec!["line 3, column 14 (range)", "'far' is not a number"],
        ),
        (
            "nan.csv",
            format!("{HEADER}\nNaN,0,0,0,1,0,0,9000,0,0,-1,0,0,9000\n"),
            vec!["line 2, column 1 (t)", "not a finite number"],
        ),
        (
            "hole.csv",
            format!("{HEADER}\n0,0,0,,1,0,0,9000,0,0,-1,0,0,9000\n"),
            vec!["line 2, column 4 (p_z)", "empty cell"],
        ),
        (
            "order.csv",
            format!("{HEADER}\n{ROW0}\n{ROW1}\n-0.5,0,0,0,1,0,0,9000,0,0,-1,0,0,9000\n"),
            vec!["order.csv line 4", "t = -0.5", "time order"],
        ),
        (
            "other.csv",
            "name,age\nbob,42\n".into(),
            vec![
                "other.csv line 1",
                "not a dogfight CSV",
                "none of the columns",
            ],
        ),
        (
            "nokind.csv",
            "t,p_x,p_y,p_z,e_x,e_y,e_z\n0,0,0,0,1,1,1\n".into(),
            vec!["not a dogfight CSV", "neither 'h'", "'range'"],
        ),
    ];
    for (name, text, needles) in &cases {
        let e = read_text(d, name, text.as_bytes())
            .err()
            .unwrap_or_else(|| panic!("{name} was accepted"));
        let msg = e.to_string();
        assert!(!msg.contains('\n'), "{name}: more than one line: {msg}");
        for n in needles {
            assert!(msg.contains(n), "{name}: '{msg}' lacks '{n}'");
        }
    }
    let e = read_text(d, "bin.csv", b"t,p_x\n\xff\xfe\x00,1\n").unwrap_err();
    assert!(e.to_string().contains("bin.csv"), "{e}");
    let e = read_trajectory_csv(d.join("absent.csv")).unwrap_err();
    assert!(matches!(e, PlotError::Io { .. }));
    assert!(e.to_string().contains("absent.csv"));

    // Empty cells outside the needed columns are fine (a law without roots).
    let csv = format!("{HEADER},p_root1\n{ROW0},\n{ROW1},1.5\n");
    assert!(read_text(d, "roots.csv", csv.as_bytes()).is_ok());
    // A backward CSV without velocity columns still reads (linear interpolation).
    let t = read_text(
        d,
        "nov.csv",
        b"t,p_x,p_y,p_z,e_x,e_y,e_z,h\n0,0,0,0,1,1,1,0\n-1,0,0,1,1,1,2,0\n",
    )
    .unwrap();
    assert!(t.velocities(Who::Pursuer).is_none());
    assert_eq!(t.t(), &[-1.0, 0.0]);
}

// ---------------------------------------------------------------------------------------
// The header against the axis ends, and the palette (layout/); PNG (png_out/); every text
// measured against the page (text_fit/)

mod layout;
mod png_out;
#[cfg(feature = "png")]
mod text_fit;
