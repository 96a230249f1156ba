//! `envelope.parquet` (`dogfight envelope --parquet`, feature `parquet`): the rows and columns
//! of `envelope.csv` ([`crate::envelope::write_csv`]) as typed Parquet columns: INT64
//! `folds` and `wave`, UTF8 names (`class`, `method`, `reason`, `capturing_law`), DOUBLE
//! otherwise; empty cells are nulls. Values are the CSV's exactly (its shortest round-trip
//! text parses back to the same f64). Snappy-compressed, one row group, no timestamps: the
//! same solution gives the same bytes.

use std::path::Path;

use dogfight_core::study::envelope::EnvelopeSolution;

/// Parquet output is built in (the `parquet` feature).
pub const AVAILABLE: bool = cfg!(feature = "parquet");

/// Why Parquet output is not available, for the CLI's error.
pub const UNAVAILABLE: &str = "Parquet output needs the `parquet` feature (cargo build --release -p dogfight-cli --features parquet)";

/// The Parquet type of a column of `envelope.csv`, by name.
pub fn parquet_type(name: &str) -> &'static str {
    match name {
        "folds" | "wave" => "INT64",
        "class" | "method" | "reason" | "capturing_law" => "BYTE_ARRAY (UTF8)",
        _ => "DOUBLE",
    }
}

/// Writes `path` (through `path.tmp`, renamed when complete); returns the number of rows.
pub fn write_parquet(path: &Path, s: &EnvelopeSolution) -> std::io::Result<u64> {
    let mut csv = Vec::new();
    crate::envelope::write_csv(&mut csv, s).map_err(std::io::Error::other)?;
    csv_bytes_to_parquet(&csv, path)
}

#[cfg(not(feature = "parquet"))]
fn csv_bytes_to_parquet(_csv: &[u8], _path: &Path) -> std::io::Result<u64> {
    Err(std::io::Error::new(
        std::io::ErrorKind::Unsupported,
        UNAVAILABLE,
    ))
}

#[cfg(feature = "parquet")]
fn csv_bytes_to_parquet(csv: &[u8], path: &Path) -> std::io::Result<u64> {
    use std::io;
    use std::path::PathBuf;
    use std::sync::Arc;

    use parquet::basic::Compression;
    use parquet::column::writer::ColumnWriter;
    use parquet::data_type::ByteArray;
    use parquet::file::properties::WriterProperties;
    use parquet::file::writer::SerializedFileWriter;

    let pq = |e: parquet::errors::ParquetError| io::Error::other(e.to_string());
    let mut reader = csv::Reader::from_reader(csv);
    let header: Vec<String> = reader
        .headers()
        .map_err(io::Error::other)?
        .iter()
        .map(str::to_string)
        .collect();
    let rows: Vec<csv::StringRecord> = reader
        .records()
        .collect::<Result<_, _>>()
        .map_err(io::Error::other)?;
    let schema = schema(&header).map_err(pq)?;
    let tmp = {
        let mut s = path.as_os_str().to_owned();
        s.push(".tmp");
        PathBuf::from(s)
    };
    let file = std::fs::File::create(&tmp)?;
    let props = Arc::new(
        WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .build(),
    );
    let mut w = SerializedFileWriter::new(file, Arc::new(schema), props).map_err(pq)?;
    let mut rg = w.next_row_group().map_err(pq)?;
    let mut k = 0;
    while let Some(mut col) = rg.next_column().map_err(pq)? {
        let cells: Vec<&str> = rows.iter().map(|r| r.get(k).unwrap_or("")).collect();
        let def: Vec<i16> = cells.iter().map(|c| i16::from(!c.is_empty())).collect();
        let present = cells.iter().filter(|c| !c.is_empty());
        let bad = |c: &str| {
            io::Error::other(format!(
                "column {}: '{c}' is not a {}",
                header[k],
                parquet_type(&header[k])
            ))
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
            ColumnWriter::ByteArrayColumnWriter(cw) => {
                let v: Vec<ByteArray> = present.map(|c| ByteArray::from(*c)).collect();
                cw.write_batch(&v, Some(&def), None).map_err(pq)?;
            }
            _ => unreachable!("only the three types above are in the schema"),
        }
        col.close().map_err(pq)?;
        k += 1;
    }
    rg.close().map_err(pq)?;
    w.close().map_err(pq)?;
    std::fs::rename(&tmp, path)?;
    Ok(rows.len() as u64)
}

/// The schema: an OPTIONAL column of [`parquet_type`] per CSV column, named as in the CSV
/// (built, not parsed: names such as `law_pure-pursuit` are no identifiers).
#[cfg(feature = "parquet")]
fn schema(names: &[String]) -> parquet::errors::Result<parquet::schema::types::Type> {
    use parquet::basic::{ConvertedType, Repetition, Type as Physical};
    use parquet::schema::types::Type;
    use std::sync::Arc;
    let fields: Vec<Arc<Type>> = names
        .iter()
        .map(|name| {
            let (physical, utf8) = match parquet_type(name) {
                "INT64" => (Physical::INT64, false),
                "DOUBLE" => (Physical::DOUBLE, false),
                _ => (Physical::BYTE_ARRAY, true),
            };
            let b =
                Type::primitive_type_builder(name, physical).with_repetition(Repetition::OPTIONAL);
            let b = if utf8 {
                b.with_converted_type(ConvertedType::UTF8)
            } else {
                b
            };
            b.build().map(Arc::new)
        })
        .collect::<Result<_, _>>()?;
    Type::group_type_builder("envelope")
        .with_fields(fields)
        .build()
}
