//! The header's extents against the axis ends (one set of numbers, or a note saying which
//! axes were widened and why), units on every axis, and the palette: the pursuer red, the
//! evader blue, and the legend saying so.

use dogfight_io::plot::{self, CsvKind, Figure, PlotOptions, Space, Trajectory};

use super::{attr_of, straight, text_of};

#[test]
fn header_and_axis_ends_agree_or_the_figure_says_why() {
    // Nothing widened: the axis ends print the header's numbers, and no note.
    let straight_svg = plot::render_svg(&straight(CsvKind::Backward), &PlotOptions::default());
    for (axis, tag) in [("x", "X"), ("y", "Y"), ("z", "Z")] {
        for (end, ext) in [("min", "MIN"), ("max", "MAX")] {
            let header = text_of(&straight_svg, &format!("extent {axis}{end}"));
            let value = text_of(&straight_svg, &format!("axis-value {axis} {end}"));
            assert_eq!(header, format!("{tag}{ext} {value}"));
        }
    }
    assert!(!straight_svg.contains("widened-note"));
    assert_eq!(
        text_of(&straight_svg, "extent-note"),
        "EXTENTS OF THE DATA, FT"
    );
    // A vertical climb: x and y widened to 20 % of z's 11,000 ft. Their ends are starred and
    // the header says which axes and why; z's ends are still the header's.
    let n = 51;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.1).collect();
    let p: Vec<[f64; 3]> = t.iter().map(|t| [0.0, 0.0, 1000.0 * t]).collect();
    let e: Vec<[f64; 3]> = t.iter().map(|t| [0.0, 0.0, 6000.0 + 1000.0 * t]).collect();
    let vertical = Trajectory::new(CsvKind::Simulate, t, p, e).unwrap();
    let fig = Figure::new(&vertical, &PlotOptions::default());
    assert_eq!(fig.widened_axes(), vec![0, 1]);
    let svg = fig.to_svg();
    assert_eq!(text_of(&svg, "axis-value x min"), "-1100.0*");
    assert_eq!(text_of(&svg, "axis-value y max"), "1100.0*");
    assert_eq!(text_of(&svg, "axis-value z max"), "11000.0");
    assert!(svg.contains(">ZMAX 11000.0<"));
    assert!(svg.contains(">* X, Y AXIS ENDS WIDENED<"));
    assert!(svg.contains(">  TO 20% OF LONGEST AXIS<"));
    // Units on every axis.
    for axis in ["x", "y", "z"] {
        assert!(text_of(&svg, &format!("axis-name {axis}")).ends_with(" (ft)"));
    }
}

#[test]
fn the_pursuer_is_red_and_the_evader_blue_and_the_legend_says_so() {
    let svg = plot::render_svg(&straight(CsvKind::Backward), &PlotOptions::default());
    let stroke = |who: &str| attr_of(&svg, &format!("class=\"path {who}\""), "stroke").unwrap();
    assert_eq!(stroke("pursuer"), dogfight_io::style::PURSUER);
    assert_eq!(stroke("evader"), dogfight_io::style::EVADER);
    // Red: red channel well above blue; blue the other way round.
    let rgb = |c: &str| [1, 3, 5].map(|i| u8::from_str_radix(&c[i..i + 2], 16).unwrap());
    let [r, _, b] = rgb(dogfight_io::style::PURSUER);
    assert!(r > 150 && b < 80);
    let [r, _, b] = rgb(dogfight_io::style::EVADER);
    assert!(b > 150 && r < 80);
    assert_eq!(text_of(&svg, "legend-colours"), "RED PURSUER, BLUE EVADER");
    let rel = plot::render_svg(
        &straight(CsvKind::Backward),
        &PlotOptions {
            space: Space::Relative,
            ..Default::default()
        },
    );
    assert_eq!(
        attr_of(&rel, "class=\"origin pursuer\"", "fill").unwrap(),
        dogfight_io::style::PURSUER
    );
    // Run colours are neither player's.
    for c in dogfight_io::style::RUNS {
        assert!(c != dogfight_io::style::PURSUER && c != dogfight_io::style::EVADER);
    }
}
