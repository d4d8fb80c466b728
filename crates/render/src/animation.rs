//! A whole run as an animation (GIF or APNG), drawn frame by frame by the same
//! [`HeadlessRenderer`] that writes `fuzzynav render`'s PNG, so every frame is what the window
//! shows at that moment.
//!
//! The run is simulated twice: once without a trace to learn how many steps it takes (so the
//! frame count, which APNG writes up front, and the progress bar's length are known), then
//! again while frames are captured; the simulation is deterministic, so both passes are the
//! same run. Frame `k` shows the state after `k × every` steps (frame 0 the start), and the
//! last frame the final state.
//!
//! To keep the files small, every frame after the first holds only the rectangle that changed
//! since the frame before, with the unchanged pixels inside it transparent: most of the scene
//! (floor, grid, obstacles, the trail so far) is written once. A GIF has one palette for all
//! frames, learnt (NeuQuant) from the first and the last frame, which between them hold every
//! colour the renderer uses (the legend shows each behaviour's and sonar state's colour in
//! every frame): a palette per changed rectangle would learn from few pixels and shift colours
//! that later frames keep.

use std::path::{Path, PathBuf};

use image::RgbaImage;

use super::RenderError;
use super::headless::{HeadlessOptions, HeadlessRenderer};
use super::view::{RenderOptions, SceneView};
use fuzzynav_sim::Simulation;

/// The animated formats, chosen by the output's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AnimationFormat {
    /// GIF: 256 colours per frame, plays everywhere.
    Gif,
    /// Animated PNG (`.apng`, or `.png`): full colour.
    Apng,
}

impl AnimationFormat {
    /// The format `path`'s extension asks for.
    pub fn from_path(path: &Path) -> Result<AnimationFormat, AnimationError> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("gif") => Ok(AnimationFormat::Gif),
            Some("apng" | "png") => Ok(AnimationFormat::Apng),
            _ => Err(AnimationError::Format {
                path: path.to_path_buf(),
            }),
        }
    }
}

/// How to draw the animation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnimationOptions {
    /// Frame size (px).
    pub size: (u32, u32),
    /// Frames per second of playback (GIF rounds the delay to 10 ms).
    pub fps: u32,
    /// Simulation steps per frame (≥ 1): at τ = 0.01 s, 10 steps per frame at 20 fps play
    /// twice as fast as real time.
    pub every_steps: u64,
    /// Which adapter draws.
    pub adapter: HeadlessOptions,
    /// Draw what the method remembers and its route ([`RenderOptions::memory`]).
    pub memory: bool,
}

/// The most frames one animation may have; past it, ask for a larger `every`.
pub(crate) const MAX_FRAMES: usize = 5000;

