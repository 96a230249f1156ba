//! Tacview export: every recording checked against the ACMI 2.2 rules (`conformance`, written
//! from the spec, not from the writer), parsed back (with the `tacview` crate's parser) and
//! checked against the trajectory it came from; the geodetic mapping against an independent
//! inverse (geodetic -> ECEF -> east-north-up); the range at capture recomputed from the
//! recorded latitude, longitude and altitude; orientation conventions against the direction
//! of motion; escaping, yaw range, dense backward sampling, determinism and bad settings.

mod conformance;

use std::collections::BTreeMap;

use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::Flight;
use dogfight_core::model::{Standard, Vectogram};
use dogfight_core::solve::backward::{self, BackwardOptions, BackwardProblem, Record};
use dogfight_core::solve::engage::{self, EngageOptions, EngageProblem};
use dogfight_core::strategy::pseudo::{Pseudo, Variant};
use dogfight_core::strategy::vectogram::VectogramLaw;
use dogfight_core::{GameParams, TerminalParams};
use dogfight_io::acmi::{
    backward_track, write_acmi, AcmiError, AcmiOptions, AircraftFrame, Frame, Track, MAX_TRACKS,
    METRES_PER_FOOT, SAMPLE_INTERVAL,
};
use tacview::record::{Color, EventKind, GlobalProperty, Property, Record as Rec, Tag};

/// One object's state in one frame of a parsed recording.
#[derive(Debug, Clone, Default)]
struct Seen {
    lon: f64,
    lat: f64,
    alt: f64,
    roll: f64,
    pitch: f64,
    yaw: f64,
    tas: f64,
}

#[derive(Debug, Default)]
struct Parsed {
    globals: Vec<GlobalProperty>,
    /// frame time -> object id -> state (absolute lon/lat).
    frames: Vec<(f64, BTreeMap<u64, Seen>)>,
    /// id -> properties given once.
    props: BTreeMap<u64, Vec<Property>>,
    events: Vec<(f64, tacview::record::Event)>,
}

fn parse(bytes: &[u8]) -> Parsed {
    let mut out = Parsed::default();
    let mut ref_lon = 0.0;
    let mut ref_lat = 0.0;
    let mut t = f64::NAN;
    let mut state: BTreeMap<u64, Seen> = BTreeMap::new();
    for rec in tacview::Parser::new(bytes).expect("ACMI header") {
        match rec.expect("every record parses") {
            Rec::GlobalProperty(g) => {
                match g {
                    GlobalProperty::ReferenceLongitude(v) => ref_lon = v,
                    GlobalProperty::ReferenceLatitude(v) => ref_lat = v,
                    _ => {}
                }
                out.globals.push(g);
            }
            Rec::Frame(ft) => {
                assert!(t.is_nan() || ft > t, "frame times increase: {t} then {ft}");
                t = ft;
                out.frames.push((t, BTreeMap::new()));
            }
            Rec::Update(u) => {
                let s = state.entry(u.id).or_default();
                for p in &u.props {
                    match p {
                        Property::T(c) => {
                            s.lon = c.longitude.expect("longitude") + ref_lon;
                            s.lat = c.latitude.expect("latitude") + ref_lat;
                            s.alt = c.altitude.expect("altitude");
                            s.roll = c.roll.expect("roll");
                            s.pitch = c.pitch.expect("pitch");
                            s.yaw = c.yaw.expect("yaw");
                        }
                        Property::TAS(v) => s.tas = *v,
                        other => out.props.entry(u.id).or_default().push(other.clone()),
                    }
                }
                let frame = out.frames.last_mut().expect("an update inside a frame");
                frame.1.insert(u.id, s.clone());
            }
            Rec::Event(e) => out.events.push((t, e)),
            Rec::Remove(_) => {}
        }
    }
    out
}

/// Inverse of the mapping, written independently of it: the recorded latitude, longitude and
/// altitude to ECEF (closed form), then to east-north-up about the origin, in ft.
fn flat_ft(o: &AcmiOptions, s: &Seen) -> [f64; 3] {
    let p = conformance::ecef(s.lat, s.lon, s.alt);
    let p0 = conformance::ecef(
        o.latitude_deg,
        o.longitude_deg,
        o.altitude_offset_ft * METRES_PER_FOOT,
    );
    let d = [p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]];
    let (sp, cp) = o.latitude_deg.to_radians().sin_cos();
    let (sl, cl) = o.longitude_deg.to_radians().sin_cos();
    [
        (-sl * d[0] + cl * d[1]) / METRES_PER_FOOT,
        (-sp * cl * d[0] - sp * sl * d[1] + cp * d[2]) / METRES_PER_FOOT,
        (cp * cl * d[0] + cp * sl * d[1] + sp * d[2]) / METRES_PER_FOOT,
    ]
}

