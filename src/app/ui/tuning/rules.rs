//! The rule editor: the rules as a table (one column per input with its hedge and term, one
//! per output, the weight, the live firing strength), or as text. Rules that a table cannot
//! hold (with `or` or parentheses) are shown and edited as text in their row. Every edit
//! becomes rule text that the engine parses, so a wrong rule is refused with the engine's own
//! message, which names the rule and the column of the word that is wrong.

use egui::{Color32, Ui};

use super::terms::text_field_ui;
use super::{ParamKey, TuningState};
use crate::fuzzy::{Engine, EngineError, Explanation, fmt_num};

/// The hedges offered in the table, in fuzzylite's spelling ("" = none).
const HEDGES: [&str; 7] = ["", "not", "very", "somewhat", "extremely", "seldom", "any"];

/// A rule the table can show: a conjunction of `input is [hedge] term` literals (in the
/// rule's own order) and `output is term` consequents.
#[derive(Debug, Clone, PartialEq)]
pub struct TableRule {
    /// `(input, hedge, term)`; `hedge` may be empty.
    pub antecedent: Vec<(String, String, String)>,
    /// `(output, term)`.
    pub consequent: Vec<(String, String)>,
    /// The rule weight.
    pub weight: f64,
}

impl TableRule {
    /// Reads the engine's canonical rule text, or `None` for a rule that needs text.
    pub fn parse(text: &str) -> Option<TableRule> {
        let body = text.trim().strip_prefix("if ")?;
        let (antecedent, rest) = body.split_once(" then ")?;
        let (consequent, weight) = match rest.rsplit_once(" with ") {
            Some((c, w)) => (c, w.trim().parse::<f64>().ok()?),
            None => (rest, 1.0),
        };
        if antecedent.contains('(') || antecedent.split_whitespace().any(|w| w == "or") {
            return None;
        }
        let antecedent = antecedent
            .split(" and ")
            .map(|lit| {
                let words: Vec<&str> = lit.split_whitespace().collect();
                match words.as_slice() {
                    [var, "is", term] => Some((var.to_string(), String::new(), term.to_string())),
                    [var, "is", hedge, term] if HEDGES.contains(hedge) => {
                        Some((var.to_string(), hedge.to_string(), term.to_string()))
                    }
                    _ => None,
                }
            })
            .collect::<Option<Vec<_>>>()?;
        let consequent = consequent
            .split(" and ")
            .map(
                |c| match c.split_whitespace().collect::<Vec<_>>().as_slice() {
                    [var, "is", term] => Some((var.to_string(), term.to_string())),
                    _ => None,
                },
            )
            .collect::<Option<Vec<_>>>()?;
        Some(TableRule {
            antecedent,
            consequent,
            weight,
        })
    }

    /// The rule as text the engine parses.
    pub fn text(&self) -> String {
        let literal = |(var, hedge, term): &(String, String, String)| {
            if hedge.is_empty() {
                format!("{var} is {term}")
            } else {
                format!("{var} is {hedge} {term}")
            }
        };
        let antecedent: Vec<String> = self.antecedent.iter().map(literal).collect();
        let consequent: Vec<String> = self
            .consequent
            .iter()
            .map(|(var, term)| format!("{var} is {term}"))
            .collect();
        let mut s = format!(
            "if {} then {}",
            antecedent.join(" and "),
            consequent.join(" and ")
        );
        if self.weight != 1.0 {
            s.push_str(&format!(" with {}", fmt_num(self.weight)));
        }
        s
    }

    /// Sets `var`'s literal: replaced where it is, appended if new, removed for `None`.
    fn set_input(&mut self, var: &str, literal: Option<(String, String)>) {
        let at = self.antecedent.iter().position(|(v, _, _)| v == var);
        match (at, literal) {
            (Some(k), Some((hedge, term))) => self.antecedent[k] = (var.to_owned(), hedge, term),
            (None, Some((hedge, term))) => self.antecedent.push((var.to_owned(), hedge, term)),
            (Some(k), None) => {
                self.antecedent.remove(k);
            }
            (None, None) => {}
        }
    }

    /// Sets `var`'s consequent the same way.
    fn set_output(&mut self, var: &str, term: Option<String>) {
        let at = self.consequent.iter().position(|(v, _)| v == var);
        match (at, term) {
            (Some(k), Some(term)) => self.consequent[k] = (var.to_owned(), term),
            (None, Some(term)) => self.consequent.push((var.to_owned(), term)),
            (Some(k), None) => {
                self.consequent.remove(k);
            }
            (None, None) => {}
        }
    }
}

/// How the rules are shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RuleView {
    /// One column per variable.
    #[default]
    Table,
    /// One text line per rule.
    Text,
}