/// Why the animation was not written.
#[derive(Debug, thiserror::Error)]
pub enum AnimationError {
    /// The output's extension names no animated format.
    #[error("{}: an animation is written as .gif or .apng (from the file name)", path.display())]
    Format {
        /// The output file as given.
        path: PathBuf,
    },
    /// Options out of range.
    #[error("{0}")]
    Options(String),
    /// Drawing a frame failed.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// The GIF encoder failed.
    #[error("encoding the GIF")]
    Gif(#[from] gif::EncodingError),
    /// The APNG encoder failed.
    #[error("encoding the APNG")]
    Apng(#[from] png::EncodingError),
    /// The file could not be written.
    #[error(transparent)]
    Write(#[from] fuzzynav_files::WriteError),
}

/// The step counts at which frames are captured for a run of `total_steps`: 0, `every`,
/// 2 × `every`, …, and `total_steps` itself when it is not a multiple.
pub fn frame_steps(total_steps: u64, every_steps: u64) -> Vec<u64> {
    let every = every_steps.max(1);
    let mut steps: Vec<u64> = (0..=total_steps / every).map(|k| k * every).collect();
    if !total_steps.is_multiple_of(every) {
        steps.push(total_steps);
    }
    steps
}

/// What was written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AnimationStats {
    /// Frames in the file.
    pub frames: usize,
    /// Steps the run took.
    pub steps: u64,
    /// The file's size (bytes).
    pub bytes: usize,
}

/// Records the run that `make_simulation` builds (called twice, see the module doc) and writes
/// it to `path` (atomically) as GIF or APNG by the extension. `progress(done, total)` is called
/// after every frame.
pub fn record_animation(
    make_simulation: impl Fn() -> Simulation,
    path: &Path,
    options: AnimationOptions,
    mut progress: impl FnMut(usize, usize),
) -> Result<AnimationStats, AnimationError> {
    let format = AnimationFormat::from_path(path)?;
    if options.fps == 0 || options.fps > 100 {
        return Err(AnimationError::Options(format!(
            "--fps must be within 1..=100, got {}",
            options.fps
        )));
    }
    if options.every_steps == 0 {
        return Err(AnimationError::Options("--every must be at least 1".into()));
    }
    let mut renderer = HeadlessRenderer::new(options.adapter)?;
    let render_options = RenderOptions {
        memory: options.memory,
        ..RenderOptions::default()
    };
    let (total_steps, last_frame) = {
        let mut sim = make_simulation();
        sim.run_to_end();
        let overlay = sim.navigator_overlay();
        let view = SceneView::from_simulation(&sim, &overlay, &render_options);
        (sim.steps(), renderer.render_fitted(&view, options.size)?.0)
    };
    let steps = frame_steps(total_steps, options.every_steps);
    if steps.len() > MAX_FRAMES {
        return Err(AnimationError::Options(format!(
            "the run takes {total_steps} steps: {} frames at --every {}, more than {MAX_FRAMES}; \
             take a larger --every",
            steps.len(),
            options.every_steps
        )));
    }
    let mut sim = make_simulation();
    let mut render_now = |sim: &Simulation| -> Result<RgbaImage, RenderError> {
        let overlay = sim.navigator_overlay();
        let view = SceneView::from_simulation(sim, &overlay, &render_options);
        Ok(renderer.render_fitted(&view, options.size)?.0)
    };
    let first_frame = render_now(&sim)?;
    let mut bytes = Vec::new();
    let mut encoder = FrameEncoder::new(
        &mut bytes,
        format,
        options,
        steps.len(),
        [&first_frame, &last_frame],
    )?;
    for (index, &step) in steps.iter().enumerate() {
        while sim.steps() < step {
            if let fuzzynav_sim::StepStatus::Finished(_) = sim.step() {
                break;
            }
        }
        let frame = if index == 0 {
            first_frame.clone()
        } else {
            render_now(&sim)?
        };
        encoder.push(&frame)?;
        progress(index + 1, steps.len());
    }
    encoder.finish()?;
    fuzzynav_files::write_atomically(path, &bytes)?;
    Ok(AnimationStats {
        frames: steps.len(),
        steps: total_steps,
        bytes: bytes.len(),
    })
}

/// The rectangle (x, y, width, height) in which `current` differs from `previous`.
fn changed_rect(previous: &RgbaImage, current: &RgbaImage) -> Option<(u32, u32, u32, u32)> {
    let (mut x0, mut y0, mut x1, mut y1) = (u32::MAX, u32::MAX, 0, 0);
    for (x, y, pixel) in current.enumerate_pixels() {
        if previous.get_pixel(x, y) != pixel {
            x0 = x0.min(x);
            y0 = y0.min(y);
            x1 = x1.max(x);
            y1 = y1.max(y);
        }
    }
    (x0 != u32::MAX).then(|| (x0, y0, x1 - x0 + 1, y1 - y0 + 1))
}

/// The pixels of `current` inside `rect`, those equal to `previous` made fully transparent
/// (keeping their colour, so that a quantiser's transparent entry is a colour of the frame).
fn changed_pixels(
    previous: &RgbaImage,
    current: &RgbaImage,
    (x, y, width, height): (u32, u32, u32, u32),
) -> Vec<u8> {
    let mut out = Vec::with_capacity((width * height * 4) as usize);
    for row in y..y + height {
        for column in x..x + width {
            let pixel = current.get_pixel(column, row);
            if previous.get_pixel(column, row) == pixel {
                out.extend_from_slice(&[pixel[0], pixel[1], pixel[2], 0]);
            } else {
                out.extend_from_slice(&[pixel[0], pixel[1], pixel[2], 255]);
            }
        }
    }
    out
}

/// The GIF's palette index that marks a pixel as "as before".
const TRANSPARENT_INDEX: u8 = 255;

/// The GIF side: one global palette of 255 colours and the indices of the frame before.
struct GifState<'a> {
    encoder: gif::Encoder<&'a mut Vec<u8>>,
    quantizer: color_quant::NeuQuant,
    /// Palette index of each colour seen so far (NeuQuant's search is slow; scenes have few
    /// distinct colours).
    cache: std::collections::HashMap<[u8; 3], u8>,
    previous: Option<Vec<u8>>,
    delay_cs: u16,
}

impl GifState<'_> {
    fn indices(&mut self, frame: &RgbaImage) -> Vec<u8> {
        frame
            .pixels()
            .map(|p| {
                let rgb = [p[0], p[1], p[2]];
                *self.cache.entry(rgb).or_insert_with(|| {
                    // The palette has 255 entries: indices fit in a byte below TRANSPARENT_INDEX.
                    self.quantizer.index_of(&[rgb[0], rgb[1], rgb[2], 255]) as u8
                })
            })
            .collect()
    }