fn run1_backward(params: &GameParams, record: Record) -> (Standard, Track) {
    let r = params.capture_radius;
    let t = TerminalParams::new(THESIS_RUNS[0]).terminal_state(r);
    let model = Standard::new(params);
    let opts = BackwardOptions {
        record,
        ..Default::default()
    };
    let bp = BackwardProblem::new(model.clone(), t, r, 10.0, opts).unwrap();
    let sol = backward::solve(&bp);
    let track = Track::from_backward(&model, "Run 1", &sol);
    (model, track)
}

/// The recording of `tracks`, which must pass the conformance check.
fn write(tracks: &[Track], o: &AcmiOptions) -> Vec<u8> {
    write_titled(tracks, o, "test")
}

fn write_titled(tracks: &[Track], o: &AcmiOptions, title: &str) -> Vec<u8> {
    let mut buf = Vec::new();
    write_acmi(&mut buf, tracks, title, 50_000.0, o).expect("write");
    let text = std::str::from_utf8(&buf).expect("UTF-8");
    if let Err(e) = conformance::check(text) {
        panic!("not ACMI 2.2: {e}");
    }
    buf
}

/// Every frame of the recording is a frame of the track (thinned to 0.01 s), at the same
/// time to the writer's 0.005 s rounding, the same position to the format's precision (1e-7
/// deg, 1 cm), the same speed and angles.
fn check_against_track(track: &Track, parsed: &Parsed, o: &AcmiOptions, ids: [u64; 2]) {
    let mut j = 0; // index into track.frames
    let mut matched = 0;
    for (t, objs) in &parsed.frames {
        let Some(p) = objs.get(&ids[0]) else { continue };
        let e = &objs[&ids[1]];
        // The kept frame is the last track frame within this 0.01 s key.
        while j + 1 < track.frames.len()
            && (track.frames[j + 1].t * 100.0).round() <= (t * 100.0).round()
        {
            j += 1;
        }
        let f: &Frame = &track.frames[j];
        assert!(
            (f.t - t).abs() <= 0.005 + 1e-9,
            "frame {t} vs track {}",
            f.t
        );
        for (who, seen) in [p, e].into_iter().enumerate() {
            let a = &f.aircraft[who];
            let pos = flat_ft(o, seen);
            for (k, (x, want)) in pos.iter().zip(a.flight.pos).enumerate() {
                assert!(
                    (x - want).abs() < 0.06,
                    "t {t} aircraft {who} axis {k}: {x} ft vs {want} ft"
                );
            }
            assert!((seen.tas - a.flight.speed * METRES_PER_FOOT).abs() < 1e-9);
            assert!((seen.pitch - a.flight.gamma.to_degrees()).abs() <= 0.05 + 1e-9);
            let yaw = (90.0 - a.flight.chi.to_degrees()).rem_euclid(360.0);
            let dyaw = (seen.yaw - yaw + 180.0).rem_euclid(360.0) - 180.0;
            assert!(dyaw.abs() <= 0.05 + 1e-9, "yaw {} vs {yaw}", seen.yaw);
            let roll = a.bank.map_or(0.0, |mu| -mu.to_degrees());
            assert!((seen.roll - roll).abs() <= 0.05 + 1e-9);
        }
        matched += 1;
    }
    assert!(matched >= 2, "the track has frames in the recording");
    // The last frame of the recording is the track's last (the capture point).
    let last = track.frames.last().unwrap();
    let (t_last, _) = parsed
        .frames
        .iter()
        .rev()
        .find(|(_, o)| o.contains_key(&ids[0]))
        .unwrap();
    assert!((t_last - last.t).abs() <= 0.005 + 1e-9);
}

