//! Tacview ACMI 2.2 export of backward paths and engagements.
//!
//! The recording is written with the `tacview` crate's writer (text ACMI, one line per
//! record). The game's flat-earth frame is mapped onto the WGS 84 ellipsoid around a
//! reference point: x points east, y north and z up (the right-handed frame the thesis's
//! heading chi, measured from x towards y, lives in), feet become metres, and a
//! configurable altitude offset lifts the engagement off the ground (the standard model
//! has no altitude dependence, so the thesis's z = 0 is arbitrary). Over the few nautical
//! miles of an engagement the local radii of curvature make the mapping accurate to well
//! under a millimetre.
//!
//! Orientation: Tacview's yaw is clockwise from true north, so yaw = 90 deg - chi; pitch is
//! the flight-path angle gamma; roll is minus the bank angle mu (a positive mu turns the
//! aircraft towards +chi, i.e. to the left, Eq. 3-19, while Tacview's roll is positive to
//! the right), with a negative C_L shown as flying inverted ([`AircraftFrame::bank`]). Models without a bank angle (the vectogram) are shown wings level.
//!
//! Two limitations of the `tacview` crate (0.2) are worked around here: it prints object
//! ids in decimal but the format (and its own parser) reads them as hexadecimal, so ids stay
//! below 10; and it prints a multi-tag `Type` in hash-set order, so `Type` is written as one
//! fixed string to keep the output deterministic. Frame times are rounded by the writer to
//! 0.01 s; frames closer together than that are thinned so times strictly increase (each
//! kept frame carries the exact state of its sample).

use std::io::{self, Write};

use dogfight_core::model::{Control, Flight, Model};
use dogfight_core::solve::backward::BackwardSolution;
use dogfight_core::solve::engage::EngageSolution;
use dogfight_core::Player;
use tacview::record::{Color, Coords, Event, EventKind, GlobalProperty, Property, Update};
use tacview::Writer;
use thiserror::Error;

/// Feet to metres (exact, international foot).
pub const METRES_PER_FOOT: f64 = 0.3048;

/// WGS 84 semi-major axis, m.
const WGS84_A: f64 = 6_378_137.0;
/// WGS 84 first eccentricity squared.
const WGS84_E2: f64 = 6.694_379_990_141_33e-3;

/// Where the flat-earth origin sits on the globe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AcmiOptions {
    /// Latitude of x = y = 0, degrees north.
    pub latitude_deg: f64,
    /// Longitude of x = y = 0, degrees east.
    pub longitude_deg: f64,
    /// Altitude of z = 0 above mean sea level, ft.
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

impl AcmiOptions {
    /// Checks the reference point: finite, |latitude| <= 85 deg (the flat-earth mapping
    /// degenerates at the poles), |longitude| <= 180 deg.
    pub fn validate(&self) -> Result<(), AcmiError> {
        let check = |field, v: f64, max: f64| {
            if !v.is_finite() {
                Err(AcmiError::InvalidField {
                    field,
                    reason: format!("{v} is not a finite number"),
                })
            } else if v.abs() > max {
                Err(AcmiError::InvalidField {
                    field,
                    reason: format!("{v} is outside [-{max}, {max}]"),
                })
            } else {
                Ok(())
            }
        };
        check("acmi.latitude", self.latitude_deg, 85.0)?;
        check("acmi.longitude", self.longitude_deg, 180.0)?;
        check("acmi.altitude_offset", self.altitude_offset_ft, 1.0e6)
    }

    /// Metres of northing and easting per degree of latitude and longitude at the reference
    /// point (the meridional and prime-vertical radii of curvature of WGS 84).
    fn metres_per_degree(&self) -> (f64, f64) {
        let phi = self.latitude_deg.to_radians();
        let w = 1.0 - WGS84_E2 * phi.sin().powi(2);
        let meridional = WGS84_A * (1.0 - WGS84_E2) / (w * w.sqrt());
        let prime_vertical = WGS84_A / w.sqrt();
        (
            meridional.to_radians(),
            (prime_vertical * phi.cos()).to_radians(),
        )
    }

