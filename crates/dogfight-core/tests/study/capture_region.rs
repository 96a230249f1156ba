//! study::capture_region and kind::{path, verify}: the classified grid agrees with the
//! capture margin (an independent criterion), the closed-form barrier separates the classes,
//! the plays pass, and the pseudo-law engagements jump where they cross a surface.

use dogfight_core::kind::path::{is_jump, reduce_engagement};
use dogfight_core::kind::{classify, Axis, Class, Reduced, Tangency};
use dogfight_core::model::Standard;
use dogfight_core::study::capture_region::{overlay, region, run_forces, RegionConfig};
use dogfight_core::study::chapter7;
use dogfight_core::GameParams;

fn axes(rho: (f64, f64, usize), vr: (f64, f64, usize), vt: (f64, f64, usize)) -> [Axis; 3] {
    [
        Axis::new("rho", rho.0, rho.1, rho.2).unwrap(),
        Axis::new("vr", vr.0, vr.1, vr.2).unwrap(),
        Axis::new("vt", vt.0, vt.1, vt.2).unwrap(),
    ]
}

#[test]
fn slower_pursuer_region_barrier_and_plays() {
    let fe = 181.5;
    let r = region(&RegionConfig {
        forces: [0.9 * fe, fe],
        radius: 5000.0,
        axes: axes(
            (8000.0, 16000.0, 2),
            (-2500.0, 500.0, 31),
            (0.0, 2000.0, 21),
        ),
        per_rho: 1,
        offsets: vec![1.0],
        dt: 0.01,
    })
    .unwrap();
    assert!((r.d - (0.9 * fe - fe)).abs() < 1e-12);
    let cells: Vec<_> = r.slices.iter().flat_map(|s| &s.cells).collect();
    assert_eq!(cells.len(), 2 * 31 * 21);
    let (mut escape, mut two) = (0, 0);
    for c in &cells {
        // the capture margin G (the evader's escape criterion) has the sign of the class
        let m = c.margin.expect("D < 0: margins");
        if m.abs() > 1e-6 {
            assert_eq!(m > 0.0, c.class.class.captured(), "{c:?}");
        }
        match c.class.class {
            Class::Escape => escape += 1,
            Class::Two => two += 1,
            other => panic!("D < 0 outside the sphere cannot be {other:?}"),
        }
    }
    assert!(escape > 0 && two > 0);
    assert_eq!((r.counts.escape, r.counts.two), (escape, two));
    // the closed-form barrier separates two roots (below) from escape (above)
    let p = r.params();
    let mut n = 0;
    for s in &r.slices {
        for pt in &s.surface {
            assert_eq!(pt.tangency, Tangency::Barrier);
            let vt = pt.state.v_t;
            if !(1.0..=1e4).contains(&vt) {
                continue;
            }
            let below = classify(&p, &Reduced::new(s.rho, pt.state.v_r, vt * (1.0 - 1e-6)));
            let above = classify(&p, &Reduced::new(s.rho, pt.state.v_r, vt * (1.0 + 1e-6)));
            assert_eq!((below.class, above.class), (Class::Two, Class::Escape));
            n += 1;
        }
    }
    assert!(n > 100, "{n} surface points checked");
    // play verification: inside captured by the Value, outside kept clear of R + |G|
    let v = &r.verification;
    assert!(v.checks >= 4);
    assert_eq!(v.checks, v.passed);
    assert!(v.worst_escape_clearance_ratio >= 1.0 - 1e-6);
    // five opponents per start
    assert_eq!(v.rows.len(), 5 * v.checks);
}

#[test]
fn faster_pursuer_has_no_escape() {
    let f = run_forces(&GameParams::default(), 2);
    assert_eq!(f, [216.0, 181.5]);
    let r = region(&RegionConfig {
        forces: f,
        radius: 5000.0,
        axes: axes((9000.0, 9000.0, 1), (-2500.0, 500.0, 41), (0.0, 2500.0, 26)),
        per_rho: 1,
        offsets: vec![1.0],
        dt: 0.01,
    })
    .unwrap();
    assert_eq!(r.d, 216.0 - 181.5);
    assert_eq!(r.counts.escape, 0);
    assert!(r.counts.three > 0 && r.counts.one > 0);
    assert_eq!(r.verification.checks, r.verification.passed);
    assert!(r.verification.checks > 0);
    // D > 0: the surface is the jump surface (and its fold)
    assert!(r.slices[0]
        .surface
        .iter()
        .all(|p| matches!(p.tangency, Tangency::Jump | Tangency::Fold | Tangency::Cusp)));
}

#[test]
fn pseudo_law_jumps_are_surface_crossings() {
    let params = GameParams::default();
    let r = params.capture_radius;
    let model = Standard::new(&params);
    let f2 = chapter7::pseudo_flight(&params, 1).unwrap();
    let f3 = chapter7::pseudo_flight(&params, 2).unwrap();
    // the reduced range is the engagement's range at every update
    let path = reduce_engagement(&model, r, &f2);
    assert_eq!(path.points.len(), f2.updates.len());
    for (p, u) in path.points.iter().zip(&f2.updates) {
        assert!(
            (p.rho - u.range).abs() <= 1e-9 * u.range,
            "{} {}",
            p.rho,
            u.range
        );
    }
    let runs = overlay(&model, r, &[(2, &f2), (3, &f3)]);
    let run2 = &runs[0];
    // Run 2 starts in the escape region of the local game (D < 0, its positive root is
    // spurious) and jumps where the path crosses the barrier.
    let start = run2.start.as_ref().unwrap();
    assert_eq!(start.class, "escape");
    assert!(run2.path.points[0].d < 0.0);
    assert!(!run2.crossings.is_empty());
    for c in &run2.crossings {
        assert!(is_jump(
            (c.before.t, c.before.value),
            (c.after.t, c.after.value)
        ));
        let before = c.before.surface_gap(r);
        let after = c.after.surface_gap(r);
        if let (Some(a), Some(b)) = (before, after) {
            assert!(a * b <= 0.0, "no sign change across the jump: {a} -> {b}");
        }
        // the path is at the surface there (within one update's motion)
        let sv = c.surface_v_t.unwrap();
        assert!((sv - c.after.v_t).abs() < 10.0, "{sv} vs {}", c.after.v_t);
    }
    // Run 3 (captured here) stays below the jump surface: no jump of the Value.
    let run3 = &runs[1];
    assert!(run3.path.capture_time.is_some());
    assert!(run3.crossings.is_empty() && run3.stays_below);
    assert!(run3.closest.unwrap().1 > 0.0);
}