#[test]
fn backward_path_parses_back_to_the_trajectory() {
    let params = GameParams::default();
    let (_, track) = run1_backward(&params, Record::Steps);
    // Integrator steps come closer together than 0.01 s near t_f: exercises the thinning.
    let close = track.frames.windows(2).any(|w| w[1].t - w[0].t < 0.01);
    assert!(close, "Run 1's steps include some under 0.01 s");
    let o = AcmiOptions::default();
    let parsed = parse(&write(std::slice::from_ref(&track), &o));
    check_against_track(&track, &parsed, &o, [1, 2]);
    // Played forwards: starts at 0, captured at 10 s, on the sphere there.
    assert_eq!(parsed.frames[0].0, 0.0);
    let (t_end, objs) = parsed.frames.last().unwrap();
    assert_eq!(*t_end, 10.0);
    let d: f64 = (0..3)
        .map(|k| flat_ft(&o, &objs[&2])[k] - flat_ft(&o, &objs[&1])[k])
        .map(|x| x * x)
        .sum::<f64>()
        .sqrt();
    assert!((d - 5000.0).abs() < 0.1, "range at capture {d} ft");
    // The capture is a bookmark naming both aircraft, at the last frame.
    assert_eq!(parsed.events.len(), 1);
    let (te, ev) = &parsed.events[0];
    assert_eq!(*te, 10.0);
    assert_eq!(ev.kind, EventKind::Bookmark);
    assert_eq!(ev.params, vec!["1".to_string(), "2".to_string()]);
    assert!(ev.text.as_deref().unwrap().contains("capture at 10.0000 s"));
}

#[test]
fn objects_are_described_once_and_globals_are_set() {
    let params = GameParams::default();
    let (_, track) = run1_backward(&params, Record::Every(0.1));
    let o = AcmiOptions {
        latitude_deg: -33.9,
        longitude_deg: 151.2,
        altitude_offset_ft: 30_000.0,
    };
    let bytes = write(std::slice::from_ref(&track), &o);
    let text = String::from_utf8(bytes.clone()).unwrap();
    assert!(text.starts_with("FileType=text/acmi/tacview\nFileVersion=2.2\n"));
    let parsed = parse(&bytes);
    assert!(parsed
        .globals
        .contains(&GlobalProperty::ReferenceLongitude(151.2)));
    assert!(parsed
        .globals
        .contains(&GlobalProperty::ReferenceLatitude(-33.9)));
    assert!(parsed
        .globals
        .iter()
        .any(|g| matches!(g, GlobalProperty::ReferenceTime(_))));
    for (id, role, color) in [(1, "Pursuer", Color::Red), (2, "Evader", Color::Blue)] {
        let props = &parsed.props[&id];
        let ty = props.iter().find_map(|p| match p {
            Property::Type(t) => Some(t.clone()),
            _ => None,
        });
        let ty = ty.expect("Type");
        assert!(ty.contains(&Tag::Air) && ty.contains(&Tag::FixedWing) && ty.len() == 2);
        assert!(props.contains(&Property::Name(format!("Run 1 {role}"))));
        assert!(props.contains(&Property::Coalition(format!("{role}s"))));
        assert!(props.contains(&Property::Color(color)));
        assert!(props.contains(&Property::Pilot("minimax".into())));
        assert_eq!(props.len(), 6, "each property once: {props:?}");
    }
    check_against_track(&track, &parsed, &o, [1, 2]);
    // The altitude offset: the pursuer ends at z = 0, i.e. 30,000 ft.
    let (_, objs) = parsed.frames.last().unwrap();
    assert!((objs[&1].alt - 30_000.0 * METRES_PER_FOOT).abs() < 0.006);
}

