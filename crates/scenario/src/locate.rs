//! A small, tolerant, bracket-aware reader of RON text that maps between field paths
//! (`obstacles[2].radius`) and line/column positions. Serde forgets where a value came from,
//! so without this a validation error could only name the field, not the spot in the file.
//!
//! It does not validate RON: it only needs brackets, commas, `key:` pairs, strings and
//! comments. It never panics, whatever the input, and it does not recurse without bound.

use std::fmt;

/// One step of a field path: a struct field or a list/tuple index.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PathSeg {
    /// `.name`
    Field(String),
    /// `[i]`
    Index(usize),
}

/// A path from the top-level `Scenario(..)` to one value, e.g. `obstacles[2].radius`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct FieldPath(pub Vec<PathSeg>);

impl FieldPath {
    /// The empty path (the whole scenario).
    pub fn root() -> Self {
        FieldPath(Vec::new())
    }

    /// This path extended by a field.
    pub fn field(&self, name: &str) -> Self {
        let mut p = self.clone();
        p.0.push(PathSeg::Field(name.to_owned()));
        p
    }

    /// This path extended by an index.
    pub fn index(&self, i: usize) -> Self {
        let mut p = self.clone();
        p.0.push(PathSeg::Index(i));
        p
    }
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, seg) in self.0.iter().enumerate() {
            match seg {
                PathSeg::Field(name) if i == 0 => write!(f, "{name}")?,
                PathSeg::Field(name) => write!(f, ".{name}")?,
                PathSeg::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

/// A 1-based line and column (columns count characters, as ron does).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct LineCol {
    /// 1-based line.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
}

impl fmt::Display for LineCol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// Byte offset → line/column.
pub(crate) fn line_col(text: &str, offset: usize) -> LineCol {
    let offset = floor_char_boundary(text, offset);
    let before = &text[..offset];
    let line = 1 + before.matches('\n').count();
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = 1 + before[line_start..].chars().count();
    LineCol { line, column }
}

/// Line/column → byte offset (clamped to the text).
pub(crate) fn offset_of(text: &str, pos: LineCol) -> usize {
    let mut offset = 0;
    for _ in 1..pos.line {
        match text[offset..].find('\n') {
            Some(i) => offset += i + 1,
            None => return text.len(),
        }
    }
    let rest = &text[offset..];
    let col = pos.column.saturating_sub(1);
    let in_line = rest.char_indices().nth(col).map_or(rest.len(), |(i, _)| i);
    let line_len = rest.find('\n').unwrap_or(rest.len());
    offset + in_line.min(line_len)
}

fn floor_char_boundary(text: &str, mut offset: usize) -> usize {
    offset = offset.min(text.len());
    while offset > 0 && !text.is_char_boundary(offset) {
        offset -= 1;
    }
    offset
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Tok {
    Open(char),
    Close,
    Comma,
    Colon,
    Ident,
    Atom,
    Other(char),
}

#[derive(Debug, Clone, Copy)]
struct Token {
    kind: Tok,
    start: usize,
    end: usize,
}

/// Advances `chars` to the first character at or after byte `pos`.
fn end_at(pos: usize, chars: &mut std::iter::Peekable<std::str::CharIndices>) {
    while let Some(&(i, _)) = chars.peek() {
        if i >= pos {
            break;
        }
        chars.next();
    }
}

/// Splits RON text into the few token kinds the locator needs; strings, chars and comments are
/// single tokens (comments are dropped) so brackets inside them do not count.
fn lex(text: &str) -> Vec<Token> {
    let bytes = text.as_bytes();
    let mut tokens = Vec::new();
    let mut chars = text.char_indices().peekable();
    let peek_at = |i: usize| -> Option<u8> { bytes.get(i).copied() };
    while let Some((start, c)) = chars.next() {
        // Each arm gives the token's kind and end; comments and whitespace give none.
        let (kind, end) = match c {
            c if c.is_whitespace() => continue,
            '/' if peek_at(start + 1) == Some(b'/') => {
                let end = text[start..].find('\n').map_or(text.len(), |i| start + i);
                end_at(end, &mut chars);
                continue;
            }
            '/' if peek_at(start + 1) == Some(b'*') => {
                end_at(block_comment_end(bytes, start), &mut chars);
                continue;
            }
            '(' | '[' | '{' => (Tok::Open(c), start + 1),
            ')' | ']' | '}' => (Tok::Close, start + 1),
            ',' => (Tok::Comma, start + 1),
            ':' => (Tok::Colon, start + 1),
            '"' => (Tok::Atom, string_end(bytes, start + 1)),
            '\'' => (Tok::Atom, char_end(bytes, start + 1)),
            // Byte string/char: lex the rest as if the `b` were not there.
            'b' if matches!(peek_at(start + 1), Some(b'"' | b'\'' | b'r')) => {
                match peek_at(start + 1) {
                    Some(b'"') => (Tok::Atom, string_end(bytes, start + 2)),
                    Some(b'\'') => (Tok::Atom, char_end(bytes, start + 2)),
                    _ => raw_string_end(bytes, start + 1).map_or_else(
                        || (Tok::Ident, ident_end(text, start)),
                        |end| (Tok::Atom, end),
                    ),
                }
            }
            // A raw string, or else a raw identifier `r#name`.
            'r' if matches!(peek_at(start + 1), Some(b'"' | b'#')) => raw_string_end(bytes, start)
                .map_or_else(
                    || (Tok::Ident, ident_end(text, (start + 2).min(text.len()))),
                    |end| (Tok::Atom, end),
                ),
            c if c.is_alphabetic() || c == '_' => (Tok::Ident, ident_end(text, start)),
            c if c.is_ascii_digit() || c == '+' || c == '-' || c == '.' => {
                (Tok::Atom, number_end(bytes, start))
            }
            other => (Tok::Other(other), start + other.len_utf8()),
        };
        end_at(end, &mut chars);
        tokens.push(Token { kind, start, end });
    }
    tokens
}

fn block_comment_end(bytes: &[u8], start: usize) -> usize {
    let mut depth = 0usize;
    let mut i = start;
    while i + 1 < bytes.len() {
        if bytes[i] == b'/' && bytes[i + 1] == b'*' {
            depth += 1;
            i += 2;
        } else if bytes[i] == b'*' && bytes[i + 1] == b'/' {
            depth = depth.saturating_sub(1);
            i += 2;
            if depth == 0 {
                return i;
            }
        } else {
            i += 1;
        }
    }
    bytes.len()
}

/// End (exclusive) of a `"` string whose body starts at `i`.
fn string_end(bytes: &[u8], mut i: usize) -> usize {
    while i < bytes.len() {
        match bytes[i] {
            b'\\' => i += 2,
            b'"' => return i + 1,
            _ => i += 1,
        }
    }
    bytes.len()
}

/// End (exclusive) of a `'` char whose body starts at `i`; stops at a newline so a stray
/// apostrophe cannot swallow the file.
fn char_end(bytes: &[u8], mut i: usize) -> usize {
    while i < bytes.len() {
        match bytes[i] {
            b'\\' => i += 2,
            b'\'' => return i + 1,
            b'\n' => return i,
            _ => i += 1,
        }
    }
    bytes.len()
}

/// End of a raw string `r#*"..."#*` starting at the `r`, or `None` when it is not one.
fn raw_string_end(bytes: &[u8], start: usize) -> Option<usize> {
    let mut i = start + 1;
    let mut hashes = 0;
    while bytes.get(i) == Some(&b'#') {
        hashes += 1;
        i += 1;
    }
    if bytes.get(i) != Some(&b'"') {
        return None;
    }
    i += 1;
    while i < bytes.len() {
        if bytes[i] == b'"'
            && bytes.len() >= i + 1 + hashes
            && bytes[i + 1..i + 1 + hashes].iter().all(|&b| b == b'#')
        {
            return Some(i + 1 + hashes);
        }
        i += 1;
    }
    Some(bytes.len())
}

fn ident_end(text: &str, start: usize) -> usize {
    let start = floor_char_boundary(text, start);
    text[start..]
        .char_indices()
        .find(|&(_, c)| !(c.is_alphanumeric() || c == '_'))
        .map_or(text.len(), |(i, _)| start + i)
}

fn number_end(bytes: &[u8], start: usize) -> usize {
    let mut i = start + 1;
    while i < bytes.len() {
        let b = bytes[i];
        let exp_sign = (b == b'+' || b == b'-') && matches!(bytes[i - 1], b'e' | b'E');
        if b.is_ascii_alphanumeric() || b == b'_' || b == b'.' || exp_sign {
            i += 1;
        } else {
            break;
        }
    }
    i
}

/// One value of the RON text: an atom or a (possibly named) group with its elements.
#[derive(Debug, Clone)]
struct Node {
    /// Byte offset of the value's first character (the name of a named group).
    start: usize,
    /// Byte offset just past the value.
    end: usize,
    children: Vec<Child>,
}

/// One element of a group: `key: value` in a struct, or a bare value in a list or tuple.
#[derive(Debug, Clone)]
struct Child {
    key: Option<String>,
    /// Where the element starts (its key, or its value when it has none).
    start: usize,
    value: Node,
}

/// Deeper groups than this are skipped by bracket counting instead of recursion.
const MAX_DEPTH: usize = 64;

struct Parser<'a> {
    text: &'a str,
    tokens: Vec<Token>,
    pos: usize,
}

impl<'a> Parser<'a> {
    fn peek(&self, k: usize) -> Option<Token> {
        self.tokens.get(self.pos + k).copied()
    }

    fn end_of_text(&self) -> usize {
        self.text.len()
    }

    /// Skips `#![enable(..)]` attributes at the top of the file.
    fn skip_attributes(&mut self) {
        while let Some(Token {
            kind: Tok::Other('#'),
            ..
        }) = self.peek(0)
        {
            self.pos += 1;
            if let Some(Token {
                kind: Tok::Other('!'),
                ..
            }) = self.peek(0)
            {
                self.pos += 1;
            }
            if let Some(Token {
                kind: Tok::Open(_),
                start,
                ..
            }) = self.peek(0)
            {
                self.skip_group(start);
            }
        }
    }

    /// Skips a group by bracket counting (no recursion); `pos` is at its opening token.
    fn skip_group(&mut self, start: usize) -> Node {
        let mut depth = 0usize;
        while let Some(t) = self.peek(0) {
            self.pos += 1;
            match t.kind {
                Tok::Open(_) => depth += 1,
                Tok::Close => {
                    depth = depth.saturating_sub(1);
                    if depth == 0 {
                        return Node {
                            start,
                            end: t.end,
                            children: Vec::new(),
                        };
                    }
                }
                _ => {}
            }
        }
        Node {
            start,
            end: self.end_of_text(),
            children: Vec::new(),
        }
    }

    /// Parses one value; always consumes at least one token unless at a closer or the end.
    fn value(&mut self, depth: usize) -> Option<Node> {
        let t = self.peek(0)?;
        match t.kind {
            Tok::Close => None,
            Tok::Ident => {
                self.pos += 1;
                match self.peek(0) {
                    Some(Token {
                        kind: Tok::Open('('),
                        ..
                    }) => Some(self.group(t.start, depth)),
                    _ => Some(Node {
                        start: t.start,
                        end: t.end,
                        children: Vec::new(),
                    }),
                }
            }
            Tok::Open(_) => Some(self.group(t.start, depth)),
            Tok::Atom | Tok::Comma | Tok::Colon | Tok::Other(_) => {
                self.pos += 1;
                Some(Node {
                    start: t.start,
                    end: t.end,
                    children: Vec::new(),
                })
            }
        }
    }

    /// Parses a group; `pos` is at its opening token, `start` is where the value began.
    fn group(&mut self, start: usize, depth: usize) -> Node {
        if depth >= MAX_DEPTH {
            return self.skip_group(start);
        }
        self.pos += 1; // the opener
        let mut children = Vec::new();
        loop {
            while let Some(Token {
                kind: Tok::Comma, ..
            }) = self.peek(0)
            {
                self.pos += 1;
            }
            let Some(t) = self.peek(0) else {
                return Node {
                    start,
                    end: self.end_of_text(),
                    children,
                };
            };
            if t.kind == Tok::Close {
                self.pos += 1;
                return Node {
                    start,
                    end: t.end,
                    children,
                };
            }
            let keyed = t.kind == Tok::Ident
                && matches!(
                    self.peek(1),
                    Some(Token {
                        kind: Tok::Colon,
                        ..
                    })
                );
            if keyed {
                self.pos += 2;
                let key = self.text.get(t.start..t.end).unwrap_or("").to_owned();
                let key = key.strip_prefix("r#").map(str::to_owned).unwrap_or(key);
                let value = match self.value(depth + 1) {
                    Some(v) => v,
                    None => Node {
                        start: t.end,
                        end: t.end,
                        children: Vec::new(),
                    },
                };
                children.push(Child {
                    key: Some(key),
                    start: t.start,
                    value,
                });
            } else {
                let Some(value) = self.value(depth + 1) else {
                    continue;
                };
                // A map entry `key: value`: keep the value, forget the key.
                let value = if let Some(Token {
                    kind: Tok::Colon, ..
                }) = self.peek(0)
                {
                    self.pos += 1;
                    self.value(depth + 1).unwrap_or(value)
                } else {
                    value
                };
                children.push(Child {
                    key: None,
                    start: value.start,
                    value,
                });
            }
        }
    }
}

/// The parsed outline of a RON document, for position ↔ path look-ups.
pub struct Outline<'a> {
    text: &'a str,
    root: Option<Node>,
}

