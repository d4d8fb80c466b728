//! The one error type of scenario files. Every problem a user can fix carries the file, the
//! line and column where known, and the field path, because the window shows these messages
//! as they are.

use std::fmt;

use ron::error::{Error as RonError, SpannedError};

use super::locate::{FieldPath, LineCol, Outline, PathSeg};

/// Where a problem is and what it is; printed `origin:line:col: field.path: message`, leaving
/// out the parts that are unknown.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    /// The file (or other source name) the text came from; empty when validating a scenario
    /// that has no text behind it (e.g. after an edit in the window).
    pub origin: String,
    /// Line and column in the text, when there is text and the spot could be found.
    pub position: Option<LineCol>,
    /// The field path, e.g. `obstacles[2].radius`; empty for the whole file.
    pub field: String,
    /// What is wrong, in plain words, with the offending value where it helps.
    pub message: String,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut prefix = false;
        if !self.origin.is_empty() {
            write!(f, "{}", self.origin)?;
            prefix = true;
        }
        if let Some(pos) = self.position {
            if prefix {
                write!(f, ":")?;
            }
            write!(f, "{pos}")?;
            prefix = true;
        }
        if prefix {
            write!(f, ": ")?;
        }
        if !self.field.is_empty() {
            write!(f, "{}: ", self.field)?;
        }
        write!(f, "{}", self.message)
    }
}

/// Why a scenario could not be read, checked or written.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The text is not a well-formed scenario: RON syntax, unknown or missing fields, wrong
    /// types.
    #[error("{0}")]
    Syntax(Diagnostic),
    /// The text parsed, but a value breaks a rule (negative radius, start inside an obstacle…).
    #[error("{0}")]
    Invalid(Diagnostic),
    /// The file could not be read or written.
    #[error(transparent)]
    Io(IoFailure),
}

/// A file that could not be read or written, with what was being done: the one I/O failure
/// of both [`ScenarioError`] and [`MapError`](crate::map::MapError), so both word it alike.
#[derive(Debug, thiserror::Error)]
#[error("{origin}: {action}")]
pub struct IoFailure {
    /// The path involved.
    pub origin: String,
    /// What was being done ("cannot read", "cannot write", …).
    pub action: &'static str,
    /// The OS error, kept as the error's source: a chain (`anyhow`'s `{:#}`,
    /// [`fuzzynav_files::error_chain`]) prints it once, and a caller can inspect its kind.
    #[source]
    pub cause: std::io::Error,
}

impl ScenarioError {
    /// The position/field/message triple, for every error but I/O ones.
    pub(crate) fn diagnostic(&self) -> Option<&Diagnostic> {
        match self {
            ScenarioError::Syntax(d) | ScenarioError::Invalid(d) => Some(d),
            ScenarioError::Io { .. } => None,
        }
    }

    /// The file (or source name) the error is about; may be empty (see [`Diagnostic::origin`]).
    pub fn origin(&self) -> &str {
        match self {
            ScenarioError::Syntax(d) | ScenarioError::Invalid(d) => &d.origin,
            ScenarioError::Io(failure) => &failure.origin,
        }
    }

    /// Line and column, when known, so the editor can jump there.
    pub fn position(&self) -> Option<LineCol> {
        self.diagnostic().and_then(|d| d.position)
    }

    /// The field path (`obstacles[2].radius`), when there is one.
    pub fn field_path(&self) -> Option<&str> {
        self.diagnostic()
            .map(|d| d.field.as_str())
            .filter(|f| !f.is_empty())
    }

    /// The message without the location prefix.
    pub fn message(&self) -> String {
        match self {
            ScenarioError::Syntax(d) | ScenarioError::Invalid(d) => d.message.clone(),
            ScenarioError::Io(IoFailure { action, cause, .. }) => format!("{action}: {cause}"),
        }
    }
}

