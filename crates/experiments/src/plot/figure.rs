//! The paper's figure layout for a scenario, drawn with plotters from finished runs: on top
//! the trajectories over the arena with the obstacles, the start, the target, the intermediate
//! targets G and the virtual obstacles; below it ωl and ωr over time, one panel per method.
//! Written as SVG (vector, for papers) or PNG, by the same drawing code.
//!
//! Everything drawn comes from the simulation's trace and the navigator's overlay after the
//! run, so a figure shows exactly the trajectory `fuzzynav run` measures.

use std::path::{Path, PathBuf};

use glam::DVec2;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::{FONT, PlotError, bitmap, png_from_rgb, register_font};
use fuzzynav_nav::Method;
use fuzzynav_sim::{Arena, NavOverlay, Simulation, SimulationConfig, TraceRow, World};

/// The map panel's chart, in metres.
type MapChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The figure's width (px, also the SVG's user units).
pub(crate) const FIGURE_WIDTH: u32 = 1000;
/// Height of one wheel-speed panel (px).
const PANEL_HEIGHT: u32 = 230;
/// Height of the title row (px).
const TITLE_HEIGHT: u32 = 40;
/// Margins and label areas of the map (px): what lies around its plotting area.
const MAP_MARGIN: u32 = 12;
const MAP_Y_LABELS: u32 = 55;
const MAP_X_LABELS: u32 = 45;
/// At most this many points per drawn line: a 100 s run has 10 000 steps, more than a figure
/// can show, and an SVG with every one of them is needlessly large.
pub(crate) const MAX_LINE_POINTS: usize = 2000;

/// Line colours of the methods, in the order given (repeating).
const COLOURS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(230, 110, 0),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];
const OBSTACLE_FILL: RGBColor = RGBColor(190, 190, 190);
const OBSTACLE_EDGE: RGBColor = RGBColor(90, 90, 90);
const VIRTUAL_OBSTACLE: RGBColor = RGBColor(214, 39, 40);
const INTERMEDIATE_TARGET: RGBColor = RGBColor(148, 40, 160);
const START: RGBColor = RGBColor(30, 140, 60);
const TARGET: RGBColor = RGBColor(200, 30, 30);

/// Why a figure could not be made.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// Nothing to draw.
    #[error("a figure needs at least one run")]
    Empty,
    /// The output's extension names no format this writes.
    #[error("{}: the figure is written as .svg or .png (from the file name)", path.display())]
    Format {
        /// The output file as given.
        path: PathBuf,
    },
    /// Drawing, encoding or writing failed.
    #[error(transparent)]
    Plot(#[from] PlotError),
}

/// What the figure calls itself in errors.
const SUBJECT: &str = "figure";

fn draw_error(error: impl std::fmt::Display) -> FigureError {
    PlotError::drawing(SUBJECT, error).into()
}

/// The two formats, chosen by the output's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FigureFormat {
    /// Vector graphics for papers.
    Svg,
    /// A bitmap for READMEs and slides.
    Png,
}

impl FigureFormat {
    /// The format `path`'s extension asks for.
    pub fn from_path(path: &Path) -> Result<FigureFormat, FigureError> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("svg") => Ok(FigureFormat::Svg),
            Some("png") => Ok(FigureFormat::Png),
            _ => Err(FigureError::Format {
                path: path.to_path_buf(),
            }),
        }
    }
}

/// One finished run to show: the method that drove it and the simulation after the run.
#[derive(Debug, Clone, Copy)]
pub struct FigureRun<'a> {
    /// Names the run in the legend and its wheel-speed panel.
    pub method: Method,
    /// The finished run: its trace, overlay and outcome are what is drawn.
    pub sim: &'a Simulation,
}

/// A drawn figure: the file's bytes, its size, and where the map put the world.
pub struct Figure {
    /// The SVG text or the PNG file.
    pub bytes: Vec<u8>,
    /// Width and height (px).
    pub size: (u32, u32),
    map: Cartesian2d<RangedCoordf64, RangedCoordf64>,
}

