//! Parquet output of a finished sweep (feature `parquet`): the complete CSV journal is read a
//! row at a time and written a row group at a time, so memory is bounded by one row group
//! whatever the number of rows.

use std::fs::File;
use std::io;
use std::path::Path;
use std::sync::Arc;

use parquet::basic::Compression;
use parquet::column::writer::ColumnWriter;
use parquet::data_type::ByteArray;
use parquet::errors::ParquetError;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::parser::parse_message_type;

use super::{io_err, tmp_path, Disk, SweepError};

/// Rows per row group of the Parquet output. A group is held in memory while it is written
/// (about 10 B per cell: 8 for the value, 2 for its definition level, so about 9 MB for the
/// 27 columns of `sweep backward`), which bounds the conversion's memory whatever the number
/// of rows; 32,768 rows keep groups large enough for column statistics and dictionary
/// encoding to pay off in pandas, polars and DuckDB.
pub const ROW_GROUP_ROWS: usize = 32_768;

/// Parquet column type of a sweep column, by name.
fn parquet_type(name: &str) -> &'static str {
    match name {
        "index" | "start" | "rhs_evaluations" => "INT64",
        "stop" | "pursuer" | "evader" | "outcome" | "backward_stop" => "BYTE_ARRAY (UTF8)",
        "started_inside" => "BOOLEAN",
        _ => "DOUBLE",
    }
}

/// The cells of one column of the row group being built.
enum Cells {
    Int(Vec<i64>),
    Double(Vec<f64>),
    Bool(Vec<bool>),
    Text(Vec<ByteArray>),
}

struct Column {
    name: String,
    /// Definition levels: 1 for a value, 0 for a null (an empty cell).
    def: Vec<i16>,
    cells: Cells,
}

impl Column {
    fn new(name: &str) -> Column {
        let cells = match parquet_type(name) {
            "INT64" => Cells::Int(Vec::new()),
            "BOOLEAN" => Cells::Bool(Vec::new()),
            "DOUBLE" => Cells::Double(Vec::new()),
            _ => Cells::Text(Vec::new()),
        };
        Column {
            name: name.to_string(),
            def: Vec::new(),
            cells,
        }
    }

    /// Adds one cell; `Err` when it is not of the column's type.
    fn push(&mut self, cell: &str) -> Result<(), ()> {
        self.def.push(i16::from(!cell.is_empty()));
        if cell.is_empty() {
            return Ok(());
        }
        match &mut self.cells {
            Cells::Int(v) => v.push(cell.parse().map_err(|_| ())?),
            Cells::Double(v) => v.push(cell.parse().map_err(|_| ())?),
            Cells::Bool(v) => v.push(cell.parse().map_err(|_| ())?),
            Cells::Text(v) => v.push(ByteArray::from(cell)),
        }
        Ok(())
    }

    fn clear(&mut self) {
        self.def.clear();
        match &mut self.cells {
            Cells::Int(v) => v.clear(),
            Cells::Double(v) => v.clear(),
            Cells::Bool(v) => v.clear(),
            Cells::Text(v) => v.clear(),
        }
    }
}

/// Converts a finished sweep CSV (this module's journal) into a Parquet file with typed
/// columns (INT64 indices and counters, DOUBLE numbers, UTF8 names, BOOLEAN flags; empty cells
/// are nulls), readable by pandas, polars and DuckDB, in row groups of [`ROW_GROUP_ROWS`]
/// rows. Returns the number of rows. See [`journal_to_parquet`].
pub fn csv_to_parquet(csv_path: &Path, out: &Path) -> Result<u64, SweepError> {
    journal_to_parquet(&Disk::real(), csv_path, out, ROW_GROUP_ROWS)
}

