//! Rules: parsing of the textual form, the antecedent tree, and its canonical text.

use std::fmt;

use super::hedge::{Hedge, Hedges};
use super::terms::Term;

/// A rule parse error that points at the offending word.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("at '{word}' (column {column}): {message}")]
pub struct RuleError {
    /// The word the parser rejected (empty at end of text).
    pub word: String,
    /// 1-based character column of that word in the rule text.
    pub column: usize,
    /// What was wrong.
    pub message: String,
}

/// A node of the antecedent tree, stored in an arena so evaluation needs no allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Node {
    /// `input is [hedges] term` (or `input is [hedges] any`, where `term` is 0 and unused).
    Is(Proposition),
    /// Conjunction of two nodes (arena indices).
    And(usize, usize),
    /// Disjunction of two nodes (arena indices).
    Or(usize, usize),
}

/// `input is [hedges] term` in a rule's antecedent: a leaf of its tree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proposition {
    /// Input variable index.
    pub input: usize,
    /// Term index within that input.
    pub term: usize,
    /// The hedges in written order (`is not` is `[Not]`: `1 - membership`).
    pub hedges: Hedges,
}

/// `output is term` in a rule's consequent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Consequent {
    /// Output variable index.
    pub output: usize,
    /// Term index within that output.
    pub term: usize,
}

/// A parsed rule. Immutable; `Display` gives its canonical text (what export writes).
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    pub(crate) nodes: Vec<Node>,
    pub(crate) consequents: Vec<Consequent>,
    pub(crate) weight: f64,
    pub(crate) text: String,
}

impl Rule {
    /// Antecedent arena; the root is the last node.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }
    /// The consequents (`then a is x and b is y`).
    pub fn consequents(&self) -> &[Consequent] {
        &self.consequents
    }
    /// The rule weight (`with w`), 1 by default.
    pub fn weight(&self) -> f64 {
        self.weight
    }
    /// Whether the antecedent uses `and` / `or` (so the rule block must define the operator).
    pub fn uses(&self) -> (bool, bool) {
        let and = self.nodes.iter().any(|n| matches!(n, Node::And(..)));
        let or = self.nodes.iter().any(|n| matches!(n, Node::Or(..)));
        (and, or)
    }

    /// Evaluates the antecedent given the flat membership table. The arena is in postfix
    /// order (children before parents), so one forward pass over `vals` suffices.
    #[inline]
    pub(crate) fn antecedent(
        &self,
        vals: &mut [f64],
        memb: &[f64],
        offsets: &[usize],
        nan_input: &[bool],
        conj: super::TNorm,
        disj: super::SNorm,
    ) -> f64 {
        let mut last = 0.0;
        for (i, n) in self.nodes.iter().enumerate() {
            let v = match *n {
                Node::Is(p) => literal_value(
                    memb,
                    offsets[p.input] + p.term,
                    p.hedges,
                    nan_input[p.input],
                ),
                Node::And(l, r) => conj.compute(vals[l], vals[r]),
                Node::Or(l, r) => disj.compute(vals[l], vals[r]),
            };
            if let Some(slot) = vals.get_mut(i) {
                *slot = v;
            }
            last = v;
        }
        last
    }

    /// Recomputes the canonical text from variable and term names.
    pub(crate) fn render(&self, inputs: &[(&str, &[Term])], outputs: &[(&str, &[Term])]) -> String {
        let mut s = String::from("if ");
        if let Some(root) = self.nodes.len().checked_sub(1) {
            render_node(&self.nodes, root, inputs, &mut s);
        }
        s.push_str(" then ");
        for (i, c) in self.consequents.iter().enumerate() {
            if i > 0 {
                s.push_str(" and ");
            }
            let (vn, terms) = outputs[c.output];
            s.push_str(vn);
            s.push_str(" is ");
            s.push_str(&terms[c.term].name);
        }
        if self.weight != 1.0 {
            s.push_str(" with ");
            s.push_str(&super::terms::fmt_num(self.weight));
        }
        s
    }
}

/// The value of `x is [hedges] t` given the membership table: the membership itself without
/// hedges; 0 for a missing (NaN) input whatever the hedges, so no rule fires through it;
/// `any` does not read the table (its term index means nothing).
#[inline]
pub(crate) fn literal_value(memb: &[f64], index: usize, hedges: Hedges, nan_input: bool) -> f64 {
    if hedges.is_empty() {
        memb[index]
    } else if nan_input {
        0.0
    } else if hedges.is_any() {
        hedges.apply(1.0)
    } else {
        hedges.apply(memb[index])
    }
}

fn prec(n: &Node) -> u8 {
    match n {
        Node::Or(..) => 1,
        Node::And(..) => 2,
        Node::Is(_) => 3,
    }
}