impl std::fmt::Debug for Figure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Figure")
            .field("bytes", &self.bytes.len())
            .field("size", &self.size)
            .finish_non_exhaustive()
    }
}

impl Figure {
    /// The figure pixel (SVG user unit) a world point (m) is drawn at in the map, so that a
    /// test can find the trajectory in the file.
    pub fn map_pixel(&self, world: DVec2) -> (i32, i32) {
        self.map.translate(&(world.x, world.y))
    }
}

/// The figure's height for `runs` methods over an arena of `arena_size` (m): the map keeps
/// one scale on both axes.
fn layout(arena_size: DVec2, runs: usize) -> (u32, u32) {
    let plot_width = f64::from(FIGURE_WIDTH - 2 * MAP_MARGIN - MAP_Y_LABELS);
    let plot_height = (plot_width * arena_size.y / arena_size.x).round() as u32;
    let map_height = plot_height + 2 * MAP_MARGIN + MAP_X_LABELS;
    (
        map_height,
        TITLE_HEIGHT + map_height + PANEL_HEIGHT * runs as u32,
    )
}

/// Every `k`-th point so that at most [`MAX_LINE_POINTS`] remain, always with the last.
fn thinned<T: Copy>(items: &[T]) -> Vec<T> {
    let stride = items.len().div_ceil(MAX_LINE_POINTS).max(1);
    let mut out: Vec<T> = items.iter().step_by(stride).copied().collect();
    if let Some(&last) = items.last()
        && !(items.len() - 1).is_multiple_of(stride)
    {
        out.push(last);
    }
    out
}