#[test]
fn engagements_share_one_clock_side_by_side() {
    // Runs 1 and 4, pseudo vs pseudo, in one recording 50,000 ft apart.
    let params = GameParams::default();
    let r = params.capture_radius;
    let mut tracks = Vec::new();
    let mut sols = Vec::new();
    for run in [0, 3] {
        let t = TerminalParams::new(THESIS_RUNS[run]).terminal_state(r);
        let model = Standard::new(&params);
        let bp =
            BackwardProblem::new(model.clone(), t, r, 10.0, BackwardOptions::default()).unwrap();
        let b = backward::solve(&bp);
        let ep = EngageProblem::from_states(
            model.clone(),
            [b.start.y[0], b.start.y[2]],
            r,
            EngageOptions::default(),
        )
        .unwrap();
        let (mut p, mut e) = (Pseudo::new(Variant::Pseudo), Pseudo::new(Variant::Pseudo));
        let sol = engage::simulate(&ep, &mut p, &mut e);
        tracks.push(Track::from_engage(
            &model,
            &format!("Run {}", run + 1),
            ["pseudo", "pseudo"],
            &sol,
        ));
        sols.push(sol);
    }
    let o = AcmiOptions::default();
    let parsed = parse(&write(&tracks, &o));
    check_against_track(&tracks[0], &parsed, &o, [1, 2]);
    // The second engagement is shifted 50,000 ft east.
    let mut shifted = tracks[1].clone();
    for f in &mut shifted.frames {
        for a in &mut f.aircraft {
            a.flight.pos[0] += 50_000.0;
        }
    }
    check_against_track(&shifted, &parsed, &o, [3, 4]);
    // Two capture events, each at its own engagement's capture time.
    assert_eq!(parsed.events.len(), 2);
    for (k, sol) in sols.iter().enumerate() {
        let tc = sol.capture_time.expect("Runs 1 and 4 capture");
        let id = format!("{:x}", 2 * k + 1);
        let (te, ev) = parsed
            .events
            .iter()
            .find(|(_, e)| e.params[0] == id)
            .unwrap();
        assert!(
            (te - tc).abs() <= 0.005 + 1e-9,
            "event at {te}, capture {tc}"
        );
        assert!(ev.text.as_deref().unwrap().contains(&format!("{tc:.4}")));
    }
}

#[test]
fn yaw_and_pitch_follow_the_direction_of_motion() {
    // A vectogram engagement: the recorded yaw (clockwise from north) and pitch agree with
    // the direction of the displacement between successive frames, which checks the
    // orientation conventions against the position mapping, independently of the formulas.
    let params = GameParams::default();
    let r = params.capture_radius;
    let t = TerminalParams::new(THESIS_RUNS[2]).terminal_state(r);
    let model = Vectogram::from_terminal(&params, &t);
    let bp = BackwardProblem::new(model.clone(), t, r, 4.0, BackwardOptions::default()).unwrap();
    let b = backward::solve(&bp);
    let ep = EngageProblem::from_states(
        model.clone(),
        [b.start.y[0], b.start.y[2]],
        r,
        EngageOptions::default(),
    )
    .unwrap();
    let (mut p, mut e) = (VectogramLaw, VectogramLaw);
    let sol = engage::simulate(&ep, &mut p, &mut e);
    let track = Track::from_engage(&model, "V", ["vectogram", "vectogram"], &sol);
    let o = AcmiOptions::default();
    let parsed = parse(&write(std::slice::from_ref(&track), &o));
    let mut checked = 0;
    // Chords over 0.1 s against the orientation at their midpoints (error O(dt^2)).
    for w in parsed.frames.windows(11) {
        let (t0, a) = &w[0];
        let (t1, b) = &w[10];
        let m = &w[5].1;
        if (t1 - t0 - 0.1).abs() > 1e-9 {
            continue;
        }
        for id in [1, 2] {
            let (pa, pb) = (flat_ft(&o, &a[&id]), flat_ft(&o, &b[&id]));
            let d = [pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]];
            let bearing = d[0].atan2(d[1]).to_degrees().rem_euclid(360.0);
            let climb = d[2].atan2(d[0].hypot(d[1])).to_degrees();
            let dyaw = (bearing - m[&id].yaw + 180.0).rem_euclid(360.0) - 180.0;
            let tol = 0.2 / climb.to_radians().cos();
            assert!(
                dyaw.abs() < tol,
                "t {t0} id {id}: bearing {bearing} vs yaw {} (climb {climb})",
                m[&id].yaw
            );
            assert!(
                (climb - m[&id].pitch).abs() < 0.2,
                "climb {climb} vs pitch {}",
                m[&id].pitch
            );
            checked += 1;
        }
    }
    assert!(checked > 100, "{checked}");
}

