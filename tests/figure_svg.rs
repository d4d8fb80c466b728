//! `fuzzynav figure`: the SVG is well-formed XML, and the trajectory it draws is the run's,
//! vertex for vertex at the map's scale; the PNG decodes at the stated size.

use std::path::Path;

use fuzzynav::experiment::run_scenario;
use fuzzynav::nav::{Controllers, Method};
use fuzzynav::plot::figure::{FigureFormat, FigureRun, draw_figure};
use fuzzynav::scenario::Scenario;
use fuzzynav::sim::Simulation;
use glam::DVec2;

fn runs(file: &str, methods: &[Method]) -> Vec<(Method, Simulation)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenario = Scenario::load(&root.join("scenarios").join(file)).expect("bundled scenario");
    let controllers = Controllers::defaults().expect("embedded controllers parse");
    methods
        .iter()
        .map(|&m| {
            (
                m,
                run_scenario(&scenario, m, None, &controllers)
                    .expect("binds")
                    .1,
            )
        })
        .collect()
}

/// The vertices of every `<polyline>` with the given stroke colour.
fn polylines(svg: &roxmltree::Document<'_>, stroke: &str) -> Vec<Vec<(f64, f64)>> {
    svg.descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(stroke))
        .map(|n| {
            n.attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .map(|pair| {
                    let (x, y) = pair.split_once(',').expect("x,y pairs");
                    (x.parse().expect("number"), y.parse().expect("number"))
                })
                .collect()
        })
        .collect()
}

fn distance_to_polyline(p: (f64, f64), line: &[(f64, f64)]) -> f64 {
    let p = DVec2::new(p.0, p.1);
    line.windows(2)
        .map(|w| {
            let (a, b) = (DVec2::new(w[0].0, w[0].1), DVec2::new(w[1].0, w[1].1));
            let ab = b - a;
            let t = if ab.length_squared() > 0.0 {
                ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            p.distance(a + ab * t)
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_deep_u_trap_svg_parses_and_holds_both_trajectories_and_the_escape() {
    let sims = runs("deep_u_trap.ron", &[Method::Paper, Method::Baseline]);
    let figure_runs: Vec<FigureRun<'_>> = sims
        .iter()
        .map(|(method, sim)| FigureRun {
            method: *method,
            sim,
        })
        .collect();
    let figure = draw_figure(&figure_runs, "deep U trap", FigureFormat::Svg).expect("draws");
    let text = std::str::from_utf8(&figure.bytes).expect("SVG is text");
    let svg = roxmltree::Document::parse(text).expect("the SVG is well-formed XML");
    let root = svg.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(
        root.attribute("width"),
        Some(figure.size.0.to_string().as_str())
    );

    // The paper method is drawn in the first colour, the baseline in the second.
    for ((_, sim), stroke) in sims.iter().zip(["#1F77B4", "#E66E00"]) {
        let lines = polylines(&svg, stroke);
        let trajectory = lines
            .iter()
            .max_by_key(|l| l.len())
            .unwrap_or_else(|| panic!("no polyline stroked {stroke}"));
        let trace = sim.trace();
        assert!(trajectory.len() > 100, "{} vertices", trajectory.len());
        let pixel = |p: DVec2| {
            let (x, y) = figure.map_pixel(p);
            (f64::from(x), f64::from(y))
        };
        let start = sim.config().start.position;
        let end = trace.last().expect("a trace").pose.position;
        assert_eq!(trajectory.first(), Some(&pixel(start)), "{stroke} start");
        assert_eq!(trajectory.last(), Some(&pixel(end)), "{stroke} end");
        // Every recorded position lies on the drawn line (within a pixel and a half: the
        // figure keeps every k-th vertex and rounds to whole pixels).
        for row in trace.iter().step_by(7) {
            let d = distance_to_polyline(pixel(row.pose.position), trajectory);
            assert!(
                d <= 1.5,
                "{stroke}: t = {} s is {d} px off the line",
                row.time
            );
        }
    }

    // The paper method escapes the trap through a virtual obstacle and an intermediate target G.
    let overlay = sims[0].1.navigator_overlay();
    assert!(!overlay.polylines.is_empty());
    let labels: Vec<&str> = svg
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(str::trim))
        .collect();
    for label in ["G1", "S", "T", "virtual obstacle", "ωl", "ωr", "t (s)"] {
        assert!(labels.contains(&label), "no text {label:?} in {labels:?}");
    }
    assert!(
        labels.iter().any(|l| l.starts_with("baseline (looping")),
        "the legend says the baseline loops: {labels:?}"
    );
    // The obstacles (five rectangles of the U and the field) as filled polygons.
    let obstacles = svg
        .descendants()
        .filter(|n| n.has_tag_name("polygon") && n.attribute("fill") == Some("#BEBEBE"))
        .count();
    assert_eq!(obstacles, sims[0].1.world().obstacles().len());
}

#[test]
fn the_png_figure_decodes_at_its_size() {
    let sims = runs("simple_field.ron", &[Method::Proposed]);
    let figure_runs = [FigureRun {
        method: sims[0].0,
        sim: &sims[0].1,
    }];
    let figure = draw_figure(&figure_runs, "simple field", FigureFormat::Png).expect("draws");
    let image = image::load_from_memory(&figure.bytes).expect("a PNG");
    assert_eq!((image.width(), image.height()), figure.size);
    // The trajectory's colour is in the picture where the map says the start is.
    let rgb = image.to_rgb8();
    let (x, y) = figure.map_pixel(sims[0].1.trace()[300].pose.position);
    let near = (-2..=2)
        .flat_map(|dx| (-2..=2).map(move |dy| (dx, dy)))
        .any(|(dx, dy)| rgb.get_pixel((x + dx) as u32, (y + dy) as u32).0 == [31, 119, 180]);
    assert!(near, "no trajectory pixel near ({x}, {y})");
}
