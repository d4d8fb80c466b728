//! The scenario editor's interaction logic: picking, dragging, creating, snapping, deleting,
//! undo and redo, on a [`Scenario`] in world coordinates (metres). It knows nothing of egui or
//! wgpu: the window converts pointer pixels to metres and calls these methods, and the tests
//! drive them directly.
//!
//! Every change is validated with [`Scenario::issues`] before it is applied. An edit that
//! would make the scenario invalid is not applied: the editor keeps the last valid state and
//! reports why in [`Editor::error`]. During a drag the shape follows the pointer only through
//! valid positions.

pub(crate) mod history;
pub mod shapes;

use crate::scenario::{Coord, ObstacleSpec, Scenario, signed_distance};
use crate::sim::DVec2;

pub use history::History;
pub use shapes::Handle;

/// What a click creates or whether it selects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Tool {
    /// Select, move, rotate and resize.
    #[default]
    Select,
    /// Drag a box from corner to corner.
    Rectangle,
    /// Drag from the centre out to the rim.
    Circle,
    /// Click the corners; close on the first corner, by double-click or Enter.
    Polygon,
    /// Drag from one end to the other.
    Wall,
}

impl Tool {
    /// All tools in toolbar order.
    pub const ALL: [Tool; 5] = [
        Tool::Select,
        Tool::Rectangle,
        Tool::Circle,
        Tool::Polygon,
        Tool::Wall,
    ];

    /// The toolbar label.
    pub fn label(self) -> &'static str {
        match self {
            Tool::Select => "Select",
            Tool::Rectangle => "Rectangle",
            Tool::Circle => "Circle",
            Tool::Polygon => "Polygon",
            Tool::Wall => "Wall",
        }
    }
}

/// What is selected; the inspector shows its fields and Delete removes an obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Selection {
    /// `scenario.obstacles[i]`.
    Obstacle(usize),
    /// The start pose.
    Start,
    /// The target.
    Target,
}

/// What lies under the pointer, most specific first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Pick {
    /// A handle of the selected obstacle.
    Handle(usize, Handle),
    /// The body of obstacle `i` (moves it).
    Obstacle(usize),
    /// The start position.
    Start,
    /// The tip of the start heading arrow.
    StartHeading,
    /// The target.
    Target,
}

/// Grid snapping of dragged and created points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Snap {
    /// Whether snapping is on.
    pub enabled: bool,
    /// Grid spacing (m).
    pub grid: f64,
    /// Rotation step (rad) used while snapping.
    pub angle: f64,
}

impl Default for Snap {
    /// Off, with a 0.1 m grid and 15° rotations when turned on.
    fn default() -> Self {
        Snap {
            enabled: false,
            grid: 0.1,
            angle: 15f64.to_radians(),
        }
    }
}

impl Snap {
    /// `point` on the grid when snapping is on.
    pub fn point(&self, point: DVec2) -> DVec2 {
        if self.enabled && self.grid > 0.0 {
            (point / self.grid).round() * self.grid
        } else {
            point
        }
    }

    /// The rotation step when snapping is on.
    pub(crate) fn angle_step(&self) -> Option<f64> {
        (self.enabled && self.angle > 0.0).then_some(self.angle)
    }
}

/// Length (m) of the start heading arrow whose tip is the heading handle.
pub(crate) const HEADING_HANDLE_LENGTH: f64 = 0.6;

/// Default thickness (m) of a new wall.
pub(crate) const DEFAULT_WALL_THICKNESS: f64 = 0.1;

/// A drag in progress: the scenario as it was when the drag began, so each pointer move
/// recomputes from there and the whole drag is one undo step.
#[derive(Debug, Clone)]
struct Drag {
    kind: DragKind,
    before: Scenario,
    grab: DVec2,
}

#[derive(Debug, Clone, Copy)]
enum DragKind {
    Move(Pick),
    Create(Tool),
}

