//! The three fuzzy controllers as data: FLL files under `assets/controllers/`, embedded in the
//! binary as the defaults, so users can tune and exchange them with fuzzylite.

use std::sync::Arc;

use fuzzynav_fuzzy::{Engine, FllError};

/// The default behaviour controller (paper-spec §3): 4 inputs, output B_v, centre average.
pub const BEHAVIOUR_FLL: &str = include_str!("../../../assets/controllers/behaviour.fll");
/// The default motion controller (paper-spec §4): B_v, d_it, φ_it, d_F → ω_l, ω_r, centroid.
pub const MOTION_FLL: &str = include_str!("../../../assets/controllers/motion.fll");
/// The baseline's virtual-target generator (paper-spec §6): d_L, d_F, d_R, φ_t → β, ρ.
pub(crate) const VIRTUAL_TARGETS_FLL: &str =
    include_str!("../../../assets/controllers/virtual_targets.fll");

/// Names one of the controllers, for the CLI (`fis export --controller`) and the tuning panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ControllerKind {
    Behaviour,
    Motion,
    VirtualTargets,
}

impl ControllerKind {
    /// All controllers, in the order the panels list them.
    pub const ALL: [ControllerKind; 3] = [
        ControllerKind::Behaviour,
        ControllerKind::Motion,
        ControllerKind::VirtualTargets,
    ];

    /// The embedded default definition.
    pub fn default_fll(self) -> &'static str {
        match self {
            ControllerKind::Behaviour => BEHAVIOUR_FLL,
            ControllerKind::Motion => MOTION_FLL,
            ControllerKind::VirtualTargets => VIRTUAL_TARGETS_FLL,
        }
    }

    /// The name used on the command line and in file names.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Behaviour => "behaviour",
            ControllerKind::Motion => "motion",
            ControllerKind::VirtualTargets => "virtual_targets",
        }
    }
}

/// The controller definitions a run uses. Cheap to clone (shared, immutable engines); the
/// tuning panel swaps one `Arc` for an edited engine and the run goes on.
#[derive(Debug, Clone, PartialEq)]
pub struct Controllers {
    pub behaviour: Arc<Engine>,
    pub motion: Arc<Engine>,
    pub virtual_targets: Arc<Engine>,
}

impl Controllers {
    /// Parses the embedded defaults. They are checked by the test suite, so an error here is a
    /// build defect; it is still returned rather than panicking.
    pub fn defaults() -> Result<Controllers, FllError> {
        Ok(Controllers {
            behaviour: Arc::new(Engine::from_fll(BEHAVIOUR_FLL)?),
            motion: Arc::new(Engine::from_fll(MOTION_FLL)?),
            virtual_targets: Arc::new(Engine::from_fll(VIRTUAL_TARGETS_FLL)?),
        })
    }

    /// The engine of one controller.
    pub fn get(&self, kind: ControllerKind) -> &Arc<Engine> {
        match kind {
            ControllerKind::Behaviour => &self.behaviour,
            ControllerKind::Motion => &self.motion,
            ControllerKind::VirtualTargets => &self.virtual_targets,
        }
    }

    /// Replaces one controller's engine.
    pub fn set(&mut self, kind: ControllerKind, engine: Arc<Engine>) {
        match kind {
            ControllerKind::Behaviour => self.behaviour = engine,
            ControllerKind::Motion => self.motion = engine,
            ControllerKind::VirtualTargets => self.virtual_targets = engine,
        }
    }
}

/// Why a controller definition cannot drive a navigator.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BindError {
    #[error("controller '{engine}' has no input variable named '{name}'")]
    MissingInput { engine: String, name: String },
    #[error("controller '{engine}' has no output variable named '{name}'")]
    MissingOutput { engine: String, name: String },
    #[error(
        "controller '{engine}' has {found} input variables; the navigator feeds exactly {expected}"
    )]
    InputCount {
        engine: String,
        expected: usize,
        found: usize,
    },
}

/// An engine bound to the variable names a navigator feeds and reads, with its scratch, so a
/// step evaluates it with no lookups and no allocation.
#[derive(Debug, Clone)]
pub(crate) struct BoundController {
    engine: Arc<Engine>,
    scratch: fuzzynav_fuzzy::Scratch,
    /// engine input index of the navigator's i-th input.
    input_slots: Vec<usize>,
    /// engine output index of the navigator's i-th output.
    output_slots: Vec<usize>,
    engine_inputs: Vec<f64>,
    engine_outputs: Vec<f64>,
}

impl BoundController {
    /// Binds `engine` to the navigator's input and output names.
    pub fn bind(engine: Arc<Engine>, inputs: &[&str], outputs: &[&str]) -> Result<Self, BindError> {
        let engine_name = engine.name().to_string();
        if engine.inputs().len() != inputs.len() {
            return Err(BindError::InputCount {
                engine: engine_name,
                expected: inputs.len(),
                found: engine.inputs().len(),
            });
        }
        let input_slots = inputs
            .iter()
            .map(|name| {
                engine
                    .input_index(name)
                    .ok_or_else(|| BindError::MissingInput {
                        engine: engine_name.clone(),
                        name: (*name).to_string(),
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let output_slots = outputs
            .iter()
            .map(|name| {
                engine
                    .output_index(name)
                    .ok_or_else(|| BindError::MissingOutput {
                        engine: engine_name.clone(),
                        name: (*name).to_string(),
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(BoundController {
            scratch: engine.scratch(),
            engine_inputs: vec![0.0; engine.inputs().len()],
            engine_outputs: vec![0.0; engine.outputs().len()],
            engine,
            input_slots,
            output_slots,
        })
    }

    /// The bound definition.
    pub fn engine(&self) -> &Arc<Engine> {
        &self.engine
    }

    /// Evaluates with inputs and outputs in the navigator's order. An output whose rules did
    /// not fire carries the engine's declared default (NaN unless the file sets one).
    pub fn evaluate(&mut self, inputs: &[f64], outputs: &mut [f64]) {
        for (&slot, &value) in self.input_slots.iter().zip(inputs) {
            self.engine_inputs[slot] = value;
        }
        self.engine.evaluate(
            &self.engine_inputs,
            &mut self.engine_outputs,
            &mut self.scratch,
        );
        for (out, &slot) in outputs.iter_mut().zip(&self.output_slots) {
            *out = self.engine_outputs[slot];
        }
    }
}
