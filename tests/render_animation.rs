//! `render --animate`: a run written as GIF and APNG has one frame per `every` steps plus the
//! start (and the end when it falls between), each the renderer's full frame once composed.
//! Drawn on the software rasterizer.

use std::path::{Path, PathBuf};
use std::process::Command;

use fuzzynav::nav::{Controllers, Method, build_navigator};
use fuzzynav::render::animation::{AnimationOptions, frame_steps, record_animation};
use fuzzynav::render::{HeadlessOptions, HeadlessRenderer, RenderOptions, SceneView};
use fuzzynav::scenario::Scenario;
use fuzzynav::sim::Simulation;

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fuzzynav-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn simple_field() -> Scenario {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    Scenario::load(&root.join("scenarios/simple_field.ron")).expect("bundled scenario")
}

/// The first 2.05 s of the simple field: 205 steps.
fn make_simulation() -> Simulation {
    let mut config = simple_field().simulation_config();
    config.max_time = 2.05;
    let controllers = Controllers::defaults().expect("embedded controllers parse");
    let navigator = build_navigator(Method::Proposed, &controllers, config.seed).expect("binds");
    Simulation::new(config, navigator)
}

fn options() -> AnimationOptions {
    AnimationOptions {
        size: (320, 200),
        fps: 10,
        every_steps: 20,
        adapter: HeadlessOptions {
            software: true,
            no_msaa: false,
        },
        memory: false,
    }
}

#[test]
fn a_gif_has_one_frame_per_k_steps_and_the_end() {
    let dir = temp_dir("animation-gif");
    let path = dir.join("run.gif");
    let stats = record_animation(make_simulation, &path, options(), |_, _| {})
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(stats.steps, 205);
    // Steps 0, 20, …, 200, and 205.
    assert_eq!(frame_steps(205, 20).len(), 12);
    assert_eq!(stats.frames, 12);

    let file = std::fs::File::open(&path).expect("written");
    let decoder = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(file)).expect("GIF");
    let frames = image::AnimationDecoder::into_frames(decoder)
        .collect_frames()
        .expect("decodes");
    assert_eq!(frames.len(), 12);
    for frame in &frames {
        assert_eq!(frame.buffer().dimensions(), (320, 200));
        assert_eq!(frame.delay().numer_denom_ms(), (100, 1));
    }
    // The robot moves: the last frame is not the first.
    let first = frames[0].buffer();
    let last = frames[11].buffer();
    let differing = first
        .pixels()
        .zip(last.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(differing > 100, "{differing} pixels changed");
    // 256 colours: the composed last frame is the renderer's final picture up to the palette
    // (a palette per rectangle once turned labels purple and kept them so).
    let direct = final_render();
    let off = last
        .pixels()
        .zip(direct.pixels())
        .filter(|(a, b)| (0..3).any(|c| a[c].abs_diff(b[c]) > 64))
        .count();
    // Measured: 2 of 64 000 (antialiased edges between two palette entries).
    assert!(
        off * 2000 < direct.len() / 4,
        "{off} pixels off by more than 64 in a channel"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The renderer's picture of the run's final state, at the animation's size.
fn final_render() -> image::RgbaImage {
    let mut sim = make_simulation();
    sim.run_to_end();
    let overlay = sim.navigator_overlay();
    let render_options = RenderOptions::default();
    let view = SceneView::from_simulation(&sim, &overlay, &render_options);
    let mut renderer = HeadlessRenderer::new(options().adapter).expect("software adapter");
    renderer
        .render_fitted(&view, options().size)
        .expect("renders")
        .0
}

#[test]
fn an_apng_has_the_same_frames_and_full_colour() {
    let dir = temp_dir("animation-apng");
    let path = dir.join("run.apng");
    let stats = record_animation(make_simulation, &path, options(), |_, _| {})
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(stats.frames, 12);
    let file = std::fs::File::open(&path).expect("written");
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .expect("PNG");
    let control = reader.info().animation_control.expect("animated");
    assert_eq!(control.num_frames, 12);
    let mut buffer = vec![0; reader.output_buffer_size().expect("size")];
    let mut decoded = 0;
    while reader.next_frame(&mut buffer).is_ok() {
        decoded += 1;
    }
    assert_eq!(decoded, 12);

    // Lossless: the frames composed (each a changed rectangle blended over the one before)
    // give exactly the renderer's picture of the final state.
    let file = std::fs::File::open(&path).expect("written");
    let decoder = image::codecs::png::PngDecoder::new(std::io::BufReader::new(file))
        .expect("PNG")
        .apng()
        .expect("APNG");
    let frames = image::AnimationDecoder::into_frames(decoder)
        .collect_frames()
        .expect("decodes");
    let composed = frames.last().expect("frames").buffer().clone();
    assert!(
        composed == final_render(),
        "the composed last frame differs from the render"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_command_writes_only_the_animation() {
    let dir = temp_dir("animation-cli");
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/simple_field.ron");
    let output = Command::new(env!("CARGO_BIN_EXE_fuzzynav"))
        .args([
            "render",
            scenario.to_str().unwrap(),
            "--animate",
            "run.gif",
            "--time-s",
            "1",
            "--every",
            "25",
            "--size",
            "160x100",
            "--software",
        ])
        .current_dir(&dir)
        .output()
        .expect("runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["run.gif"], "no scene.png beside it");
    let stdout = String::from_utf8_lossy(&output.stdout);
    // 100 steps at 25 per frame: 0, 25, 50, 75, 100.
    assert!(stdout.contains("5 frames of 100 steps"), "{stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}
