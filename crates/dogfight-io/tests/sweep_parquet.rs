//! Parquet output of sweeps (feature `parquet`): typed columns, nulls for empty cells,
//! values equal to the CSV's, read back with the parquet crate's own reader; streamed in
//! row groups of bounded size, compressed, and the same bytes every time.
#![cfg(feature = "parquet")]

use std::path::Path;

use dogfight_io::sweep::{csv_to_parquet, journal_to_parquet, Disk, Journal, ROW_GROUP_ROWS};
use parquet::basic::{Compression, Encoding};
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;

/// Every row of a Parquet file, as (column name, value) pairs.
fn read_back(path: &Path) -> Vec<Vec<(String, Field)>> {
    let reader = SerializedFileReader::new(std::fs::File::open(path).unwrap()).unwrap();
    reader
        .get_row_iter(None)
        .unwrap()
        .map(|r| {
            r.unwrap()
                .get_column_iter()
                .map(|(k, v)| (k.clone(), v.clone()))
                .collect()
        })
        .collect()
}

/// True when the Parquet value is the CSV cell: a null for an empty cell, the same integer,
/// flag or text, the same f64 bit for bit.
fn same(cell: &str, v: &Field) -> bool {
    match v {
        Field::Null => cell.is_empty(),
        Field::Long(x) => cell.parse::<i64>().ok() == Some(*x),
        Field::Bool(x) => cell.parse::<bool>().ok() == Some(*x),
        Field::Str(x) => cell == x,
        Field::Double(x) => cell.parse::<f64>().ok().map(f64::to_bits) == Some(x.to_bits()),
        _ => false,
    }
}

/// A journal of `n` rows with the columns and kinds of a sweep: integers, doubles from tiny to
/// huge of both signs, nulls, UTF8 (one with a comma, so quoted) and flags.
fn journal(dir: &Path, n: u64) -> std::path::PathBuf {
    let csv = dir.join("rows.csv");
    let header = "index,s1,stop,p_x,started_inside,outcome,rhs_evaluations";
    let mut j = Journal::open(&csv, header, serde_json::json!({"t": n}), 0..n, false).unwrap();
    let mut text = String::new();
    let mut x = 0x9e37_79b9_7f4a_7c15u64;
    for i in 0..n {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let v = f64::from_bits(x >> 2) * if x & 1 == 1 { -1.0 } else { 1.0 };
        let v = if v.is_finite() { v } else { i as f64 * 0.1 };
        let null = i % 7 == 3;
        let cell = |s: String| if null { String::new() } else { s };
        text.push_str(&format!(
            "{i},{},{},{},{},{},{}\n",
            cell(format!("{}", 700.0 + (x % 700_000) as f64 / 1000.0)),
            ["completed", "max_speed", "no_usable_draw"][(x % 3) as usize],
            cell(format!("{v:?}")),
            cell(format!("{}", x & 2 == 2)),
            if i % 5 == 0 {
                "\"law failed: a, b\""
            } else {
                "captured"
            },
            x % 5000,
        ));
    }
    j.append(&text, n).unwrap();
    j.finish().unwrap();
    csv
}

