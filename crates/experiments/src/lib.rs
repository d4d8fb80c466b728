//! The experiments built on the simulator: one run summarised ([`experiment`]), batches of
//! scenarios × methods × seeds and suites of generated layouts ([`batch`]), the layout
//! families they draw from ([`generate`]) and the shortest-path reference they are measured
//! against ([`shortest_path`]), the throughput benchmarks ([`bench`]), automatic tuning of the
//! controllers ([`tune`]) and every chart and figure ([`plot`]). Everything here drives
//! headless simulations; nothing needs a GPU or a window.

pub mod batch;
pub mod bench;
pub mod experiment;
pub mod generate;
pub mod plot;
pub mod shortest_path;
pub mod tune;
