//! Tacview ACMI 2.2 recordings (text) of backward paths and engagements.
//!
//! **Format.** The file is the header `FileType=text/acmi/tacview`, `FileVersion=2.2`, the
//! global properties (object 0: `DataSource`, `DataRecorder`, a fixed `ReferenceTime` so that
//! the output is deterministic, `Title`, `ReferenceLongitude`, `ReferenceLatitude`), then
//! frames `#t` in strictly increasing time, each with one line per aircraft
//! `id,T=lon|lat|alt|roll|pitch|yaw,TAS=...` (ids in hexadecimal; `Type`, `Name`, `Pilot`,
//! `Group`, `Coalition` and `Color` on an object's first line only) and a `Bookmark` event at
//! each capture. Text values are escaped as the format requires ([`escape_text`]): a comma as
//! `\,` (a bare comma would end the property), a backslash as `\\`, a line break as `\` and
//! the break. The lines are written here rather than with the `tacview` crate, whose writer
//! prints text as is, object ids in decimal and rounds yaw up to 360.
//!
//! **Globe.** The game's flat-earth frame is a local east-north-up (ENU) frame: x east, y north
//! and z up (the right-handed frame the thesis's heading chi, measured from x towards y, lives
//! in), feet become metres, and its origin sits at the reference latitude and longitude,
//! [`AcmiOptions::altitude_offset_ft`] above the WGS 84 ellipsoid (the standard model has no
//! altitude dependence, so the thesis's z = 0 is arbitrary). Each position goes ENU -> ECEF
//! -> WGS 84 latitude, longitude and height with the `map_3d` crate (closed-form inverse,
//! You 2000; chosen over `nav-types`, which would bring in `nalgebra`, and `geo`, which has no
//! ECEF): exact to rounding, so distances in the recording are the game's. Written to 1e-8 deg
//! (about 1 mm) and 1 mm of height, the positions recovered from the file lie within 2 mm of
//! the game's and the range at capture within 5 mm of R, within 20 km of the origin
//! (tested). The height is written as Tacview's altitude above sea level (the
//! geoid's undulation is not modelled). A recording whose aircraft would be below sea level is
//! refused, naming `acmi.altitude_offset`.
//!
//! **Orientation.** Tacview's yaw is clockwise from true north, so yaw = 90 deg - chi, in
//! [0, 360); pitch is the flight-path angle gamma; roll is minus the bank angle mu (a positive
//! mu turns the aircraft towards +chi, i.e. to the left, Eq. 3-19, while Tacview's roll is
//! positive to the right), with a negative C_L shown as flying inverted
//! ([`AircraftFrame::bank`]). Models without a bank angle (the vectogram) are shown wings
//! level. The angles are taken in the origin's east-north-up frame; at a point d km from the
//! origin the local north and vertical differ from it by under 0.01 deg per km (0.14 deg
//! where a second engagement sits, 15 km east).
//!
//! **Sampling.** Frame times are rounded to 0.01 s; frames closer together than that are
//! thinned so that times strictly increase (each kept frame carries the exact state of its
//! sample). A backward path is best recorded densely, every [`SAMPLE_INTERVAL`] s, with
//! [`backward_track`], rather than one frame per integrator step.

use std::io::{self, Write};

use dogfight_core::model::{Control, Flight, Model};
use dogfight_core::solve::backward::{
    self, BackwardOptions, BackwardProblem, BackwardSolution, Record,
};
use dogfight_core::solve::engage::EngageSolution;
use dogfight_core::Player;
use thiserror::Error;

/// Feet to metres (exact, international foot).
pub const METRES_PER_FOOT: f64 = 0.3048;

/// Seconds between the frames of a backward path's recording (10 Hz).
pub const SAMPLE_INTERVAL: f64 = 0.1;

/// Where the flat-earth origin sits on the globe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AcmiOptions {
    /// Latitude of x = y = 0, degrees north.
    pub latitude_deg: f64,
    /// Longitude of x = y = 0, degrees east.
    pub longitude_deg: f64,
    /// Height of z = 0 above the ellipsoid (taken as sea level), ft; 0 or more.
    pub altitude_offset_ft: f64,
}

