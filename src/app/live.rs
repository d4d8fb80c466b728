//! A navigator the window can retune while it runs.
//!
//! The window does not reach into the simulation to swap engines: it builds this wrapper,
//! keeps the other end of its [`LiveLink`], and posts edited engines there; the wrapper swaps
//! them in at the start of its next decision (the run goes on with the same memory, and a
//! swap made while paused needs no access to the simulation). After each decision it
//! publishes the inputs each controller saw, for the tuning panel's live explanation.

use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

use crate::fuzzy::Engine;
use crate::nav::proposed::{behaviour, motion};
use crate::nav::{BindError, ControllerKind, Controllers, Method, MethodNavigator, baseline};
use crate::sim::{Decision, Mode, NavInput, NavOverlay, Navigator};

/// The inputs one controller saw at the last step, with the names the navigator feeds them
/// under (which the engine maps to its own order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerInputs {
    /// Variable names, in the navigator's order.
    pub names: [&'static str; 4],
    /// Their values (the units of the FLL variables: degrees for angles, metres).
    pub values: [f64; 4],
}

impl ControllerInputs {
    /// The values in `engine`'s input order; an input the engine lacks reads NaN (fires no
    /// rule), an engine input the navigator does not feed also reads NaN.
    pub fn for_engine(&self, engine: &Engine) -> Vec<f64> {
        let mut values = vec![f64::NAN; engine.inputs().len()];
        for (name, value) in self.names.iter().zip(self.values) {
            if let Some(slot) = engine.input_index(name)
                && let Some(v) = values.get_mut(slot)
            {
                *v = value;
            }
        }
        values
    }
}

/// The shared end between the window and the running navigator.
#[derive(Debug, Default)]
pub(crate) struct LiveLink {
    pending: Vec<(ControllerKind, Arc<Engine>)>,
    inputs: [Option<ControllerInputs>; 3],
    last_error: Option<BindError>,
}

/// A handle on a [`LiveLink`]; cloning shares it.
#[derive(Debug, Clone, Default)]
pub struct LinkHandle(Arc<Mutex<LiveLink>>);

impl LinkHandle {
    fn lock(&self) -> MutexGuard<'_, LiveLink> {
        // The data is plain values; a panic elsewhere cannot leave them half-written.
        self.0.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Queues `engine` for `kind`; the navigator uses it from its next step.
    pub fn post(&self, kind: ControllerKind, engine: Arc<Engine>) {
        let mut link = self.lock();
        link.pending.retain(|(k, _)| *k != kind);
        link.pending.push((kind, engine));
    }

    /// The inputs `kind` saw at the last step, if the navigator has run it yet.
    pub fn inputs(&self, kind: ControllerKind) -> Option<ControllerInputs> {
        self.lock().inputs[kind_index(kind)]
    }

    /// Takes the error of the last refused engine swap, if any.
    pub fn take_error(&self) -> Option<BindError> {
        self.lock().last_error.take()
    }
}

fn kind_index(kind: ControllerKind) -> usize {
    match kind {
        ControllerKind::Behaviour => 0,
        ControllerKind::Motion => 1,
        ControllerKind::VirtualTargets => 2,
    }
}

/// The method's navigator plus the live link (see the module doc).
#[derive(Debug, Clone)]
pub(crate) struct LiveNavigator {
    inner: MethodNavigator,
    link: LinkHandle,
}

impl LiveNavigator {
    /// Builds the navigator of `method` and the link to retune it.
    pub fn new(
        method: Method,
        controllers: &Controllers,
        seed: u64,
    ) -> Result<(LiveNavigator, LinkHandle), BindError> {
        let inner = MethodNavigator::new(method, controllers, seed)?;
        let link = LinkHandle::default();
        Ok((
            LiveNavigator {
                inner,
                link: link.clone(),
            },
            link,
        ))
    }

    fn apply_pending(&mut self) {
        let pending = std::mem::take(&mut self.link.lock().pending);
        for (kind, engine) in pending {
            let result = match (&mut self.inner, kind) {
                (MethodNavigator::Proposed(nav), ControllerKind::Behaviour) => {
                    nav.set_behaviour_engine(engine)
                }
                (MethodNavigator::Proposed(nav), ControllerKind::Motion) => {
                    nav.set_motion_engine(engine)
                }
                (MethodNavigator::Baseline(nav), ControllerKind::VirtualTargets) => {
                    nav.set_generator_engine(engine)
                }
                // A controller this method does not use: nothing to swap.
                _ => Ok(()),
            };
            if let Err(error) = result {
                self.link.lock().last_error = Some(error);
            }
        }
    }

    fn publish_inputs(&self) {
        let mut published: [Option<ControllerInputs>; 3] = [None; 3];
        match &self.inner {
            MethodNavigator::Proposed(nav) => {
                if let Some(p) = nav.last_perception() {
                    published[0] = Some(ControllerInputs {
                        names: behaviour::INPUTS,
                        values: behaviour::inputs(p),
                    });
                    published[1] = Some(ControllerInputs {
                        names: motion::INPUTS,
                        values: motion::inputs(nav.last_behaviour_value(), p, nav.side()),
                    });
                }
            }
            MethodNavigator::Baseline(nav) => {
                if let Some(p) = nav.last_perception() {
                    published[2] = Some(ControllerInputs {
                        names: baseline::INPUTS,
                        values: baseline::inputs(p),
                    });
                }
            }
        }
        self.link.lock().inputs = published;
    }
}

impl Navigator for LiveNavigator {
    fn name(&self) -> &str {
        self.inner.navigator().name()
    }

    fn decide(&mut self, input: &NavInput<'_>) -> Decision {
        self.apply_pending();
        let decision = self.inner.navigator_mut().decide(input);
        self.publish_inputs();
        decision
    }

    fn overlay(&self) -> NavOverlay {
        self.inner.navigator().overlay()
    }

    fn escapes(&self) -> u32 {
        self.inner.navigator().escapes()
    }

    fn current_target(&self) -> Option<crate::sim::DVec2> {
        self.inner.navigator().current_target()
    }

    fn active_polyline_count(&self) -> u32 {
        self.inner.navigator().active_polyline_count()
    }

    fn modes(&self) -> &'static [Mode] {
        self.inner.navigator().modes()
    }
}
