//! The fixed-step loop: sense, decide, integrate, check, record.
