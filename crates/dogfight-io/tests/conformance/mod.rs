//! A conformance checker for Tacview ACMI 2.2 text recordings, written from the format's
//! published description (Tacview's "Technical Reference - ACMI flight recordings 2.2"),
//! independently of `dogfight_io::acmi` and of the `tacview` crate:
//!
//! - the header: `FileType=text/acmi/tacview` (an optional UTF-8 BOM before it), then
//!   `FileVersion=2.2`;
//! - then, one record a line (LF, or CR LF): `#t` a time frame in seconds from the
//!   `ReferenceTime` (here required to increase strictly), `-id` an object removed, `//` a
//!   comment, or `id,Name=Value,...` with the id in hexadecimal without prefix or leading
//!   zeros (0 is the global object);
//! - properties are separated by commas; inside a value a comma is written `\,`, a backslash
//!   `\\`, and an end of line `\` followed by the line break; any other backslash is an
//!   error here;
//! - property names are the spec's (global: `DataSource` ... `ReferenceLatitude`, `Event`;
//!   objects: `T`, `Name`, `Type`, ..., `TAS`, ...); `T` is `lon|lat|alt` with 3, 5, 6 or 9
//!   components (an empty one keeps the last value), longitude and latitude offsets from
//!   `ReferenceLongitude`/`ReferenceLatitude`, altitude in metres, roll in [-180, 180], pitch
//!   in [-90, 90], yaw in [0, 360); `Type` is tags from the spec's list joined by `+`; `Color`
//!   one of the spec's seven; `ReferenceTime` an ISO 8601 UTC time; an `Event` is
//!   `Kind|id|...|text` with the spec's kinds and ids of objects already seen;
//! - object records come inside a frame.
//!
//! `check` returns what the recording says (unescaped texts, absolute coordinates per frame)
//! or the first violation, as "line N: reason".

#![allow(dead_code)]

use std::collections::BTreeMap;

const GLOBAL: &[&str] = &[
    "DataSource",
    "DataRecorder",
    "ReferenceTime",
    "RecordingTime",
    "Author",
    "Title",
    "Category",
    "Briefing",
    "Debriefing",
    "Comments",
    "ReferenceLongitude",
    "ReferenceLatitude",
    "Event",
];

const OBJECT_TEXT: &[&str] = &[
    "Name",
    "Type",
    "Parent",
    "Next",
    "ShortName",
    "LongName",
    "FullName",
    "CallSign",
    "Registration",
    "Squawk",
    "ICAO24",
    "Pilot",
    "Group",
    "Country",
    "Coalition",
    "Color",
    "Shape",
    "Debug",
    "Label",
    "FocusedTarget",
    "LockedTarget",
];

const OBJECT_NUMERIC: &[&str] = &[
    "Importance",
    "Slot",
    "Disabled",
    "Visible",
    "Health",
    "Length",
    "Width",
    "Height",
    "Radius",
    "IAS",
    "CAS",
    "TAS",
    "Mach",
    "AOA",
    "AOS",
    "AGL",
    "HDG",
    "HDM",
    "Throttle",
    "Throttle2",
    "EngineRPM",
    "EngineRPM2",
    "Afterburner",
    "AirBrakes",
    "Flaps",
    "LandingGear",
    "LandingGearHandle",
    "Tailhook",
    "Parachute",
    "DragChute",
];

const TAGS: &[&str] = &[
    "Air",
    "Ground",
    "Sea",
    "Weapon",
    "Sensor",
    "Navaid",
    "Misc",
    "Static",
    "Heavy",
    "Medium",
    "Light",
    "Minor",
    "FixedWing",
    "Rotorcraft",
    "Armor",
    "AntiAircraft",
    "Vehicle",
    "Watercraft",
    "Human",
    "Biologic",
    "Missile",
    "Rocket",
    "Bomb",
    "Torpedo",
    "Projectile",
    "Beam",
    "Decoy",
    "Building",
    "Bullseye",
    "Waypoint",
    "Tank",
    "Warship",
    "AircraftCarrier",
    "Submarine",
    "Infantry",
    "Parachutist",
    "Shell",
    "Bullet",
    "Grenade",
    "Flare",
    "Chaff",
    "SmokeGrenade",
    "Aerodrome",
    "Container",
    "Shrapnel",
    "Explosion",
];

