//! Helpers shared by the command-line tests.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the `dogfight` binary in the workspace root.
pub fn dogfight(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dogfight"))
        .args(args)
        .current_dir(workspace())
        .output()
        .expect("run dogfight")
}

/// The workspace root (where `examples/` is).
pub fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts a clean failure on bad input: exit code 2, exactly one line on stderr containing
/// `needle`, no panic, nothing on stdout.
pub fn assert_bad_input(args: &[&str], needle: &str) {
    let o = dogfight(args);
    let err = stderr(&o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{args:?}: exit {:?}, stderr {err}",
        o.status
    );
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: not one line: {err}"
    );
    assert!(err.contains(needle), "{args:?}: '{err}' lacks '{needle}'");
    assert!(o.stdout.is_empty(), "{args:?}: printed to stdout on error");
}

/// The path as text.
pub fn s(p: &std::path::Path) -> &str {
    p.to_str().unwrap()
}

/// Asserts a clean failure with `code`: one line on stderr containing `needle`, no panic.
pub fn assert_fails(o: &Output, code: i32, needle: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(code), "exit {:?}: {err}", o.status);
    assert!(!err.contains("panicked"), "panicked: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "not one line: {err}");
    assert!(err.len() <= 320, "too long ({}): {err}", err.len());
    assert!(err.contains(needle), "'{err}' lacks '{needle}'");
}

/// Writes `text` to `dir/name`.
pub fn write(dir: &std::path::Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}
