//! Reading the CSVs that `dogfight backward --csv` and `dogfight simulate --csv` write.

use std::path::Path;

use super::{CsvKind, PlotError, Trajectory};

/// The columns every figure needs.
const POSITIONS: [&str; 6] = ["p_x", "p_y", "p_z", "e_x", "e_y", "e_z"];
/// Velocity columns: used (cubic Hermite interpolation) when all six are there.
const VELOCITIES: [&str; 6] = ["p_vx", "p_vy", "p_vz", "e_vx", "e_vy", "e_vz"];

/// Reads a CSV written by `dogfight backward --csv` (told by its `h` column) or `dogfight
/// simulate --csv` (told by its `range` column) into a [`Trajectory`] in increasing time.
///
/// Every cell must be a number or empty (the simulate CSV leaves a law's roots empty where it
/// has none); t, the positions and (when present) the velocities must be finite numbers; all
/// rows as long as the header; the rows in time order, either way (the backward CSV runs
/// from t = 0 back to -duration). The model is read from a backward header's costate columns
/// (`p_lambda_v`: standard, `p_lambda_vx`: vectogram, else zero-g) and from a simulate header's
/// controls only for the vectogram model (`p_l1`).
pub fn read_trajectory_csv(path: impl AsRef<Path>) -> Result<Trajectory, PlotError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    use crate::input::{read_capped, MAX_LINE_BYTES, MAX_TABLE_BYTES};
    let bytes = read_capped(path, MAX_TABLE_BYTES, Some(MAX_LINE_BYTES)).map_err(|source| {
        PlotError::Io {
            file: file.clone(),
            source,
        }
    })?;
    parse(&file, &bytes)
}

fn parse(file: &str, bytes: &[u8]) -> Result<Trajectory, PlotError> {
    let file = file.to_string();
    let csv_err = |e: csv::Error, file: &str| PlotError::Csv {
        file: file.to_string(),
        line: e.position().map_or(0, |p| p.line()),
        message: match e.kind() {
            csv::ErrorKind::Utf8 { .. } => "not UTF-8 text".to_string(),
            _ => e.to_string(),
        },
    };
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(PlotError::Empty { file });
    }
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(bytes);
    let mut records = reader.records();
    let header = match records.next() {
        None => return Err(PlotError::Empty { file }),
        Some(r) => r.map_err(|e| csv_err(e, &file))?,
    };
    let names: Vec<String> = header.iter().map(|s| s.trim().to_string()).collect();
    let find = |n: &str| names.iter().position(|c| c == n);

    let kind = if find("h").is_some() {
        CsvKind::Backward
    } else if find("range").is_some() {
        CsvKind::Simulate
    } else {
        let known = std::iter::once("t")
            .chain(POSITIONS)
            .filter(|c| find(c).is_some())
            .count();
        let reason = if known == 0 {
            format!(
                "its header has none of the columns t, p_x, ..., e_z (it starts '{}')",
                shorten(&names.join(","), 40)
            )
        } else {
            "its header has neither 'h' (a `backward --csv` file) nor 'range' (a `simulate \
             --csv` file)"
                .to_string()
        };
        return Err(PlotError::NotOurs { file, reason });
    };
    let column = |n: &str| {
        find(n).ok_or_else(|| PlotError::MissingColumn {
            file: file.clone(),
            column: n.to_string(),
            kind,
        })
    };
    let t_col = column("t")?;
    let mut pos_cols = [0usize; 6];
    for (slot, n) in pos_cols.iter_mut().zip(POSITIONS) {
        *slot = column(n)?;
    }
    let vel_cols: Option<Vec<usize>> = VELOCITIES.iter().map(|n| find(n)).collect();
    let model = match kind {
        CsvKind::Backward => Some(if find("p_lambda_v").is_some() {
            "standard"
        } else if find("p_lambda_vx").is_some() {
            "vectogram"
        } else {
            "zero-g"
        }),
        CsvKind::Simulate => find("p_l1").map(|_| "vectogram"),
    };
    let mut required = vec![false; names.len()];
    required[t_col] = true;
    for &c in pos_cols.iter().chain(vel_cols.iter().flatten()) {
        required[c] = true;
    }

    let mut t = Vec::new();
    let mut pos = [Vec::new(), Vec::new()];
    let mut vel = [Vec::new(), Vec::new()];
    let mut lines = Vec::new();
    let mut values = vec![0.0; names.len()];
    for rec in records {
        let rec = rec.map_err(|e| csv_err(e, &file))?;
        let line = rec.position().map_or(0, |p| p.line());
        if rec.len() == 1 && rec.get(0).is_some_and(|s| s.trim().is_empty()) {
            continue;
        }
        if rec.len() < names.len() {
            return Err(PlotError::ShortRow {
                file,
                line,
                found: rec.len(),
                expected: names.len(),
            });
        }
        if rec.len() > names.len() {
            return Err(PlotError::LongRow {
                file,
                line,
                found: rec.len(),
                expected: names.len(),
            });
        }
        for (j, cell) in rec.iter().enumerate() {
            let cell = cell.trim();
            let bad = |problem: String| PlotError::BadCell {
                file: file.clone(),
                line,
                column: j + 1,
                name: names[j].clone(),
                problem,
            };
            if cell.is_empty() {
                if required[j] {
                    return Err(bad("empty cell".into()));
                }
                values[j] = f64::NAN;
                continue;
            }
            let v: f64 = cell
                .parse()
                .map_err(|_| bad(format!("'{}' is not a number", shorten(cell, 30))))?;
            if required[j] && !v.is_finite() {
                return Err(bad(format!("'{cell}' is not a finite number")));
            }
            values[j] = v;
        }
        t.push(values[t_col]);
        lines.push(line);
        for k in 0..2 {
            let c = &pos_cols[3 * k..3 * k + 3];
            pos[k].push([values[c[0]], values[c[1]], values[c[2]]]);
            if let Some(vc) = &vel_cols {
                let c = &vc[3 * k..3 * k + 3];
                vel[k].push([values[c[0]], values[c[1]], values[c[2]]]);
            }
        }
    }
    if t.is_empty() {
        return Err(PlotError::NoRows { file });
    }

    // Time order: increasing or decreasing (set by the first change), never both.
    let mut dir = 0.0;
    for i in 1..t.len() {
        let d = t[i] - t[i - 1];
        if d == 0.0 {
            continue;
        }
        if dir == 0.0 {
            dir = d.signum();
        } else if d.signum() != dir {
            return Err(PlotError::TimeOrder {
                file,
                line: lines[i],
                t: t[i],
            });
        }
    }
    if dir < 0.0 {
        t.reverse();
        for k in 0..2 {
            pos[k].reverse();
            vel[k].reverse();
        }
    }
    let [pp, pe] = pos;
    let mut traj = Trajectory::new(kind, t, pp, pe)?;
    if vel_cols.is_some() {
        let [vp, ve] = vel;
        traj = traj.with_velocities(vp, ve)?;
    }
    if let Some(m) = model {
        traj = traj.with_model(m);
    }
    Ok(traj)
}

fn shorten(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        let mut out: String = s.chars().take(n).collect();
        out.push_str("...");
        out
    }
}
