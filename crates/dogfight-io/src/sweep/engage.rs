//! `sweep engage`: the pairs of laws, the starts (drawn by backward integration, or read
//! from `--from FILE` through [`StartRow`]), and the per-pair summary of a finished sweep
//! (read back through [`EngageSweepRow`]).

use std::io;
use std::path::Path;

use dogfight_core::model::ModelKind;
use dogfight_core::registry;
use dogfight_core::sweep::{BackwardSummary, Design};
use dogfight_core::{Flight, TerminalParams};

use super::{design, invalid, io_err, parse_durations, SweepError};
use crate::table::{header, EngageSweepRow, StartRow, FLIGHT_COLUMNS};

/// Every pursuer of `pursuers` against every evader of `evaders`, each a law that fits
/// `model` and needs no backward solution (not `open-loop`).
pub fn law_pairs(
    pursuers: &[String],
    evaders: &[String],
    model: ModelKind,
) -> Result<Vec<(String, String)>, SweepError> {
    for (names, field) in [(pursuers, "pursuer"), (evaders, "evader")] {
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(invalid(
                    &format!("--{field}"),
                    format!("'{n}' is given twice (each law once: every pair is one row)"),
                ));
            }
            if n == "open-loop" {
                return Err(invalid(
                    field,
                    "open-loop needs a backward solution per start; not for sweeps",
                ));
            }
            registry::check_fits(n, model, field)?;
        }
    }
    let pairs = pursuers
        .iter()
        .flat_map(|p| evaders.iter().map(move |e| (p.clone(), e.clone())));
    Ok(pairs.collect())
}

/// The starts of an engagement sweep.
#[derive(Debug, Clone)]
pub enum EngageStarts {
    /// Start i is drawn by integrating row i of `design` backward for a duration drawn in
    /// [lo, hi] s (`--random N --durations MIN:MAX`).
    Backward {
        /// The terminal parameters.
        design: Design,
        /// Shortest duration, s.
        lo: f64,
        /// Longest duration, s.
        hi: f64,
    },
    /// Read from `--from FILE`.
    File(Vec<FileStart>),
}

impl EngageStarts {
    /// `--from FILE`, or `--random N` (with `--seed`, `--durations`): exactly one of them.
    pub fn resolve(
        from: Option<&Path>,
        random: Option<u64>,
        seed: u64,
        durations: &str,
    ) -> Result<EngageStarts, SweepError> {
        match (from, random) {
            (Some(_), Some(_)) => Err(invalid("--from and --random", "give one of them")),
            (None, None) => Err(invalid("starts", "give --random N or --from FILE")),
            (Some(p), None) => Ok(EngageStarts::File(read_starts(p)?)),
            (None, Some(_)) => {
                let (lo, hi) = parse_durations(durations)?;
                let design = design(None, random, seed)?;
                Ok(EngageStarts::Backward { design, lo, hi })
            }
        }
    }