/// Turns ron's error into a [`ScenarioError::Syntax`] that names the field and says what is
/// wrong in plain words.
pub(crate) fn from_ron(err: &SpannedError, text: &str, origin: &str) -> ScenarioError {
    let pos = LineCol {
        line: err.span.start.line,
        column: err.span.start.col,
    };
    let outline = Outline::new(text);
    let mut path = outline.path_at(pos);
    let message = match &err.code {
        RonError::NoSuchStructField {
            expected,
            found,
            outer,
        } => {
            ensure_last_field(&mut path, found);
            format!(
                "unknown field `{found}`{}; expected {}",
                in_outer(outer),
                one_of(expected)
            )
        }
        RonError::MissingStructField { field, outer } => {
            ensure_last_field(&mut path, field);
            format!("missing required field `{field}`{}", in_outer(outer))
        }
        RonError::DuplicateStructField { field, outer } => {
            ensure_last_field(&mut path, field);
            format!("field `{field}` is given twice{}", in_outer(outer))
        }
        RonError::NoSuchEnumVariant {
            expected,
            found,
            outer,
        } => {
            let what = match outer.as_deref() {
                Some("ObstacleSpec") => "obstacle kind".to_owned(),
                Some("Method") => "method".to_owned(),
                Some(o) => format!("variant of {o}"),
                None => "variant".to_owned(),
            };
            let hint = if SCENARIO_FIELDS.contains(&found.as_str()) {
                format!(" (`{found}` is a scenario field: is a `]` or `)` missing before it?)")
            } else {
                String::new()
            };
            format!(
                "unknown {what} `{found}`; expected {}{hint}",
                one_of(expected)
            )
        }
        RonError::InvalidValueForType { expected, found } => {
            format!("wrong type: expected {expected}, found {found}")
        }
        RonError::ExpectedDifferentLength { expected, found } => {
            format!("wrong length: expected {expected}, found {found} elements")
        }
        RonError::ExpectedDifferentStructName { expected, found } => {
            format!("expected `{expected}(..)`, found `{found}(..)`")
        }
        RonError::ExpectedFloat => "wrong type: expected a number".to_owned(),
        RonError::ExpectedInteger => "wrong type: expected an integer".to_owned(),
        RonError::IntegerOutOfBounds => "integer out of range".to_owned(),
        RonError::ExpectedString => "wrong type: expected a string in double quotes".to_owned(),
        RonError::ExpectedBoolean => "wrong type: expected `true` or `false`".to_owned(),
        RonError::ExpectedArray => "wrong type: expected a list `[..]`".to_owned(),
        RonError::ExpectedStructLike | RonError::ExpectedNamedStructLike(_) => {
            "expected `(` opening a group of fields".to_owned()
        }
        RonError::ExpectedStructLikeEnd | RonError::ExpectedOptionEnd => {
            "expected `)` (missing comma or closing parenthesis?)".to_owned()
        }
        RonError::ExpectedArrayEnd => "expected `]` (missing comma or closing bracket?)".to_owned(),
        RonError::ExpectedComma => {
            "syntax error: expected `,` or a closing bracket here".to_owned()
        }
        RonError::ExpectedMapColon => "expected `:` after the field name".to_owned(),
        RonError::ExpectedIdentifier => "expected a field name".to_owned(),
        RonError::ExpectedOption => "expected `Some(..)` or `None`".to_owned(),
        RonError::ExpectedStringEnd => "unterminated string".to_owned(),
        RonError::Eof => "unexpected end of file (unclosed bracket or parenthesis?)".to_owned(),
        RonError::TrailingCharacters => "unexpected text after the end of the scenario".to_owned(),
        RonError::UnexpectedChar(c) => format!("syntax error: unexpected character {c:?}"),
        RonError::UnclosedBlockComment => "unclosed block comment `/* ..`".to_owned(),
        RonError::ExceededRecursionLimit => "nested too deeply".to_owned(),
        RonError::Utf8Error(e) => format!("not valid UTF-8: {e}"),
        other => lower_first(&other.to_string()),
    };
    ScenarioError::Syntax(Diagnostic {
        origin: origin.to_owned(),
        position: Some(pos),
        field: path.to_string(),
        message,
    })
}

/// The top-level field names, to recognise a field swallowed by an unclosed bracket.
const SCENARIO_FIELDS: &[&str] = &[
    "name",
    "description",
    "arena",
    "start",
    "target",
    "obstacles",
    "robot",
    "sonar",
    "method",
    "seed",
    "max_time_s",
    "dt_s",
    "arrival_radius",
    "loop_timeout_s",
];

/// For unknown/missing fields the located path may or may not already end in the field.
fn ensure_last_field(path: &mut FieldPath, field: &str) {
    if path.0.last() != Some(&PathSeg::Field(field.to_owned())) {
        path.0.push(PathSeg::Field(field.to_owned()));
    }
}

fn in_outer(outer: &Option<String>) -> String {
    match outer.as_deref() {
        Some(o) if !o.is_empty() => format!(" in {o}"),
        _ => String::new(),
    }
}

fn one_of(alts: &[&str]) -> String {
    match alts {
        [] => "none here".to_owned(),
        [one] => format!("`{one}`"),
        _ => {
            let list: Vec<String> = alts.iter().map(|a| format!("`{a}`")).collect();
            format!("one of {}", list.join(", "))
        }
    }
}

fn lower_first(s: &str) -> String {
    let mut chars = s.chars();
    match chars.next() {
        Some(c) => c.to_lowercase().chain(chars).collect(),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_leaves_out_unknown_parts() {
        let mut d = Diagnostic {
            origin: "scenarios/foo.ron".into(),
            position: Some(LineCol {
                line: 12,
                column: 9,
            }),
            field: "obstacles[2].radius".into(),
            message: "must be positive, got -0.5".into(),
        };
        assert_eq!(
            d.to_string(),
            "scenarios/foo.ron:12:9: obstacles[2].radius: must be positive, got -0.5"
        );
        d.position = None;
        assert_eq!(
            d.to_string(),
            "scenarios/foo.ron: obstacles[2].radius: must be positive, got -0.5"
        );
        d.origin.clear();
        assert_eq!(
            d.to_string(),
            "obstacles[2].radius: must be positive, got -0.5"
        );
        d.field.clear();
        assert_eq!(d.to_string(), "must be positive, got -0.5");
    }
}
