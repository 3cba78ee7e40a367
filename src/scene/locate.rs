//! Finds where a field path (`particles[3].mass`) stands in a RON source, so that a check made
//! after parsing can still point at a line and column.
//!
//! RON's deserializer reports positions only for its own errors; the scene's semantic checks
//! (a zero mass, a spring index out of range) run on the parsed values. This is a small scanner
//! of RON's syntax (comments, strings, chars, numbers, identifiers, `(...)`, `[...]`, `{...}`)
//! that walks the same path through the text.

use std::fmt;

use bevy::math::DVec3;

/// One step of a path into a scene file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Segment {
    Field(&'static str),
    Index(usize),
}

/// A path such as `springs[2].b`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct FieldPath(pub Vec<Segment>);

impl FieldPath {
    pub fn field(&self, name: &'static str) -> Self {
        let mut path = self.clone();
        path.0.push(Segment::Field(name));
        path
    }

    pub fn index(&self, index: usize) -> Self {
        let mut path = self.clone();
        path.0.push(Segment::Index(index));
        path
    }
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, segment) in self.0.iter().enumerate() {
            match segment {
                Segment::Field(name) if i == 0 => write!(f, "{name}")?,
                Segment::Field(name) => write!(f, ".{name}")?,
                Segment::Index(index) => write!(f, "[{index}]")?,
            }
        }
        Ok(())
    }
}

/// 1-based line and column of the value at `path` in `source`; where the path is not written
/// out (a field left to its default), the position of its innermost written parent.
pub fn locate(source: &str, path: &FieldPath) -> (usize, usize) {
    let mut scanner = Scanner {
        chars: source.char_indices().peekable(),
        line: 1,
        column: 1,
    };
    scanner.skip_trivia();
    let mut best = (scanner.line, scanner.column);
    scanner.find(&path.0, &mut best);
    best
}

struct Scanner<'a> {
    chars: std::iter::Peekable<std::str::CharIndices<'a>>,
    line: usize,
    column: usize,
}

impl Scanner<'_> {
    fn peek(&mut self) -> Option<char> {
        self.chars.peek().map(|(_, c)| *c)
    }

    fn bump(&mut self) -> Option<char> {
        let (_, c) = self.chars.next()?;
        if c == '\n' {
            self.line += 1;
            self.column = 1;
        } else {
            self.column += 1;
        }
        Some(c)
    }

    fn skip_trivia(&mut self) {
        loop {
            match self.peek() {
                Some(c) if c.is_whitespace() => {
                    self.bump();
                }
                Some('/') => {
                    let mut ahead = self.chars.clone();
                    ahead.next();
                    match ahead.peek().map(|(_, c)| *c) {
                        Some('/') => {
                            while !matches!(self.peek(), None | Some('\n')) {
                                self.bump();
                            }
                        }
                        Some('*') => {
                            self.bump();
                            self.bump();
                            let mut previous = ' ';
                            while let Some(c) = self.bump() {
                                if previous == '*' && c == '/' {
                                    break;
                                }
                                previous = c;
                            }
                        }
                        _ => return,
                    }
                }
                _ => return,
            }
        }
    }

    fn identifier(&mut self) -> String {
        let mut name = String::new();
        while let Some(c) = self.peek() {
            if c.is_alphanumeric() || c == '_' || c == '#' {
                name.push(c);
                self.bump();
            } else {
                break;
            }
        }
        name
    }

    /// Skips one value; stops at `,` or a closing bracket that is not its own.
    fn skip_value(&mut self) {
        let mut depth = 0usize;
        while let Some(c) = self.peek() {
            match c {
                '(' | '[' | '{' => depth += 1,
                ')' | ']' | '}' => {
                    if depth == 0 {
                        return;
                    }
                    depth -= 1;
                }
                ',' if depth == 0 => return,
                '"' | '\'' => {
                    self.skip_quoted(c);
                    continue;
                }
                '/' => {
                    let before = (self.line, self.column);
                    self.skip_trivia();
                    if before != (self.line, self.column) {
                        continue;
                    }
                }
                _ => {}
            }
            self.bump();
        }
    }

    fn skip_quoted(&mut self, quote: char) {
        self.bump();
        while let Some(c) = self.bump() {
            if c == '\\' {
                self.bump();
            } else if c == quote {
                return;
            }
        }
    }

    /// At the start of a value: walks `path` into it, updating `best` at each step found.
    fn find(&mut self, path: &[Segment], best: &mut (usize, usize)) -> bool {
        *best = (self.line, self.column);
        let Some((first, rest)) = path.split_first() else {
            return true;
        };
        // An optional struct or enum-variant name, or `Some`, before the brackets.
        if self.peek().is_some_and(|c| c.is_alphabetic() || c == '_') {
            self.identifier();
            self.skip_trivia();
        }
        let Some(open) = self.peek().filter(|c| matches!(c, '(' | '[')) else {
            return false;
        };
        self.bump();
        let mut element = 0usize;
        loop {
            self.skip_trivia();
            match self.peek() {
                None | Some(')' | ']' | '}') => return false,
                _ => {}
            }
            // `name: value` inside parentheses is a struct field; anything else is an element.
            let mut field_name = None;
            if open == '(' {
                let mut ahead = Scanner {
                    chars: self.chars.clone(),
                    line: self.line,
                    column: self.column,
                };
                let name = ahead.identifier();
                ahead.skip_trivia();
                if !name.is_empty() && ahead.peek() == Some(':') {
                    ahead.bump();
                    ahead.skip_trivia();
                    *self = ahead;
                    field_name = Some(name);
                }
            }
            let wanted = match (first, &field_name) {
                (Segment::Field(name), Some(found)) => found == name,
                (Segment::Index(index), None) => *index == element,
                // `Some(...)` around a struct: look inside for the field.
                (Segment::Field(_), None) if element == 0 && self.peek() == Some('(') => {
                    return self.find(path, best);
                }
                _ => false,
            };
            if wanted {
                return self.find(rest, best);
            }
            self.skip_value();
            element += 1;
            self.skip_trivia();
            if self.peek() == Some(',') {
                self.bump();
            }
        }
    }
}