    /// How many starts.
    pub fn len(&self) -> u64 {
        match self {
            EngageStarts::Backward { design, .. } => design.len(),
            EngageStarts::File(v) => v.len() as u64,
        }
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl FileStart {
    /// Row `index` of an engagement sweep from this start (`start` is its index) with the
    /// laws `pursuer` and `evader`: every column but the result's.
    pub fn row(&self, index: u64, start: u64, pursuer: &str, evader: &str) -> EngageSweepRow {
        let mut row = EngageSweepRow {
            index,
            start,
            pursuer: pursuer.to_string(),
            evader: evader.to_string(),
            minimax_duration: self.duration,
            backward_stop: self.stop.clone(),
            ..Default::default()
        };
        row.set_terminal(self.terminal.map(|t| t.to_array()));
        row.set_start(self.flights.as_ref());
        row
    }
}

impl From<&BackwardSummary> for FileStart {
    fn from(b: &BackwardSummary) -> FileStart {
        FileStart {
            flights: b.start,
            terminal: b.terminal,
            duration: Some(b.duration),
            stop: b.stop.to_string(),
        }
    }
}

/// One start of an engagement sweep: read from `--from`, or drawn (`From<&BackwardSummary>`).
#[derive(Debug, Clone, PartialEq)]
pub struct FileStart {
    /// Both aircraft at t = 0; None where the row has none (e.g. a backward sweep's row off the
    /// usable part).
    pub flights: Option<[Flight; 2]>,
    /// S1..S7 when the file has them (a `sweep backward` file).
    pub terminal: Option<TerminalParams>,
    /// The backward duration (the minimax Value of the start), s.
    pub duration: Option<f64>,
    /// The backward stop reason ("" when the file has none).
    pub stop: String,
}

/// Reads the starts of `sweep engage --from FILE`: a CSV with the columns p_x, p_y, p_z, p_v,
/// p_gamma, p_chi, e_x, ..., e_chi ([`StartRow`]; other columns are ignored), e.g. a `sweep
/// backward` output. A row's twelve start cells are all empty (no start) or all finite
/// numbers.
pub fn read_starts(path: &Path) -> Result<Vec<FileStart>, SweepError> {
    let field = format!("--from {}", path.display());
    let bad = |reason: String| invalid(&field, reason);
    use crate::input::{Capped, MAX_LINE_BYTES, MAX_TABLE_BYTES};
    let file = crate::input::open(path).map_err(|e| bad(e.to_string()))?;
    let file = Capped::new(file, MAX_TABLE_BYTES, Some(MAX_LINE_BYTES));
    let mut rd = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(file);
    let headers = rd.headers().map_err(|e| bad(e.to_string()))?.clone();
    for c in FLIGHT_COLUMNS {
        if !headers.iter().any(|h| h == c) {
            return Err(bad(format!(
                "no column '{c}' (needs {})",
                FLIGHT_COLUMNS.join(",")
            )));
        }
    }
    let mut out = Vec::new();
    for rec in rd.records() {
        let rec = rec.map_err(|e| bad(e.to_string()))?;
        let line = rec.position().map_or(0, |p| p.line());
        let cell = |name: &str| {
            let i = headers.iter().position(|h| h == name);
            i.and_then(|i| rec.get(i)).unwrap_or("").to_string()
        };
        let row: StartRow = rec.deserialize(Some(&headers)).map_err(|e| {
            // The first numeric cell of the schema that does not parse is the culprit (csv
            // does not report the field of a value's own parse error).
            let numeric = |h: &&str| *h != "stop" && !cell(h).is_empty();
            let name = header::<StartRow>()
                .split(',')
                .filter(numeric)
                .find(|h| cell(h).parse::<f64>().is_err())
                .map(str::to_string);
            match name {
                Some(n) => bad(format!(
                    "line {line}, column {n}: '{}' is not a number",
                    cell(&n)
                )),
                None => bad(format!("line {line}: {e}")),
            }
        })?;
        let flights = row.start().map_err(|c| {
            bad(format!(
                "line {line}, column {c}: '{}' is not a finite number",
                cell(c)
            ))
        })?;
        out.push(FileStart {
            flights,
            terminal: row.terminal().map(TerminalParams::new),
            duration: row.duration,
            stop: row.stop,
        });
    }
    if out.is_empty() {
        return Err(bad("no rows".into()));
    }
    Ok(out)
}

/// The captures of one pair of laws in a finished `sweep engage` file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PairStats {
    /// Rows of the pair.
    pub runs: usize,
    /// Capture times of the captured rows, s, ascending.
    pub capture_times: Vec<f64>,
    /// Capture time minus the start's minimax Value, s, where both are known (file order).
    pub excess: Vec<f64>,
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

impl PairStats {
    /// Captured rows over all rows, percent (0 without rows).
    pub fn capture_rate(&self) -> f64 {
        if self.runs > 0 {
            100.0 * self.capture_times.len() as f64 / self.runs as f64
        } else {
            0.0
        }
    }

    /// Mean capture time, s.
    pub fn mean_capture_time(&self) -> Option<f64> {
        mean(&self.capture_times)
    }

    /// The capture time at quantile `q` in [0, 1] (the nearest rank), s.
    pub fn capture_time_quantile(&self, q: f64) -> Option<f64> {
        let n = self.capture_times.len();
        (n > 0).then(|| self.capture_times[((n - 1) as f64 * q).round() as usize])
    }

    /// Mean of [`excess`](Self::excess), s.
    pub fn mean_excess(&self) -> Option<f64> {
        mean(&self.excess)
    }
}

/// Reads a finished engagement sweep (resumed parts included) back into one [`PairStats`]
/// per pair of `pairs`, in that order; rows of other pairs are skipped.
pub fn pair_stats(path: &Path, pairs: &[(String, String)]) -> Result<Vec<PairStats>, SweepError> {
    let err = |e: csv::Error| io_err(path, io::Error::other(e.to_string()));
    let mut rd = csv::Reader::from_path(path).map_err(err)?;
    let mut acc = vec![PairStats::default(); pairs.len()];
    for row in rd.deserialize::<EngageSweepRow>() {
        let row = row.map_err(err)?;
        let Some(j) = pairs
            .iter()
            .position(|(p, e)| row.pursuer == *p && row.evader == *e)
        else {
            continue;
        };
        let a = &mut acc[j];
        a.runs += 1;
        if let (Some(t), "captured") = (row.capture_time, row.outcome.as_str()) {
            a.capture_times.push(t);
            if let Some(v) = row.minimax_duration {
                a.excess.push(t - v);
            }
        }
    }
    for a in &mut acc {
        a.capture_times.sort_by(f64::total_cmp);
    }
    Ok(acc)
}

/// The closing summary of `sweep engage`: a Markdown table, one line per pair.
pub fn summary_table(pairs: &[(String, String)], stats: &[PairStats]) -> String {
    let s = |x: Option<f64>| x.map_or("-".into(), |x| format!("{x:.3}"));
    let mut t = String::from(
        "| pursuer | evader | runs | captured | capture rate | mean capture time (s) | median | p90 | \
         mean (capture - minimax) (s) |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for ((p, e), a) in pairs.iter().zip(stats) {
        t.push_str(&format!(
            "| {p} | {e} | {} | {} | {:.1}% | {} | {} | {} | {} |\n",
            a.runs,
            a.capture_times.len(),
            a.capture_rate(),
            s(a.mean_capture_time()),
            s(a.capture_time_quantile(0.5)),
            s(a.capture_time_quantile(0.9)),
            s(a.mean_excess()),
        ));
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::{line, BackwardSweepRow};

    fn file(text: &str) -> tempfile::NamedTempFile {
        let mut f = tempfile::NamedTempFile::new().unwrap();
        std::io::Write::write_all(&mut f, text.as_bytes()).unwrap();
        f
    }

    #[test]
    fn starts_read_back_what_a_backward_sweep_wrote() {
        let f = Flight {
            pos: [-9000.5, 1.0, 2.0],
            speed: 1200.0,
            gamma: 0.01,
            chi: -0.2,
        };
        let mut a = BackwardSweepRow {
            duration: 10.0,
            stop: "completed".into(),
            ..Default::default()
        };
        a.set_terminal(Some([1200.0, 0.1, 0.2, 0.3, 1100.0, 0.4, 0.5]));
        a.set_start(Some(&[f, f]));
        let b = BackwardSweepRow {
            index: 1,
            stop: "not_usable".into(),
            ..Default::default()
        };
        let text = format!(
            "{}\n{}\n{}\n",
            header::<BackwardSweepRow>(),
            line(&a),
            line(&b)
        );
        let got = read_starts(file(&text).path()).unwrap();
        assert_eq!(got[0].flights, Some([f, f]));
        assert_eq!(got[0].terminal.map(|t| t.to_array()), a.terminal());
        assert_eq!(
            (got[0].duration, got[0].stop.as_str()),
            (Some(10.0), "completed")
        );
        assert_eq!((got[1].flights, got[1].stop.as_str()), (None, "not_usable"));
    }

    #[test]
    fn bad_starts_name_the_line_and_column() {
        let head = FLIGHT_COLUMNS.join(",");
        let row = "1,2,3,900,0,0,9000,0,0,800,0,0";
        for (body, needle) in [
            (row.replacen("900", "fast", 1), "line 2, column p_v: 'fast'"),
            (row[..row.len() - 1].to_string(), "line 2, column e_chi: ''"),
            (
                row.replacen("9000", "inf", 1),
                "line 2, column e_x: 'inf' is not a finite",
            ),
        ] {
            let text = format!("{head}\n{body}\n");
            let e = read_starts(file(&text).path()).unwrap_err().to_string();
            assert!(e.contains(needle), "{e}");
        }
        let e = read_starts(file("p_x,p_y\n1,2\n").path()).unwrap_err();
        assert!(e.to_string().contains("no column 'p_z'"), "{e}");
        let e = read_starts(file(&format!("{head}\n")).path()).unwrap_err();
        assert!(e.to_string().ends_with("no rows"), "{e}");
    }

    #[test]
    fn pair_statistics_use_the_nearest_rank() {
        let s = PairStats {
            runs: 5,
            capture_times: vec![1.0, 2.0, 3.0, 10.0],
            excess: vec![0.5, -0.5],
        };
        assert_eq!(s.capture_rate(), 80.0);
        assert_eq!(s.mean_capture_time(), Some(4.0));
        assert_eq!(s.capture_time_quantile(0.5), Some(3.0)); // rank round(1.5) = 2
        assert_eq!(s.capture_time_quantile(0.9), Some(10.0));
        assert_eq!(s.mean_excess(), Some(0.0));
        assert_eq!(PairStats::default().capture_time_quantile(0.5), None);
    }
}
