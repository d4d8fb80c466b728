//! The paper's metrics (Lt, Dc, Ro, N) and the outcome of a run.