/// The editor of one scenario: the document, the selection, the tool, the drag in progress
/// and the undo history.
#[derive(Debug, Clone)]
pub struct Editor {
    scenario: Scenario,
    history: History,
    selection: Option<Selection>,
    /// The active tool.
    pub tool: Tool,
    /// Grid snapping.
    pub snap: Snap,
    drag: Option<Drag>,
    polygon_draft: Vec<DVec2>,
    error: Option<EditError>,
    revision: u64,
    /// The edit group still open: further edits in it join its undo step (see
    /// [`Editor::apply_in_group`]).
    open_group: Option<u64>,
}

impl Editor {
    /// An editor on `scenario` (assumed valid, as loading validates) with empty history.
    pub fn new(scenario: Scenario) -> Editor {
        Editor {
            scenario,
            history: History::default(),
            selection: None,
            tool: Tool::Select,
            snap: Snap::default(),
            drag: None,
            polygon_draft: Vec::new(),
            error: None,
            revision: 0,
            open_group: None,
        }
    }

    /// The current (always valid) scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Counts applied changes; the app rebuilds the simulation when it moves.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// The current selection.
    pub fn selection(&self) -> Option<Selection> {
        self.selection
    }

    /// Selects something (or nothing); an index past the end selects nothing.
    pub fn select(&mut self, selection: Option<Selection>) {
        self.selection = match selection {
            Some(Selection::Obstacle(i)) if i >= self.scenario.obstacles.len() => None,
            other => other,
        };
    }

    /// Why the last edit was refused, until the next successful edit.
    pub fn error(&self) -> Option<&EditError> {
        self.error.as_ref()
    }

    /// The corners clicked so far with the polygon tool.
    pub(crate) fn polygon_draft(&self) -> &[DVec2] {
        &self.polygon_draft
    }

    /// Whether a drag is in progress (the view must not pan then).
    pub(crate) fn is_dragging(&self) -> bool {
        self.drag.is_some()
    }

    /// Whether undo has something to restore.
    pub fn can_undo(&self) -> bool {
        self.history.can_undo()
    }

    /// Whether redo has something to restore.
    pub(crate) fn can_redo(&self) -> bool {
        self.history.can_redo()
    }

    /// Replaces the document (a file was opened): history, selection and drafts are dropped.
    pub(crate) fn replace_scenario(&mut self, scenario: Scenario) {
        self.open_group = None;
        self.scenario = scenario;
        self.history.clear();
        self.selection = None;
        self.drag = None;
        self.polygon_draft.clear();
        self.error = None;
        self.revision += 1;
    }

    /// Applies `edit` to a copy; keeps it (one undo step) when the result is valid, otherwise
    /// leaves the scenario unchanged and returns the first problem. For typed values in the
    /// inspector and any edit that is not a drag.
    pub fn apply(&mut self, edit: impl FnOnce(&mut Scenario)) -> Result<(), EditError> {
        self.open_group = None;
        self.apply_recorded(edit, true).map(|_| ())
    }

    /// As [`Editor::apply`], but the edits of one `group` (e.g. one inspector field while it
    /// is dragged or typed in) make a single undo step until [`Editor::end_group`]: dragging a
    /// value changes it every frame and typing changes it every keystroke, and Ctrl+Z must
    /// undo the whole change, not its last frame.
    pub(crate) fn apply_in_group(
        &mut self,
        group: u64,
        edit: impl FnOnce(&mut Scenario),
    ) -> Result<(), EditError> {
        let record = self.open_group != Some(group);
        if self.apply_recorded(edit, record)? {
            self.open_group = Some(group);
        }
        Ok(())
    }

    /// Closes the open edit group: the next edit is a new undo step.
    pub(crate) fn end_group(&mut self) {
        self.open_group = None;
    }

    /// Applies `edit` when valid, recording the state before it when `record`; returns
    /// whether anything changed.
    fn apply_recorded(
        &mut self,
        edit: impl FnOnce(&mut Scenario),
        record: bool,
    ) -> Result<bool, EditError> {
        let mut candidate = self.scenario.clone();
        edit(&mut candidate);
        if candidate == self.scenario {
            return Ok(false);
        }
        match first_issue(&candidate) {
            Some(problem) => {
                self.error = Some(problem.clone());
                Err(problem)
            }
            None => {
                let before = std::mem::replace(&mut self.scenario, candidate);
                if record {
                    self.history.record(before);
                }
                self.error = None;
                self.revision += 1;
                Ok(true)
            }
        }
    }

