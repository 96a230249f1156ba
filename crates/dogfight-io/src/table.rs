//! Typed CSV rows: each file kind has one schema (a row type), and the writer and the reader
//! both go through it with serde and the `csv` crate.
//!
//! - Sweep rows ([`BackwardSweepRow`], [`EngageSweepRow`]) are flat structs: the field names
//!   are the column names and [`header`] derives the header from them. [`StartRow`] is the
//!   part of those rows that `sweep engage --from` reads back; the three share their S1..S7
//!   and start-state columns through one macro, so they cannot drift apart.
//! - Path rows ([`BackwardPathRow`], [`EngagePathRow`]) have columns that depend on the model
//!   (its costates and controls), so their headers come from [`backward_csv_header`] and
//!   [`engage_csv_header`], and the rows serialize in the same order.
//!
//! Numbers are written in Rust's shortest round-trip form (`Display`: `0.1`, `1`, `0.0000001`),
//! not in `ryu`'s (`1.0`, `1e-7`), which `csv` would use: the files keep their exact bytes, and
//! every cell parses back to the same f64. An empty cell is a missing value.

use std::io::Write;

use dogfight_core::model::{Control, Flight, Model};
use dogfight_core::solve::backward::BackwardSolution;
use dogfight_core::solve::engage::EngageSolution;
use dogfight_core::sweep::BackwardSummary;
use dogfight_core::Player;
use serde::{Deserialize, Serialize};

/// serde for an f64 cell in the shortest round-trip form.
mod num {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(x)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        let s = String::deserialize(d)?;
        s.trim().parse().map_err(serde::de::Error::custom)
    }
}

/// serde for an optional f64 cell: empty for `None`.
mod opt_num {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match x {
            Some(x) => s.collect_str(x),
            None => s.serialize_none(),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        match Option::<String>::deserialize(d)? {
            Some(s) if !s.trim().is_empty() => {
                s.trim().parse().map(Some).map_err(serde::de::Error::custom)
            }
            _ => Ok(None),
        }
    }
}

/// Several f64 cells in the shortest round-trip form.
fn nums<S: serde::Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
    struct Cell(f64);
    impl Serialize for Cell {
        fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            s.collect_str(&self.0)
        }
    }
    s.collect_seq(v.iter().map(|&x| Cell(x)))
}

/// Several optional f64 cells.
fn opt_nums<S: serde::Serializer>(v: &[Option<f64>], s: S) -> Result<S::Ok, S::Error> {
    struct Cell(Option<f64>);
    impl Serialize for Cell {
        fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            opt_num::serialize(&self.0, s)
        }
    }
    s.collect_seq(v.iter().map(|&x| Cell(x)))
}

/// The header line (no newline) of a flat row type: its field names.
pub fn header<T: Serialize + Default>() -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(T::default()).expect("a flat row");
    let bytes = w.into_inner().expect("in memory");
    let text = String::from_utf8(bytes).expect("UTF-8");
    text.lines().next().unwrap_or_default().to_string()
}

/// One row as a CSV line (no newline), quoted where a cell needs it.
pub fn line<T: Serialize>(row: &T) -> String {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    w.serialize(row).expect("a row of cells");
    let mut text = String::from_utf8(w.into_inner().expect("in memory")).expect("UTF-8");
    text.truncate(text.trim_end_matches('\n').len());
    text
}

/// The start-state columns of the sweep rows, in order.
pub const FLIGHT_COLUMNS: [&str; 12] = [
    "p_x", "p_y", "p_z", "p_v", "p_gamma", "p_chi", "e_x", "e_y", "e_z", "e_v", "e_gamma", "e_chi",
];

