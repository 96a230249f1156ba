//! The report renderers (src/report): every number in the prose comes from the study values
//! (a perturbed value changes the text), the text is the same from run to run outside the
//! provenance block, and index.html stands alone.

use std::collections::HashSet;
use std::sync::OnceLock;

use base64::Engine as _;
use dogfight_core::kind::Axis;
use dogfight_core::model::Standard;
use dogfight_core::solve::shoot::{ShootOptions, Shooter};
use dogfight_core::study::capture_region::{
    self, CaptureRegion, CaseForces, RegionConfig, ReportCase,
};
use dogfight_core::study::chapter7::{self, Chapter7};
use dogfight_core::study::optimal_play::{self, OptimalPlay};
use dogfight_core::study::random_starts::{self, RandomStarts};
use dogfight_core::GameParams;
use dogfight_io::report::markdown::{without_provenance, Table};
use dogfight_io::report::{self, figures, html, Provenance, Reproduction};

/// The studies, small: Chapter VII in full, one capture-region case on a coarse grid (and
/// its level set), optimal play from Run 1's start only, three random starts.
#[derive(Clone)]
struct Studies {
    ch7: Chapter7,
    kind: CaptureRegion,
    optimal: OptimalPlay,
    random: RandomStarts,
}

impl Studies {
    fn compute() -> Studies {
        let params = GameParams::default();
        let r = params.capture_radius;
        let ch7 = chapter7::run(&params).unwrap();
        let fe = capture_region::run_forces(&params, 0)[1];
        let region = capture_region::region(&RegionConfig {
            forces: [0.9 * fe, fe],
            radius: r,
            axes: [
                Axis::new("rho", 8000.0, 16000.0, 2).unwrap(),
                Axis::new("vr", -2500.0, 500.0, 21).unwrap(),
                Axis::new("vt", 0.0, 2000.0, 11).unwrap(),
            ],
            per_rho: 1,
            offsets: vec![1.0],
            dt: 0.01,
        })
        .unwrap();
        let level =
            capture_region::level_set(&region, 12000.0, (-2500.0, 500.0), (0.0, 2000.0), [9, 9, 9])
                .0;
        let flights = [(2, ch7.paths[1].pseudo()), (3, ch7.paths[2].pseudo())];
        let kind = CaptureRegion {
            cases: vec![ReportCase {
                forces: CaseForces::Ratio(0.9),
                region,
                level_set: Some(level),
            }],
            overlay: capture_region::overlay(&Standard::new(&params), r, &flights),
            per_rho: 1,
            offsets: vec![1.0],
            dt: 0.01,
        };
        let shooter = Shooter::new(Standard::new(&params), r, ShootOptions::default()).unwrap();
        let optimal = optimal_play::run(&shooter, r, &ch7.starts()[..1]);
        let random = random_starts::run(
            &shooter,
            r,
            &random_starts::Config {
                starts: 3,
                plays: 1,
                ..Default::default()
            },
        );
        Studies {
            ch7,
            kind,
            optimal,
            random,
        }
    }

    fn reproduction(&self) -> Reproduction<'_> {
        Reproduction {
            chapter7: &self.ch7,
            capture_region: &self.kind,
            optimal: &self.optimal,
            random: &self.random,
            envelope: None,
            version: "test",
        }
    }

    fn markdown(&self) -> String {
        let figs = figures::appendix_c(&self.ch7).unwrap();
        report::document(&self.reproduction(), &figs, &Provenance::default()).to_markdown()
    }
}

fn studies() -> &'static Studies {
    static S: OnceLock<Studies> = OnceLock::new();
    S.get_or_init(Studies::compute)
}

#[test]
fn the_text_is_the_same_from_run_to_run() {
    let a = studies();
    let figs = figures::appendix_c(&a.ch7).unwrap();
    let r = a.reproduction();
    let p1 = Provenance {
        optimal_seconds: 1.0,
        total_seconds: 2.0,
        ..Default::default()
    };
    let p2 = Provenance {
        optimal_seconds: 3.5,
        total_seconds: 7.25,
        ..Default::default()
    };
    // one value rendered twice: the same bytes
    let d1 = report::document(&r, &figs, &p1);
    assert_eq!(
        d1.to_markdown(),
        report::document(&r, &figs, &p1).to_markdown()
    );
    assert_eq!(
        html::page(&d1),
        html::page(&report::document(&r, &figs, &p1))
    );
    // other timings change the provenance block only
    let (m1, m2) = (
        d1.to_markdown(),
        report::document(&r, &figs, &p2).to_markdown(),
    );
    assert_ne!(m1, m2);
    assert_eq!(without_provenance(&m1), without_provenance(&m2));
    assert!(!m1.contains("3.5 s") && m2.contains("3.5 s"));
    // two runs of the studies: the same text outside the provenance block
    let b = Studies::compute();
    assert_eq!(
        without_provenance(&a.markdown()),
        without_provenance(&b.markdown())
    );
}

