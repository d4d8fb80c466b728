//! RON scenario files.
