//! The generations of a tuning as CSV, the file a tuning writes besides the FLL and the
//! convergence plot (drawn by [`crate::plot::convergence`]).

use super::search::GenerationRow;

/// The CSV columns, in order.
pub const CSV_COLUMNS: [&str; 7] = [
    "generation",
    "best_train",
    "mean_train",
    "validation",
    "validation_mean",
    "evaluations",
    "wall_time_s",
];

/// The rows as CSV text (header first); floats in shortest round-trip form.
pub fn generations_csv(rows: &[GenerationRow]) -> String {
    let mut text = CSV_COLUMNS.join(",");
    text.push('\n');
    for row in rows {
        text.push_str(&format!(
            "{},{},{},{},{},{},{:.3}\n",
            row.generation,
            row.best_train,
            row.mean_train,
            row.validation,
            row.validation_mean,
            row.evaluations,
            row.wall_time_s
        ));
    }
    text
}