    /// (longitude, latitude) offsets from the reference, degrees, and altitude, m, of a
    /// flat-earth position in ft.
    pub fn geodetic(&self, pos: &[f64; 3]) -> (f64, f64, f64) {
        let (m_per_deg_lat, m_per_deg_lon) = self.metres_per_degree();
        (
            pos[0] * METRES_PER_FOOT / m_per_deg_lon,
            pos[1] * METRES_PER_FOOT / m_per_deg_lat,
            (pos[2] + self.altitude_offset_ft) * METRES_PER_FOOT,
        )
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
    /// its start; it ends at capture either way.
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

/// The `tacview` writer rounds frame times to this.
const FRAME_RESOLUTION: f64 = 0.01;

fn frame_key(t: f64) -> i64 {
    (t / FRAME_RESOLUTION).round() as i64
}

/// Object id of `who` in track `k` (1-based ids below 10; see the module docs).
fn object_id(track: usize, who: Player) -> u64 {
    (2 * track + who.index() + 1) as u64
}

/// The most tracks one recording holds.
pub const MAX_TRACKS: usize = 4;

/// Writes `tracks` as one ACMI 2.2 text recording. Several tracks share one clock (each
/// starts at 0); `spacing_ft` moves track k by k x spacing east so their paths do not
/// overlap in the viewer.
pub fn write_acmi<W: Write>(
    out: W,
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
    let mut w = Writer::new(out)?;
    w.write(GlobalProperty::DataSource(
        "dogfight (AFIT 1971 pursuit-evasion game)".into(),
    ))?;
    w.write(GlobalProperty::DataRecorder(format!(
        "dogfight {}",
        env!("CARGO_PKG_VERSION")
    )))?;
    // A fixed reference time keeps the output deterministic.
    w.write(GlobalProperty::ReferenceTime("1971-03-01T12:00:00Z".into()))?;
    w.write(GlobalProperty::Title(title.into()))?;
    w.write(GlobalProperty::ReferenceLongitude(opts.longitude_deg))?;
    w.write(GlobalProperty::ReferenceLatitude(opts.latitude_deg))?;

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
            w.write(tacview::record::Record::Frame(
                key as f64 * FRAME_RESOLUTION,
            ))?;
            current = Some(key);
        }
        let track = &tracks[k];
        let frame = &track.frames[i];
        for who in Player::BOTH {
            let a = &frame.aircraft[who.index()];
            let mut pos = a.flight.pos;
            pos[0] += k as f64 * spacing_ft;
            let (dlon, dlat, alt) = opts.geodetic(&pos);
            let coords = Coords {
                longitude: Some(dlon),
                latitude: Some(dlat),
                altitude: Some(alt),
                roll: Some(a.bank.map_or(0.0, |mu| -mu.to_degrees())),
                pitch: Some(a.flight.gamma.to_degrees()),
                yaw: Some((90.0 - a.flight.chi.to_degrees()).rem_euclid(360.0)),
                ..Coords::default()
            };
            let mut props = vec![
                Property::T(coords),
                Property::TAS(a.flight.speed * METRES_PER_FOOT),
            ];
            if !announced[k] {
                let role = match who {
                    Player::Pursuer => "Pursuer",
                    Player::Evader => "Evader",
                };
                props.extend([
                    Property::Unknown("Type".into(), "Air+FixedWing".into()),
                    Property::Name(format!("{} {role}", track.label)),
                    Property::Pilot(track.pilots[who.index()].clone()),
                    Property::Group(track.label.clone()),
                    Property::Coalition(format!("{role}s")),
                    Property::Color(match who {
                        Player::Pursuer => Color::Red,
                        Player::Evader => Color::Blue,
                    }),
                ]);
            }
            w.write(Update {
                id: object_id(k, who),
                props,
            })?;
        }
        announced[k] = true;
        if i == track.frames.len() - 1 {
            if let Some(tc) = track.capture_time {
                w.write(Event {
                    kind: EventKind::Bookmark,
                    params: vec![
                        format!("{:x}", object_id(k, Player::Pursuer)),
                        format!("{:x}", object_id(k, Player::Evader)),
                    ],
                    text: Some(format!("{}: capture at {tc:.4} s", track.label)),
                })?;
            }
        }
    }
    Ok(())
}