/// The rule editor; returns an edited engine when a rule was added, removed or changed.
pub(super) fn rules_ui(
    ui: &mut Ui,
    state: &mut TuningState,
    engine: &Engine,
    explanation: Option<&Explanation>,
) -> Option<Engine> {
    let mut edited = None;
    let texts: Vec<String> = engine.rules().iter().map(|r| r.to_string()).collect();
    egui::CollapsingHeader::new(format!("Rules ({})", texts.len()))
        .id_salt("rules")
        .default_open(true)
        .show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.selectable_value(&mut state.rule_view, RuleView::Table, "table");
                ui.selectable_value(&mut state.rule_view, RuleView::Text, "text");
            });
            if let Some(problem) = &state.rule_error {
                ui.colored_label(Color32::from_rgb(255, 110, 110), problem);
            }
            let mut new_texts = None;
            egui::ScrollArea::horizontal()
                .id_salt("rules table")
                .show(ui, |ui| {
                    new_texts = rule_rows_ui(ui, state, engine, &texts, explanation);
                });
            if let Some(t) = new_add_rule_ui(ui, state, engine, &texts) {
                new_texts = Some(t);
            }
            if let Some(texts) = new_texts {
                edited = commit(state, engine, texts);
            }
        });
    edited
}

/// The rows, as a table or as text; returns the new rule texts after an edit.
fn rule_rows_ui(
    ui: &mut Ui,
    state: &mut TuningState,
    engine: &Engine,
    texts: &[String],
    explanation: Option<&Explanation>,
) -> Option<Vec<String>> {
    let mut result = None;
    let columns = 4 + engine.inputs().len() + engine.outputs().len();
    egui::Grid::new("rule rows")
        .num_columns(columns)
        .spacing([4.0, 2.0])
        .striped(true)
        .show(ui, |ui| {
            if state.rule_view == RuleView::Table {
                ui.label("#");
                ui.label("fires");
                for v in engine.inputs() {
                    ui.label(egui::RichText::new(v.name()).small().strong());
                }
                for v in engine.outputs() {
                    ui.label(
                        egui::RichText::new(format!("then {}", v.name()))
                            .small()
                            .strong(),
                    );
                }
                ui.label(egui::RichText::new("weight").small());
                ui.end_row();
            }
            for (i, text) in texts.iter().enumerate() {
                let strength = explanation
                    .and_then(|e| e.activations.get(i))
                    .copied()
                    .unwrap_or(0.0);
                ui.label(format!("{}", i + 1));
                let _ = ui
                    .add(
                        egui::ProgressBar::new(strength as f32)
                            .desired_width(44.0)
                            .text(format!("{strength:.2}")),
                    )
                    .accessible_name(format!("rule {} fires {strength:.2}", i + 1));
                let row = match (state.rule_view, TableRule::parse(text)) {
                    (RuleView::Table, Some(rule)) => table_row_ui(ui, state, engine, i, rule),
                    _ => text_row_ui(ui, state, i, text, strength > 0.0),
                };
                let remove = ui
                    .small_button("x")
                    .on_hover_text(format!("remove rule {}", i + 1));
                if let Some(new) = row {
                    let mut all = texts.to_vec();
                    all[i] = new;
                    result = Some(all);
                }
                if remove.clicked() {
                    let mut all = texts.to_vec();
                    all.remove(i);
                    result = Some(all);
                }
                ui.end_row();
            }
        });
    result
}

/// One rule as table cells; returns its new text after an edit.
fn table_row_ui(
    ui: &mut Ui,
    state: &mut TuningState,
    engine: &Engine,
    index: usize,
    rule: TableRule,
) -> Option<String> {
    let mut edited = rule.clone();
    for v in engine.inputs() {
        let current = rule
            .antecedent
            .iter()
            .find(|(var, _, _)| var == v.name())
            .map(|(_, h, t)| (h.clone(), t.clone()));
        ui.horizontal(|ui| {
            let mut hedge = current.as_ref().map_or(String::new(), |(h, _)| h.clone());
            let mut term = current.as_ref().map(|(_, t)| t.clone());
            let _ = egui::ComboBox::from_id_salt(("rule hedge", index, v.name()))
                .selected_text(if hedge.is_empty() { "is" } else { &hedge })
                .width(20.0)
                .show_ui(ui, |ui| {
                    for h in HEDGES {
                        let label = if h.is_empty() { "(none)" } else { h };
                        ui.selectable_value(&mut hedge, h.to_owned(), label);
                    }
                })
                .response
                .accessible_name(format!("rule {} {} hedge", index + 1, v.name()));
            term_combo(
                ui,
                ("rule input", index, v.name()),
                &format!("rule {} {}", index + 1, v.name()),
                &mut term,
                v.terms().iter().map(|t| t.name.as_str()),
            );
            let after = term.map(|t| (hedge, t));
            if after != current {
                edited.set_input(v.name(), after);
            }
        });
    }
    for v in engine.outputs() {
        let current = rule
            .consequent
            .iter()
            .find(|(var, _)| var == v.name())
            .map(|(_, t)| t.clone());
        let mut term = current.clone();
        term_combo(
            ui,
            ("rule output", index, v.name()),
            &format!("rule {} {}", index + 1, v.name()),
            &mut term,
            v.terms().iter().map(|t| t.name.as_str()),
        );
        if term != current {
            edited.set_output(v.name(), term);
        }
    }
    let key = ParamKey::rule(index, 1);
    if let Some(text) = text_field_ui(
        ui,
        state,
        &key,
        &fmt_num(rule.weight),
        &format!("rule {} weight", index + 1),
        36.0,
        None,
    ) {
        match text.trim().parse::<f64>() {
            Ok(w) => edited.weight = w,
            Err(_) => {
                state.rule_error = Some(format!(
                    "rule {}: weight '{}' is not a number",
                    index + 1,
                    text.trim()
                ));
            }
        }
    }
    (edited != rule).then(|| edited.text())
}

