//! Navigation methods.