fn render_node(nodes: &[Node], idx: usize, inputs: &[(&str, &[Term])], s: &mut String) {
    match nodes[idx] {
        Node::Is(p) => {
            let (vn, terms) = inputs[p.input];
            s.push_str(vn);
            s.push_str(" is ");
            for (i, h) in p.hedges.as_slice().iter().enumerate() {
                if i > 0 {
                    s.push(' ');
                }
                s.push_str(h.name());
            }
            if !p.hedges.is_any() {
                if !p.hedges.is_empty() {
                    s.push(' ');
                }
                s.push_str(&terms[p.term].name);
            }
        }
        Node::And(l, r) | Node::Or(l, r) => {
            let me = prec(&nodes[idx]);
            let word = if me == 2 { " and " } else { " or " };
            let lp = prec(&nodes[l]) < me;
            let rp = prec(&nodes[r]) <= me;
            wrap(nodes, l, lp, inputs, s);
            s.push_str(word);
            wrap(nodes, r, rp, inputs, s);
        }
    }
}

fn wrap(nodes: &[Node], i: usize, paren: bool, inputs: &[(&str, &[Term])], s: &mut String) {
    if paren {
        s.push('(');
    }
    render_node(nodes, i, inputs, s);
    if paren {
        s.push(')');
    }
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

#[derive(Debug, Clone, Copy)]
struct Tok<'a> {
    word: &'a str,
    column: usize,
}

fn tokenize(text: &str) -> Vec<Tok<'_>> {
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    let col_of = |byte: usize| text[..byte].chars().count() + 1;
    let mut toks: Vec<(usize, usize)> = Vec::new();
    for (i, ch) in text.char_indices() {
        if ch.is_whitespace() || ch == '(' || ch == ')' {
            if let Some(s) = start.take() {
                toks.push((s, i));
            }
            if ch == '(' || ch == ')' {
                toks.push((i, i + 1));
            }
        } else if start.is_none() {
            start = Some(i);
        }
    }
    if let Some(s) = start {
        toks.push((s, text.len()));
    }
    for (s, e) in toks {
        out.push(Tok {
            word: &text[s..e],
            column: col_of(s),
        });
    }
    out
}

/// Name tables the parser resolves against.
pub(crate) struct Names<'a> {
    pub inputs: &'a [(&'a str, &'a [Term])],
    pub outputs: &'a [(&'a str, &'a [Term])],
}

const MAX_DEPTH: usize = 64;
const KEYWORDS: [&str; 12] = [
    "if",
    "is",
    "not",
    "and",
    "or",
    "then",
    "with",
    "any",
    "extremely",
    "seldom",
    "somewhat",
    "very",
];

struct Parser<'a, 'n> {
    toks: Vec<Tok<'a>>,
    pos: usize,
    end_col: usize,
    names: &'n Names<'n>,
    nodes: Vec<Node>,
}