impl<'a> Outline<'a> {
    /// Reads the outline of `text`; never fails (malformed text gives a partial outline).
    pub fn new(text: &'a str) -> Self {
        let mut p = Parser {
            text,
            tokens: lex(text),
            pos: 0,
        };
        p.skip_attributes();
        let root = p.value(0);
        Outline { text, root }
    }

    /// Where the value at `path` starts, or where its deepest existing ancestor starts when
    /// the value is not written out (e.g. a defaulted field); `None` without any outline.
    pub(crate) fn position_of(&self, path: &FieldPath) -> Option<LineCol> {
        let mut node = self.root.as_ref()?;
        for seg in &path.0 {
            let next = match seg {
                PathSeg::Field(name) => node
                    .children
                    .iter()
                    .find(|c| c.key.as_deref() == Some(name.as_str())),
                PathSeg::Index(i) => node.children.get(*i),
            };
            match next {
                Some(child) => node = &child.value,
                None => break,
            }
        }
        Some(line_col(self.text, node.start))
    }

    /// The path of the innermost element whose text contains `pos`, for naming the field a
    /// parse error happened in. A position on a group's closing bracket belongs to the group,
    /// which is where ron reports a missing field.
    pub(crate) fn path_at(&self, pos: LineCol) -> FieldPath {
        let offset = offset_of(self.text, pos);
        let mut path = FieldPath::root();
        let Some(mut node) = self.root.as_ref() else {
            return path;
        };
        loop {
            let hit = node
                .children
                .iter()
                .enumerate()
                .rev()
                .find(|(_, c)| c.start <= offset && offset < c.value.end);
            match hit {
                Some((i, child)) => {
                    path.0.push(match &child.key {
                        Some(k) => PathSeg::Field(k.clone()),
                        None => PathSeg::Index(i),
                    });
                    node = &child.value;
                }
                None => return path,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = r#"#![enable(implicit_some)]
Scenario(
    name: "a (tricky] \" name", // a comment with ( and [
    /* block /* nested */ ) */
    obstacles: [
        Circle(center: (1.0, 2.0), radius: 0.3),
        Rectangle(min: (3.0, 3.3), max: (3.8, 4.5)),
        Circle(center: (6.0, 2.0), radius: -0.5),
    ],
    seed: 7,
)
"#;

    fn path(s: &[&str]) -> FieldPath {
        let mut p = FieldPath::root();
        for seg in s {
            p = match seg.parse::<usize>() {
                Ok(i) => p.index(i),
                Err(_) => p.field(seg),
            };
        }
        p
    }

    #[test]
    fn finds_nested_values() {
        let o = Outline::new(TEXT);
        assert_eq!(
            o.position_of(&path(&["obstacles", "2", "radius"])),
            Some(LineCol {
                line: 8,
                column: 44
            })
        );
        assert_eq!(
            o.position_of(&path(&["obstacles", "1"])),
            Some(LineCol { line: 7, column: 9 })
        );
        assert_eq!(
            o.position_of(&path(&["obstacles", "1", "max", "1"])),
            Some(LineCol {
                line: 7,
                column: 47
            })
        );
        assert_eq!(
            o.position_of(&path(&["seed"])),
            Some(LineCol {
                line: 10,
                column: 11
            })
        );
        // Missing field: falls back to the enclosing value.
        assert_eq!(
            o.position_of(&path(&["obstacles", "1", "angle_deg"])),
            Some(LineCol { line: 7, column: 9 })
        );
    }

    #[test]
    fn maps_positions_back_to_paths() {
        let o = Outline::new(TEXT);
        assert_eq!(
            o.path_at(LineCol {
                line: 8,
                column: 45
            })
            .to_string(),
            "obstacles[2].radius"
        );
        assert_eq!(
            o.path_at(LineCol {
                line: 7,
                column: 25
            })
            .to_string(),
            "obstacles[1].min[0]"
        );
        assert_eq!(
            o.path_at(LineCol {
                line: 3,
                column: 10
            })
            .to_string(),
            "name"
        );
    }

    #[test]
    fn line_col_round_trips() {
        for offset in [0, 5, 30, 100, TEXT.len()] {
            let lc = line_col(TEXT, offset);
            assert_eq!(offset_of(TEXT, lc), offset);
        }
    }

    #[test]
    fn never_panics_on_garbage() {
        for text in [
            "",
            "(",
            ")",
            "[[[[",
            "r#",
            "b",
            "'",
            "\"",
            "/*",
            "a: b: c",
            "((a:),,:)",
            "é(ü: 'x",
        ] {
            let o = Outline::new(text);
            let _ = o.position_of(&path(&["a", "0", "b"]));
            let _ = o.path_at(LineCol { line: 1, column: 3 });
            let _ = o.path_at(LineCol {
                line: 9,
                column: 99,
            });
        }
        let deep = "(".repeat(100_000);
        let o = Outline::new(&deep);
        let _ = o.path_at(LineCol {
            line: 1,
            column: 50_000,
        });
    }
}
