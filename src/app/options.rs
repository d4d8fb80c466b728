//! How the window draws, decided once at start-up: the command line (`cli/gui.rs`) builds a
//! [`WindowOptions`], starting from [`WindowOptions::from_env`], the only place the window's
//! `FUZZYNAV_*` variables are read. The rest of the window takes the options as data.

/// How the scene reaches the screen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ScenePath {
    /// The wgpu renderer's image copied into the framebuffer where the surface allows it,
    /// else shown as an egui image.
    #[default]
    Composited,
    /// The wgpu renderer's image always shown as an egui image (the older path).
    Image,
    /// No wgpu renderer: the scene painted with egui shapes.
    Egui,
}

/// The swap chain's present mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Present {
    /// Vsync (always available).
    #[default]
    Fifo,
    /// No vsync; frames may tear.
    Immediate,
    /// Vsync without blocking, where the platform has it.
    Mailbox,
}

/// The window's drawing switches; the defaults suit both a GPU and a software rasteriser.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WindowOptions {
    /// How the scene is drawn.
    pub scene: ScenePath,
    /// Plots without grid and background; `None` decides by the adapter (lean on a software
    /// rasteriser, where every shaded pixel costs).
    pub lean_plots: Option<bool>,
    /// MSAA samples of the scene (1 or 4); `None` decides by the adapter (1 on a software
    /// rasteriser, 4 on a GPU).
    pub msaa: Option<u32>,
    /// The present mode (falls back to vsync where the surface lacks it).
    pub present: Present,
    /// egui's anti-aliasing feathering (off saves fill on a software rasteriser).
    pub(crate) feathering: bool,
    /// egui's dithering (off by default: a noise computation per pixel, no visible banding
    /// in this flat UI).
    pub(crate) dithering: bool,
    /// Print frame-time statistics to stderr every few seconds.
    pub(crate) frame_stats: bool,
}

impl WindowOptions {
    /// The defaults with the `FUZZYNAV_*` measuring switches of docs/window.md applied:
    /// `FUZZYNAV_SCENE=image|egui`, `FUZZYNAV_LEAN_PLOTS=1|0`, `FUZZYNAV_MSAA=1|4`,
    /// `FUZZYNAV_PRESENT=immediate|mailbox`, `FUZZYNAV_FEATHERING=0`, `FUZZYNAV_DITHERING=1`,
    /// `FUZZYNAV_FRAME_STATS=1`. Unknown values keep the default.
    pub fn from_env() -> WindowOptions {
        Self::from_lookup(|name| std::env::var(name).ok())
    }

    /// [`WindowOptions::from_env`] over any source of variables (tests pass a map).
    pub(crate) fn from_lookup(var: impl Fn(&str) -> Option<String>) -> WindowOptions {
        let get = |name: &str| var(name);
        WindowOptions {
            scene: match get("FUZZYNAV_SCENE").as_deref() {
                Some("image") => ScenePath::Image,
                Some("egui") => ScenePath::Egui,
                _ => ScenePath::Composited,
            },
            lean_plots: match get("FUZZYNAV_LEAN_PLOTS").as_deref() {
                Some("1") => Some(true),
                Some("0") => Some(false),
                _ => None,
            },
            msaa: match get("FUZZYNAV_MSAA").as_deref() {
                Some("1") => Some(1),
                Some("4") => Some(4),
                _ => None,
            },
            present: match get("FUZZYNAV_PRESENT").as_deref() {
                Some("immediate") => Present::Immediate,
                Some("mailbox") => Present::Mailbox,
                _ => Present::Fifo,
            },
            feathering: get("FUZZYNAV_FEATHERING").as_deref() != Some("0"),
            dithering: get("FUZZYNAV_DITHERING").as_deref() == Some("1"),
            frame_stats: get("FUZZYNAV_FRAME_STATS").is_some_and(|v| v != "0"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_variables_give_the_defaults_and_each_variable_sets_its_switch() {
        let none = WindowOptions::from_lookup(|_| None);
        assert_eq!(none.scene, ScenePath::Composited);
        assert!(none.feathering && !none.dithering && !none.frame_stats);
        assert_eq!((none.lean_plots, none.msaa), (None, None));
        let all = WindowOptions::from_lookup(|name| {
            Some(
                match name {
                    "FUZZYNAV_SCENE" => "egui",
                    "FUZZYNAV_LEAN_PLOTS" => "0",
                    "FUZZYNAV_MSAA" => "4",
                    "FUZZYNAV_PRESENT" => "mailbox",
                    "FUZZYNAV_FEATHERING" => "0",
                    "FUZZYNAV_DITHERING" => "1",
                    "FUZZYNAV_FRAME_STATS" => "1",
                    _ => return None,
                }
                .to_owned(),
            )
        });
        assert_eq!(all.scene, ScenePath::Egui);
        assert_eq!((all.lean_plots, all.msaa), (Some(false), Some(4)));
        assert_eq!(all.present, Present::Mailbox);
        assert!(!all.feathering && all.dithering && all.frame_stats);
    }
}
