//! The aligned text tables that the batch and suite summaries print: each names its groups in
//! its first columns and declares its statistics columns as a table of (header, cell), so the
//! columns they share are written once and every table lines up the same way.

use super::summary::RunStats;

/// One statistics column of a summary table: its header, and a group's cell in it.
pub(crate) type StatColumn = (&'static str, fn(&RunStats) -> String);

/// How many runs the group has.
pub(crate) const RUNS: StatColumn = ("runs", |s| s.runs.to_string());
/// The share of the group's runs that reached the target.
pub(crate) const SUCCESS: StatColumn =
    ("success", |s| format!("{:.1} %", 100.0 * s.success_rate()));
/// How many of the group's runs ended in a collision.
pub(crate) const COLLIDED: StatColumn = ("collided", |s| s.collided.to_string());

/// A summary table: per row the group's name cells (under `names`) and then one cell per
/// column of `columns`, with a rule before each row index in `rules_before`.
pub(crate) fn stats_table<const K: usize>(
    names: [&str; K],
    rows: &[([String; K], &RunStats)],
    columns: &[StatColumn],
    rules_before: &[usize],
) -> String {
    let header: Vec<&str> = names
        .into_iter()
        .chain(columns.iter().map(|(header, _)| *header))
        .collect();
    let body: Vec<Vec<String>> = rows
        .iter()
        .map(|(names, stats)| {
            names
                .iter()
                .cloned()
                .chain(columns.iter().map(|(_, cell)| cell(stats)))
                .collect()
        })
        .collect();
    aligned_table(&header, &body, rules_before)
}

/// Text columns padded to their widest cell: the first two (names) left-aligned, the numbers
/// right-aligned, two spaces apart, a dashed rule under the header and before each row index in
/// `rules_before`.
fn aligned_table(header: &[&str], body: &[Vec<String>], rules_before: &[usize]) -> String {
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in body {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |cells: &[String]| {
        let mut text = String::new();
        for (i, (cell, width)) in cells.iter().zip(&widths).enumerate() {
            let pad = " ".repeat(width - cell.chars().count());
            if i < 2 {
                text.push_str(cell);
                text.push_str(&pad);
            } else {
                text.push_str(&pad);
                text.push_str(cell);
            }
            text.push_str("  ");
        }
        text.trim_end().to_string() + "\n"
    };
    let rule = "-".repeat(widths.iter().sum::<usize>() + 2 * (header.len().max(1) - 1)) + "\n";
    let header: Vec<String> = header.iter().map(|h| h.to_string()).collect();
    let mut table = line(&header);
    table.push_str(&rule);
    for (i, row) in body.iter().enumerate() {
        if rules_before.contains(&i) {
            table.push_str(&rule);
        }
        table.push_str(&line(row));
    }
    table
}

/// A missing statistic prints as "-", a present one with `decimals` places.
pub(crate) fn optional_cell(value: Option<f64>, decimals: usize) -> String {
    match value {
        Some(v) => format!("{v:.decimals$}"),
        None => "-".to_string(),
    }
}
