//! The files of the game of kind: classification.csv, surfaces.csv, verify.csv,
//! level_set.csv, summary.json and the pictures (SVG, PNG).

use std::fmt::Write as _;

use dogfight_core::kind::level_set::LevelSet;
use dogfight_core::kind::verify::Verification;
use dogfight_core::study::capture_region::{CaptureRegion, LevelSetAgreement, OverlayRun, Region};
use serde_json::{json, Value};

use super::charts::{overlay_charts, region_charts};
use super::{agreement_text, overlay_lines};
use crate::plot::region::{render_chart_svg, Chart};
use crate::report::{png_of, File, ReportError};

fn or_empty(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| x.to_string())
}

/// classification.csv: every start with its class, roots and (D <= 0) capture margin.
pub fn classification_csv(region: &Region) -> String {
    let mut csv = String::from(
        "rho,v_r,v_t,class,valid_positive,value,capture_margin,tangency,root1,root2,root3,root4\n",
    );
    for s in &region.slices {
        for c in &s.cells {
            let roots: Vec<String> = (0..4)
                .map(|i| or_empty(c.class.roots.as_slice().get(i).copied()))
                .collect();
            let margin = or_empty(c.margin.filter(|m| m.is_finite()));
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{margin},{},{}",
                s.rho,
                c.state.v_r,
                c.state.v_t,
                c.class.class.name(),
                c.class.valid_positive,
                or_empty(c.class.value),
                c.class.tangency.map_or("", |t| t.name()),
                roots.join(",")
            );
        }
    }
    csv
}

/// surfaces.csv: the double-root curves.
pub fn surfaces_csv(region: &Region) -> String {
    let mut csv = String::from("rho,tau,v_r,v_t,surface,other_root\n");
    for s in &region.slices {
        for pt in &s.surface {
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{}",
                s.rho,
                pt.tau,
                pt.state.v_r,
                pt.state.v_t,
                pt.tangency.name(),
                or_empty(pt.other)
            );
        }
    }
    csv
}

/// verify.csv: every play of the verification. `capture_margin` is empty where it is not a
/// finite number: for D > 0 (the pursuer has the larger force) every start is captured and
/// the margin G is +infinite ([`dogfight_core::kind::capture_margin`]).
pub fn verify_csv(v: &Verification) -> String {
    let mut csv = String::from(
        "rho,v_r,v_t,tau_surface,dv_t,capture_margin,value,pursuer,evader,capture_time,min_range\n",
    );
    for r in &v.rows {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{},{}",
            r.rho,
            r.v_r,
            r.v_t,
            r.tau_surface,
            r.dv_t,
            or_empty(Some(r.capture_margin).filter(|m| m.is_finite())),
            or_empty(r.value),
            r.pursuer,
            r.evader,
            or_empty(r.capture_time),
            r.min_range
        );
    }
    csv
}

/// level_set.csv: phi at every node.
pub fn level_set_csv(ls: &LevelSet) -> String {
    let mut csv = String::from("rho,v_r,v_t,phi\n");
    for i in 0..ls.axes[0].2 {
        for j in 0..ls.axes[1].2 {
            for k in 0..ls.axes[2].2 {
                let _ = writeln!(
                    csv,
                    "{},{},{},{}",
                    ls.coord(0, i),
                    ls.coord(1, j),
                    ls.coord(2, k),
                    ls.at(i, j, k)
                );
            }
        }
    }
    csv
}

/// A chart as a picture file `dir/name.svg` (and `.png` when `png`), with its file names.
fn chart_files(
    dir: &str,
    name: &str,
    chart: &Chart,
    png: bool,
    out: &mut Vec<File>,
) -> Result<Vec<String>, ReportError> {
    let svg = render_chart_svg(chart);
    let mut names = vec![format!("{name}.svg")];
    let mut files = vec![File::new(
        format!("{dir}{name}.svg"),
        svg.clone().into_bytes(),
    )];
    if png {
        if let Some(bytes) = png_of(&svg)? {
            names.push(format!("{name}.png"));
            files.push(File::new(format!("{dir}{name}.png"), bytes));
        }
    }
    out.extend(files);
    Ok(names)
}

/// The files of one region under `dir` (ending in `/`, or empty): its pictures and
/// classification.csv, surfaces.csv, verify.csv; and the names of the pictures.
pub fn region_files(
    dir: &str,
    region: &Region,
    png: bool,
    out: &mut Vec<File>,
) -> Result<Vec<String>, ReportError> {
    let mut pictures = Vec::new();
    for (name, chart) in region_charts(region) {
        pictures.extend(chart_files(dir, &name, &chart, png, out)?);
    }
    out.push(File::new(
        format!("{dir}classification.csv"),
        classification_csv(region).into_bytes(),
    ));
    out.push(File::new(
        format!("{dir}surfaces.csv"),
        surfaces_csv(region).into_bytes(),
    ));
    out.push(File::new(
        format!("{dir}verify.csv"),
        verify_csv(&region.verification).into_bytes(),
    ));
    Ok(pictures)
}

/// The overlay pictures under `dir`; their names.
pub fn overlay_files(
    dir: &str,
    runs: &[OverlayRun],
    png: bool,
    out: &mut Vec<File>,
) -> Result<Vec<String>, ReportError> {
    let mut names = Vec::new();
    for (name, chart) in overlay_charts(runs) {
        names.extend(chart_files(dir, &name, &chart, png, out)?);
    }
    Ok(names)
}

fn finite_or_null(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

/// summary.json of `capture-region`: forces, counts, verification, the overlay's lines, the
/// level set (with its sentence) and the files written.
pub fn summary_json(
    region: &Region,
    grid: &str,
    overlay: &[OverlayRun],
    level_set: Option<&LevelSetAgreement>,
    files: &[String],
) -> Value {
    let v = &region.verification;
    json!({
        "fp": region.forces[0], "fe": region.forces[1], "d": region.d,
        "capture_radius": region.radius,
        "grid": grid,
        "counts": region.counts.all().iter()
            .map(|(c, n)| (c.name().to_string(), json!(n)))
            .collect::<serde_json::Map<_, _>>(),
        "verify": {
            "checks": v.checks, "passed": v.passed,
            "min_offset_all_passed": v.min_offset_all_passed,
            "worst_capture_minus_value": finite_or_null(v.worst_capture_excess),
            "least_clearance_over_margin": finite_or_null(v.worst_escape_clearance_ratio),
        },
        "runs_overlay_jumps": overlay_lines(overlay),
        "level_set": level_set.map(|a| json!({
            "nodes": a.nodes, "agree": a.agree, "columns": a.columns,
            "median_surface_error": finite_or_null(a.median_surface_error),
            "max_surface_error": finite_or_null(a.max_surface_error),
            "vt_spacing": a.vt_spacing, "text": agreement_text(a),
        })),
        "files": files,
    })
}

/// The report's files of the study under `kind/`: each case's region under `kind/caseN/`,
/// the overlay pictures under `kind/`.
pub fn study_files(study: &CaptureRegion, png: bool) -> Result<Vec<File>, ReportError> {
    let mut out = Vec::new();
    for (k, c) in study.cases.iter().enumerate() {
        region_files(&format!("kind/case{}/", k + 1), &c.region, png, &mut out)?;
    }
    overlay_files("kind/", &study.overlay, png, &mut out)?;
    Ok(out)
}