impl Default for AcmiOptions {
    /// Wright-Patterson AFB, Ohio (home of AFIT, where the thesis was written), with z = 0 at
    /// 20,000 ft so that every thesis run stays well above the ground.
    fn default() -> Self {
        AcmiOptions {
            latitude_deg: 39.826,
            longitude_deg: -84.048,
            altitude_offset_ft: 20_000.0,
        }
    }
}

/// Bad ACMI settings.
#[derive(Debug, Error, PartialEq)]
pub enum AcmiError {
    /// A setting out of range or not finite.
    #[error("{field}: {reason}")]
    InvalidField {
        /// The setting.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// Nothing to write.
    #[error("the recording has no frames")]
    Empty,
}

/// A point on the WGS 84 ellipsoid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geodetic {
    /// Latitude, degrees north.
    pub latitude_deg: f64,
    /// Longitude, degrees east, in [-180, 180].
    pub longitude_deg: f64,
    /// Height above the ellipsoid, m.
    pub height_m: f64,
}

impl AcmiOptions {
    /// Checks the reference point: finite, |latitude| <= 85 deg (the local frame is tied to
    /// the meridian, which degenerates at the poles), |longitude| <= 180 deg, and an
    /// altitude offset from 0 to 1e6 ft: a negative one would put the game's z = 0 (the
    /// pursuer's altitude at capture) below sea level, underground.
    pub fn validate(&self) -> Result<(), AcmiError> {
        let check = |field, v: f64, min: f64, max: f64| {
            if !v.is_finite() {
                Err(AcmiError::InvalidField {
                    field,
                    reason: format!("{v} is not a finite number"),
                })
            } else if v < min || v > max {
                Err(AcmiError::InvalidField {
                    field,
                    reason: format!("{v} is outside [{min}, {max}]"),
                })
            } else {
                Ok(())
            }
        };
        check("acmi.latitude", self.latitude_deg, -85.0, 85.0)?;
        check("acmi.longitude", self.longitude_deg, -180.0, 180.0)?;
        check(
            "acmi.altitude_offset",
            self.altitude_offset_ft,
            -1.0e6,
            1.0e6,
        )?;
        if self.altitude_offset_ft < 0.0 {
            return Err(AcmiError::InvalidField {
                field: "acmi.altitude_offset",
                reason: format!(
                    "{} ft (--acmi-altitude) puts z = 0 below sea level, underground; give 0 \
                     or more",
                    self.altitude_offset_ft
                ),
            });
        }
        Ok(())
    }

    /// The WGS 84 latitude, longitude and height of a flat-earth position in ft (x east, y
    /// north, z up from the origin [`Self::altitude_offset_ft`] above the ellipsoid).
    pub fn to_geodetic(&self, pos: &[f64; 3]) -> Geodetic {
        let [e, n, u] = pos.map(|c| c * METRES_PER_FOOT);
        let (lat, lon, h) = map_3d::enu2geodetic(
            e,
            n,
            u,
            self.latitude_deg.to_radians(),
            self.longitude_deg.to_radians(),
            self.altitude_offset_ft * METRES_PER_FOOT,
            map_3d::Ellipsoid::WGS84,
        );
        Geodetic {
            latitude_deg: lat.to_degrees(),
            longitude_deg: lon.to_degrees(),
            height_m: h,
        }
    }

    /// (longitude, latitude) offsets from the reference point, degrees, and height, m, of a
    /// flat-earth position in ft: what a recording's `T=` holds.
    pub fn geodetic(&self, pos: &[f64; 3]) -> (f64, f64, f64) {
        let g = self.to_geodetic(pos);
        let dlon = (g.longitude_deg - self.longitude_deg + 180.0).rem_euclid(360.0) - 180.0;
        (dlon, g.latitude_deg - self.latitude_deg, g.height_m)
    }
}

/// One aircraft at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AircraftFrame {
    /// Position, speed and angles.
    pub flight: Flight,
    /// Where the lift points about the velocity, rad, where the model has a bank angle: 0
    /// lift up, positive towards +chi. This is the thesis's mu when C_L >= 0; a negative
    /// C_L (our optimal controls keep |mu| <= 90 deg and let C_L change sign) is shown as
    /// the equivalent inverted attitude, mu + 180 deg, so the aircraft's lift axis in the
    /// viewer is the real lift direction.
    pub bank: Option<f64>,
}