    /// Steps back one edit (Ctrl+Z). Returns whether anything changed.
    pub fn undo(&mut self) -> bool {
        self.cancel();
        match self.history.undo(&self.scenario) {
            Some(previous) => {
                self.scenario = previous;
                self.after_history_step();
                true
            }
            None => false,
        }
    }

    /// Redoes an undone edit (Ctrl+Shift+Z). Returns whether anything changed.
    pub(crate) fn redo(&mut self) -> bool {
        self.cancel();
        match self.history.redo(&self.scenario) {
            Some(next) => {
                self.scenario = next;
                self.after_history_step();
                true
            }
            None => false,
        }
    }

    fn after_history_step(&mut self) {
        self.select(self.selection);
        self.error = None;
        self.revision += 1;
    }

    /// Deletes the selected obstacle (Delete key). The start and target cannot be deleted.
    pub fn delete_selected(&mut self) -> Result<(), EditError> {
        let Some(Selection::Obstacle(i)) = self.selection else {
            return Ok(());
        };
        self.apply(|s| {
            if i < s.obstacles.len() {
                s.obstacles.remove(i);
            }
        })?;
        self.selection = None;
        Ok(())
    }

    /// What lies under `point`, within `tolerance` metres (the window passes a few pixels'
    /// worth). Handles of the selected obstacle win, then the start heading, start and
    /// target, then obstacles from the topmost (last drawn) down.
    pub fn pick(&self, point: DVec2, tolerance: f64) -> Option<Pick> {
        if let Some(Selection::Obstacle(i)) = self.selection
            && let Some(obstacle) = self.scenario.obstacles.get(i)
        {
            let nearest = shapes::handles(obstacle)
                .into_iter()
                .map(|(handle, at)| (handle, at.distance(point)))
                .filter(|(_, distance)| *distance <= tolerance)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((handle, _)) = nearest {
                return Some(Pick::Handle(i, handle));
            }
        }
        let start = self.scenario.start.position();
        if heading_handle(&self.scenario).distance(point) <= tolerance {
            return Some(Pick::StartHeading);
        }
        let marker_radius = self.scenario.robot.body_radius.max(tolerance);
        if start.distance(point) <= marker_radius {
            return Some(Pick::Start);
        }
        if self.scenario.target.to_dvec2().distance(point) <= marker_radius.max(0.15) {
            return Some(Pick::Target);
        }
        self.scenario
            .obstacles
            .iter()
            .enumerate()
            .rev()
            .find(|(_, o)| obstacle_distance(o, point) <= tolerance)
            .map(|(i, _)| Pick::Obstacle(i))
    }

    /// The pointer went down at `point` (m). Select picks and starts a drag on what is hit
    /// (or clears the selection); the shape tools start creating; the polygon tool adds a
    /// corner or closes the polygon on its first corner.
    pub fn pointer_down(&mut self, point: DVec2, tolerance: f64) {
        self.open_group = None;
        self.drag = None;
        match self.tool {
            Tool::Select => {
                let picked = self.pick(point, tolerance);
                self.selection = picked.map(|p| match p {
                    Pick::Handle(i, _) | Pick::Obstacle(i) => Selection::Obstacle(i),
                    Pick::Start | Pick::StartHeading => Selection::Start,
                    Pick::Target => Selection::Target,
                });
                if let Some(pick) = picked {
                    self.drag = Some(Drag {
                        kind: DragKind::Move(pick),
                        before: self.scenario.clone(),
                        grab: point,
                    });
                }
            }
            Tool::Polygon => {
                let corner = self.snap.point(point);
                let closes = self.polygon_draft.len() >= 3
                    && self.polygon_draft[0].distance(point) <= tolerance;
                if closes {
                    // A failed close reports the problem and keeps the draft for fixing.
                    let _ = self.finish_polygon();
                } else {
                    self.polygon_draft.push(corner);
                }
            }
            tool @ (Tool::Rectangle | Tool::Circle | Tool::Wall) => {
                self.drag = Some(Drag {
                    kind: DragKind::Create(tool),
                    before: self.scenario.clone(),
                    grab: self.snap.point(point),
                });
            }
        }
    }

