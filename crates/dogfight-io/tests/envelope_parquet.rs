//! `envelope.parquet` (feature `parquet`): read back with the parquet crate's own reader, it
//! holds envelope.csv's columns and cells exactly (typed, empty cells null); it is
//! Snappy-compressed, and the same solution gives the same bytes.
#![cfg(feature = "parquet")]

use dogfight_io::envelope::{job_from_toml, write_csv};
use dogfight_io::envelope_parquet::{parquet_type, write_parquet};
use parquet::basic::Compression;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;

const SCENARIO: &str = include_str!("data/envelope_small.toml");

#[test]
fn parquet_equals_the_csv_and_is_deterministic() {
    let job = job_from_toml(SCENARIO, "small.toml").unwrap();
    let s = job.problem.solve();
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.parquet"), dir.path().join("b.parquet"));
    assert_eq!(write_parquet(&a, &s).unwrap(), 12);
    write_parquet(&b, &s).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert!(!dir.path().join("a.parquet.tmp").exists());

    let mut csv = Vec::new();
    write_csv(&mut csv, &s).unwrap();
    let csv = String::from_utf8(csv).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();

    let reader = SerializedFileReader::new(std::fs::File::open(&a).unwrap()).unwrap();
    let meta = reader.metadata();
    assert_eq!(meta.file_metadata().num_rows(), 12);
    assert_eq!(meta.num_row_groups(), 1);
    for c in meta.row_group(0).columns() {
        assert_eq!(c.compression(), Compression::SNAPPY, "{}", c.column_path());
    }
    let got: Vec<Vec<(String, Field)>> = reader
        .get_row_iter(None)
        .unwrap()
        .map(|r| {
            r.unwrap()
                .get_column_iter()
                .map(|(k, v)| (k.clone(), v.clone()))
                .collect()
        })
        .collect();
    assert_eq!(got.len(), rows.len());
    let mut nulls = 0;
    for (row, want) in got.iter().zip(&rows) {
        let names: Vec<&str> = row.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(names, header);
        for (k, (name, field)) in row.iter().enumerate() {
            let cell = want[k];
            match field {
                Field::Null => {
                    assert_eq!(cell, "", "{name}");
                    nulls += 1;
                }
                Field::Double(v) => {
                    assert_eq!(parquet_type(name), "DOUBLE");
                    assert_eq!(
                        v.to_bits(),
                        cell.parse::<f64>().unwrap().to_bits(),
                        "{name}"
                    );
                }
                Field::Long(v) => {
                    assert_eq!(parquet_type(name), "INT64");
                    assert_eq!(*v, cell.parse::<i64>().unwrap(), "{name}");
                }
                Field::Str(v) => {
                    assert!(parquet_type(name).contains("UTF8"));
                    assert_eq!(v, cell, "{name}");
                }
                other => panic!("{name}: unexpected {other:?}"),
            }
        }
    }
    assert!(
        nulls > 0,
        "the slice has cells without a value: nulls were tested"
    );
}