#[test]
fn parquet_is_streamed_in_bounded_compressed_row_groups_equal_to_the_csv() {
    let dir = tempfile::tempdir().unwrap();
    let n = 1000u64;
    let csv = journal(dir.path(), n);
    let out = dir.path().join("rows.parquet");
    let group = 64;
    assert_eq!(
        journal_to_parquet(&Disk::real(), &csv, &out, group).unwrap(),
        n
    );

    // Several row groups, none over the bound: the rows were not held whole.
    let reader = SerializedFileReader::new(std::fs::File::open(&out).unwrap()).unwrap();
    let meta = reader.metadata();
    let groups = meta.row_groups();
    assert_eq!(groups.len() as u64, n.div_ceil(group as u64));
    assert!(groups.iter().all(|g| g.num_rows() <= group as i64));
    assert_eq!(groups.iter().map(|g| g.num_rows()).sum::<i64>(), n as i64);
    // Every column chunk compressed with Snappy; the doubles byte-stream-split.
    for g in groups {
        for c in g.columns() {
            assert_eq!(c.compression(), Compression::SNAPPY, "{}", c.column_path());
            let split = c.encodings().any(|e| e == Encoding::BYTE_STREAM_SPLIT);
            assert_eq!(
                split,
                c.column_type() == parquet::basic::Type::DOUBLE,
                "{}",
                c.column_path()
            );
        }
    }
    // Nothing that changes from run to run in the footer.
    assert!(meta.file_metadata().key_value_metadata().is_none());
    assert!(meta
        .file_metadata()
        .created_by()
        .is_some_and(|c| c.starts_with("parquet-rs version")));

    // The rows read back are the CSV's, cell for cell.
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut rd = csv::Reader::from_reader(text.as_bytes());
    let names: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
    let records: Vec<csv::StringRecord> = rd.records().map(Result::unwrap).collect();
    let got = read_back(&out);
    assert_eq!(got.len(), records.len());
    for (row, rec) in got.iter().zip(&records) {
        let keys: Vec<&String> = row.iter().map(|(k, _)| k).collect();
        assert_eq!(keys, names.iter().collect::<Vec<_>>());
        for ((k, v), cell) in row.iter().zip(rec.iter()) {
            assert!(same(cell, v), "{k}: CSV {cell:?}, Parquet {v:?}");
        }
    }

    // The same bytes again; and with the default group size, one group for these rows.
    let again = dir.path().join("again.parquet");
    journal_to_parquet(&Disk::real(), &csv, &again, group).unwrap();
    assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(&again).unwrap());
    let whole = dir.path().join("whole.parquet");
    csv_to_parquet(&csv, &whole).unwrap();
    let r = SerializedFileReader::new(std::fs::File::open(&whole).unwrap()).unwrap();
    assert_eq!(r.metadata().row_groups().len(), 1);
    assert!(n < ROW_GROUP_ROWS as u64);
    assert!(!dir.path().join("whole.parquet.tmp").exists());
}

#[test]
fn csv_journal_converts_to_typed_parquet() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("rows.csv");
    let header = "index,s1,stop,p_x,started_inside,rhs_evaluations";
    let mut j = Journal::open(&csv, header, serde_json::json!({"t": 1}), 0..3, false).unwrap();
    let rows = "0,1200.5,completed,-5533.603340388903,false,398\n\
                1,,no_usable_draw,,,0\n\
                2,0.1,max_speed,0.000000000031868729877260193,true,12\n";
    j.append(rows, 3).unwrap();
    j.finish().unwrap();
    let out = dir.path().join("rows.parquet");
    assert_eq!(csv_to_parquet(&csv, &out).unwrap(), 3);

    let reader = SerializedFileReader::new(std::fs::File::open(&out).unwrap()).unwrap();
    assert_eq!(reader.metadata().file_metadata().num_rows(), 3);
    let got = read_back(&out);
    let names: Vec<&str> = got[0].iter().map(|(k, _)| k.as_str()).collect();
    assert_eq!(names.join(","), header);
    assert_eq!(got[0][0].1, Field::Long(0));
    assert_eq!(got[0][1].1, Field::Double(1200.5));
    assert_eq!(got[0][2].1, Field::Str("completed".into()));
    assert_eq!(got[0][3].1, Field::Double(-5533.603340388903));
    assert_eq!(got[0][4].1, Field::Bool(false));
    assert_eq!(got[0][5].1, Field::Long(398));
    // Empty cells are nulls.
    assert_eq!(got[1][1].1, Field::Null);
    assert_eq!(got[1][3].1, Field::Null);
    assert_eq!(got[1][4].1, Field::Null);
    // Exactly the CSV's value, bit for bit.
    match &got[2][3].1 {
        Field::Double(x) => assert_eq!(x.to_bits(), 3.1868729877260193e-11f64.to_bits()),
        other => panic!("{other:?}"),
    }
    assert_eq!(got[2][4].1, Field::Bool(true));
}

#[test]
fn a_malformed_cell_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("bad.csv");
    std::fs::write(&csv, "index,s1\n0,abc\n").unwrap();
    let e = csv_to_parquet(&csv, &dir.path().join("bad.parquet")).unwrap_err();
    assert!(e.to_string().contains("column s1: 'abc'"), "{e}");
}