/// Defines a sweep row: `$lead` fields, then S1..S7, then `$mid` fields, then both aircraft's
/// start (x, y, z, v, gamma, chi; pursuer then evader), then `$tail` fields.
macro_rules! sweep_row {
    (
        $(#[$meta:meta])* pub struct $name:ident {
            $($(#[$lm:meta])* pub $l:ident: $lt:ty,)*
            ;
            $($(#[$mm:meta])* pub $m:ident: $mt:ty,)*
            ;
            $($(#[$tm:meta])* pub $t:ident: $tt:ty,)*
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
        pub struct $name {
            $($(#[$lm])* pub $l: $lt,)*
            /// S1, ft/s (empty when the row has no terminal parameters).
            #[serde(default, with = "opt_num")]
            pub s1: Option<f64>,
            /// S2, rad.
            #[serde(default, with = "opt_num")]
            pub s2: Option<f64>,
            /// S3, rad.
            #[serde(default, with = "opt_num")]
            pub s3: Option<f64>,
            /// S4, rad.
            #[serde(default, with = "opt_num")]
            pub s4: Option<f64>,
            /// S5, ft/s.
            #[serde(default, with = "opt_num")]
            pub s5: Option<f64>,
            /// S6, rad.
            #[serde(default, with = "opt_num")]
            pub s6: Option<f64>,
            /// S7, rad.
            #[serde(default, with = "opt_num")]
            pub s7: Option<f64>,
            $($(#[$mm])* pub $m: $mt,)*
            /// The pursuer's start x, ft (empty when the row has no start).
            #[serde(default, with = "opt_num")]
            pub p_x: Option<f64>,
            /// y, ft.
            #[serde(default, with = "opt_num")]
            pub p_y: Option<f64>,
            /// z, ft.
            #[serde(default, with = "opt_num")]
            pub p_z: Option<f64>,
            /// V, ft/s.
            #[serde(default, with = "opt_num")]
            pub p_v: Option<f64>,
            /// gamma, rad.
            #[serde(default, with = "opt_num")]
            pub p_gamma: Option<f64>,
            /// chi, rad.
            #[serde(default, with = "opt_num")]
            pub p_chi: Option<f64>,
            /// The evader's start x, ft.
            #[serde(default, with = "opt_num")]
            pub e_x: Option<f64>,
            /// y, ft.
            #[serde(default, with = "opt_num")]
            pub e_y: Option<f64>,
            /// z, ft.
            #[serde(default, with = "opt_num")]
            pub e_z: Option<f64>,
            /// V, ft/s.
            #[serde(default, with = "opt_num")]
            pub e_v: Option<f64>,
            /// gamma, rad.
            #[serde(default, with = "opt_num")]
            pub e_gamma: Option<f64>,
            /// chi, rad.
            #[serde(default, with = "opt_num")]
            pub e_chi: Option<f64>,
            $($(#[$tm])* pub $t: $tt,)*
        }

        impl $name {
            /// S1..S7 when all seven are given.
            pub fn terminal(&self) -> Option<[f64; 7]> {
                Some([self.s1?, self.s2?, self.s3?, self.s4?, self.s5?, self.s6?, self.s7?])
            }

            /// Sets S1..S7 (all empty for `None`).
            pub fn set_terminal(&mut self, s: Option<[f64; 7]>) {
                let c = |k: usize| s.map(|s| s[k]);
                [self.s1, self.s2, self.s3, self.s4, self.s5, self.s6, self.s7] =
                    [c(0), c(1), c(2), c(3), c(4), c(5), c(6)];
            }

            /// The twelve start cells in [`FLIGHT_COLUMNS`] order.
            pub fn start_cells(&self) -> [Option<f64>; 12] {
                [
                    self.p_x, self.p_y, self.p_z, self.p_v, self.p_gamma, self.p_chi,
                    self.e_x, self.e_y, self.e_z, self.e_v, self.e_gamma, self.e_chi,
                ]
            }

            /// Sets both aircraft's start (all empty for `None`).
            pub fn set_start(&mut self, f: Option<&[Flight; 2]>) {
                let c = |who: usize, k: usize| {
                    f.map(|f| {
                        let a = &f[who];
                        [a.pos[0], a.pos[1], a.pos[2], a.speed, a.gamma, a.chi][k]
                    })
                };
                [self.p_x, self.p_y, self.p_z, self.p_v, self.p_gamma, self.p_chi] =
                    [c(0, 0), c(0, 1), c(0, 2), c(0, 3), c(0, 4), c(0, 5)];
                [self.e_x, self.e_y, self.e_z, self.e_v, self.e_gamma, self.e_chi] =
                    [c(1, 0), c(1, 1), c(1, 2), c(1, 3), c(1, 4), c(1, 5)];
            }

            /// Both aircraft's start: `Ok(None)` when all twelve cells are empty, else every
            /// cell a finite number (`Err` names the first column that is not).
            pub fn start(&self) -> Result<Option<[Flight; 2]>, &'static str> {
                let v = self.start_cells();
                if v.iter().all(Option::is_none) {
                    return Ok(None);
                }
                let mut x = [0.0; 12];
                for (k, c) in v.iter().enumerate() {
                    x[k] = c.filter(|c| c.is_finite()).ok_or(FLIGHT_COLUMNS[k])?;
                }
                let f = |o: usize| Flight {
                    pos: [x[o], x[o + 1], x[o + 2]],
                    speed: x[o + 3],
                    gamma: x[o + 4],
                    chi: x[o + 5],
                };
                Ok(Some([f(0), f(6)]))
            }
        }
    };
}

sweep_row! {
    /// One row of `sweep backward`: S1..S7, the duration reached and why it ended, both
    /// aircraft's start, and the invariants.
    pub struct BackwardSweepRow {
        /// Row index.
        pub index: u64,
        ;
        /// Seconds integrated backward.
        #[serde(with = "num")]
        pub duration: f64,
        /// The stop reason, `not_usable` or `no_usable_draw`.
        pub stop: String,
        ;
        /// max |H| along the path.
        #[serde(with = "opt_num")]
        pub hamiltonian_max_abs: Option<f64>,
        /// Drift of H_P.
        #[serde(with = "opt_num")]
        pub pursuer_hamiltonian_drift: Option<f64>,
        /// Drift of H_E.
        #[serde(with = "opt_num")]
        pub evader_hamiltonian_drift: Option<f64>,
        /// First entry into the capture sphere, s before t_f, if any.
        #[serde(with = "opt_num")]
        pub entered_capture_sphere: Option<f64>,
        /// Right-hand-side evaluations.
        pub rhs_evaluations: u64,
    }
}

impl BackwardSweepRow {
    /// Row `index` of a backward summary.
    pub fn new(index: u64, s: &BackwardSummary) -> Self {
        let inv = s.invariants;
        let mut row = BackwardSweepRow {
            index,
            duration: s.duration,
            stop: s.stop.to_string(),
            hamiltonian_max_abs: inv.map(|v| v.hamiltonian_max_abs),
            pursuer_hamiltonian_drift: inv.map(|v| v.pursuer_hamiltonian_drift),
            evader_hamiltonian_drift: inv.map(|v| v.evader_hamiltonian_drift),
            entered_capture_sphere: s.entered_capture_sphere,
            rhs_evaluations: s.n_rhs as u64,
            ..Default::default()
        };
        row.set_terminal(s.terminal.map(|t| t.to_array()));
        row.set_start(s.start.as_ref());
        row
    }
}

sweep_row! {
    /// One row of `sweep engage`: the start (drawn, or read with `--from`), the pair of laws,
    /// and how the engagement ended.
    pub struct EngageSweepRow {
        /// Row index.
        pub index: u64,
        /// The start's index.
        pub start: u64,
        /// The pursuer's law.
        pub pursuer: String,
        /// The evader's law.
        pub evader: String,
        ;
        /// The backward duration that drew the start (its open-loop minimax Value), s.
        #[serde(with = "opt_num")]
        pub minimax_duration: Option<f64>,
        /// Its stop reason.
        pub backward_stop: String,
        ;
        /// `captured`, `escaped`, `timeout`, `stopped`, or why it was not flown
        /// (`no_start`, `invalid_start`).
        pub outcome: String,
        /// When the range reached R, s.
        #[serde(with = "opt_num")]
        pub capture_time: Option<f64>,
        /// Least range, ft.
        #[serde(with = "opt_num")]
        pub min_range: Option<f64>,
        /// When, s.
        #[serde(with = "opt_num")]
        pub min_range_time: Option<f64>,
        /// When the engagement ended, s.
        #[serde(with = "opt_num")]
        pub end_time: Option<f64>,
        /// The start was inside the capture sphere.
        pub started_inside: Option<bool>,
    }
}

impl EngageSweepRow {
    /// The result columns of a flown engagement.
    pub fn set_flown<const N: usize>(&mut self, sol: &EngageSolution<N>) {
        self.outcome = sol.outcome.name().to_string();
        self.capture_time = sol.capture_time;
        self.min_range = Some(sol.min_range);
        self.min_range_time = Some(sol.min_range_time);
        self.end_time = Some(sol.end_time);
        self.started_inside = Some(sol.started_inside);
    }
}

sweep_row! {
    /// What `sweep engage --from FILE` reads of each row: the start, and when the file is a
    /// `sweep backward` output, its S1..S7, duration (the minimax Value of the start) and stop
    /// reason. Other columns are ignored.
    pub struct StartRow {
        ;
        /// The backward duration, s.
        #[serde(default, with = "opt_num")]
        pub duration: Option<f64>,
        /// The backward stop reason.
        #[serde(default)]
        pub stop: String,
        ;
    }
}

/// One aircraft's position, velocity, V, gamma and chi as written in path CSVs.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct AircraftCells {
    #[serde(serialize_with = "nums")]
    cells: [f64; 9],
}

impl AircraftCells {
    /// Column names after the player's prefix.
    pub const COLUMNS: [&'static str; 9] = ["x", "y", "z", "vx", "vy", "vz", "v", "gamma", "chi"];

    /// The cells of a flight condition.
    pub fn new(f: &Flight) -> Self {
        let v = f.velocity();
        AircraftCells {
            cells: [
                f.pos[0], f.pos[1], f.pos[2], v[0], v[1], v[2], f.speed, f.gamma, f.chi,
            ],
        }
    }
}

/// A control's values: C_L and mu, or l1..l3.
fn control_values(c: Control) -> Vec<f64> {
    match c {
        Control::Lift { cl, mu } => vec![cl, mu],
        Control::Direction(l) => l.to_vec(),
    }
}

fn control_columns(p: &str, c: Option<Control>) -> Vec<String> {
    match c {
        Some(Control::Direction(_)) => (1..=3).map(|i| format!("{p}_l{i}")).collect(),
        _ => vec![format!("{p}_cl"), format!("{p}_mu")],
    }
}

fn prefix(who: Player) -> &'static str {
    &who.name()[..1]
}

/// One sample of a backward path: t (from t_f, <= 0), then per player (pursuer, evader) its
/// aircraft cells, costates and controls, then H, H_P, H_E.
#[derive(Debug, Clone, Serialize)]
pub struct BackwardPathRow {
    #[serde(with = "num")]
    t: f64,
    players: [BackwardPlayerCells; 2],
    #[serde(serialize_with = "nums")]
    hamiltonians: [f64; 3],
}

#[derive(Debug, Clone, Serialize)]
struct BackwardPlayerCells {
    aircraft: AircraftCells,
    #[serde(serialize_with = "nums")]
    costates: Vec<f64>,
    #[serde(serialize_with = "nums")]
    controls: Vec<f64>,
}

/// The CSV header of a backward path: t, each aircraft's position, velocity, V, gamma, chi,
/// its costates, its controls, then H, H_P, H_E.
pub fn backward_csv_header<const N: usize, M: Model<N>>(controls: &[Control; 2]) -> Vec<String> {
    let mut h = vec!["t".to_string()];
    for who in Player::BOTH {
        let p = prefix(who);
        h.extend(AircraftCells::COLUMNS.map(|c| format!("{p}_{c}")));
        h.extend(M::STATE_NAMES.map(|c| format!("{p}_lambda_{c}")));
        h.extend(control_columns(p, Some(controls[who.index()])));
    }
    h.extend(["h".into(), "h_p".into(), "h_e".into()]);
    h
}

/// The rows of a backward path.
pub fn backward_path_rows<'a, const N: usize, M: Model<N>>(
    model: &'a M,
    sol: &'a BackwardSolution<N>,
) -> impl Iterator<Item = BackwardPathRow> + 'a {
    sol.samples.iter().map(move |s| BackwardPathRow {
        t: s.t,
        players: Player::BOTH.map(|who| BackwardPlayerCells {
            aircraft: AircraftCells::new(&model.flight(who, s.state(who))),
            costates: s.costate(who).to_vec(),
            controls: control_values(s.controls[who.index()]),
        }),
        hamiltonians: [s.hamiltonian(), s.h_p, s.h_e],
    })
}

/// Writes a backward path as CSV.
pub fn write_backward_csv<const N: usize, M: Model<N>, W: Write>(
    out: W,
    model: &M,
    sol: &BackwardSolution<N>,
) -> Result<(), csv::Error> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(out);
    w.write_record(backward_csv_header::<N, M>(&sol.terminal.controls))?;
    for row in backward_path_rows(model, sol) {
        w.serialize(row)?;
    }
    w.flush()?;
    Ok(())
}

/// What one law computed at an update: its time-to-go and every real root of its quartic
/// (6-95), empty where it has none.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct LawCells {
    #[serde(with = "opt_num")]
    time_to_go: Option<f64>,
    #[serde(serialize_with = "opt_nums")]
    roots: [Option<f64>; 4],
}

#[derive(Debug, Clone, Serialize)]
struct EngagePlayerCells {
    aircraft: AircraftCells,
    #[serde(serialize_with = "nums")]
    controls: Vec<f64>,
}

/// One update of an engagement: t, per player its aircraft cells and controls, the range,
/// per player its [`LawCells`], and (when asked for) whether each law used its fallback at
/// this update (1 or 0).
#[derive(Debug, Clone, Serialize)]
pub struct EngagePathRow {
    #[serde(with = "num")]
    t: f64,
    players: [EngagePlayerCells; 2],
    #[serde(with = "num")]
    range: f64,
    laws: [LawCells; 2],
    #[serde(skip_serializing_if = "Option::is_none")]
    fallback: Option<[u8; 2]>,
}

/// The CSV header of an engagement: t, each aircraft's position, velocity, V, gamma, chi and
/// controls, the range, each law's time-to-go and roots 1..4, then `p_fallback`, `e_fallback`
/// with `fallbacks`.
pub fn engage_csv_header<const N: usize>(sol: &EngageSolution<N>, fallbacks: bool) -> Vec<String> {
    let first = sol.updates.first().map(|u| u.controls);
    let mut h = vec!["t".to_string()];
    for who in Player::BOTH {
        let p = prefix(who);
        h.extend(AircraftCells::COLUMNS.map(|c| format!("{p}_{c}")));
        h.extend(control_columns(p, first.map(|c| c[who.index()])));
    }
    h.push("range".into());
    for who in Player::BOTH {
        let p = prefix(who);
        h.push(format!("{p}_time_to_go"));
        h.extend((1..=4).map(|i| format!("{p}_root{i}")));
    }
    if fallbacks {
        h.extend(["p_fallback".into(), "e_fallback".into()]);
    }
    h
}

/// The rows of an engagement, one per update, with the fallback columns if `fallbacks`.
pub fn engage_path_rows<'a, const N: usize, M: Model<N>>(
    model: &'a M,
    sol: &'a EngageSolution<N>,
    fallbacks: bool,
) -> impl Iterator<Item = EngagePathRow> + 'a {
    sol.updates.iter().map(move |u| EngagePathRow {
        t: u.t,
        players: Player::BOTH.map(|who| {
            let i = who.index();
            EngagePlayerCells {
                aircraft: AircraftCells::new(&model.flight(who, &u.state[i])),
                controls: control_values(u.controls[i]),
            }
        }),
        range: u.range,
        laws: u.diagnostics.map(|d| {
            let roots = d.roots.map(|r| r.as_slice().to_vec()).unwrap_or_default();
            LawCells {
                time_to_go: d.time_to_go,
                roots: [0, 1, 2, 3].map(|k| roots.get(k).copied()),
            }
        }),
        fallback: fallbacks.then(|| u.diagnostics.map(|d| u8::from(d.fallback))),
    })
}

/// Writes an engagement as CSV, one row per control update (so that root jumps of the
/// quartic are visible).
pub fn write_engage_csv<const N: usize, M: Model<N>, W: Write>(
    out: W,
    model: &M,
    sol: &EngageSolution<N>,
) -> Result<(), csv::Error> {
    write_engage_csv_with(out, model, sol, false)
}

/// [`write_engage_csv`], with the columns `p_fallback`, `e_fallback` if `fallbacks` (1 at the
/// updates where that law used its fallback, 0 elsewhere).
pub fn write_engage_csv_with<const N: usize, M: Model<N>, W: Write>(
    out: W,
    model: &M,
    sol: &EngageSolution<N>,
    fallbacks: bool,
) -> Result<(), csv::Error> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(out);
    w.write_record(engage_csv_header(sol, fallbacks))?;
    for row in engage_path_rows(model, sol, fallbacks) {
        w.serialize(row)?;
    }
    w.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_their_shortest_round_trip_form() {
        let mut row = BackwardSweepRow {
            index: 3,
            duration: 1.0,
            stop: "completed".into(),
            hamiltonian_max_abs: Some(1e-10),
            pursuer_hamiltonian_drift: Some(-0.0),
            rhs_evaluations: 7,
            ..Default::default()
        };
        row.set_terminal(Some([
            1200.0,
            0.1,
            -0.25,
            1e-7,
            1100.5,
            f64::MIN_POSITIVE,
            3.0,
        ]));
        let text = line(&row);
        let cells: Vec<&str> = text.split(',').collect();
        assert_eq!(&cells[..4], ["3", "1200", "0.1", "-0.25"]);
        assert_eq!(cells[4], "0.0000001");
        assert_eq!(cells[8], "1", "duration");
        assert_eq!(cells[22], "0.0000000001");
        assert_eq!(cells[23], "-0");
        assert_eq!(cells[24], "", "a missing value is an empty cell");
        // Every cell reads back to the same value.
        let file = format!("{}\n{text}\n", header::<BackwardSweepRow>());
        let mut rd = csv::ReaderBuilder::new().from_reader(file.as_bytes());
        let back: BackwardSweepRow = rd.deserialize().next().unwrap().unwrap();
        assert_eq!(back, row);
        assert_eq!(back.s6.unwrap().to_bits(), f64::MIN_POSITIVE.to_bits());
    }

    #[test]
    fn the_start_reader_shares_the_sweep_schema() {
        let b = header::<BackwardSweepRow>();
        let e = header::<EngageSweepRow>();
        for h in [&b, &e] {
            assert!(h.contains(&FLIGHT_COLUMNS.join(",")), "{h}");
            assert!(h.contains("s1,s2,s3,s4,s5,s6,s7,"), "{h}");
        }
        // Every column the reader wants is a column of the backward sweep file.
        let cols: Vec<&str> = b.split(',').collect();
        for c in header::<StartRow>().split(',') {
            assert!(cols.contains(&c), "{c}");
        }
        let f = Flight {
            pos: [1.0, -2.5, 3e5],
            speed: 900.25,
            gamma: -0.1,
            chi: 3.0,
        };
        let mut row = BackwardSweepRow::default();
        row.set_start(Some(&[f, Flight { speed: 1.0, ..f }]));
        let text = format!("{b}\n{}\n", line(&row));
        let mut rd = csv::ReaderBuilder::new().from_reader(text.as_bytes());
        let back: StartRow = rd.deserialize().next().unwrap().unwrap();
        assert_eq!(back.start(), Ok(Some([f, Flight { speed: 1.0, ..f }])));
        let mut part = back.clone();
        part.e_gamma = Some(f64::NAN);
        assert_eq!(part.start(), Err("e_gamma"));
        assert_eq!(StartRow::default().start(), Ok(None));
    }
}