#[test]
fn bank_sign_matches_the_turn() {
    // In the standard model lift banked to positive angles turns towards +chi (Eq. 3-19),
    // which seen from above with x east and y north is a left turn: Tacview's roll is then
    // negative. Run 1's controls include negative C_L (shown inverted), so both signs of
    // C_L are exercised.
    let params = GameParams::default();
    let (_, track) = run1_backward(&params, Record::Every(0.01));
    let mut seen = 0;
    for w in track.frames.windows(2) {
        for who in 0..2 {
            let (a, b) = (&w[0].aircraft[who], &w[1].aircraft[who]);
            let mu = a.bank.unwrap();
            let dchi = b.flight.chi - a.flight.chi;
            // Away from vertical flight, where chi itself is ill-defined.
            if mu.sin().abs() > 0.2 && a.flight.gamma.abs() < 1.0 && dchi.abs() > 1e-5 {
                assert_eq!(dchi.signum(), mu.sin().signum(), "chi turns with sin(mu)");
                seen += 1;
            }
        }
    }
    assert!(seen > 10, "{seen}");
    let inverted = track
        .frames
        .iter()
        .flat_map(|f| f.aircraft)
        .any(|a| a.bank.unwrap().cos() < 0.0);
    assert!(inverted, "some frame has negative lift");
    // And the written roll is -mu in degrees (checked frame by frame above in
    // check_against_track); here the convention end to end for one frame:
    let o = AcmiOptions::default();
    let parsed = parse(&write(std::slice::from_ref(&track), &o));
    let mu0 = track.frames[0].aircraft[0].bank.unwrap().to_degrees();
    assert!((parsed.frames[0].1[&1].roll + mu0).abs() <= 0.05 + 1e-9);
}

#[test]
fn output_is_deterministic() {
    let params = GameParams::default();
    let (_, track) = run1_backward(&params, Record::Every(0.05));
    let o = AcmiOptions::default();
    let a = write(std::slice::from_ref(&track), &o);
    for _ in 0..5 {
        assert_eq!(a, write(std::slice::from_ref(&track), &o));
    }
}