    fn push(&mut self, frame: &RgbaImage) -> Result<(), AnimationError> {
        let (width, height) = frame.dimensions();
        let indices = self.indices(frame);
        let rect = match &self.previous {
            None => Some((0, 0, width, height)),
            Some(previous) => changed_indices_rect(previous, &indices, width),
        };
        // An unchanged frame is still a frame (a pause): one transparent pixel.
        let (x, y, w, h) = rect.unwrap_or((0, 0, 1, 1));
        let mut buffer = Vec::with_capacity((w * h) as usize);
        for row in y..y + h {
            for column in x..x + w {
                let i = (row * width + column) as usize;
                let same = self.previous.as_ref().is_some_and(|p| p[i] == indices[i]);
                buffer.push(if same { TRANSPARENT_INDEX } else { indices[i] });
            }
        }
        // Sizes fit in u16: checked against the canvas when the encoder was made.
        let gif_frame = gif::Frame {
            delay: self.delay_cs,
            dispose: gif::DisposalMethod::Keep,
            transparent: Some(TRANSPARENT_INDEX),
            left: x as u16,
            top: y as u16,
            width: w as u16,
            height: h as u16,
            buffer: std::borrow::Cow::Owned(buffer),
            ..gif::Frame::default()
        };
        self.encoder.write_frame(&gif_frame)?;
        self.previous = Some(indices);
        Ok(())
    }
}

/// The rectangle (x, y, width, height) in which two index buffers of rows of `width` differ.
fn changed_indices_rect(
    previous: &[u8],
    current: &[u8],
    width: u32,
) -> Option<(u32, u32, u32, u32)> {
    let (mut x0, mut y0, mut x1, mut y1) = (u32::MAX, u32::MAX, 0, 0);
    for (i, (a, b)) in previous.iter().zip(current).enumerate() {
        if a != b {
            let (x, y) = (i as u32 % width, i as u32 / width);
            x0 = x0.min(x);
            y0 = y0.min(y);
            x1 = x1.max(x);
            y1 = y1.max(y);
        }
    }
    (x0 != u32::MAX).then(|| (x0, y0, x1 - x0 + 1, y1 - y0 + 1))
}

enum Sink<'a> {
    Gif(Box<GifState<'a>>),
    Apng {
        writer: png::Writer<&'a mut Vec<u8>>,
        previous: Option<RgbaImage>,
    },
}

/// Writes frames one by one into a buffer, each after the first as its changed rectangle.
struct FrameEncoder<'a> {
    sink: Sink<'a>,
}

