//! The command line's errors and their exit codes: 2 for bad input (found before any work
//! starts), 1 for a failure while running or a command that found no answer.

use std::fmt;

/// Why a command failed.
#[derive(Debug)]
pub enum CliError {
    /// Bad input: a flag, a file or a value out of range (exit 2).
    Usage(String),
    /// The command ran and printed its answer, and there is none (exit 1): `solve`.
    NoSolution(String),
    /// Something failed while running, e.g. writing a file (exit 1).
    Failure(anyhow::Error),
}

/// A command's result.
pub type Result<T> = std::result::Result<T, CliError>;

impl CliError {
    /// A usage error with this message.
    pub fn usage(e: impl fmt::Display) -> CliError {
        CliError::Usage(e.to_string())
    }

    /// The process exit code.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Usage(_) => 2,
            CliError::NoSolution(_) | CliError::Failure(_) => 1,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Usage(m) | CliError::NoSolution(m) => f.write_str(m),
            CliError::Failure(e) => {
                // The chain, each cause once: an error whose message already shows its cause
                // (thiserror's "{path}: {source}") is not followed by it again.
                let mut text = e.to_string();
                for cause in e.chain().skip(1).map(|c| c.to_string()) {
                    if !text.contains(&cause) {
                        text = format!("{text}: {cause}");
                    }
                }
                f.write_str(&text)
            }
        }
    }
}

impl std::error::Error for CliError {}

/// An `anyhow` error keeps its kind when it wraps a `CliError` (under any context), and its
/// whole message either way.
impl From<anyhow::Error> for CliError {
    fn from(e: anyhow::Error) -> CliError {
        match e.downcast_ref::<CliError>() {
            Some(CliError::Usage(_)) => CliError::Usage(format!("{e:#}")),
            Some(CliError::NoSolution(_)) => CliError::NoSolution(format!("{e:#}")),
            _ => CliError::Failure(e),
        }
    }
}

/// A refused output is bad input (exit 2); a failed write, a failure while running (exit 1).
impl From<dogfight_io::files::FileError> for CliError {
    fn from(e: dogfight_io::files::FileError) -> CliError {
        match e {
            dogfight_io::files::FileError::Refused(m) => CliError::Usage(m),
            failed => CliError::Failure(failed.into()),
        }
    }
}

impl From<serde_json::Error> for CliError {
    fn from(e: serde_json::Error) -> CliError {
        CliError::Failure(e.into())
    }
}

/// A usage error as an `anyhow::Error`, for the commands that still return `anyhow::Result`
/// (`reproduce`, `capture-region`); to go once they return [`Result`].
pub(crate) fn usage(e: impl fmt::Display) -> anyhow::Error {
    anyhow::Error::new(CliError::usage(e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use anyhow::Context;

    #[test]
    fn exit_codes_survive_anyhow_and_context() {
        let e: anyhow::Result<()> = Err(usage("terminal.s2: not a number"));
        let e = CliError::from(e.context("--scenario x.toml").unwrap_err());
        assert_eq!(e.exit_code(), 2);
        assert_eq!(
            e.to_string(),
            "--scenario x.toml: terminal.s2: not a number"
        );
        let e = CliError::from(anyhow::anyhow!("disk full").context("writing out.csv"));
        assert_eq!(e.exit_code(), 1);
        assert_eq!(e.to_string(), "writing out.csv: disk full");
        // A message that shows its source already does not repeat it.
        #[derive(Debug)]
        struct Shows(std::io::Error);
        impl fmt::Display for Shows {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "out.csv: {}", self.0)
            }
        }
        impl std::error::Error for Shows {
            fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
                Some(&self.0)
            }
        }
        let full = std::io::Error::other("No space left on device");
        let e = CliError::Failure(anyhow::Error::new(Shows(full)).context("--out"));
        assert_eq!(e.to_string(), "--out: out.csv: No space left on device");
        let e = CliError::from(anyhow::Error::new(CliError::NoSolution(
            "no solution".into(),
        )));
        assert_eq!(e.exit_code(), 1);
        assert!(matches!(e, CliError::NoSolution(_)));
    }
}