/// A scene file's `(x, y, z)`, as written.
pub(super) type Vector = (f64, f64, f64);

/// One thing wrong in a scene, where it is and what it is.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneProblem {
    pub line: usize,
    pub column: usize,
    /// The field, as a path such as `springs[2].b` (empty for the file as a whole).
    pub field: String,
    pub message: String,
}

/// Runs every check on the parsed file, noting each problem at its place in the source.
pub(super) struct Checker<'a> {
    source: &'a str,
    pub(super) problems: Vec<SceneProblem>,
}

impl<'a> Checker<'a> {
    pub(super) fn new(source: &'a str) -> Self {
        Self {
            source,
            problems: Vec::new(),
        }
    }

    pub(super) fn problem(&mut self, path: &FieldPath, message: impl Into<String>) {
        let (line, column) = locate(self.source, path);
        self.problems.push(SceneProblem {
            line,
            column,
            field: path.to_string(),
            message: message.into(),
        });
    }

    pub(super) fn finite(&mut self, path: &FieldPath, value: f64) -> bool {
        if value.is_finite() {
            true
        } else {
            self.problem(path, format!("must be a finite number, got {value}"));
            false
        }
    }

    pub(super) fn vector(&mut self, path: &FieldPath, (x, y, z): Vector) -> DVec3 {
        if ![x, y, z].iter().all(|v| v.is_finite()) {
            self.problem(path, format!("must be three finite numbers, got ({x}, {y}, {z})"));
        }
        DVec3::new(x, y, z)
    }

    pub(super) fn positive(&mut self, path: &FieldPath, value: f64) {
        if self.finite(path, value) && value <= 0.0 {
            self.problem(path, format!("must be greater than zero, got {value}"));
        }
    }

    pub(super) fn non_negative(&mut self, path: &FieldPath, value: f64) {
        if self.finite(path, value) && value < 0.0 {
            self.problem(path, format!("must not be negative, got {value}"));
        }
    }

    /// `value` within `range`, both ends included.
    pub(super) fn within(&mut self, path: &FieldPath, value: u32, range: std::ops::RangeInclusive<u32>) {
        if !range.contains(&value) {
            self.problem(
                path,
                format!("must be between {} and {}, got {value}", range.start(), range.end()),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SOURCE: &str = "// a comment\nScene(\n    dt: 0.001,\n    particles: [\n        (position: (0, 0, 0), mass: 1),\n        /* two */ (position: (1, 0, 0), mass: -2),\n    ],\n    springs: [(a: 0, b: \"x,)\", c: 'y')],\n)\n";

    fn path(segments: Vec<Segment>) -> FieldPath {
        FieldPath(segments)
    }

    #[test]
    fn finds_fields_and_elements() {
        use Segment::*;
        assert_eq!(locate(SOURCE, &path(vec![Field("dt")])), (3, 9));
        assert_eq!(
            locate(SOURCE, &path(vec![Field("particles"), Index(1), Field("mass")])),
            (6, 47)
        );
        assert_eq!(locate(SOURCE, &path(vec![Field("particles"), Index(1)])), (6, 19));
        assert_eq!(
            locate(SOURCE, &path(vec![Field("springs"), Index(0), Field("c")])),
            (8, 35)
        );
    }

    #[test]
    fn a_missing_field_points_at_its_parent() {
        use Segment::*;
        assert_eq!(
            locate(SOURCE, &path(vec![Field("particles"), Index(0), Field("velocity")])),
            (5, 9)
        );
    }

    #[test]
    fn displays_like_a_rust_path() {
        use Segment::*;
        assert_eq!(
            path(vec![Field("springs"), Index(2), Field("b")]).to_string(),
            "springs[2].b"
        );
    }
}
