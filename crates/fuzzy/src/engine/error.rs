//! Why an engine definition is refused, with indices the importers turn into lines.

use super::super::rule::RuleError;

/// Why an engine definition was rejected. Indices point into the definition so the FLL
/// importer can report the line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EngineError {
    /// An invalid variable name, range or property.
    #[error("variable '{name}': {message}")]
    Variable {
        /// Whether it is an output.
        output: bool,
        /// Index in inputs or outputs.
        index: usize,
        /// Variable name.
        name: String,
        /// Reason.
        message: String,
    },
    /// An invalid term.
    #[error("term '{term}' of '{variable}': {message}")]
    Term {
        /// Whether the variable is an output.
        output: bool,
        /// Variable index.
        index: usize,
        /// Term index.
        term_index: usize,
        /// Variable name.
        variable: String,
        /// Term name.
        term: String,
        /// Reason.
        message: String,
    },
    /// A rule that does not parse or cannot be evaluated with the block's operators.
    #[error("rule {index}: {error}")]
    Rule {
        /// Rule index.
        index: usize,
        /// The parse error, pointing at the word.
        error: RuleError,
    },
    /// A term removal refused because a rule still names the term.
    #[error(
        "term '{term}' of '{variable}' is used by rule {rule} ({text}); edit or remove that rule first"
    )]
    TermInUse {
        /// Variable name.
        variable: String,
        /// Term name.
        term: String,
        /// 1-based number of the rule that names it.
        rule: usize,
        /// That rule's text.
        text: String,
    },
    /// A variable name passed to an editing method is not in the engine.
    #[error("no such variable or term: {variable}")]
    NoSuchVariable {
        /// The name asked for.
        variable: String,
    },
    /// A term index passed to an editing method is out of bounds.
    #[error("no such variable or term: {variable} term {index}")]
    NoSuchTerm {
        /// The variable's name (which may itself be unknown).
        variable: String,
        /// The index asked for.
        index: usize,
    },
}