/// Draws the figure of `runs` (all of one scenario) titled `title`.
pub fn draw_figure(
    runs: &[FigureRun<'_>],
    title: &str,
    format: FigureFormat,
) -> Result<Figure, FigureError> {
    let first = runs.first().ok_or(FigureError::Empty)?;
    register_font(SUBJECT)?;
    let arena = *first.sim.world().arena();
    let (map_height, height) = layout(arena.max - arena.min, runs.len());
    let size = (FIGURE_WIDTH, height);
    match format {
        FigureFormat::Svg => {
            let mut text = String::new();
            let map = {
                let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
                let map = draw_on(&root, runs, title, map_height, Lines::Joined)?;
                root.present().map_err(draw_error)?;
                map
            };
            Ok(Figure {
                bytes: text.into_bytes(),
                size,
                map,
            })
        }
        FigureFormat::Png => {
            let (pixels, map) = bitmap(SUBJECT, size, |root| {
                draw_on(root, runs, title, map_height, Lines::Segments)
            })?;
            let bytes = png_from_rgb(&pixels, size).map_err(|e| PlotError::Encode(SUBJECT, e))?;
            Ok(Figure { bytes, size, map })
        }
    }
}

/// Draws the figure and writes it (atomically) to `path`, as SVG or PNG by its extension.
pub fn write_figure(
    runs: &[FigureRun<'_>],
    title: &str,
    path: &Path,
) -> Result<Figure, FigureError> {
    let format = FigureFormat::from_path(path)?;
    let figure = draw_figure(runs, title, format)?;
    fuzzynav_files::write_atomically(path, &figure.bytes).map_err(PlotError::from)?;
    Ok(figure)
}

/// How lines are handed to the backend. The SVG gets one polyline per line, whose joins the
/// viewer strokes (with a miter limit); plotters' bitmap backend mitres thick polylines without
/// a limit, so a sharp reversal (ωl dropping and recovering within two points) would draw a
/// spike hundreds of pixels long: there each line is drawn as separate segments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Lines {
    Joined,
    Segments,
}

/// The elements that draw `points` as one line in `style`.
fn line_elements(
    points: Vec<(f64, f64)>,
    style: ShapeStyle,
    lines: Lines,
) -> Vec<PathElement<(f64, f64)>> {
    match lines {
        Lines::Joined => vec![PathElement::new(points, style)],
        Lines::Segments => points
            .windows(2)
            .map(|pair| PathElement::new(pair.to_vec(), style))
            .collect(),
    }
}

fn draw_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    runs: &[FigureRun<'_>],
    title: &str,
    map_height: u32,
    lines: Lines,
) -> Result<Cartesian2d<RangedCoordf64, RangedCoordf64>, FigureError> {
    root.fill(&WHITE).map_err(draw_error)?;
    let body = root
        .titled(title, (FONT, 22).into_font().color(&BLACK))
        .map_err(draw_error)?;
    let (map_area, panels) = body.split_vertically(map_height);
    let map = draw_map(&map_area, runs, lines)?;
    let t_end = runs
        .iter()
        .filter_map(|r| r.sim.trace().last().map(|row| row.time))
        .fold(1.0_f64, f64::max);
    let speed_limit = runs
        .iter()
        .flat_map(|r| r.sim.trace())
        .map(|row| row.speeds.left.abs().max(row.speeds.right.abs()))
        .fold(1.0_f64, f64::max)
        * 1.1;
    for (index, (run, area)) in runs
        .iter()
        .zip(panels.split_evenly((runs.len(), 1)))
        .enumerate()
    {
        draw_wheel_speeds(&area, run, index, t_end, speed_limit, lines)?;
    }
    Ok(map)
}

/// The outcome in words for the legend and the panel titles.
fn outcome_label(sim: &Simulation) -> String {
    use fuzzynav_sim::{Outcome, TimeoutReason};
    match sim.outcome() {
        Some(Outcome::ReachedTarget) => format!("reached in {:.1} s", sim.time()),
        Some(Outcome::Collided { .. }) => format!("collided at {:.1} s", sim.time()),
        Some(Outcome::TimedOut {
            reason: TimeoutReason::Loop,
        }) => format!("looping, stopped at {:.1} s", sim.time()),
        Some(Outcome::TimedOut {
            reason: TimeoutReason::TimeLimit,
        }) => format!("time limit {:.0} s", sim.time()),
        None => format!("running, {:.1} s", sim.time()),
    }
}

fn colour(index: usize) -> RGBColor {
    COLOURS[index % COLOURS.len()]
}

fn draw_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    runs: &[FigureRun<'_>],
    lines: Lines,
) -> Result<Cartesian2d<RangedCoordf64, RangedCoordf64>, FigureError> {
    let sim = runs[0].sim;
    let mut chart = map_axes(area, sim.world().arena())?;
    draw_obstacles(&mut chart, sim.world())?;
    draw_overlays(&mut chart, runs)?;
    draw_trajectories(&mut chart, runs, lines)?;
    draw_start_and_target(&mut chart, sim.config())?;
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font((FONT, 15))
        .draw()
        .map_err(draw_error)?;
    Ok(chart.as_coord_spec().clone())
}

/// The map's chart: metres on both axes, labelled, no grid.
fn map_axes<'a, DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    arena: &Arena,
) -> Result<MapChart<'a, DB>, FigureError> {
    let mut chart = ChartBuilder::on(area)
        .margin(MAP_MARGIN)
        .x_label_area_size(MAP_X_LABELS)
        .y_label_area_size(MAP_Y_LABELS)
        .build_cartesian_2d(arena.min.x..arena.max.x, arena.min.y..arena.max.y)
        .map_err(draw_error)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| format!("{y:.0}"))
        .x_desc("x (m)")
        .y_desc("y (m)")
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 16))
        .draw()
        .map_err(draw_error)?;
    Ok(chart)
}