#[test]
fn bad_settings_are_named() {
    let params = GameParams::default();
    let (_, track) = run1_backward(&params, Record::Ends);
    let cases = [
        (f64::NAN, 0.0, 0.0, "acmi.latitude"),
        (90.0, 0.0, 0.0, "acmi.latitude"),
        (0.0, 181.0, 0.0, "acmi.longitude"),
        (0.0, f64::INFINITY, 0.0, "acmi.longitude"),
        (0.0, 0.0, f64::NAN, "acmi.altitude_offset"),
    ];
    for (lat, lon, alt, field) in cases {
        let o = AcmiOptions {
            latitude_deg: lat,
            longitude_deg: lon,
            altitude_offset_ft: alt,
        };
        match o.validate() {
            Err(AcmiError::InvalidField { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{o:?}: {other:?}"),
        }
        let mut buf = Vec::new();
        let e = write_acmi(&mut buf, std::slice::from_ref(&track), "x", 0.0, &o).unwrap_err();
        assert!(e.to_string().contains(field), "{e}");
    }
    let o = AcmiOptions::default();
    let mut buf = Vec::new();
    assert!(write_acmi(&mut buf, &[], "x", 0.0, &o).is_err());
    let many = vec![track.clone(); MAX_TRACKS + 1];
    assert!(write_acmi(&mut buf, &many, "x", 0.0, &o).is_err());
    // Ends only: the two end points make a recording.
    assert_eq!(track.frames.len(), 2);
    let parsed = parse(&write(std::slice::from_ref(&track), &o));
    assert_eq!(parsed.frames.len(), 2);
}

// ---------------------------------------------------------------------------------------
// The format's rules, the globe mapping's accuracy, sampling, altitude

#[test]
fn the_conformance_checker_refuses_violations() {
    conformance::assert_refuses_violations();
}

fn checked(bytes: &[u8]) -> conformance::Recording {
    conformance::check(std::str::from_utf8(bytes).unwrap()).unwrap()
}

#[test]
fn range_at_capture_recomputed_from_the_recording_is_r() {
    // Runs 1-4 (standard model, 10 s, sampled every 0.1 s), at the default place and far
    // from it, the second engagement 50,000 ft east: every recorded position, taken back
    // through ECEF to the game's frame, is within 2 mm of the game's, and the range at
    // capture from the recorded latitude, longitude and altitude is R = 1524 m within 5 mm
    // (the module docs' claim).
    let params = GameParams::default();
    let r_m = params.capture_radius * METRES_PER_FOOT;
    assert_eq!(r_m, 1524.0);
    for o in [
        AcmiOptions::default(),
        AcmiOptions {
            latitude_deg: -33.9,
            longitude_deg: 179.95,
            altitude_offset_ft: 40_000.0,
        },
    ] {
        for (run, s) in THESIS_RUNS.iter().enumerate() {
            let t = TerminalParams::new(*s).terminal_state(params.capture_radius);
            let model = Standard::new(&params);
            let opts = BackwardOptions {
                record: Record::Every(0.1),
                ..Default::default()
            };
            let bp =
                BackwardProblem::new(model.clone(), t, params.capture_radius, 10.0, opts).unwrap();
            let sol = backward::solve(&bp);
            let track = Track::from_backward(&model, "R", &sol);
            let tracks = [track.clone(), track.clone()];
            let rec = checked(&write(&tracks, &o));
            assert_eq!(rec.frames.len(), track.frames.len(), "one frame per sample");
            let mut worst: f64 = 0.0;
            for (k, (_, ups)) in rec.frames.iter().enumerate() {
                for up in ups {
                    let (tr, who) = ((up.id as usize - 1) / 2, (up.id as usize - 1) % 2);
                    let s = Seen {
                        lon: up.t[0],
                        lat: up.t[1],
                        alt: up.t[2],
                        ..Seen::default()
                    };
                    let got = flat_ft(&o, &s);
                    let mut want = track.frames[k].aircraft[who].flight.pos;
                    want[0] += tr as f64 * 50_000.0;
                    let d = (0..3)
                        .map(|i| (got[i] - want[i]).powi(2))
                        .sum::<f64>()
                        .sqrt();
                    worst = worst.max(d * METRES_PER_FOOT);
                }
            }
            assert!(worst < 0.002, "run {}: {worst} m off", run + 1);
            let last = rec.frames.len() - 1;
            for (p, e) in [(1, 2), (3, 4)] {
                let d = conformance::distance(
                    &rec.state_at(last, p).unwrap(),
                    &rec.state_at(last, e).unwrap(),
                );
                assert!(
                    (d - r_m).abs() < 0.005,
                    "run {} at {o:?}: range at capture {d} m",
                    run + 1
                );
            }
        }
    }
}

#[test]
fn text_values_are_escaped_and_read_back() {
    let params = GameParams::default();
    let (_, mut track) = run1_backward(&params, Record::Every(0.5));
    track.label = r"Run 1, a\b".into();
    track.pilots[1] = "pseudo, bang".into();
    let title = "dogfight: minimax path, S = [1200.0, 0.001, 0.1]\nsecond line";
    let bytes = write_titled(std::slice::from_ref(&track), &AcmiOptions::default(), title);
    let text = String::from_utf8(bytes.clone()).unwrap();
    assert!(text.contains(r"0,Title=dogfight: minimax path\, S = [1200.0\, 0.001\, 0.1]\"));
    let rec = checked(&bytes);
    assert_eq!(rec.globals["Title"], title);
    assert_eq!(rec.objects[&1]["Name"], r"Run 1, a\b Pursuer");
    assert_eq!(rec.objects[&2]["Pilot"], "pseudo, bang");
    assert_eq!(rec.events[0].text, r"Run 1, a\b: capture at 10.0000 s");
    assert_eq!(rec.events[0].ids, vec![1, 2]);
    // The pursuer is red and the evader blue, as in the figures.
    assert_eq!(rec.objects[&1]["Color"], "Red");
    assert_eq!(rec.objects[&2]["Color"], "Blue");
}

fn level(x: f64, chi_deg: f64) -> AircraftFrame {
    AircraftFrame {
        flight: Flight {
            pos: [x, 0.0, 0.0],
            speed: 1000.0,
            gamma: 0.0,
            chi: chi_deg.to_radians(),
        },
        bank: Some(0.0),
    }
}

#[test]
fn yaw_is_in_0_to_360() {
    // Headings just either side of north (chi = 90 deg): yaw = 90 - chi is written in
    // [0, 360), 0 rather than 360 where it rounds up.
    let chis = [
        90.0,
        90.0001,
        90.004,
        90.006,
        89.9999,
        -270.0,
        450.0,
        90.0 - 1e-12,
    ];
    let frames: Vec<Frame> = chis
        .iter()
        .enumerate()
        .map(|(k, &c)| Frame {
            t: k as f64 * 0.1,
            aircraft: [level(100.0 * k as f64, c), level(9000.0, c + 180.0)],
        })
        .collect();
    let track = Track {
        label: "N".into(),
        pilots: ["a".into(), "b".into()],
        frames,
        capture_time: None,
    };
    let rec = checked(&write(
        std::slice::from_ref(&track),
        &AcmiOptions::default(),
    ));
    for (k, &c) in chis.iter().enumerate() {
        let yaw = rec.frames[k].1[0].t[5];
        assert!((0.0..360.0).contains(&yaw), "chi {c}: yaw {yaw}");
        let want = (90.0 - c).rem_euclid(360.0);
        let d = (yaw - want + 180.0).rem_euclid(360.0) - 180.0;
        assert!(d.abs() <= 0.005 + 1e-9, "chi {c}: yaw {yaw}, want {want}");
    }
}

#[test]
fn negative_or_underground_altitudes_are_refused() {
    let o = AcmiOptions {
        altitude_offset_ft: -100.0,
        ..AcmiOptions::default()
    };
    let e = o.validate().unwrap_err();
    assert!(matches!(
        e,
        AcmiError::InvalidField {
            field: "acmi.altitude_offset",
            ..
        }
    ));
    let msg = e.to_string();
    assert!(
        msg.contains("--acmi-altitude") && msg.contains("underground"),
        "{msg}"
    );
    assert!(!msg.contains('\n'));
    let sea = AcmiOptions {
        altitude_offset_ft: 0.0,
        ..AcmiOptions::default()
    };
    assert!(sea.validate().is_ok());
    // A path that dives below z = -offset is refused whole, naming the setting and the
    // least offset that would do.
    let mut low = level(0.0, 0.0);
    low.flight.pos[2] = -1000.0;
    let track = Track {
        label: "Low".into(),
        pilots: ["a".into(), "b".into()],
        frames: vec![Frame {
            t: 0.0,
            aircraft: [level(0.0, 0.0), low],
        }],
        capture_time: None,
    };
    let o = AcmiOptions {
        altitude_offset_ft: 500.0,
        ..AcmiOptions::default()
    };
    let mut buf = Vec::new();
    let e = write_acmi(&mut buf, std::slice::from_ref(&track), "x", 0.0, &o).unwrap_err();
    let msg = e.to_string();
    assert!(msg.starts_with("acmi.altitude_offset: "), "{msg}");
    assert!(
        msg.contains("evader") && msg.contains("below sea level"),
        "{msg}"
    );
    assert!(msg.contains("at least 1000 ft"), "{msg}");
    assert!(buf.is_empty(), "nothing written");
    let ok = AcmiOptions {
        altitude_offset_ft: 1000.0,
        ..AcmiOptions::default()
    };
    checked(&write(std::slice::from_ref(&track), &ok));
}

#[test]
fn backward_paths_are_recorded_at_10_hz() {
    // Run 3 with the vectogram model: its integrator takes a handful of steps over 10 s, so
    // one frame per step is a coarse recording; `backward_track` samples it every 0.1 s, and
    // its ends are the steps' ends.
    let params = GameParams::default();
    let r = params.capture_radius;
    let t = TerminalParams::new(THESIS_RUNS[2]).terminal_state(r);
    let model = Vectogram::from_terminal(&params, &t);
    let opts = BackwardOptions {
        record: Record::Steps,
        ..Default::default()
    };
    let bp = BackwardProblem::new(model.clone(), t, r, 10.0, opts).unwrap();
    let steps = Track::from_backward(&model, "V", &backward::solve(&bp));
    let dense = backward_track(&bp, "V").unwrap();
    assert!(steps.frames.len() < 20, "{} steps", steps.frames.len());
    assert_eq!(dense.frames.len(), 101);
    for w in dense.frames.windows(2) {
        assert!((w[1].t - w[0].t - SAMPLE_INTERVAL).abs() < 1e-9);
    }
    for (a, b) in [
        (&steps.frames[0], &dense.frames[0]),
        (steps.frames.last().unwrap(), dense.frames.last().unwrap()),
    ] {
        for who in 0..2 {
            let (p, q) = (a.aircraft[who].flight.pos, b.aircraft[who].flight.pos);
            assert!((0..3).all(|i| (p[i] - q[i]).abs() < 1e-6), "{p:?} vs {q:?}");
        }
    }
    let rec = checked(&write(
        std::slice::from_ref(&dense),
        &AcmiOptions::default(),
    ));
    assert_eq!(rec.frames.len(), 101);
    assert_eq!(rec.events.len(), 1);
}
