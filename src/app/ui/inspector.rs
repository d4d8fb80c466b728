//! The inspector: the selected obstacle's, the start's or the target's fields, typed or
//! dragged, each change one validated, undoable edit of the editor.

use egui::Ui;

use crate::app::change::Change;
use crate::app::editor::{Editor, Selection};
use crate::app::view::Notice;
use crate::scenario::ObstacleSpec;

/// A numeric field that edits the scenario through the editor (validated, undoable).
fn number_ui(
    ui: &mut Ui,
    editor: &mut Editor,
    changes: &mut Vec<Change>,
    label: &str,
    value: f64,
    speed: f64,
    set: impl FnOnce(&mut crate::scenario::Scenario, f64),
) {
    let label_response = ui.label(label);
    let mut edited = value;
    let unit = if label.contains('°') { "°" } else { " m" };
    let response = ui
        .add(
            egui::DragValue::new(&mut edited)
                .speed(speed)
                .max_decimals(3)
                .suffix(unit),
        )
        // Screen readers (and tests) find the field by its label.
        .labelled_by(label_response.id);
    // One drag, or one spell of typing, is one undo step.
    let group = response.id.value();
    if response.changed()
        && edited != value
        && let Err(problem) = editor.apply_in_group(group, |s| set(s, edited))
    {
        changes.push(Notice::error(format!("refused: {problem}")).into());
    }
    if response.drag_stopped() || response.lost_focus() {
        editor.end_group();
    }
    ui.end_row();
}

/// The selected thing's fields, editable by typing (degrees in the UI, metres elsewhere).
/// Returns why an edit was refused.
pub(crate) fn inspector_ui(ui: &mut Ui, editor: &mut Editor) -> Vec<Change> {
    let mut changes = Vec::new();
    ui.heading("Selection");
    let Some(selection) = editor.selection() else {
        ui.weak("click an obstacle, the start or the target");
        return changes;
    };
    egui::Grid::new("inspector")
        .num_columns(2)
        .show(ui, |ui| match selection {
            Selection::Start => {
                let start = editor.scenario().start;
                number_ui(ui, editor, &mut changes, "x (m)", start.x, 0.01, |s, v| {
                    s.start.x = v
                });
                number_ui(ui, editor, &mut changes, "y (m)", start.y, 0.01, |s, v| {
                    s.start.y = v
                });
                number_ui(
                    ui,
                    editor,
                    &mut changes,
                    "heading (°)",
                    start.heading_deg,
                    1.0,
                    |s, v| s.start.heading_deg = v,
                );
            }
            Selection::Target => {
                let target = editor.scenario().target;
                number_ui(ui, editor, &mut changes, "x (m)", target.x, 0.01, |s, v| {
                    s.target.x = v
                });
                number_ui(ui, editor, &mut changes, "y (m)", target.y, 0.01, |s, v| {
                    s.target.y = v
                });
            }
            Selection::Obstacle(i) => {
                let Some(obstacle) = editor.scenario().obstacles.get(i).cloned() else {
                    return;
                };
                ui.label("kind");
                ui.label(obstacle.kind());
                ui.end_row();
                obstacle_fields_ui(ui, editor, &mut changes, i, &obstacle);
            }
        });
    changes
}

/// The fields of obstacle `i`, by its kind.
fn obstacle_fields_ui(
    ui: &mut Ui,
    editor: &mut Editor,
    changes: &mut Vec<Change>,
    i: usize,
    obstacle: &ObstacleSpec,
) {
    macro_rules! field {
        ($label:expr, $value:expr, $speed:expr, $pattern:pat => $target:expr) => {
            number_ui(ui, editor, changes, $label, $value, $speed, move |s, v| {
                if let Some($pattern) = s.obstacles.get_mut(i) {
                    *$target = v;
                }
            })
        };
    }
    match obstacle {
        ObstacleSpec::Rectangle {
            min,
            max,
            angle_deg,
            ..
        } => {
            field!("min x (m)", min.0, 0.01, ObstacleSpec::Rectangle { min, .. } => &mut min.0);
            field!("min y (m)", min.1, 0.01, ObstacleSpec::Rectangle { min, .. } => &mut min.1);
            field!("max x (m)", max.0, 0.01, ObstacleSpec::Rectangle { max, .. } => &mut max.0);
            field!("max y (m)", max.1, 0.01, ObstacleSpec::Rectangle { max, .. } => &mut max.1);
            field!("angle (°)", *angle_deg, 1.0, ObstacleSpec::Rectangle { angle_deg, .. } => angle_deg);
        }
        ObstacleSpec::Circle { center, radius, .. } => {
            field!("centre x (m)", center.0, 0.01, ObstacleSpec::Circle { center, .. } => &mut center.0);
            field!("centre y (m)", center.1, 0.01, ObstacleSpec::Circle { center, .. } => &mut center.1);
            field!("radius (m)", *radius, 0.01, ObstacleSpec::Circle { radius, .. } => radius);
        }
        ObstacleSpec::Wall {
            from,
            to,
            thickness,
            ..
        } => {
            field!("from x (m)", from.0, 0.01, ObstacleSpec::Wall { from, .. } => &mut from.0);
            field!("from y (m)", from.1, 0.01, ObstacleSpec::Wall { from, .. } => &mut from.1);
            field!("to x (m)", to.0, 0.01, ObstacleSpec::Wall { to, .. } => &mut to.0);
            field!("to y (m)", to.1, 0.01, ObstacleSpec::Wall { to, .. } => &mut to.1);
            field!("thickness (m)", *thickness, 0.005, ObstacleSpec::Wall { thickness, .. } => thickness);
        }
        ObstacleSpec::Polygon { vertices, .. } => {
            ui.label("corners");
            ui.label(vertices.len().to_string());
            ui.end_row();
            ui.label("");
            ui.weak("drag the corner handles");
            ui.end_row();
        }
    }
}