/// Both aircraft at one instant, `t` seconds from the start of the recording.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Seconds since the start.
    pub t: f64,
    /// Pursuer, evader.
    pub aircraft: [AircraftFrame; 2],
}

/// One engagement to record: a pair of aircraft flying `frames`.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Shown in the object names, e.g. "Run 1 pseudo".
    pub label: String,
    /// The pursuer's and the evader's strategy (or "minimax" for a backward path).
    pub pilots: [String; 2],
    /// In time order.
    pub frames: Vec<Frame>,
    /// When the range reached R, s since the start.
    pub capture_time: Option<f64>,
}

/// Both aircraft at `t` from their model states and (where known) their controls.
fn frame<const N: usize, M: Model<N>>(
    model: &M,
    t: f64,
    states: [&[f64; N]; 2],
    controls: Option<&[Control; 2]>,
) -> Frame {
    Frame {
        t,
        aircraft: Player::BOTH.map(|who| AircraftFrame {
            flight: model.flight(who, states[who.index()]),
            bank: match controls.map(|c| c[who.index()]) {
                Some(Control::Lift { cl, mu }) if cl < 0.0 => Some((-mu.sin()).atan2(-mu.cos())),
                Some(Control::Lift { mu, .. }) => Some(mu),
                _ => None,
            },
        }),
    }
}

impl Track {
    /// A backward path played forwards: time 0 is the start (t - t_f = -duration) and the
    /// capture comes at `duration`, when the path ended on the capture sphere. A path that
    /// stopped for another reason than completing the requested duration still begins at
    /// its start; it ends at capture either way. One frame per recorded sample: see
    /// [`backward_track`] for a dense recording.
    pub fn from_backward<const N: usize, M: Model<N>>(
        model: &M,
        label: &str,
        sol: &BackwardSolution<N>,
    ) -> Track {
        let mut frames: Vec<Frame> = sol
            .samples
            .iter()
            .rev()
            .map(|s| {
                frame(
                    model,
                    s.t + sol.duration,
                    [s.state(Player::Pursuer), s.state(Player::Evader)],
                    Some(&s.controls),
                )
            })
            .collect();
        // A recording at least holds the two ends.
        if frames.is_empty() {
            for s in [&sol.start, &sol.terminal] {
                frames.push(frame(
                    model,
                    s.t + sol.duration,
                    [s.state(Player::Pursuer), s.state(Player::Evader)],
                    Some(&s.controls),
                ));
            }
        }
        Track {
            label: label.to_string(),
            pilots: ["minimax".to_string(), "minimax".to_string()],
            frames,
            capture_time: Some(sol.duration),
        }
    }

    /// A forward engagement: one frame per control update and one at its end.
    pub fn from_engage<const N: usize, M: Model<N>>(
        model: &M,
        label: &str,
        pilots: [&str; 2],
        sol: &EngageSolution<N>,
    ) -> Track {
        let mut frames: Vec<Frame> = sol
            .updates
            .iter()
            .map(|u| frame(model, u.t, [&u.state[0], &u.state[1]], Some(&u.controls)))
            .collect();
        if frames.last().map_or(true, |f| f.t < sol.end_time) {
            let last = sol.updates.last().map(|u| &u.controls);
            let [p, e] = &sol.final_state;
            frames.push(frame(model, sol.end_time, [p, e], last));
        }
        Track {
            label: label.to_string(),
            pilots: pilots.map(str::to_string),
            frames,
            capture_time: sol.capture_time,
        }
    }
}

/// The recording of a backward problem's path, densely sampled: the problem solved once more
/// with its samples every [`SAMPLE_INTERVAL`] s of dense output (or its own interval, where
/// it records more densely), whatever it records for its CSV. The integrator takes the same
/// steps either way; only the recorded points differ.
pub fn backward_track<const N: usize, M: Model<N> + Clone>(
    problem: &BackwardProblem<M, N>,
    label: &str,
) -> Result<Track, dogfight_core::Error> {
    let dt = match problem.options().record {
        Record::Every(dt) if dt < SAMPLE_INTERVAL => dt,
        _ => SAMPLE_INTERVAL,
    };
    let dense = BackwardProblem::new(
        problem.model().clone(),
        *problem.terminal(),
        problem.capture_radius(),
        problem.duration(),
        BackwardOptions {
            record: Record::Every(dt),
            ..*problem.options()
        },
    )?;
    let sol = backward::solve(&dense);
    Ok(Track::from_backward(dense.model(), label, &sol))
}