    /// The pointer moved to `point` with the button held: the dragged thing follows, through
    /// valid states only.
    pub fn pointer_drag(&mut self, point: DVec2) {
        let Some(drag) = &self.drag else {
            return;
        };
        let DragKind::Move(pick) = drag.kind else {
            // Shapes being created are only drawn (see `creation_preview`) until release.
            return;
        };
        let mut candidate = drag.before.clone();
        move_picked(&mut candidate, pick, drag.grab, point, &self.snap);
        if candidate == self.scenario {
            return;
        }
        match first_issue(&candidate) {
            None => {
                self.scenario = candidate;
                self.error = None;
                self.revision += 1;
            }
            Some(problem) => self.error = Some(problem),
        }
    }

    /// The pointer was released at `point`: a move becomes one undo step; a creation adds
    /// the new obstacle (a click without dragging creates a default-sized one).
    pub fn pointer_up(&mut self, point: DVec2) {
        let Some(drag) = self.drag.take() else {
            return;
        };
        match drag.kind {
            DragKind::Move(_) => {
                if drag.before != self.scenario {
                    self.history.record(drag.before);
                }
            }
            DragKind::Create(tool) => {
                let end = self.snap.point(point);
                if let Some(obstacle) = created_obstacle(tool, drag.grab, end) {
                    let index = self.scenario.obstacles.len();
                    if self.apply(|s| s.obstacles.push(obstacle)).is_ok() {
                        self.selection = Some(Selection::Obstacle(index));
                    }
                }
            }
        }
    }

    /// The obstacle a creation drag would add if released at `point`, for drawing a preview.
    pub(crate) fn creation_preview(&self, point: DVec2) -> Option<ObstacleSpec> {
        let drag = self.drag.as_ref()?;
        match drag.kind {
            DragKind::Create(tool) => created_obstacle(tool, drag.grab, self.snap.point(point)),
            DragKind::Move(_) => None,
        }
    }

    /// Closes the polygon being drawn (double-click or Enter). Needs three corners; an
    /// invalid polygon (e.g. self-intersecting) is refused and the draft kept.
    pub(crate) fn finish_polygon(&mut self) -> Result<(), EditError> {
        if self.polygon_draft.len() < 3 {
            self.error = Some(EditError::TooFewCorners);
            return Err(EditError::TooFewCorners);
        }
        let mut corners = self.polygon_draft.clone();
        corners.dedup_by(|a, b| a.distance(*b) < 1e-9);
        let obstacle = ObstacleSpec::Polygon {
            name: String::new(),
            vertices: corners.into_iter().map(Coord::from).collect(),
        };
        let index = self.scenario.obstacles.len();
        self.apply(|s| s.obstacles.push(obstacle))?;
        self.polygon_draft.clear();
        self.selection = Some(Selection::Obstacle(index));
        Ok(())
    }

    /// Abandons the drag or the polygon draft (Escape); a half-done move is rolled back.
    pub fn cancel(&mut self) {
        self.open_group = None;
        if let Some(drag) = self.drag.take()
            && matches!(drag.kind, DragKind::Move(_))
            && drag.before != self.scenario
        {
            self.scenario = drag.before;
            self.revision += 1;
        }
        self.polygon_draft.clear();
    }
}

/// The first validation problem of `scenario`, with its field.
pub(crate) fn first_issue(scenario: &Scenario) -> Option<EditError> {
    scenario
        .issues()
        .into_iter()
        .next()
        .map(|issue| EditError::Invalid {
            field: issue.path.to_string(),
            message: issue.message,
        })
}

/// Why the editor refused an edit; the scenario is left as it was.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EditError {
    /// The edited scenario would break a rule of the file format: the first one broken,
    /// with the field it is about (`obstacles[2].radius`).
    #[error("{field}: {message}")]
    Invalid {
        /// The field path.
        field: String,
        /// What is wrong there.
        message: String,
    },
    /// A polygon was closed with fewer than three corners.
    #[error("a polygon needs at least three corners")]
    TooFewCorners,
}

