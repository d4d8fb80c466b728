//! Nothing lost on a crash: edits not yet saved are copied to the state folder a moment after
//! they are made; a window started afterwards offers them back (Restore or Discard); saving
//! removes the copy. Each test uses its own folder.

#![cfg(feature = "window")]

use crate::common::temp_dir;

use std::path::Path;

use crate::common::window::{SCENARIO, app, harness};
use egui_kittest::kittest::Queryable;
use fuzzynav::app::App;
use fuzzynav::app::recovery::Recovery;
use fuzzynav::scenario::Scenario;

/// Moves the start by 0.3 m, as a drag in the editor would.
fn edit(app: &mut App) {
    app.document
        .editor
        .apply(|s| s.start.x += 0.3)
        .expect("a valid edit");
}

fn copy_exists(dir: &Path) -> bool {
    dir.join("recovery.ron").is_file()
}

#[test]
fn a_window_dropped_with_unsaved_edits_gives_them_back_on_the_next_start() {
    let dir = temp_dir("recovery-restore");
    let mut first = app();
    first.set_recovery(Recovery::in_dir(&dir));
    let mut h = harness(first);
    h.run_steps(2);
    assert!(!copy_exists(&dir), "nothing unsaved, nothing written");
    edit(h.state_mut());
    let edited = h.state().document.scenario().clone();
    h.run_steps(2);
    assert!(!copy_exists(&dir), "written only once the edit settled");
    h.run_steps(60);
    assert!(copy_exists(&dir), "written a moment after the edit");
    // The window dies without saving or asking.
    drop(h);

    let mut second = app();
    second.set_recovery(Recovery::in_dir(&dir));
    let mut h2 = harness(second);
    h2.run_steps(2);
    h2.get_by_label("Restore").click();
    h2.run_steps(3);
    let state = h2.state();
    assert_eq!(state.document.scenario(), &edited);
    assert!(
        state.document.is_dirty(),
        "restored edits are still unsaved"
    );
    assert_eq!(state.document.path.as_deref(), Some(Path::new(SCENARIO)));
    assert!(copy_exists(&dir), "kept until saved");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn saving_removes_the_copy_and_discarding_drops_it() {
    let dir = temp_dir("recovery-save");
    let file = dir.join("scene.ron");
    std::fs::copy(SCENARIO, &file).expect("copy the scenario");
    let scenario = Scenario::load(&file).expect("loads");
    let mut first = App::new(scenario, Some(file.clone())).expect("the app starts");
    let state_dir = dir.join("state");
    first.set_recovery(Recovery::in_dir(&state_dir));
    let mut h = harness(first);
    edit(h.state_mut());
    h.run_steps(60);
    assert!(copy_exists(&state_dir));
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    h.run_steps(2);
    assert!(!h.state().document.is_dirty());
    assert!(!copy_exists(&state_dir), "saving removes the copy");
    assert_eq!(
        Scenario::load(&file).expect("saved").start,
        h.state().document.scenario().start
    );

    // Edited again and killed; the next start discards the copy.
    edit(h.state_mut());
    h.run_steps(60);
    assert!(copy_exists(&state_dir));
    drop(h);
    let mut second = app();
    second.set_recovery(Recovery::in_dir(&state_dir));
    let mut h2 = harness(second);
    h2.run_steps(2);
    h2.get_by_label("Discard").click();
    h2.run_steps(3);
    assert!(!copy_exists(&state_dir));
    assert!(!h2.state().document.is_dirty());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_open_dialog_offers_the_recent_files_of_this_and_earlier_sessions() {
    let dir = temp_dir("recent-files");
    // A file away from the folder the dialog starts in (the current file's), so only the
    // recent list can offer it.
    let elsewhere = dir.join("from-earlier.ron");
    std::fs::copy("scenarios/u_trap.ron", &elsewhere).expect("copy");
    let mut earlier = app();
    earlier.set_recovery(Recovery::in_dir(&dir));
    assert!(earlier.open_now(&elsewhere));
    drop(earlier);

    let mut later = app();
    later.set_recovery(Recovery::in_dir(&dir));
    assert!(later.open_now(Path::new(SCENARIO)));
    let mut h = harness(later);
    h.run_steps(2);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    h.run_steps(3);
    assert!(h.state().view.dialogs.file_browser.is_some());
    h.get_by_label("from-earlier.ron").click();
    h.run_steps(3);
    let state = h.state();
    assert!(
        state.view.dialogs.file_browser.is_none(),
        "the dialog closes"
    );
    let opened = state.document.path.as_deref().expect("a file");
    assert_eq!(opened, std::path::absolute(&elsewhere).unwrap());
    let kept = fuzzynav::app::recent::RecentFiles::load(Some(&dir));
    assert!(kept.paths()[0].ends_with("from-earlier.ron"));
    assert!(kept.paths()[1].ends_with(SCENARIO));
    let _ = std::fs::remove_dir_all(&dir);
}