/// `f` changes the value; the report must then differ, and contain `expect`.
fn perturbed(f: impl FnOnce(&mut Studies), expect: &[&str]) {
    let base = studies().markdown();
    let mut s = studies().clone();
    f(&mut s);
    let md = s.markdown();
    assert_ne!(md, base, "the perturbation did not reach the text");
    for e in expect {
        assert!(md.contains(e), "report lacks {e:?}");
        assert!(
            !base.contains(e),
            "{e:?} was in the report before the perturbation"
        );
    }
}

#[test]
fn every_number_in_the_prose_comes_from_the_values() {
    // a capture time: the table and the summary follow
    perturbed(
        |s| s.ch7.runs[0].forward[0].capture_time = Some(9.5),
        &[
            "| 1 | 10.00 s | 9.50 s (captured)",
            "Run 1 (thesis: 10.00 s; ours: 9.50 s)",
        ],
    );
    // the cited SciPy agreement
    perturbed(
        |s| s.ch7.settings.scipy_start_agreement = 3e-8,
        &["about 3e-8 relative"],
    );
    // the thesis's printed numbers
    perturbed(|s| s.ch7.thesis.run2_time_to_go_start = 45.5, &["45.50 s"]);
    // Run 2's time-to-go at the start as printed, and R + D tau^2/2 there
    perturbed(
        |s| s.ch7.runs[1].forward[0].time_to_go_start = Some(44.125),
        &["is 44.12 s (thesis", "as printed 44.12 s, the smallest"],
    );
    perturbed(
        |s| s.ch7.runs[1].forward[0].denominator_start = Some(-12345.0),
        &["R + D tau^2/2 = -12345 ft"],
    );
    // the Value under the validity rule
    perturbed(
        |s| s.ch7.runs[1].forward_valid[0].capture_time = Some(5.875),
        &["and the capture time is 5.88 s (as printed"],
    );
    // the same-play column and the runs it names
    perturbed(
        |s| s.ch7.runs[0].identical_to_valid[0] = false,
        &["In Runs 3 and 4 the pseudo law plays the same"],
    );
    // Run 2's first jump as printed
    perturbed(
        |s| {
            let j = &mut s.ch7.runs[1].forward[0].jumps[0];
            j.tau_before = Some(47.5);
        },
        &["jumping 47.50 ->"],
    );
    // Run 3 crossing the surface instead of staying below it
    perturbed(
        |s| {
            let o = s.kind.overlay.iter_mut().find(|o| o.run == 3).unwrap();
            o.stays_below = false;
        },
        &["Our Run 3 crosses the surface"],
    );
    // the evader's conjugate point (was typed in as 7.3-8.0 s)
    perturbed(
        |s| s.optimal.runs[0].evader_conjugate_before_capture = Some(6.25),
        &["conjugate point 6.2 s before capture on Run 1"],
    );
    // a fold time (was typed in as "about 9.7 s")
    perturbed(
        |s| {
            let l = &mut s.optimal.runs[0].extremals[0];
            l.extremal.folds = Some(1);
            l.first_fold_before_capture = Some(4.321);
        },
        &["the field folds 4.32 s before capture"],
    );
    // the random-start design (S5 was left out of the typed-in ranges)
    perturbed(
        |s| s.random.design.ranges.hi[4] = 1250.0,
        &["S5 in [600, 1250] ft/s"],
    );
    perturbed(
        |s| s.random.design.duration = (2.0, 13.0),
        &["T in [2, 13] s"],
    );
    // a solved duration (was typed in as "T = 10.012 s")
    perturbed(
        |s| {
            if let optimal_play::Solved::Found(e) = &mut s.optimal.runs[0].solve {
                e.duration = 10.25;
            }
        },
        &["| 10.250000 |"],
    );
}

#[test]
fn the_report_quotes_the_thesis_and_shows_the_tables() {
    let md = studies().markdown();
    for needle in [
        "46.89",
        "48.04 -> 6.83",
        "1.11 -> 104.20",
        "5014 ft",
        "dt = 0.2",
        "C_Lmax = 0.77",
        "## The pseudo law as printed and under the validity rule",
        "pseudo-valid",
        "| Run 2 time-to-go at the start | 46.89 s |",
        "| Run 3 closest approach | 5014 ft at 10.0 s, no capture |",
    ] {
        assert!(md.contains(needle), "report lacks {needle}");
    }
    // no tracker wording, no source paths, the Value named only as the Value
    for bad in [
        "issue 5",
        "solve/shoot/",
        "tests/shoot.rs",
        "study.rs",
        "Values of the game with",
    ] {
        assert!(!md.contains(bad), "report contains {bad:?}");
    }
    // five lines of summary under the title, then the parameters and the runs' S1..S7
    let title = "# Chapter VII reproduced\n\n";
    assert!(md.starts_with(title), "{}", &md[..80]);
    let lines: Vec<&str> = md[title.len()..]
        .lines()
        .take_while(|l| !l.is_empty())
        .collect();
    assert_eq!(lines.len(), 5, "{lines:#?}");
    assert!(lines.iter().all(|l| l.starts_with("- **")), "{lines:#?}");
    assert!(
        lines[0].starts_with("- **Reproduced**") && lines[1].starts_with("- **Not reproduced**")
    );
    let first = md.find("\n## ").unwrap() + 1;
    let params = &md[first..];
    assert!(
        params.starts_with("## Parameters and terminal conditions\n\nTerminal parameters"),
        "{}",
        &params[..80]
    );
    assert!(params.find("| run | S1, ft/s |").unwrap() < params.find("| quantity |").unwrap());
    for needle in [
        "| g |",
        "| capture radius R |",
        "| control update interval dt |",
        "rtol",
        "| k_D, 1/ft |",
    ] {
        assert!(md.contains(needle), "report lacks {needle}");
    }
}