/// Where the start's heading handle is: the tip of the heading arrow.
pub(crate) fn heading_handle(scenario: &Scenario) -> DVec2 {
    let heading = scenario.start.heading_deg.to_radians();
    scenario.start.position() + DVec2::from_angle(heading) * HEADING_HANDLE_LENGTH
}

/// Distance (m) from `point` to the obstacle, 0 inside; walls and thin shapes are picked by
/// their outline as well as their area.
fn obstacle_distance(obstacle: &ObstacleSpec, point: DVec2) -> f64 {
    let by_area = signed_distance(obstacle, point).max(0.0);
    match obstacle {
        ObstacleSpec::Wall { from, to, .. } => by_area.min(
            crate::sim::geometry::point_segment_distance(point, from.to_dvec2(), to.to_dvec2()),
        ),
        _ => by_area,
    }
}

/// Applies a move of `pick` from `grab` to `point` to `scenario` (the state at drag start).
fn move_picked(scenario: &mut Scenario, pick: Pick, grab: DVec2, point: DVec2, snap: &Snap) {
    match pick {
        Pick::Obstacle(i) => {
            if let Some(obstacle) = scenario.obstacles.get_mut(i) {
                let anchor = shapes::centre(obstacle);
                let delta = snap.point(anchor + (point - grab)) - anchor;
                obstacle.translate(delta);
            }
        }
        Pick::Handle(i, handle) => {
            if let Some(obstacle) = scenario.obstacles.get_mut(i) {
                let target = if handle == Handle::Rotate {
                    point
                } else {
                    snap.point(point)
                };
                *obstacle = shapes::drag_handle(obstacle, handle, grab, target, snap.angle_step());
            }
        }
        Pick::Start => {
            let anchor = scenario.start.position();
            let moved = snap.point(anchor + (point - grab));
            scenario.start.x = moved.x;
            scenario.start.y = moved.y;
        }
        Pick::StartHeading => {
            let direction = point - scenario.start.position();
            if direction.length() > 1e-6 {
                let mut heading = direction.to_angle();
                if let Some(step) = snap.angle_step() {
                    heading = (heading / step).round() * step;
                }
                scenario.start.heading_deg = shapes::normalise_degrees(heading.to_degrees());
            }
        }
        Pick::Target => {
            let anchor = scenario.target.to_dvec2();
            let moved = snap.point(anchor + (point - grab));
            scenario.target.x = moved.x;
            scenario.target.y = moved.y;
        }
    }
}

