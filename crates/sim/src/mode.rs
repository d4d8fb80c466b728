//! The label a navigator puts on each decision. The simulation gives it no meaning: it counts
//! time per mode, records the label in the trace, and hands it to whoever draws or prints it.
//! The navigator owns the vocabulary (the proposed method's four behaviours are defined in `nav/`).

/// How many distinct modes one navigator may declare: the size of the per-mode time table in
/// [`crate::Metrics`], fixed so the metrics stay `Copy` and allocation-free.
pub const MAX_MODES: usize = 8;

/// What a navigator reports it was doing at a step, opaque to the simulation. The index keys
/// per-mode arrays (time, colours) without a lookup; the abbreviation travels with it so traces,
/// tables and legends can print it without asking the navigator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Mode {
    index: u8,
    abbreviation: &'static str,
}

impl Mode {
    /// A mode of a navigator's declared list ([`crate::Navigator::modes`]); `index` is its
    /// position there and must be below [`MAX_MODES`] (checked, at compile time in constants).
    pub const fn new(index: usize, abbreviation: &'static str) -> Mode {
        assert!(
            index < MAX_MODES,
            "a navigator declares at most MAX_MODES modes"
        );
        Mode {
            index: index as u8,
            abbreviation,
        }
    }

    /// Position in the navigator's declared list, for per-mode arrays.
    pub const fn index(self) -> usize {
        self.index as usize
    }

    /// The short tag printed in traces, tables and legends (e.g. "TR").
    pub const fn abbreviation(self) -> &'static str {
        self.abbreviation
    }
}
