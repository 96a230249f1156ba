//! Parquet output of a finished sweep (feature `parquet`).

use std::fs::File;
use std::io;
use std::path::{Path, PathBuf};

use super::{io_err, SweepError};

/// Parquet column type of a sweep column, by name.
fn parquet_type(name: &str) -> &'static str {
    match name {
        "index" | "start" | "rhs_evaluations" => "INT64",
        "stop" | "pursuer" | "evader" | "outcome" | "backward_stop" => "BYTE_ARRAY (UTF8)",
        "started_inside" => "BOOLEAN",
        _ => "DOUBLE",
    }
}

/// Converts a finished sweep CSV (this module's journal) into a Parquet file with typed
/// columns (INT64 indices and counters, DOUBLE numbers, UTF8 names, BOOLEAN flags; empty cells
/// are nulls), readable by pandas, polars and DuckDB. Returns the number of rows. Values are
/// the CSV's exactly (shortest round-trip text parses back to the same f64).
pub fn csv_to_parquet(csv_path: &Path, out: &Path) -> Result<u64, SweepError> {
    use std::sync::Arc;

    use parquet::column::writer::ColumnWriter;
    use parquet::data_type::ByteArray;
    use parquet::file::properties::WriterProperties;
    use parquet::file::writer::SerializedFileWriter;
    use parquet::schema::parser::parse_message_type;

    let pq = |e: parquet::errors::ParquetError| io_err(out, io::Error::other(e.to_string()));
    let text = std::fs::read_to_string(csv_path).map_err(|e| io_err(csv_path, e))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let fields: Vec<String> = header
        .iter()
        .map(|h| match parquet_type(h).split_once(' ') {
            Some((physical, logical)) => format!("OPTIONAL {physical} {h} {logical};"),
            None => format!("OPTIONAL {} {h};", parquet_type(h)),
        })
        .collect();
    let schema =
        parse_message_type(&format!("message sweep {{ {} }}", fields.join(" "))).map_err(pq)?;
    let tmp = {
        let mut s = out.as_os_str().to_owned();
        s.push(".tmp");
        PathBuf::from(s)
    };
    let file = File::create(&tmp).map_err(|e| io_err(&tmp, e))?;
    let props = Arc::new(WriterProperties::builder().build());
    let mut w = SerializedFileWriter::new(file, Arc::new(schema), props).map_err(pq)?;
    const GROUP: usize = 1 << 16;
    for group in rows.chunks(GROUP) {
        let mut rg = w.next_row_group().map_err(pq)?;
        let mut k = 0;
        while let Some(mut col) = rg.next_column().map_err(pq)? {
            let cells: Vec<&str> = group
                .iter()
                .map(|r| r.get(k).copied().unwrap_or(""))
                .collect();
            let def: Vec<i16> = cells.iter().map(|c| i16::from(!c.is_empty())).collect();
            let present = cells.iter().filter(|c| !c.is_empty());
            let bad = |c: &str| {
                io_err(
                    csv_path,
                    io::Error::other(format!(
                        "column {}: '{c}' is not a {}",
                        header[k],
                        parquet_type(header[k])
                    )),
                )
            };
            match col.untyped() {
                ColumnWriter::Int64ColumnWriter(cw) => {
                    let v: Vec<i64> = present
                        .map(|c| c.parse().map_err(|_| bad(c)))
                        .collect::<Result<_, _>>()?;
                    cw.write_batch(&v, Some(&def), None).map_err(pq)?;
                }
                ColumnWriter::DoubleColumnWriter(cw) => {
                    let v: Vec<f64> = present
                        .map(|c| c.parse().map_err(|_| bad(c)))
                        .collect::<Result<_, _>>()?;
                    cw.write_batch(&v, Some(&def), None).map_err(pq)?;
                }
                ColumnWriter::BoolColumnWriter(cw) => {
                    let v: Vec<bool> = present
                        .map(|c| c.parse().map_err(|_| bad(c)))
                        .collect::<Result<_, _>>()?;
                    cw.write_batch(&v, Some(&def), None).map_err(pq)?;
                }
                ColumnWriter::ByteArrayColumnWriter(cw) => {
                    let v: Vec<ByteArray> = present.map(|c| ByteArray::from(*c)).collect();
                    cw.write_batch(&v, Some(&def), None).map_err(pq)?;
                }
                _ => unreachable!("only the four types above are in the schema"),
            }
            col.close().map_err(pq)?;
            k += 1;
        }
        rg.close().map_err(pq)?;
    }
    w.close().map_err(pq)?;
    std::fs::rename(&tmp, out).map_err(|e| io_err(out, e))?;
    Ok(rows.len() as u64)
}