/// The obstacle a creation drag from `from` to `to` makes; a click (no real drag) gives a
/// default size around the click.
fn created_obstacle(tool: Tool, from: DVec2, to: DVec2) -> Option<ObstacleSpec> {
    let clicked = from.distance(to) < shapes::MIN_SIZE;
    let name = String::new();
    Some(match tool {
        Tool::Rectangle => {
            let (min, max) = if clicked {
                (from - DVec2::new(0.5, 0.25), from + DVec2::new(0.5, 0.25))
            } else {
                let size = (to - from).abs().max(DVec2::splat(shapes::MIN_SIZE));
                let min = from.min(to);
                (min, min + size)
            };
            ObstacleSpec::Rectangle {
                name,
                min: Coord::from(min),
                max: Coord::from(max),
                angle_deg: 0.0,
            }
        }
        Tool::Circle => ObstacleSpec::Circle {
            name,
            center: Coord::from(from),
            radius: if clicked { 0.3 } else { from.distance(to) },
        },
        Tool::Wall => {
            let end = if clicked { from + DVec2::X } else { to };
            ObstacleSpec::Wall {
                name,
                from: Coord::from(from),
                to: Coord::from(end),
                thickness: DEFAULT_WALL_THICKNESS,
            }
        }
        Tool::Select | Tool::Polygon => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOLERANCE: f64 = 0.05;

    fn scenario() -> Scenario {
        let text = r#"Scenario(
            name: "editor test",
            arena: (min: (0.0, 0.0), max: (12.0, 8.0)),
            start: (x: 1.0, y: 4.0, heading_deg: 0.0),
            target: (x: 11.0, y: 4.0),
            obstacles: [
                Rectangle(name: "A", min: (4.0, 3.0), max: (5.0, 5.0)),
                Circle(center: (8.0, 6.0), radius: 0.5),
            ],
        )"#;
        match Scenario::from_ron_str(text, "test") {
            Ok(s) => s,
            Err(e) => panic!("test scenario is invalid: {e}"),
        }
    }

    fn rectangle_min(editor: &Editor, i: usize) -> DVec2 {
        match &editor.scenario().obstacles[i] {
            ObstacleSpec::Rectangle { min, .. } => min.to_dvec2(),
            other => panic!("obstacle {i} is {other:?}"),
        }
    }

    #[test]
    fn pick_finds_obstacles_start_target_and_nothing() {
        let editor = Editor::new(scenario());
        assert_eq!(
            editor.pick(DVec2::new(4.5, 4.0), TOLERANCE),
            Some(Pick::Obstacle(0))
        );
        assert_eq!(
            editor.pick(DVec2::new(8.3, 6.0), TOLERANCE),
            Some(Pick::Obstacle(1))
        );
        assert_eq!(
            editor.pick(DVec2::new(1.05, 4.05), TOLERANCE),
            Some(Pick::Start)
        );
        assert_eq!(
            editor.pick(DVec2::new(1.6, 4.0), TOLERANCE),
            Some(Pick::StartHeading)
        );
        assert_eq!(
            editor.pick(DVec2::new(11.0, 4.1), TOLERANCE),
            Some(Pick::Target)
        );
        assert_eq!(editor.pick(DVec2::new(6.5, 1.0), TOLERANCE), None);
        // Just outside the rectangle but within the tolerance still picks it.
        assert_eq!(
            editor.pick(DVec2::new(5.04, 4.0), TOLERANCE),
            Some(Pick::Obstacle(0))
        );
    }

    #[test]
    fn handles_of_the_selected_obstacle_win_over_its_body() {
        let mut editor = Editor::new(scenario());
        editor.select(Some(Selection::Obstacle(0)));
        assert_eq!(
            editor.pick(DVec2::new(5.0, 5.0), TOLERANCE),
            Some(Pick::Handle(0, Handle::Corner(2)))
        );
        assert_eq!(
            editor.pick(
                DVec2::new(4.5, 5.0 + shapes::ROTATE_HANDLE_OFFSET),
                TOLERANCE
            ),
            Some(Pick::Handle(0, Handle::Rotate))
        );
    }

    #[test]
    fn dragging_an_obstacle_moves_it_and_is_one_undo_step() {
        let mut editor = Editor::new(scenario());
        editor.pointer_down(DVec2::new(4.5, 4.0), TOLERANCE);
        assert_eq!(editor.selection(), Some(Selection::Obstacle(0)));
        editor.pointer_drag(DVec2::new(5.0, 4.2));
        editor.pointer_drag(DVec2::new(5.5, 4.5));
        editor.pointer_up(DVec2::new(5.5, 4.5));
        assert!((rectangle_min(&editor, 0) - DVec2::new(5.0, 3.5)).length() < 1e-9);
        assert!(editor.undo());
        assert!((rectangle_min(&editor, 0) - DVec2::new(4.0, 3.0)).length() < 1e-9);
        assert!(!editor.undo(), "the whole drag must be a single undo step");
        assert!(editor.redo());
        assert!((rectangle_min(&editor, 0) - DVec2::new(5.0, 3.5)).length() < 1e-9);
    }

    #[test]
    fn dragging_onto_the_start_is_refused_and_keeps_the_last_valid_position() {
        let mut editor = Editor::new(scenario());
        editor.pointer_down(DVec2::new(4.5, 4.0), TOLERANCE);
        editor.pointer_drag(DVec2::new(4.0, 4.0));
        let valid = rectangle_min(&editor, 0);
        // The rectangle's centre onto the start: invalid.
        editor.pointer_drag(DVec2::new(1.0, 4.0));
        assert!(editor.error().is_some(), "an invalid drag must say why");
        assert_eq!(rectangle_min(&editor, 0), valid);
        assert!(editor.scenario().validate().is_ok());
    }

    #[test]
    fn snapping_puts_moved_centres_on_the_grid() {
        let mut editor = Editor::new(scenario());
        editor.snap.enabled = true;
        editor.snap.grid = 0.5;
        editor.pointer_down(DVec2::new(8.0, 6.0), TOLERANCE);
        editor.pointer_drag(DVec2::new(8.37, 5.12));
        editor.pointer_up(DVec2::new(8.37, 5.12));
        match &editor.scenario().obstacles[1] {
            ObstacleSpec::Circle { center, .. } => {
                assert_eq!((center.0, center.1), (8.5, 5.0));
            }
            other => panic!("{other:?}"),
        }
        let snapped = editor.snap.point(DVec2::new(1.26, -0.74));
        assert_eq!(snapped, DVec2::new(1.5, -0.5));
    }

    #[test]
    fn start_heading_follows_the_handle_in_degrees() {
        let mut editor = Editor::new(scenario());
        let tip = heading_handle(editor.scenario());
        editor.pointer_down(tip, TOLERANCE);
        editor.pointer_drag(DVec2::new(1.0, 5.0));
        editor.pointer_up(DVec2::new(1.0, 5.0));
        assert!((editor.scenario().start.heading_deg - 90.0).abs() < 1e-9);
    }

    #[test]
    fn target_drag_moves_the_target() {
        let mut editor = Editor::new(scenario());
        editor.pointer_down(DVec2::new(11.0, 4.0), TOLERANCE);
        editor.pointer_drag(DVec2::new(10.0, 2.0));
        editor.pointer_up(DVec2::new(10.0, 2.0));
        assert_eq!(editor.scenario().target.x, 10.0);
        assert_eq!(editor.scenario().target.y, 2.0);
        assert_eq!(editor.selection(), Some(Selection::Target));
    }

    #[test]
    fn creation_tools_add_shapes_and_undo_removes_them() {
        let mut editor = Editor::new(scenario());
        editor.tool = Tool::Rectangle;
        editor.pointer_down(DVec2::new(6.0, 1.0), TOLERANCE);
        editor.pointer_drag(DVec2::new(7.0, 2.0));
        assert!(editor.creation_preview(DVec2::new(7.0, 2.0)).is_some());
        editor.pointer_up(DVec2::new(7.0, 2.0));
        assert_eq!(editor.scenario().obstacles.len(), 3);
        assert_eq!(editor.selection(), Some(Selection::Obstacle(2)));

        editor.tool = Tool::Wall;
        editor.pointer_down(DVec2::new(6.0, 7.0), TOLERANCE);
        editor.pointer_up(DVec2::new(9.0, 7.0));
        editor.tool = Tool::Circle;
        editor.pointer_down(DVec2::new(10.0, 1.0), TOLERANCE);
        editor.pointer_up(DVec2::new(10.0, 1.0));
        assert_eq!(editor.scenario().obstacles.len(), 5);
        assert!(editor.undo() && editor.undo() && editor.undo());
        assert_eq!(editor.scenario().obstacles.len(), 2);
    }

    #[test]
    fn polygon_closes_on_its_first_corner_or_on_finish() {
        let mut editor = Editor::new(scenario());
        editor.tool = Tool::Polygon;
        for corner in [(6.0, 1.0), (7.0, 1.0), (7.0, 2.0)] {
            editor.pointer_down(DVec2::new(corner.0, corner.1), TOLERANCE);
        }
        assert_eq!(editor.polygon_draft().len(), 3);
        editor.pointer_down(DVec2::new(6.01, 1.0), TOLERANCE);
        assert!(editor.polygon_draft().is_empty());
        assert_eq!(editor.scenario().obstacles.len(), 3);

        editor.pointer_down(DVec2::new(9.0, 1.0), TOLERANCE);
        editor.pointer_down(DVec2::new(10.0, 1.0), TOLERANCE);
        assert!(
            editor.finish_polygon().is_err(),
            "two corners are not a polygon"
        );
        editor.pointer_down(DVec2::new(10.0, 2.0), TOLERANCE);
        assert!(editor.finish_polygon().is_ok());
        assert_eq!(editor.scenario().obstacles.len(), 4);
    }

    #[test]
    fn delete_removes_the_selected_obstacle() {
        let mut editor = Editor::new(scenario());
        editor.select(Some(Selection::Obstacle(0)));
        assert!(editor.delete_selected().is_ok());
        assert_eq!(editor.scenario().obstacles.len(), 1);
        assert_eq!(editor.selection(), None);
        assert!(editor.undo());
        assert_eq!(editor.scenario().obstacles.len(), 2);
    }

    #[test]
    fn an_invalid_typed_edit_is_refused_with_the_field() {
        let mut editor = Editor::new(scenario());
        let before = editor.scenario().clone();
        let result = editor.apply(|s| {
            if let ObstacleSpec::Circle { radius, .. } = &mut s.obstacles[1] {
                *radius = -1.0;
            }
        });
        match result {
            Err(EditError::Invalid { field, .. }) => {
                assert!(field.starts_with("obstacles[1]"), "field: {field}")
            }
            other => panic!("expected an invalid edit, got {other:?}"),
        }
        assert_eq!(editor.scenario(), &before);
        assert!(!editor.can_undo());
    }

    #[test]
    fn a_new_edit_after_undo_drops_the_redo_stack() {
        let mut editor = Editor::new(scenario());
        assert!(editor.apply(|s| s.target.x = 10.0).is_ok());
        assert!(editor.undo());
        assert!(editor.can_redo());
        assert!(editor.apply(|s| s.target.y = 3.0).is_ok());
        assert!(!editor.can_redo());
    }

    #[test]
    fn edits_in_one_group_are_one_undo_step_until_the_group_ends() {
        let mut editor = Editor::new(scenario());
        // A value dragged over three frames, then a second drag of the same field.
        for x in [10.5, 10.0, 9.5] {
            assert!(editor.apply_in_group(7, |s| s.target.x = x).is_ok());
        }
        editor.end_group();
        assert!(editor.apply_in_group(7, |s| s.target.x = 9.0).is_ok());
        assert!(editor.undo());
        assert_eq!(
            editor.scenario().target.x,
            9.5,
            "the second drag is its own step"
        );
        assert!(editor.undo());
        assert_eq!(
            editor.scenario().target.x,
            11.0,
            "the first drag is one step"
        );
        assert!(!editor.can_undo());
    }

    #[test]
    fn another_field_or_an_undo_starts_a_new_step() {
        let mut editor = Editor::new(scenario());
        assert!(editor.apply_in_group(1, |s| s.target.x = 10.0).is_ok());
        assert!(editor.apply_in_group(2, |s| s.target.y = 3.0).is_ok());
        assert!(editor.undo());
        assert_eq!(editor.scenario().target.y, 4.0);
        assert_eq!(editor.scenario().target.x, 10.0);
        // Typing on in field 1 after the undo must be undoable on its own.
        assert!(editor.apply_in_group(1, |s| s.target.x = 9.0).is_ok());
        assert!(editor.undo());
        assert_eq!(editor.scenario().target.x, 10.0);
        // A refused value leaves the group as it was and records nothing.
        assert!(editor.apply_in_group(1, |s| s.target.x = f64::NAN).is_err());
        assert_eq!(editor.scenario().target.x, 10.0);
        assert!(editor.undo());
        assert_eq!(editor.scenario().target.x, 11.0);
        assert!(!editor.can_undo());
    }

    #[test]
    fn cancel_rolls_back_a_half_done_move() {
        let mut editor = Editor::new(scenario());
        editor.pointer_down(DVec2::new(4.5, 4.0), TOLERANCE);
        editor.pointer_drag(DVec2::new(6.5, 4.0));
        editor.cancel();
        assert!((rectangle_min(&editor, 0) - DVec2::new(4.0, 3.0)).length() < 1e-9);
        assert!(!editor.can_undo());
    }
}