/// Arena walls and obstacles, filled and outlined.
fn draw_obstacles<DB: DrawingBackend>(
    chart: &mut MapChart<'_, DB>,
    world: &World,
) -> Result<(), FigureError> {
    let arena = world.arena();
    let t = arena.wall_thickness;
    let (lo, hi) = (arena.min, arena.max);
    let walls = [
        [(lo.x, lo.y), (hi.x, lo.y + t)],
        [(lo.x, hi.y - t), (hi.x, hi.y)],
        [(lo.x, lo.y), (lo.x + t, hi.y)],
        [(hi.x - t, lo.y), (hi.x, hi.y)],
    ];
    chart
        .draw_series(
            walls
                .iter()
                .map(|corners| Rectangle::new(*corners, OBSTACLE_EDGE.filled())),
        )
        .map_err(draw_error)?;
    let outlines: Vec<Vec<(f64, f64)>> = world
        .obstacles()
        .iter()
        .map(|o| o.shape.outline(48).iter().map(|p| (p.x, p.y)).collect())
        .collect();
    chart
        .draw_series(
            outlines
                .iter()
                .map(|points| Polygon::new(points.clone(), OBSTACLE_FILL.filled())),
        )
        .map_err(draw_error)?;
    chart
        .draw_series(outlines.iter().map(|points| {
            let mut closed = points.clone();
            closed.extend(points.first().copied());
            PathElement::new(closed, OBSTACLE_EDGE.stroke_width(1))
        }))
        .map_err(draw_error)?;
    Ok(())
}

/// Virtual obstacles (the overlays' polylines) and intermediate targets (their markers) of
/// every run (the baseline has none), each kind named once in the legend.
fn draw_overlays<DB: DrawingBackend>(
    chart: &mut MapChart<'_, DB>,
    runs: &[FigureRun<'_>],
) -> Result<(), FigureError> {
    let overlays: Vec<NavOverlay> = runs.iter().map(|r| r.sim.navigator_overlay()).collect();
    let mut vo_labelled = false;
    for overlay in &overlays {
        for vo in &overlay.polylines {
            let points: Vec<(f64, f64)> = vo.points.iter().map(|p| (p.x, p.y)).collect();
            let style = if vo.active {
                VIRTUAL_OBSTACLE.stroke_width(3)
            } else {
                VIRTUAL_OBSTACLE.mix(0.5).stroke_width(2)
            };
            let drawn = chart
                .draw_series(DashedLineSeries::new(points, 8, 5, style))
                .map_err(draw_error)?;
            if !vo_labelled {
                vo_labelled = true;
                drawn.label("virtual obstacle").legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 22, y)], VIRTUAL_OBSTACLE.stroke_width(3))
                });
            }
        }
    }
    let mut g_labelled = false;
    for overlay in &overlays {
        for (k, g) in overlay.markers.iter().enumerate() {
            let marker = EmptyElement::at((g.x, g.y))
                + Polygon::new(
                    vec![(0, -7), (7, 0), (0, 7), (-7, 0)],
                    INTERMEDIATE_TARGET.filled(),
                )
                + Text::new(
                    format!("G{}", k + 1),
                    (9, -18),
                    (FONT, 15).into_font().color(&INTERMEDIATE_TARGET),
                );
            let drawn = chart
                .draw_series(std::iter::once(marker))
                .map_err(draw_error)?;
            if !g_labelled {
                g_labelled = true;
                drawn.label("intermediate target G").legend(|(x, y)| {
                    Polygon::new(
                        vec![(x + 11, y - 6), (x + 17, y), (x + 11, y + 6), (x + 5, y)],
                        INTERMEDIATE_TARGET.filled(),
                    )
                });
            }
        }
    }
    Ok(())
}

/// The trajectories, one colour per method, the first method drawn last (on top).
fn draw_trajectories<DB: DrawingBackend>(
    chart: &mut MapChart<'_, DB>,
    runs: &[FigureRun<'_>],
    lines: Lines,
) -> Result<(), FigureError> {
    for (index, run) in runs.iter().enumerate().rev() {
        let points: Vec<(f64, f64)> = thinned(run.sim.trace())
            .iter()
            .map(|row: &TraceRow| (row.pose.position.x, row.pose.position.y))
            .collect();
        let start = run.sim.config().start.position;
        let line: Vec<(f64, f64)> = std::iter::once((start.x, start.y)).chain(points).collect();
        let style = colour(index).stroke_width(2);
        chart
            .draw_series(line_elements(line, style, lines))
            .map_err(draw_error)?
            .label(format!("{} ({})", run.method, outcome_label(run.sim)))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], style));
    }
    Ok(())
}

