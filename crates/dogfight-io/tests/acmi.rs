//! Tacview export: the recording parsed back (with the `tacview` crate's parser) and checked
//! against the trajectory it came from; the geodetic mapping against independent series;
//! orientation conventions against the direction of motion; determinism and bad settings.

use std::collections::BTreeMap;

use dogfight_core::game::THESIS_RUNS;
use dogfight_core::model::{Standard, Vectogram};
use dogfight_core::solve::backward::{self, BackwardOptions, BackwardProblem, Record};
use dogfight_core::solve::engage::{self, EngageOptions, EngageProblem};
use dogfight_core::strategy::pseudo::{Pseudo, Variant};
use dogfight_core::strategy::vectogram::VectogramLaw;
use dogfight_core::{GameParams, TerminalParams};
use dogfight_io::acmi::{
    write_acmi, AcmiError, AcmiOptions, Frame, Track, MAX_TRACKS, METRES_PER_FOOT,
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

/// Inverse of the mapping, by independent series for the length of a degree on WGS 84
/// (meridian: 111132.954 - 559.822 cos 2phi + 1.175 cos 4phi m; parallel: 111412.84 cos phi
/// - 93.5 cos 3phi + 0.118 cos 5phi m), accurate to about a centimetre per degree.
fn flat_ft(o: &AcmiOptions, s: &Seen) -> [f64; 3] {
    let phi = o.latitude_deg.to_radians();
    let m_lat = 111_132.954 - 559.822 * (2.0 * phi).cos() + 1.175 * (4.0 * phi).cos();
    let m_lon = 111_412.84 * phi.cos() - 93.5 * (3.0 * phi).cos() + 0.118 * (5.0 * phi).cos();
    [
        (s.lon - o.longitude_deg) * m_lon / METRES_PER_FOOT,
        (s.lat - o.latitude_deg) * m_lat / METRES_PER_FOOT,
        s.alt / METRES_PER_FOOT - o.altitude_offset_ft,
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

fn write(tracks: &[Track], o: &AcmiOptions) -> Vec<u8> {
    let mut buf = Vec::new();
    write_acmi(&mut buf, tracks, "test", 50_000.0, o).expect("write");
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