/// The resolution of frame times, s.
const FRAME_RESOLUTION: f64 = 0.01;

fn frame_key(t: f64) -> i64 {
    (t / FRAME_RESOLUTION).round() as i64
}

/// Object id of `who` in track `k` (1-based).
fn object_id(track: usize, who: Player) -> u64 {
    (2 * track + who.index() + 1) as u64
}

/// The most tracks one recording holds.
pub const MAX_TRACKS: usize = 4;

/// A text value escaped for ACMI 2.2: `\` as `\\`, `,` as `\,`, a line break (LF or CR LF)
/// as `\` and LF; other control characters become spaces.
pub fn escape_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.replace("\r\n", "\n").chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            ',' => out.push_str("\\,"),
            '\n' => out.push_str("\\\n"),
            c if c.is_control() => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// `x` with at most `decimals` decimals, trailing zeros dropped, never "-0".
fn num(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// An angle, degrees, rounded to hundredths and then wrapped into [lo, lo + 360).
fn angle(deg: f64, lo: i64) -> String {
    let h = (deg * 100.0).round() as i64;
    let h = (h - 100 * lo).rem_euclid(36_000) + 100 * lo;
    num(h as f64 / 100.0, 2)
}

/// Writes `tracks` as one ACMI 2.2 text recording. Several tracks share one clock (each
/// starts at 0); `spacing_ft` moves track k by k x spacing east so their paths do not
/// overlap in the viewer. Refuses bad options, no frames, more than [`MAX_TRACKS`] tracks
/// and an aircraft below sea level, before writing anything.
pub fn write_acmi<W: Write>(
    mut out: W,
    tracks: &[Track],
    title: &str,
    spacing_ft: f64,
    opts: &AcmiOptions,
) -> Result<(), io::Error> {
    let invalid = |e: AcmiError| io::Error::new(io::ErrorKind::InvalidInput, e.to_string());
    opts.validate().map_err(invalid)?;
    if tracks.is_empty() || tracks.iter().all(|t| t.frames.is_empty()) {
        return Err(invalid(AcmiError::Empty));
    }
    if tracks.len() > MAX_TRACKS {
        return Err(invalid(AcmiError::InvalidField {
            field: "tracks",
            reason: format!("{} tracks, at most {MAX_TRACKS}", tracks.len()),
        }));
    }
    let place = |k: usize, a: &AircraftFrame| {
        let mut pos = a.flight.pos;
        pos[0] += k as f64 * spacing_ft;
        opts.geodetic(&pos)
    };
    // Every aircraft above sea level, or nothing is written.
    for (k, track) in tracks.iter().enumerate() {
        for f in &track.frames {
            for who in Player::BOTH {
                let a = &f.aircraft[who.index()];
                let h = place(k, a).2;
                if h < 0.0 {
                    let need = opts.altitude_offset_ft - h / METRES_PER_FOOT;
                    return Err(invalid(AcmiError::InvalidField {
                        field: "acmi.altitude_offset",
                        reason: format!(
                            "{} ft (--acmi-altitude) puts the {} of {} {:.0} ft below sea \
                             level at {:.2} s; give at least {:.0} ft",
                            opts.altitude_offset_ft,
                            who.name(),
                            track.label,
                            -h / METRES_PER_FOOT,
                            f.t,
                            need.ceil()
                        ),
                    }));
                }
            }
        }
    }

    writeln!(out, "FileType=text/acmi/tacview")?;
    writeln!(out, "FileVersion=2.2")?;
    let global = |out: &mut W, name: &str, value: &str| writeln!(out, "0,{name}={value}");
    global(
        &mut out,
        "DataSource",
        &escape_text("dogfight (AFIT 1971 pursuit-evasion game)"),
    )?;
    let recorder = format!("dogfight {}", env!("CARGO_PKG_VERSION"));
    global(&mut out, "DataRecorder", &escape_text(&recorder))?;
    global(&mut out, "ReferenceTime", "1971-03-01T12:00:00Z")?;
    global(&mut out, "Title", &escape_text(title))?;
    global(&mut out, "ReferenceLongitude", &num(opts.longitude_deg, 8))?;
    global(&mut out, "ReferenceLatitude", &num(opts.latitude_deg, 8))?;

    // Merge all tracks' frames onto one clock of 0.01 s keys, in order.
    let mut events: Vec<(i64, usize, usize)> = Vec::new(); // (key, track, frame index)
    for (k, track) in tracks.iter().enumerate() {
        let mut last_key: Option<i64> = None;
        for (i, f) in track.frames.iter().enumerate() {
            let key = frame_key(f.t);
            match last_key {
                // Thin: of several frames within one key keep the last one (so the final
                // state at capture survives).
                Some(prev) if prev >= key => {
                    if let Some(e) = events.iter_mut().rev().find(|e| e.1 == k) {
                        e.2 = i;
                    }
                }
                _ => {
                    events.push((key, k, i));
                    last_key = Some(key);
                }
            }
        }
    }
    events.sort_by_key(|e| (e.0, e.1)); // stable: tracks in order within one frame

    let mut announced = vec![false; tracks.len()];
    let mut current: Option<i64> = None;
    for (key, k, i) in events {
        if current != Some(key) {
            writeln!(out, "#{}", num(key as f64 * FRAME_RESOLUTION, 2))?;
            current = Some(key);
        }
        let track = &tracks[k];
        let frame = &track.frames[i];
        for who in Player::BOTH {
            let a = &frame.aircraft[who.index()];
            let (dlon, dlat, alt) = place(k, a);
            write!(
                out,
                "{:x},T={}|{}|{}|{}|{}|{},TAS={}",
                object_id(k, who),
                num(dlon, 8),
                num(dlat, 8),
                num(alt, 3),
                angle(a.bank.map_or(0.0, |mu| -mu.to_degrees()), -180),
                num(a.flight.gamma.to_degrees(), 2),
                angle(90.0 - a.flight.chi.to_degrees(), 0),
                a.flight.speed * METRES_PER_FOOT
            )?;
            if !announced[k] {
                let role = match who {
                    Player::Pursuer => "Pursuer",
                    Player::Evader => "Evader",
                };
                write!(
                    out,
                    ",Type=Air+FixedWing,Name={},Pilot={},Group={},Coalition={role}s,Color={}",
                    escape_text(&format!("{} {role}", track.label)),
                    escape_text(&track.pilots[who.index()]),
                    escape_text(&track.label),
                    crate::style::acmi_colour(who)
                )?;
            }
            writeln!(out)?;
        }
        announced[k] = true;
        if i == track.frames.len() - 1 {
            if let Some(tc) = track.capture_time {
                let text = format!("{}: capture at {tc:.4} s", track.label);
                writeln!(
                    out,
                    "0,Event=Bookmark|{:x}|{:x}|{}",
                    object_id(k, Player::Pursuer),
                    object_id(k, Player::Evader),
                    escape_text(&text)
                )?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_values_are_escaped() {
        assert_eq!(escape_text(r"a,b\c"), r"a\,b\\c");
        assert_eq!(escape_text("one\r\ntwo\nthree\t"), "one\\\ntwo\\\nthree ");
    }

    #[test]
    fn angles_wrap_after_rounding() {
        assert_eq!(angle(359.996, 0), "0");
        assert_eq!(angle(360.0, 0), "0");
        assert_eq!(angle(-0.001, 0), "0");
        assert_eq!(angle(-0.01, 0), "359.99");
        assert_eq!(angle(180.0, -180), "-180");
        assert_eq!(angle(-180.004, -180), "-180");
        assert_eq!(angle(90.125, 0), "90.13");
        assert_eq!(num(-0.0000000001, 8), "0");
        assert_eq!(num(2.5, 3), "2.5");
        assert_eq!(num(10.0, 2), "10");
    }
}
