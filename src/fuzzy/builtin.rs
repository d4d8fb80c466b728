//! Built-in controllers shipped with fuzzynav, as FLL text.

/// FLL text of the built-in controller `name` (e.g. `behaviour`, `motion`), so the CLI can
/// export it and the navigator can load it. Filled in by the navigation module's owner.
pub fn builtin_controller(name: &str) -> Option<&'static str> {
    let _ = name;
    None
}
