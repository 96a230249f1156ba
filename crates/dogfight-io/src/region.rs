//! The flags of `capture-region` validated into the core's [`RegionConfig`] once, with the
//! errors under the flags' names (`--dt`, `--grid`, ...).

use dogfight_core::error::Error;
use dogfight_core::kind::Axis;
use dogfight_core::study::capture_region::{run_forces, RegionConfig};
use dogfight_core::GameParams;

/// What the command line gives `capture-region`.
#[derive(Debug, Clone, PartialEq)]
pub struct RegionFlags {
    /// `--fp`, ft/s^2.
    pub fp: Option<f64>,
    /// `--fe`, ft/s^2.
    pub fe: Option<f64>,
    /// `--ratio` F_P / F_E.
    pub ratio: Option<f64>,
    /// `--run` N (1-4).
    pub run: Option<usize>,
    /// `--radius` R, ft.
    pub radius: f64,
    /// `--grid` RHO,VR,VT (each MIN:MAX:N or one value).
    pub grid: String,
    /// `--verify`: starts per side and range.
    pub verify: usize,
    /// `--offsets`, ft/s.
    pub offsets: Vec<f64>,
    /// `--dt`, s.
    pub dt: f64,
}

/// The default F_E of `--ratio`: the evader of Runs 1-3.
pub fn default_fe() -> f64 {
    run_forces(&GameParams::default(), 0)[1]
}

/// A core field's name as a flag: `dt` -> `--dt`; the grid's axes keep theirs
/// (`grid.rho`).
fn flag(field: &str) -> String {
    match field {
        "dt" | "verify" | "offsets" | "grid" | "radius" => format!("--{field}"),
        other => other.to_string(),
    }
}

impl RegionFlags {
    /// [F_P, F_E] from exactly one of `--fp` with `--fe`, `--ratio` (optionally with
    /// `--fe`), `--run`.
    pub fn forces(&self) -> Result<[f64; 2], Error> {
        let params = GameParams::default();
        match (self.fp, self.fe, self.ratio, self.run) {
            (None, None, None, Some(n)) => {
                if !(1..=4).contains(&n) {
                    return Err(Error::field(
                        "--run",
                        format!("must be 1, 2, 3 or 4, got {n}"),
                    ));
                }
                Ok(run_forces(&params, n - 1))
            }
            (Some(fp), Some(fe), None, None) => Ok([fp, fe]),
            (None, fe, Some(k), None) => {
                if !(k.is_finite() && k > 0.0) {
                    return Err(Error::field(
                        "--ratio",
                        format!(
                            "must be a positive number, got {}",
                            dogfight_core::error::num(k)
                        ),
                    ));
                }
                let fe = fe.unwrap_or_else(default_fe);
                Ok([k * fe, fe])
            }
            (None, None, None, None) => Err(Error::field(
                "forces",
                "give --fp F --fe F, --ratio K [--fe F], or --run N",
            )),
            _ => Err(Error::field(
                "forces",
                "give exactly one of: --fp with --fe, --ratio (optionally with --fe), --run",
            )),
        }
    }

    /// The grid's three axes from `--grid`.
    pub fn axes(&self) -> Result<[Axis; 3], Error> {
        let parts: Vec<&str> = self.grid.split(',').collect();
        if parts.len() != 3 {
            return Err(Error::field(
                "--grid",
                format!(
                    "'{}' is not RHO,VR,VT (each MIN:MAX:N or one value)",
                    self.grid
                ),
            ));
        }
        Ok([
            Axis::parse("grid.rho", parts[0])?,
            Axis::parse("grid.vr", parts[1])?,
            Axis::parse("grid.vt", parts[2])?,
        ])
    }

    /// Every flag checked, before any work: the problem of [`region`](dogfight_core::study::capture_region::region).
    pub fn resolve(&self) -> Result<RegionConfig, Error> {
        let cfg = RegionConfig {
            forces: self.forces()?,
            radius: self.radius,
            axes: self.axes()?,
            per_rho: self.verify,
            offsets: self.offsets.clone(),
            dt: self.dt,
        };
        cfg.validate().map_err(|e| e.with_field_name(flag))?;
        Ok(cfg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flags() -> RegionFlags {
        RegionFlags {
            fp: None,
            fe: None,
            ratio: None,
            run: Some(2),
            radius: 5000.0,
            grid: "6000:30000:5,-3000:1000:21,0:3000:11".into(),
            verify: 3,
            offsets: vec![10.0, 1.0],
            dt: 0.01,
        }
    }

    #[test]
    fn flags_resolve_into_the_region_and_name_the_flag_when_wrong() {
        let cfg = flags().resolve().unwrap();
        assert_eq!(cfg.forces, run_forces(&GameParams::default(), 1));
        assert_eq!(cfg.axes[1].n, 21);
        let bad = |f: fn(&mut RegionFlags), needle: &str| {
            let mut a = flags();
            f(&mut a);
            let e = a.resolve().unwrap_err().to_string();
            assert!(e.starts_with(needle), "{e} does not start with {needle}");
        };
        bad(|a| a.dt = 1e-7, "--dt: must be between");
        bad(|a| a.verify = 1000, "--verify: at most");
        bad(|a| a.offsets = vec![-1.0], "--offsets: every offset");
        bad(
            |a| a.grid = "6000:30000:4294967296,-3000:1000:4294967296,0".into(),
            "--grid: 4294967296 x 4294967296 x 1",
        );
        bad(
            |a| a.grid = "0:30000:5,-3000:1000:3,0".into(),
            "grid.rho: must be positive",
        );
        bad(|a| a.grid = "1,2".into(), "--grid: '1,2' is not");
        bad(|a| a.run = Some(5), "--run: must be 1, 2, 3 or 4");
        bad(|a| a.ratio = Some(2.0), "forces: give exactly one of");
    }
}