/// The start pose (a dot with a heading tick) and the target.
fn draw_start_and_target<DB: DrawingBackend>(
    chart: &mut MapChart<'_, DB>,
    config: &SimulationConfig,
) -> Result<(), FigureError> {
    let start = config.start;
    let heading = DVec2::from_angle(start.heading) * (config.robot.body_radius * 2.0);
    let tip = start.position + heading;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(start.position.x, start.position.y), (tip.x, tip.y)],
            START.stroke_width(3),
        )))
        .map_err(draw_error)?;
    chart
        .draw_series(std::iter::once(
            EmptyElement::at((start.position.x, start.position.y))
                + Circle::new((0, 0), 6, START.filled())
                + Text::new("S", (-14, 6), (FONT, 17).into_font().color(&START)),
        ))
        .map_err(draw_error)?;
    let target = config.target;
    chart
        .draw_series(std::iter::once(
            EmptyElement::at((target.x, target.y))
                + Circle::new((0, 0), 7, TARGET.stroke_width(2))
                + Cross::new((0, 0), 4, TARGET.stroke_width(2))
                + Text::new("T", (9, -20), (FONT, 17).into_font().color(&TARGET)),
        ))
        .map_err(draw_error)?;
    Ok(())
}

fn draw_wheel_speeds<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    run: &FigureRun<'_>,
    index: usize,
    t_end: f64,
    speed_limit: f64,
    lines: Lines,
) -> Result<(), FigureError> {
    let mut chart = ChartBuilder::on(area)
        .margin(MAP_MARGIN)
        .caption(
            format!("{}: wheel speeds ({})", run.method, outcome_label(run.sim)),
            (FONT, 17),
        )
        .x_label_area_size(40)
        .y_label_area_size(MAP_Y_LABELS)
        .build_cartesian_2d(0.0..t_end, -speed_limit..speed_limit)
        .map_err(draw_error)?;
    chart
        .configure_mesh()
        .light_line_style(TRANSPARENT)
        .bold_line_style(BLACK.mix(0.12))
        .y_labels(5)
        .x_label_formatter(&|t| format!("{t:.0}"))
        .y_label_formatter(&|w| format!("{w:.0}"))
        .x_desc("t (s)")
        .y_desc("ω (rad/s)")
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .draw()
        .map_err(draw_error)?;
    let rows = thinned(run.sim.trace());
    let base = colour(index);
    let left = base.stroke_width(2);
    let right = RGBColor(base.0 / 2, base.1 / 2, base.2 / 2).stroke_width(1);
    chart
        .draw_series(line_elements(
            rows.iter().map(|r| (r.time, r.speeds.left)).collect(),
            left,
            lines,
        ))
        .map_err(draw_error)?
        .label("ωl")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], left));
    chart
        .draw_series(line_elements(
            rows.iter().map(|r| (r.time, r.speeds.right)).collect(),
            right,
            lines,
        ))
        .map_err(draw_error)?
        .label("ωr")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], right));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font((FONT, 14))
        .draw()
        .map_err(draw_error)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_the_ends_and_the_bound() {
        let short: Vec<u32> = (0..10).collect();
        assert_eq!(thinned(&short), short);
        let long: Vec<u32> = (0..10_001).collect();
        let thin = thinned(&long);
        assert!(thin.len() <= MAX_LINE_POINTS + 1, "{}", thin.len());
        assert_eq!(thin.first(), Some(&0));
        assert_eq!(thin.last(), Some(&10_000));
    }

    #[test]
    fn the_format_follows_the_extension() {
        assert_eq!(
            FigureFormat::from_path(Path::new("a/fig.SVG")).unwrap(),
            FigureFormat::Svg
        );
        assert_eq!(
            FigureFormat::from_path(Path::new("fig.png")).unwrap(),
            FigureFormat::Png
        );
        assert!(FigureFormat::from_path(Path::new("fig.pdf")).is_err());
    }
}
