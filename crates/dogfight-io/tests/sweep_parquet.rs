//! Parquet output of sweeps (feature `parquet`): typed columns, nulls for empty cells, and
//! values equal to the CSV's, read back with the parquet crate's own reader.
#![cfg(feature = "parquet")]

use dogfight_io::sweep::{csv_to_parquet, Journal};
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;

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