/// A term picker with "—" for no term.
fn term_combo<'a>(
    ui: &mut Ui,
    id: impl std::hash::Hash + std::fmt::Debug,
    label: &str,
    term: &mut Option<String>,
    names: impl Iterator<Item = &'a str>,
) {
    let _ = egui::ComboBox::from_id_salt(id)
        .selected_text(term.as_deref().unwrap_or("-"))
        .width(44.0)
        .show_ui(ui, |ui| {
            ui.selectable_value(term, None, "-");
            for name in names {
                ui.selectable_value(term, Some(name.to_owned()), name);
            }
        })
        .response
        .accessible_name(label);
}

/// One rule as a text line; returns the typed text when committed.
fn text_row_ui(
    ui: &mut Ui,
    state: &mut TuningState,
    index: usize,
    text: &str,
    firing: bool,
) -> Option<String> {
    let key = ParamKey::rule(index, 0);
    let label = format!("rule {}", index + 1);
    let colour = (!firing).then_some(Color32::from_gray(150));
    text_field_ui(ui, state, &key, text, &label, 420.0, colour)
}

/// The line that adds a rule: typed text, or in the table a rule to fill in.
fn new_add_rule_ui(
    ui: &mut Ui,
    state: &mut TuningState,
    engine: &Engine,
    texts: &[String],
) -> Option<Vec<String>> {
    let mut result = None;
    ui.horizontal(|ui| {
        let response = ui
            .add(
                egui::TextEdit::singleline(&mut state.new_rule)
                    .hint_text("if … then …")
                    .desired_width(300.0),
            )
            .accessible_name("new rule");
        let entered = response.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        let add = ui.button("Add rule");
        if add.clicked() || entered {
            let typed = state.new_rule.trim().to_owned();
            let text = if typed.is_empty() {
                starter_rule(engine)
            } else {
                Some(typed)
            };
            if let Some(text) = text {
                let mut all = texts.to_vec();
                all.push(text);
                result = Some(all);
            }
        }
    });
    result
}

/// A rule to fill in: the first term of the first input and of every output.
fn starter_rule(engine: &Engine) -> Option<String> {
    let input = engine.inputs().first()?;
    let mut rule = TableRule {
        antecedent: vec![(
            input.name().to_owned(),
            String::new(),
            input.terms().first()?.name.clone(),
        )],
        consequent: Vec::new(),
        weight: 1.0,
    };
    for v in engine.outputs() {
        rule.consequent
            .push((v.name().to_owned(), v.terms().first()?.name.clone()));
    }
    Some(rule.text())
}

/// Rebuilds the engine with `texts`; a refused rule keeps the controller as it was, and the
/// message says which rule and where.
fn commit(state: &mut TuningState, engine: &Engine, texts: Vec<String>) -> Option<Engine> {
    let added = texts.len() > engine.rules().len();
    match engine.with_rules(texts) {
        Ok(new) => {
            state.rule_error = None;
            if added {
                state.new_rule.clear();
            }
            Some(new)
        }
        Err(EngineError::Rule { index, error }) => {
            state.rule_error = Some(format!("rule {} refused: {error}", index + 1));
            None
        }
        Err(other) => {
            state.rule_error = Some(format!("rules refused: {other}"));
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_conjunctive_rule_reads_into_the_table_and_back() {
        let text = "if a is very lo and b is hi then z is one and y is two with 0.5";
        let rule = TableRule::parse(text).unwrap();
        assert_eq!(rule.antecedent[0], ("a".into(), "very".into(), "lo".into()));
        assert_eq!(rule.weight, 0.5);
        assert_eq!(rule.text(), text);
    }

    #[test]
    fn rules_with_or_or_parentheses_stay_text() {
        assert!(TableRule::parse("if a is lo or b is hi then z is one").is_none());
        assert!(TableRule::parse("if (a is lo and b is hi) then z is one").is_none());
        assert!(TableRule::parse("if a is very very lo then z is one").is_none());
    }

    #[test]
    fn setting_a_cell_keeps_the_order_of_the_other_literals() {
        let mut rule = TableRule::parse("if b is hi and a is lo then z is one").unwrap();
        rule.set_input("b", Some(("not".into(), "lo".into())));
        rule.set_input("c", Some((String::new(), "mid".into())));
        rule.set_input("a", None);
        rule.set_output("z", None);
        rule.set_output("y", Some("two".into()));
        assert_eq!(rule.text(), "if b is not lo and c is mid then y is two");
    }
}