/// [`csv_to_parquet`] on `disk`, `group_rows` rows per row group (at least 1).
///
/// The journal is read a row at a time and each row group is written as soon as it is full,
/// so memory does not grow with the number of rows. Values are the CSV's exactly (shortest
/// round-trip text parses back to the same f64); DOUBLE columns are BYTE_STREAM_SPLIT
/// encoded (read by pyarrow, polars and DuckDB). The pages are compressed with Snappy: the
/// `snap` crate is pure Rust (zstd, which compresses more, needs a C build of libzstd), and
/// Snappy is Parquet's customary codec, read by every Parquet reader. The bytes depend only
/// on the journal: no timestamps, no thread count (the file is written on one thread, in
/// row order). The file is written to `out.tmp`, synced and renamed, so a failure (a full
/// disk) never leaves a partial `out`.
pub fn journal_to_parquet(
    disk: &Disk,
    csv_path: &Path,
    out: &Path,
    group_rows: usize,
) -> Result<u64, SweepError> {
    let group_rows = group_rows.max(1);
    let tmp = tmp_path(out);
    let pq = |e: ParquetError| io_err(out, plain(e));
    let input = File::open(csv_path).map_err(|e| io_err(csv_path, e))?;
    let mut rd = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(io::BufReader::new(input));
    let csv_err = |e: csv::Error| io_err(csv_path, io::Error::other(e.to_string()));
    let header: Vec<String> = rd
        .headers()
        .map_err(csv_err)?
        .iter()
        .map(str::to_string)
        .collect();
    if header.iter().all(|h| h.is_empty()) {
        return Err(io_err(csv_path, io::Error::other("has no header line")));
    }
    let fields: Vec<String> = header
        .iter()
        .map(|h| match parquet_type(h).split_once(' ') {
            Some((physical, logical)) => format!("OPTIONAL {physical} {h} {logical};"),
            None => format!("OPTIONAL {} {h};", parquet_type(h)),
        })
        .collect();
    let schema =
        parse_message_type(&format!("message sweep {{ {} }}", fields.join(" "))).map_err(pq)?;
    let file = File::create(&tmp).map_err(|e| io_err(&tmp, e))?;
    // DOUBLE columns byte-stream-split (the k-th bytes of all values together, so that
    // Snappy finds the runs of signs and exponents): 200,000 rows of `sweep backward` take
    // 33.8 MB instead of 44.7 MB with dictionaries (46.4 MB uncompressed); the sweep's
    // doubles are nearly all distinct, so dictionaries do not pay for them.
    let mut props = WriterProperties::builder().set_compression(Compression::SNAPPY);
    for h in header.iter().filter(|h| parquet_type(h) == "DOUBLE") {
        let c = parquet::schema::types::ColumnPath::from(h.as_str());
        props = props
            .set_column_dictionary_enabled(c.clone(), false)
            .set_column_encoding(c, parquet::basic::Encoding::BYTE_STREAM_SPLIT);
    }
    let props = props.build();
    let mut w = SerializedFileWriter::new(disk.writer(file), Arc::new(schema), Arc::new(props))
        .map_err(pq)?;
    let mut columns: Vec<Column> = header.iter().map(|h| Column::new(h)).collect();
    let mut record = csv::StringRecord::new();
    let (mut rows, mut in_group) = (0u64, 0usize);
    loop {
        let more = rd.read_record(&mut record).map_err(csv_err)?;
        if more {
            for (col, cell) in columns.iter_mut().zip(record.iter()) {
                col.push(cell).map_err(|()| {
                    let shown: String = cell.chars().take(40).collect();
                    let reason = format!(
                        "row {rows}, column {}: '{shown}' is not a {}",
                        col.name,
                        parquet_type(&col.name)
                    );
                    io_err(csv_path, io::Error::other(reason))
                })?;
            }
            rows += 1;
            in_group += 1;
        }
        if in_group > 0 && (in_group == group_rows || !more) {
            write_group(&mut w, &mut columns).map_err(pq)?;
            in_group = 0;
        }
        if !more {
            break;
        }
    }
    let file = w.into_inner().map_err(pq)?.into_inner();
    file.sync_all().map_err(|e| io_err(&tmp, e))?;
    std::fs::rename(&tmp, out).map_err(|e| io_err(out, e))?;
    Ok(rows)
}

/// The I/O error inside a Parquet error (a full disk reads "No space left on device", not
/// "External: ..."), else the Parquet error's text.
fn plain(e: ParquetError) -> io::Error {
    match e {
        ParquetError::External(b) => match b.downcast::<io::Error>() {
            Ok(io) => *io,
            Err(b) => io::Error::other(b.to_string()),
        },
        other => io::Error::other(other.to_string()),
    }
}

/// Writes the buffered cells as one row group, and empties the buffers.
fn write_group<W: io::Write + Send>(
    w: &mut SerializedFileWriter<W>,
    columns: &mut [Column],
) -> parquet::errors::Result<()> {
    let mut rg = w.next_row_group()?;
    for c in columns.iter_mut() {
        let mut col = rg
            .next_column()?
            .expect("one column writer per header column");
        let def = Some(&c.def[..]);
        match (col.untyped(), &c.cells) {
            (ColumnWriter::Int64ColumnWriter(cw), Cells::Int(v)) => cw.write_batch(v, def, None),
            (ColumnWriter::DoubleColumnWriter(cw), Cells::Double(v)) => {
                cw.write_batch(v, def, None)
            }
            (ColumnWriter::BoolColumnWriter(cw), Cells::Bool(v)) => cw.write_batch(v, def, None),
            (ColumnWriter::ByteArrayColumnWriter(cw), Cells::Text(v)) => {
                cw.write_batch(v, def, None)
            }
            _ => unreachable!("the schema and the buffers come from the same parquet_type"),
        }?;
        col.close()?;
        c.clear();
    }
    rg.close()?;
    Ok(())
}