const COLORS: &[&str] = &["Red", "Orange", "Yellow", "Green", "Cyan", "Blue", "Violet"];

const EVENTS: &[&str] = &[
    "Message",
    "Bookmark",
    "Debug",
    "LeftArea",
    "Destroyed",
    "TakenOff",
    "Landed",
    "Timeout",
];

/// One object's update in one frame: absolute longitude, latitude (deg), altitude (m), roll,
/// pitch, yaw (deg) after it, and the other properties it set (unescaped).
#[derive(Debug, Clone, PartialEq)]
pub struct Seen {
    pub id: u64,
    pub t: [f64; 6],
    pub props: Vec<(String, String)>,
}

/// An event: its frame time, kind, object ids and text.
#[derive(Debug, Clone, PartialEq)]
pub struct EventSeen {
    pub time: f64,
    pub kind: String,
    pub ids: Vec<u64>,
    pub text: String,
}

/// What a conforming recording says.
#[derive(Debug, Clone, Default)]
pub struct Recording {
    /// Global properties, unescaped (the last value of each).
    pub globals: BTreeMap<String, String>,
    /// Each object's properties other than `T`, unescaped, as last set.
    pub objects: BTreeMap<u64, BTreeMap<String, String>>,
    /// Frames in order: time and the updates in it.
    pub frames: Vec<(f64, Vec<Seen>)>,
    /// Events in order.
    pub events: Vec<EventSeen>,
}

impl Recording {
    /// The last state of object `id` at or before frame `k`.
    pub fn state_at(&self, k: usize, id: u64) -> Option<[f64; 6]> {
        self.frames[..=k]
            .iter()
            .rev()
            .find_map(|(_, u)| u.iter().find(|s| s.id == id).map(|s| s.t))
    }
}

/// The logical records of `text` after the header, with their first physical line numbers:
/// an escaped line break continues a record.
fn records(text: &str) -> Result<Vec<(usize, String)>, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut line = 1;
    let mut start = 1;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' => match chars.next() {
                Some('\n') => {
                    cur.push_str("\\\n");
                    line += 1;
                }
                Some('\r') if chars.peek() == Some(&'\n') => {
                    chars.next();
                    cur.push_str("\\\n");
                    line += 1;
                }
                Some(d) => {
                    cur.push('\\');
                    cur.push(d);
                }
                None => return Err(format!("line {line}: a backslash ends the file")),
            },
            '\r' if chars.peek() == Some(&'\n') => {}
            '\n' => {
                out.push((start, std::mem::take(&mut cur)));
                line += 1;
                start = line;
            }
            c => cur.push(c),
        }
    }
    if !cur.is_empty() {
        out.push((start, cur));
    }
    Ok(out)
}

/// Splits an object record's properties at unescaped commas and unescapes each.
fn split_props(s: &str, line: usize) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        match c {
            '\\' => match chars.next() {
                Some(',') => cur.push(','),
                Some('\\') => cur.push('\\'),
                Some('\n') => cur.push('\n'),
                other => {
                    return Err(format!(
                        "line {line}: '\\{}' is no ACMI escape (\\, \\\\ or \\ + end of line)",
                        other.map_or(String::new(), String::from)
                    ))
                }
            },
            ',' => out.push(std::mem::take(&mut cur)),
            c if c.is_control() => {
                return Err(format!("line {line}: control character {c:?} in a record"))
            }
            c => cur.push(c),
        }
    }
    out.push(cur);
    Ok(out)
}