impl<'a> FrameEncoder<'a> {
    /// The first and the last frame train the GIF's palette.
    fn new(
        out: &'a mut Vec<u8>,
        format: AnimationFormat,
        options: AnimationOptions,
        frames: usize,
        [first_frame, last_frame]: [&RgbaImage; 2],
    ) -> Result<FrameEncoder<'a>, AnimationError> {
        let (width, height) = options.size;
        let sink = match format {
            AnimationFormat::Gif => {
                let (Ok(w), Ok(h)) = (u16::try_from(width), u16::try_from(height)) else {
                    return Err(AnimationError::Options(format!(
                        "a GIF is at most 65535 px a side, got {width}x{height}"
                    )));
                };
                let mut samples = first_frame.as_raw().clone();
                samples.extend_from_slice(last_frame.as_raw());
                let quantizer = color_quant::NeuQuant::new(10, 255, &samples);
                let mut palette = quantizer.color_map_rgb();
                palette.resize(256 * 3, 0);
                let mut encoder = gif::Encoder::new(out, w, h, &palette)?;
                encoder.set_repeat(gif::Repeat::Infinite)?;
                Sink::Gif(Box::new(GifState {
                    encoder,
                    quantizer,
                    cache: std::collections::HashMap::new(),
                    previous: None,
                    delay_cs: (100.0 / f64::from(options.fps)).round().max(1.0) as u16,
                }))
            }
            AnimationFormat::Apng => {
                let mut encoder = png::Encoder::new(out, width, height);
                encoder.set_color(png::ColorType::Rgba);
                encoder.set_depth(png::BitDepth::Eight);
                encoder.set_animated(frames as u32, 0)?;
                encoder.set_frame_delay(1, options.fps as u16)?;
                Sink::Apng {
                    writer: encoder.write_header()?,
                    previous: None,
                }
            }
        };
        Ok(FrameEncoder { sink })
    }

    fn push(&mut self, frame: &RgbaImage) -> Result<(), AnimationError> {
        match &mut self.sink {
            Sink::Gif(state) => state.push(frame),
            Sink::Apng { writer, previous } => {
                let rect = match previous.as_ref() {
                    None => Some((0, 0, frame.width(), frame.height())),
                    Some(previous) => changed_rect(previous, frame),
                };
                let (rect, mut pixels) = match (previous.as_ref(), rect) {
                    (None, _) => (
                        (0, 0, frame.width(), frame.height()),
                        frame.as_raw().clone(),
                    ),
                    (Some(previous), Some(rect)) => (rect, changed_pixels(previous, frame, rect)),
                    (Some(previous), None) => {
                        ((0, 0, 1, 1), changed_pixels(previous, frame, (0, 0, 1, 1)))
                    }
                };
                let (x, y, width, height) = rect;
                writer.reset_frame_position()?;
                writer.set_frame_dimension(width, height)?;
                writer.set_frame_position(x, y)?;
                let first = previous.is_none();
                writer.set_blend_op(if first {
                    png::BlendOp::Source
                } else {
                    png::BlendOp::Over
                })?;
                writer.set_dispose_op(png::DisposeOp::None)?;
                // APNG blends by alpha: unchanged pixels fully transparent and black, which
                // deflates best.
                for pixel in pixels.chunks_exact_mut(4) {
                    if pixel[3] == 0 {
                        pixel.copy_from_slice(&[0, 0, 0, 0]);
                    }
                }
                writer.write_image_data(&pixels)?;
                *previous = Some(frame.clone());
                Ok(())
            }
        }
    }

    fn finish(self) -> Result<(), AnimationError> {
        match self.sink {
            Sink::Gif(state) => {
                state.encoder.into_inner()?;
            }
            Sink::Apng { writer, .. } => writer.finish()?,
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_cover_the_start_every_k_steps_and_the_end() {
        assert_eq!(frame_steps(10, 5), vec![0, 5, 10]);
        assert_eq!(frame_steps(11, 5), vec![0, 5, 10, 11]);
        assert_eq!(frame_steps(0, 5), vec![0]);
        assert_eq!(frame_steps(3, 0), vec![0, 1, 2, 3]);
    }

    #[test]
    fn the_changed_rectangle_bounds_every_changed_pixel() {
        let a = RgbaImage::from_pixel(8, 6, image::Rgba([10, 20, 30, 255]));
        let mut b = a.clone();
        assert_eq!(changed_rect(&a, &b), None);
        b.put_pixel(2, 1, image::Rgba([0, 0, 0, 255]));
        b.put_pixel(5, 4, image::Rgba([0, 0, 0, 255]));
        assert_eq!(changed_rect(&a, &b), Some((2, 1, 4, 4)));
        let pixels = changed_pixels(&a, &b, (2, 1, 4, 4));
        let opaque = pixels.chunks_exact(4).filter(|p| p[3] == 255).count();
        assert_eq!(opaque, 2);
    }

    #[test]
    fn the_format_follows_the_extension() {
        assert_eq!(
            AnimationFormat::from_path(Path::new("run.GIF")).unwrap(),
            AnimationFormat::Gif
        );
        assert_eq!(
            AnimationFormat::from_path(Path::new("run.apng")).unwrap(),
            AnimationFormat::Apng
        );
        assert!(AnimationFormat::from_path(Path::new("run.mp4")).is_err());
    }
}
