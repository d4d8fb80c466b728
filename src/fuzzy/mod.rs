//! Generic fuzzy inference. Knows nothing of robots.