fn hex_id(s: &str, line: usize) -> Result<u64, String> {
    let ok = !s.is_empty()
        && s.bytes().all(|b| b.is_ascii_hexdigit())
        && (s == "0" || !s.starts_with('0'));
    if !ok {
        return Err(format!(
            "line {line}: object id '{s}' is not hexadecimal without prefix or leading zeros"
        ));
    }
    u64::from_str_radix(s, 16).map_err(|e| format!("line {line}: id '{s}': {e}"))
}

fn number(s: &str, what: &str, line: usize) -> Result<f64, String> {
    let v: f64 = s
        .parse()
        .map_err(|_| format!("line {line}: {what} '{s}' is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("line {line}: {what} '{s}' is not finite"))
    }
}

fn iso_utc(s: &str) -> bool {
    let b = s.as_bytes();
    let digits =
        |r: std::ops::Range<usize>| r.clone().all(|i| b.get(i).is_some_and(u8::is_ascii_digit));
    b.len() >= 20
        && digits(0..4)
        && b[4] == b'-'
        && digits(5..7)
        && b[7] == b'-'
        && digits(8..10)
        && b[10] == b'T'
        && digits(11..13)
        && b[13] == b':'
        && digits(14..16)
        && b[16] == b':'
        && digits(17..19)
        && b.last() == Some(&b'Z')
        && (b.len() == 20 || (b[19] == b'.' && digits(20..b.len() - 1) && b.len() > 21))
}

/// Checks `text` against ACMI 2.2 and returns what it says.
pub fn check(text: &str) -> Result<Recording, String> {
    let recs = records(text)?;
    let mut it = recs.into_iter();
    match it.next() {
        Some((_, l)) if l == "FileType=text/acmi/tacview" => {}
        other => {
            return Err(format!(
                "line 1: {other:?} is not FileType=text/acmi/tacview"
            ))
        }
    }
    match it.next() {
        Some((_, l)) if l == "FileVersion=2.2" => {}
        other => return Err(format!("line 2: {other:?} is not FileVersion=2.2")),
    }
    let mut rec = Recording::default();
    let mut time: Option<f64> = None;
    let mut last_t: BTreeMap<u64, [Option<f64>; 9]> = BTreeMap::new();
    for (line, r) in it {
        if r.is_empty() || r.starts_with("//") {
            continue;
        }
        if let Some(t) = r.strip_prefix('#') {
            let t = number(t, "frame time", line)?;
            if let Some(prev) = time {
                if t <= prev {
                    return Err(format!("line {line}: frame #{t} after #{prev}"));
                }
            }
            time = Some(t);
            rec.frames.push((t, Vec::new()));
            continue;
        }
        if let Some(id) = r.strip_prefix('-') {
            let id = hex_id(id, line)?;
            if rec.objects.remove(&id).is_none() {
                return Err(format!("line {line}: removes unknown object {id:x}"));
            }
            continue;
        }
        let (id, rest) = r
            .split_once(',')
            .ok_or_else(|| format!("line {line}: '{r}' has no property"))?;
        let id = hex_id(id, line)?;
        let props = split_props(rest, line)?;
        if id == 0 {
            for p in props {
                let (name, value) = p
                    .split_once('=')
                    .ok_or_else(|| format!("line {line}: global '{p}' is not Name=Value"))?;
                if !GLOBAL.contains(&name) {
                    return Err(format!(
                        "line {line}: '{name}' is no ACMI 2.2 global property"
                    ));
                }
                match name {
                    "ReferenceLongitude" | "ReferenceLatitude" => {
                        let v = number(value, name, line)?;
                        let lim = if name == "ReferenceLatitude" {
                            90.0
                        } else {
                            180.0
                        };
                        if v.abs() > lim {
                            return Err(format!("line {line}: {name}={v} is out of range"));
                        }
                    }
                    "ReferenceTime" | "RecordingTime" if !iso_utc(value) => {
                        return Err(format!("line {line}: {name}={value} is not ISO 8601 UTC"));
                    }
                    "Event" => {
                        let time =
                            time.ok_or_else(|| format!("line {line}: an event before any frame"))?;
                        let parts: Vec<&str> = value.split('|').collect();
                        if parts.len() < 2 || !EVENTS.contains(&parts[0]) {
                            return Err(format!(
                                "line {line}: event '{value}' is not Kind|...|text"
                            ));
                        }
                        let mut ids = Vec::new();
                        for p in &parts[1..parts.len() - 1] {
                            let id = hex_id(p, line)?;
                            if !rec.objects.contains_key(&id) {
                                return Err(format!("line {line}: event names unknown object {p}"));
                            }
                            ids.push(id);
                        }
                        rec.events.push(EventSeen {
                            time,
                            kind: parts[0].to_string(),
                            ids,
                            text: parts[parts.len() - 1].to_string(),
                        });
                        continue;
                    }
                    _ => {}
                }
                rec.globals.insert(name.to_string(), value.to_string());
            }
            continue;
        }
        let time = time.ok_or_else(|| format!("line {line}: object {id:x} before any frame"))?;
        let known = last_t.contains_key(&id);
        let mut seen = Seen {
            id,
            t: [f64::NAN; 6],
            props: Vec::new(),
        };
        let mut had_t = false;
        for p in props {
            let (name, value) = p
                .split_once('=')
                .ok_or_else(|| format!("line {line}: property '{p}' is not Name=Value"))?;
            if name == "T" {
                had_t = true;
                let parts: Vec<&str> = value.split('|').collect();
                if ![3, 5, 6, 9].contains(&parts.len()) {
                    return Err(format!("line {line}: T has {} components", parts.len()));
                }
                let slot = last_t.entry(id).or_insert([None; 9]);
                for (k, c) in parts.iter().enumerate() {
                    if !c.is_empty() {
                        slot[k] = Some(number(c, "T component", line)?);
                    }
                }
                continue;
            }
            let ok = OBJECT_TEXT.contains(&name)
                || OBJECT_NUMERIC.contains(&name)
                || name
                    .strip_prefix("LockedTarget")
                    .is_some_and(|d| d.len() == 1);
            if !ok {
                return Err(format!(
                    "line {line}: '{name}' is no ACMI 2.2 object property"
                ));
            }
            if OBJECT_NUMERIC.contains(&name) {
                number(value, name, line)?;
            }
            match name {
                "Color" if !COLORS.contains(&value) => {
                    return Err(format!(
                        "line {line}: Color={value} is not one of {COLORS:?}"
                    ));
                }
                "Type" => {
                    if let Some(bad) = value.split('+').find(|t| !TAGS.contains(t)) {
                        return Err(format!("line {line}: Type tag '{bad}' is not ACMI 2.2's"));
                    }
                }
                _ => {}
            }
            rec.objects
                .entry(id)
                .or_default()
                .insert(name.to_string(), value.to_string());
            seen.props.push((name.to_string(), value.to_string()));
        }
        let slot = last_t
            .get(&id)
            .copied()
            .ok_or_else(|| format!("line {line}: object {id:x} first seen without T"))?;
        if !known || had_t {
            let [lon, lat, alt] = [slot[0], slot[1], slot[2]];
            let (Some(lon), Some(lat), Some(alt)) = (lon, lat, alt) else {
                return Err(format!(
                    "line {line}: object {id:x} has no full position yet"
                ));
            };
            let ref_lon = rec
                .globals
                .get("ReferenceLongitude")
                .map_or(Ok(0.0), |v| number(v, "", line))?;
            let ref_lat = rec
                .globals
                .get("ReferenceLatitude")
                .map_or(Ok(0.0), |v| number(v, "", line))?;
            let (lon, lat) = (lon + ref_lon, lat + ref_lat);
            if lat.abs() > 90.0 || lon.abs() > 360.0 {
                return Err(format!(
                    "line {line}: position {lon}, {lat} is off the globe"
                ));
            }
            let [roll, pitch, yaw] = [slot[3], slot[4], slot[5]].map(|v| v.unwrap_or(0.0));
            if !(-180.0..=180.0).contains(&roll) {
                return Err(format!("line {line}: roll {roll} is outside [-180, 180]"));
            }
            if !(-90.0..=90.0).contains(&pitch) {
                return Err(format!("line {line}: pitch {pitch} is outside [-90, 90]"));
            }
            if !(0.0..360.0).contains(&yaw) {
                return Err(format!("line {line}: yaw {yaw} is outside [0, 360)"));
            }
            seen.t = [lon, lat, alt, roll, pitch, yaw];
        }
        rec.objects.entry(id).or_default();
        let frame = rec
            .frames
            .last_mut()
            .expect("a frame exists once time is set");
        debug_assert_eq!(frame.0, time);
        frame.1.push(seen);
    }
    Ok(rec)
}

/// WGS 84 latitude, longitude (deg) and height (m) to Earth-centred, Earth-fixed x, y, z (m).
pub fn ecef(lat_deg: f64, lon_deg: f64, h: f64) -> [f64; 3] {
    let a = 6_378_137.0;
    let f = 1.0 / 298.257_223_563;
    let e2 = f * (2.0 - f);
    let (sp, cp) = lat_deg.to_radians().sin_cos();
    let (sl, cl) = lon_deg.to_radians().sin_cos();
    let n = a / (1.0 - e2 * sp * sp).sqrt();
    [
        (n + h) * cp * cl,
        (n + h) * cp * sl,
        (n * (1.0 - e2) + h) * sp,
    ]
}

/// Straight-line distance, m, between two recorded points (absolute lon, lat, alt).
pub fn distance(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    let (p, q) = (ecef(a[1], a[0], a[2]), ecef(b[1], b[0], b[2]));
    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
}

/// Self-test of the checker: recordings that break one rule each are refused.
pub fn assert_refuses_violations() {
    let ok = "FileType=text/acmi/tacview\nFileVersion=2.2\n0,ReferenceTime=2011-06-02T05:00:00Z\n\
              0,Title=a\\, b\n#0\n1,T=1|2|3|0|0|10,Name=x,Color=Red,Type=Air+FixedWing\n#0.5\n\
              1,T=1.1||\n0,Event=Bookmark|1|done\n";
    let r = check(ok).unwrap_or_else(|e| panic!("a conforming file is refused: {e}"));
    assert_eq!(r.globals["Title"], "a, b");
    assert_eq!(r.frames.len(), 2);
    assert_eq!(r.frames[1].1[0].t[..3], [1.1, 2.0, 3.0]);
    assert_eq!(r.events[0].ids, vec![1]);
    for (bad, why) in [
        (ok.replace("a\\, b", "a, b"), "bare comma in a text"),
        (ok.replace("|0|0|10", "|0|0|360"), "yaw of 360"),
        (ok.replace("#0.5", "#0"), "frames not increasing"),
        (ok.replace("Name=x", "Nom=x"), "unknown property"),
        (
            ok.replace("Color=Red", "Color=Pink"),
            "colour not in the spec",
        ),
        (ok.replace("FixedWing", "Jet"), "unknown tag"),
        (ok.replace("FileVersion=2.2", "FileVersion=2.1"), "version"),
        (
            ok.replace("\n1,T=1|2", "\n01,T=1|2"),
            "leading zero in an id",
        ),
        (ok.replace("a\\, b", "a\\t b"), "unknown escape"),
        (
            ok.replace("|1|done", "|7|done"),
            "event names an unknown object",
        ),
        (
            ok.replace("2011-06-02T05:00:00Z", "June 2011"),
            "reference time",
        ),
    ] {
        assert!(check(&bad).is_err(), "the checker accepts a {why}");
    }
}