fn attributes<'a>(html: &'a str, name: &str) -> Vec<&'a str> {
    let pat = format!(" {name}=\"");
    html.match_indices(&pat)
        .map(|(i, _)| {
            let rest = &html[i + pat.len()..];
            &rest[..rest.find('"').unwrap()]
        })
        .collect()
}

#[test]
fn index_html_stands_alone() {
    let s = studies();
    let figs = figures::appendix_c(&s.ch7).unwrap();
    let doc = report::document(&s.reproduction(), &figs, &Provenance::default());
    let page = html::page(&doc);
    // no reference to a file beside the page
    for v in attributes(&page, "src")
        .into_iter()
        .chain(attributes(&page, "href"))
    {
        assert!(
            v.starts_with('#') || v.starts_with("data:"),
            "local reference {v:?}"
        );
    }
    // every anchor exists, once
    let ids = attributes(&page, "id");
    let unique: HashSet<&str> = ids.iter().copied().collect();
    assert_eq!(unique.len(), ids.len(), "duplicate ids");
    for href in attributes(&page, "href") {
        if let Some(a) = href.strip_prefix('#') {
            assert!(unique.contains(a), "no element with id {a:?}");
        }
    }
    for (_, sec) in doc.headings() {
        assert!(unique.contains(sec.anchor().as_str()), "{}", sec.title);
        assert!(
            page.contains(&format!("href=\"#{}\"", sec.anchor())),
            "TOC lacks {}",
            sec.title
        );
    }
    // each Appendix C figure once, inline; the other pictures as SVG data URIs
    assert_eq!(figs.len(), 28);
    for f in &figs {
        assert_eq!(
            page.matches(&format!("<figure id=\"fig{}\">", f.number))
                .count(),
            1
        );
        let caption = format!("<figcaption>{}</figcaption>", html::escape(&f.caption));
        assert_eq!(page.matches(&caption).count(), 1, "{}", f.caption);
    }
    assert_eq!(page.matches("<svg").count(), 28);
    let uris: Vec<&str> = attributes(&page, "src");
    assert!(!uris.is_empty());
    for u in uris {
        let data = u.strip_prefix("data:image/svg+xml;base64,").unwrap();
        let svg = base64::engine::general_purpose::STANDARD
            .decode(data)
            .unwrap();
        assert!(String::from_utf8(svg).unwrap().starts_with("<svg"));
    }
    // readable in a narrow window and printable
    assert!(page.contains("name=\"viewport\""));
    assert!(page.contains("@media print"));
    assert!(page.contains("class=\"table-wrap\""));
}

#[test]
fn json_files_keep_their_fields() {
    let s = studies();
    let v = report::json::results(&s.ch7);
    for k in ["g", "cl_max", "capture_radius", "runs", "sensitivity"] {
        assert!(v.get(k).is_some(), "results.json lacks {k}");
    }
    let run = &v["runs"][1];
    for k in [
        "run",
        "terminal",
        "backward",
        "open_loop_evader_cl_start",
        "open_loop_pursuer_cl_start",
        "forward",
        "forward_valid",
        "identical_to_valid",
        "thesis",
    ] {
        assert!(run.get(k).is_some(), "runs[1] lacks {k}");
    }
    assert_eq!(run["forward"].as_array().unwrap().len(), 3);
    assert_eq!(run["forward_valid"].as_array().unwrap().len(), 3);
    assert_eq!(run["forward_valid"][0]["law"], "pseudo-valid");
    for k in [
        "time_to_go_start",
        "evader_time_to_go_start",
        "denominator_start",
    ] {
        assert!(run["forward"][0].get(k).is_some(), "forward lacks {k}");
    }
    let o = report::json::optimal(&s.optimal, &s.random, 1.0);
    for k in ["seconds", "runs", "random", "provenance"] {
        assert!(o.get(k).is_some(), "optimal.json lacks {k}");
    }
    assert_eq!(o["runs"][0]["thesis_extremal"], "the answer");
    assert_eq!(o["random"]["starts"], 3);
}

#[test]
fn tables_escape_pipes() {
    let mut t = Table::new(["a", "b"]);
    t.row(["x|y", "z"]);
    assert_eq!(t.render(), "| a | b |\n|---|---|\n| x\\|y | z |\n");
}