impl<'a> Parser<'a, '_> {
    fn peek(&self) -> Option<Tok<'a>> {
        self.toks.get(self.pos).copied()
    }
    fn err<T>(&self, tok: Option<Tok<'_>>, message: impl Into<String>) -> Result<T, RuleError> {
        Err(match tok {
            Some(t) => RuleError {
                word: t.word.to_string(),
                column: t.column,
                message: message.into(),
            },
            None => RuleError {
                word: String::new(),
                column: self.end_col,
                message: message.into(),
            },
        })
    }
    fn expect(&mut self, kw: &str) -> Result<(), RuleError> {
        match self.peek() {
            Some(t) if t.word == kw => {
                self.pos += 1;
                Ok(())
            }
            t => self.err(t, format!("expected '{kw}'")),
        }
    }
    fn push(&mut self, n: Node) -> usize {
        self.nodes.push(n);
        self.nodes.len() - 1
    }

    fn expr(&mut self, depth: usize) -> Result<usize, RuleError> {
        let mut left = self.conj(depth)?;
        while self.peek().is_some_and(|t| t.word == "or") {
            self.pos += 1;
            let right = self.conj(depth)?;
            left = self.push(Node::Or(left, right));
        }
        Ok(left)
    }

    fn conj(&mut self, depth: usize) -> Result<usize, RuleError> {
        let mut left = self.atom(depth)?;
        while self.peek().is_some_and(|t| t.word == "and") {
            self.pos += 1;
            let right = self.atom(depth)?;
            left = self.push(Node::And(left, right));
        }
        Ok(left)
    }

    fn atom(&mut self, depth: usize) -> Result<usize, RuleError> {
        let t = self.peek();
        match t {
            Some(tok) if tok.word == "(" => {
                if depth >= MAX_DEPTH {
                    return self.err(t, "parentheses nested too deeply");
                }
                self.pos += 1;
                let inner = self.expr(depth + 1)?;
                match self.peek() {
                    Some(c) if c.word == ")" => {
                        self.pos += 1;
                        Ok(inner)
                    }
                    other => self.err(other, "expected ')' to close the '(' here"),
                }
            }
            Some(tok) if Hedge::from_name(tok.word).is_some() => self.err(
                t,
                format!(
                    "'{}' goes after 'is' (write 'x is {} term')",
                    tok.word, tok.word
                ),
            ),
            Some(tok) => {
                let Some(input) = self.names.inputs.iter().position(|(n, _)| *n == tok.word) else {
                    if self.names.outputs.iter().any(|(n, _)| *n == tok.word) {
                        return self.err(t, "output variables cannot appear in an antecedent");
                    }
                    if KEYWORDS.contains(&tok.word) || tok.word == ")" {
                        return self.err(t, "expected an input variable");
                    }
                    return self.err(t, "unknown input variable");
                };
                self.pos += 1;
                self.expect("is")?;
                let mut list: Vec<Hedge> = Vec::new();
                while let Some(h) = self.peek().and_then(|t| Hedge::from_name(t.word)) {
                    if list.len() == super::hedge::MAX_HEDGES {
                        return self.err(self.peek(), "too many hedges on one proposition");
                    }
                    list.push(h);
                    self.pos += 1;
                    if h == Hedge::Any {
                        break;
                    }
                }
                let hedges = Hedges::from_slice(&list).unwrap_or(Hedges::NONE);
                if hedges.is_any() {
                    return Ok(self.push(Node::Is(Proposition {
                        input,
                        term: 0,
                        hedges,
                    })));
                }
                let tt = self.peek();
                let terms = self.names.inputs[input].1;
                match tt {
                    Some(tw) => match terms.iter().position(|term| term.name == tw.word) {
                        Some(term) => {
                            self.pos += 1;
                            Ok(self.push(Node::Is(Proposition {
                                input,
                                term,
                                hedges,
                            })))
                        }
                        None => self.err(
                            tt,
                            format!(
                                "unknown term for input '{}' (or unknown hedge; hedges: any, extremely, not, seldom, somewhat, very)",
                                self.names.inputs[input].0
                            ),
                        ),
                    },
                    None => self.err(tt, "expected a term"),
                }
            }
            None => self.err(t, "expected an input variable"),
        }
    }

    fn consequent(&mut self) -> Result<Consequent, RuleError> {
        let t = self.peek();
        let Some(tok) = t else {
            return self.err(t, "expected an output variable");
        };
        let Some(output) = self.names.outputs.iter().position(|(n, _)| *n == tok.word) else {
            if self.names.inputs.iter().any(|(n, _)| *n == tok.word) {
                return self.err(t, "input variables cannot appear in a consequent");
            }
            return self.err(t, "unknown output variable");
        };
        self.pos += 1;
        self.expect("is")?;
        let tt = self.peek();
        let terms = self.names.outputs[output].1;
        match tt {
            Some(tw) if Hedge::from_name(tw.word).is_some() => {
                self.err(tt, "hedges in consequents are not supported")
            }
            Some(tw) => match terms.iter().position(|term| term.name == tw.word) {
                Some(term) => {
                    self.pos += 1;
                    Ok(Consequent { output, term })
                }
                None => self.err(
                    tt,
                    format!(
                        "unknown term for output '{}' (hedges are not supported in consequents)",
                        self.names.outputs[output].0
                    ),
                ),
            },
            None => self.err(tt, "expected a term"),
        }
    }
}

/// Parses `if <antecedent> then <consequents> [with <weight>]`.
pub(crate) fn parse_rule(text: &str, names: &Names<'_>) -> Result<Rule, RuleError> {
    let toks = tokenize(text);
    let end_col = text.chars().count() + 1;
    let mut p = Parser {
        toks,
        pos: 0,
        end_col,
        names,
        nodes: Vec::new(),
    };
    p.expect("if")?;
    p.expr(0)?;
    match p.peek() {
        Some(t) if t.word == "then" => p.pos += 1,
        Some(t) if t.word == ")" => return p.err(Some(t), "unbalanced ')'"),
        t => return p.err(t, "expected 'and', 'or' or 'then'"),
    }
    let mut consequents = vec![p.consequent()?];
    let mut weight = 1.0;
    loop {
        match p.peek() {
            None => break,
            Some(t) if t.word == "and" => {
                p.pos += 1;
                consequents.push(p.consequent()?);
            }
            Some(t) if t.word == "with" => {
                p.pos += 1;
                let wt = p.peek();
                let Some(w) = wt else {
                    return p.err(wt, "expected a weight after 'with'");
                };
                match w.word.parse::<f64>() {
                    Ok(v) if (0.0..=1.0).contains(&v) => weight = v,
                    _ => return p.err(wt, "weight must be a number in [0, 1]"),
                }
                p.pos += 1;
                if let Some(extra) = p.peek() {
                    return p.err(Some(extra), "unexpected word after the weight");
                }
                break;
            }
            Some(t) => return p.err(Some(t), "expected 'and', 'with' or end of rule"),
        }
    }
    for (i, c) in consequents.iter().enumerate() {
        if consequents[..i].iter().any(|d| d.output == c.output) {
            let word = names.outputs[c.output].0;
            let col = p
                .toks
                .iter()
                .filter(|t| t.word == word)
                .nth(1)
                .map_or(end_col, |t| t.column);
            return Err(RuleError {
                word: word.to_string(),
                column: col,
                message: "output assigned twice in one rule".into(),
            });
        }
    }
    let mut rule = Rule {
        nodes: p.nodes,
        consequents,
        weight,
        text: String::new(),
    };
    rule.text = rule.render(names.inputs, names.outputs);
    Ok(rule)
}
