//! VMD's grammar, by recursive descent over the tokens, into an [`Expr`]:
//!
//! ```text
//! or      := and ("or" and)*
//! and     := not ("and" not)*
//! not     := "not" not | primary
//! primary := "(" or ")" | WORD | TEXTFIELD value+ | NUMBERFIELD (value+ | OP number)
//!          | ("within" | "exwithin") number "of" or | "same" KEY "as" or | SHORTHAND
//! ```
//!
//! `not` binds tighter than `and`, `and` than `or` (VMD's precedence); `within ... of` and
//! `same ... as` take everything to their right as their argument, as in VMD and MDAnalysis
//! (`within 5 of resname HEM and name FE` is within 5 of the haem's iron). Nesting is bounded,
//! so that no text, however deep, can exhaust the stack.

use super::SelectionError;
use super::lexer::{Comparison, Token, TokenKind, tokenize};
use super::pattern::Pattern;
use super::shorthand::{Shorthand, number_and_code, split_range};
use super::words::{Keyword, NumberField, SameKey, TextField, Word, keyword, spelling, suggestion};

/// Parentheses, `not`, `within` and `same` nested deeper than this are refused.
pub const MAX_DEPTH: usize = 200;

/// Texts longer than this (in bytes) are refused before they are read.
pub const MAX_TEXT: usize = 65_536;

/// The largest distance `within` takes, Å.
pub const MAX_WITHIN: f64 = 10_000.0;

/// A value or range of a numeric field: `lo..=hi`, and for `resid 60B` an insertion code.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NumberValue {
    /// The first value.
    pub lo: f64,
    /// The last value (equal to `lo` for a single one).
    pub hi: f64,
    /// The insertion code (`resid 60B`).
    pub insertion_code: Option<char>,
}

/// A parsed selection.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A single word.
    Word(Word),
    /// A text field and its values (any may match).
    Text(TextField, Vec<Pattern>),
    /// A numeric field and its values and ranges (any may match).
    Number(NumberField, Vec<NumberValue>),
    /// A numeric comparison (`z > 10`).
    Compare(NumberField, Comparison, f64),
    /// Residues by the shorthand.
    Residues(Shorthand),
    /// Everything the operand does not select.
    Not(Box<Expr>),
    /// What all operands select.
    And(Vec<Expr>),
    /// What any operand selects.
    Or(Vec<Expr>),
    /// Atoms within `distance` Å of the operand's (`exclusive`: leaving out the operand's own).
    Within {
        /// Å.
        distance: f64,
        /// `exwithin`.
        exclusive: bool,
        /// The atoms distances are measured to.
        of: Box<Expr>,
    },
    /// Atoms that share the key with an atom of the operand.
    Same(SameKey, Box<Expr>),
}

fn number(text: &str) -> Option<f64> {
    text.parse::<f64>().ok().filter(|v| v.is_finite())
}

struct Parser<'a> {
    text: &'a str,
    tokens: Vec<Token>,
    next: usize,
    depth: usize,
}

/// Parses a selection text.
pub fn parse(text: &str) -> Result<Expr, SelectionError> {
    if text.len() > MAX_TEXT {
        let shown: String = text.chars().take(40).collect();
        return Err(SelectionError::syntax(
            &format!("{shown}..."),
            1,
            format!("the selection is {} bytes long; at most {MAX_TEXT} are read", text.len()),
        ));
    }
    let mut parser = Parser { text, tokens: tokenize(text)?, next: 0, depth: 0 };
    if parser.tokens.is_empty() {
        return Err(SelectionError::syntax(text, 1, "the selection is empty (\"all\" selects everything)".into()));
    }
    let expr = parser.or()?;
    match parser.peek() {
        None => Ok(expr),
        Some(t) if t.kind == TokenKind::Close => Err(parser.error_at(t.column, "this \")\" closes nothing".into())),
        Some(t) => {
            let message = format!("expected \"and\" or \"or\" before \"{}\"", t.text);
            Err(parser.error_at(t.column, message))
        }
    }
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.next)
    }

    fn peek_keyword(&self) -> Option<Keyword> {
        self.peek().filter(|t| t.kind == TokenKind::Word).and_then(|t| keyword(&t.text))
    }

    fn take(&mut self) -> Option<Token> {
        let token = self.tokens.get(self.next).cloned();
        self.next += token.is_some() as usize;
        token
    }

    fn eat(&mut self, wanted: Keyword) -> bool {
        let found = self.peek_keyword() == Some(wanted);
        self.next += found as usize;
        found
    }

    fn error_at(&self, column: usize, message: String) -> SelectionError {
        SelectionError::syntax(self.text, column, format!("{message} at column {column}"))
    }

    /// The column just past the last token (where a missing word would go).
    fn end_column(&self) -> usize {
        self.text.chars().count() + 1
    }

    /// Runs `inner` one level deeper, refusing to go past [`MAX_DEPTH`].
    fn nested(
        &mut self,
        column: usize,
        inner: impl FnOnce(&mut Self) -> Result<Expr, SelectionError>,
    ) -> Result<Expr, SelectionError> {
        if self.depth >= MAX_DEPTH {
            return Err(self.error_at(column, format!("the selection nests more than {MAX_DEPTH} levels deep")));
        }
        self.depth += 1;
        let expr = inner(self);
        self.depth -= 1;
        expr
    }

    fn or(&mut self) -> Result<Expr, SelectionError> {
        let mut terms = vec![self.and()?];
        while self.eat(Keyword::Or) {
            terms.push(self.operand("or")?);
        }
        Ok(if terms.len() == 1 { terms.pop().expect("one term") } else { Expr::Or(terms) })
    }

    fn and(&mut self) -> Result<Expr, SelectionError> {
        let mut terms = vec![self.not()?];
        while self.eat(Keyword::And) {
            terms.push(self.operand_not("and")?);
        }
        Ok(if terms.len() == 1 { terms.pop().expect("one term") } else { Expr::And(terms) })
    }

    /// The `and` operand after `or`, with a message naming what it follows if none is there.
    fn operand(&mut self, after: &str) -> Result<Expr, SelectionError> {
        self.require(after)?;
        self.and()
    }

    fn operand_not(&mut self, after: &str) -> Result<Expr, SelectionError> {
        self.require(after)?;
        self.not()
    }

    fn require(&self, after: &str) -> Result<(), SelectionError> {
        match self.peek() {
            None => Err(SelectionError::syntax(
                self.text,
                self.end_column(),
                format!("a selection must follow \"{after}\""),
            )),
            Some(_) => Ok(()),
        }
    }

    fn not(&mut self) -> Result<Expr, SelectionError> {
        let Some(token) = self.peek().cloned() else {
            return Err(SelectionError::syntax(self.text, self.end_column(), "a selection is missing".into()));
        };
        if self.eat(Keyword::Not) {
            self.require("not")?;
            return self.nested(token.column, |p| Ok(Expr::Not(Box::new(p.not()?))));
        }
        self.primary()
    }

    fn primary(&mut self) -> Result<Expr, SelectionError> {
        let token = self.take().expect("callers check a token is there");
        match token.kind {
            TokenKind::Open => self.nested(token.column, |p| {
                p.require("(")?;
                let inner = p.or()?;
                match p.take() {
                    Some(t) if t.kind == TokenKind::Close => Ok(inner),
                    Some(t) => Err(p.error_at(t.column, format!("expected \")\" before \"{}\"", t.text))),
                    None => Err(p.error_at(token.column, "this \"(\" is not closed".into())),
                }
            }),
            TokenKind::Close => Err(self.error_at(token.column, "expected a selection before \")\"".into())),
            TokenKind::Quoted => Err(self.error_at(
                token.column,
                format!("the string \"{}\" must follow a field, as in name \"{}\"", token.text, token.text),
            )),
            TokenKind::Compare(c) => Err(self.error_at(
                token.column,
                format!("\"{}\" must follow a numeric field, as in z {} 10", c.symbol(), c.symbol()),
            )),
            TokenKind::Word => match keyword(&token.text) {
                Some(Keyword::Word(word)) => Ok(Expr::Word(word)),
                Some(Keyword::Text(field)) => self.text_values(field, &token),
                Some(Keyword::Number(field)) => self.number_values(field, &token),
                Some(k @ (Keyword::Within | Keyword::ExWithin)) => self.within(k == Keyword::ExWithin, &token),
                Some(Keyword::Same) => self.same(&token),
                Some(other) => {
                    Err(self.error_at(token.column, format!("expected a selection, found \"{}\"", spelling(other))))
                }
                None => Shorthand::parse(&token.text).map(Expr::Residues).ok_or_else(|| {
                    let hint = match suggestion(&token.text) {
                        Some(word) => format!(" (did you mean \"{word}\"?)"),
                        None => " (a field such as name or resname, a word such as protein, or residues such as A:42)"
                            .into(),
                    };
                    self.error_at(token.column, format!("unknown word \"{}\"", token.text)).with_suffix(&hint)
                }),
            },
        }
    }

    /// Whether the next token can be a field's value: a word that is not reserved, or a string.
    fn value_follows(&self) -> bool {
        self.peek().is_some_and(|t| match t.kind {
            TokenKind::Quoted => true,
            TokenKind::Word => keyword(&t.text).is_none(),
            _ => false,
        })
    }

    fn no_value(&self, field: &Token) -> SelectionError {
        let found = match self.peek() {
            Some(t) => format!(", found \"{}\"", t.text),
            None => String::new(),
        };
        self.error_at(field.column, format!("\"{}\" needs at least one value{found}", field.text))
    }

    fn text_values(&mut self, field: TextField, token: &Token) -> Result<Expr, SelectionError> {
        let ignore_case = field == TextField::Element;
        let mut patterns = Vec::new();
        while self.value_follows() {
            let value = self.take().expect("value_follows saw one");
            let pattern = match value.kind {
                TokenKind::Quoted => Pattern::regex(&value.text, ignore_case),
                _ => Pattern::word(&value.text, ignore_case),
            };
            patterns.push(pattern.map_err(|m| self.error_at(value.column, format!("{m}: \"{}\"", value.text)))?);
            if self.peek_keyword() == Some(Keyword::To) {
                let column = self.peek().map_or(0, |t| t.column);
                return Err(
                    self.error_at(column, format!("ranges (\"to\") take numbers; \"{}\" holds text", token.text))
                );
            }
        }
        if patterns.is_empty() {
            return Err(self.no_value(token));
        }
        Ok(Expr::Text(field, patterns))
    }

    fn read_number(&self, field: NumberField, value: &Token, with_code: bool) -> Result<NumberValue, SelectionError> {
        let bad = || {
            let kind = if field.is_integer() { "whole numbers" } else { "numbers" };
            self.error_at(value.column, format!("\"{}\" is not a number (this field takes {kind})", value.text))
        };
        if value.kind != TokenKind::Word {
            return Err(bad());
        }
        if with_code && let Some((n, code)) = number_and_code(&value.text) {
            return Ok(NumberValue { lo: n as f64, hi: n as f64, insertion_code: code });
        }
        let v = number(&value.text).filter(|v| !field.is_integer() || v.fract() == 0.0).ok_or_else(bad)?;
        Ok(NumberValue { lo: v, hi: v, insertion_code: None })
    }

    fn number_values(&mut self, field: NumberField, token: &Token) -> Result<Expr, SelectionError> {
        if let Some(TokenKind::Compare(op)) = self.peek().map(|t| t.kind.clone()) {
            self.take();
            let value = self.take().ok_or_else(|| {
                SelectionError::syntax(
                    self.text,
                    self.end_column(),
                    format!("a number must follow \"{}\"", op.symbol()),
                )
            })?;
            let v = self.read_number(field, &value, false)?;
            return Ok(Expr::Compare(field, op, v.lo));
        }
        let with_code = field == NumberField::ResidueNumber;
        let mut values = Vec::new();
        while self.value_follows() {
            let value = self.take().expect("value_follows saw one");
            let one = match split_range(&value.text).filter(|_| field.is_integer() && value.kind == TokenKind::Word) {
                Some((a, b)) => {
                    let part = |text: &str| Token { text: text.to_string(), ..value.clone() };
                    let (lo, hi) =
                        (self.read_number(field, &part(a), false)?, self.read_number(field, &part(b), false)?);
                    NumberValue { lo: lo.lo, hi: hi.lo, insertion_code: None }
                }
                None => self.read_number(field, &value, with_code)?,
            };
            let one = if self.eat(Keyword::To) {
                let end = self.take().filter(|t| t.kind == TokenKind::Word).ok_or_else(|| {
                    SelectionError::syntax(self.text, self.end_column(), "a number must follow \"to\"".into())
                })?;
                let hi = self.read_number(field, &end, false)?;
                NumberValue { lo: one.lo, hi: hi.lo, insertion_code: None }
            } else {
                one
            };
            if one.hi < one.lo {
                return Err(self.error_at(value.column, format!("the range {} to {} is empty", one.lo, one.hi)));
            }
            values.push(one);
        }
        if values.is_empty() {
            return Err(self.no_value(token));
        }
        Ok(Expr::Number(field, values))
    }

    fn within(&mut self, exclusive: bool, token: &Token) -> Result<Expr, SelectionError> {
        let missing = |p: &Self, what: &str| {
            SelectionError::syntax(p.text, p.end_column(), format!("{what} must follow \"{}\"", token.text))
        };
        let distance = self.take().ok_or_else(|| missing(self, "a distance in Å"))?;
        let d = number(&distance.text)
            .filter(|_| distance.kind == TokenKind::Word)
            .ok_or_else(|| self.error_at(distance.column, format!("\"{}\" is not a distance in Å", distance.text)))?;
        if !(0.0..=MAX_WITHIN).contains(&d) {
            return Err(self.error_at(distance.column, format!("the distance {d} Å must be in [0, {MAX_WITHIN}]")));
        }
        if !self.eat(Keyword::Of) {
            return Err(match self.peek() {
                Some(t) => {
                    self.error_at(t.column, format!("expected \"of\" after \"{} {}\"", token.text, distance.text))
                }
                None => missing(self, "\"of\""),
            });
        }
        self.require("of")?;
        self.nested(token.column, |p| Ok(Expr::Within { distance: d, exclusive, of: Box::new(p.or()?) }))
    }

    fn same(&mut self, token: &Token) -> Result<Expr, SelectionError> {
        let key_token = self.take().ok_or_else(|| {
            SelectionError::syntax(
                self.text,
                self.end_column(),
                "a field must follow \"same\", as in same residue as".into(),
            )
        })?;
        let key = match keyword(&key_token.text) {
            Some(Keyword::Number(NumberField::ResidueIndex)) => SameKey::Residue,
            Some(Keyword::Number(NumberField::ResidueNumber)) => SameKey::ResidueNumber,
            Some(Keyword::Text(field)) => SameKey::Text(field),
            _ => {
                return Err(self.error_at(
                    key_token.column,
                    format!(
                        "\"same {}\" is not one of same residue, resid, resname, chain, segid, name, element or altloc",
                        key_token.text
                    ),
                ));
            }
        };
        if !self.eat(Keyword::As) {
            return Err(match self.peek() {
                Some(t) => self.error_at(t.column, format!("expected \"as\" after \"same {}\"", key_token.text)),
                None => SelectionError::syntax(self.text, self.end_column(), "\"as\" must follow \"same ...\"".into()),
            });
        }
        self.require("as")?;
        self.nested(token.column, |p| Ok(Expr::Same(key, Box::new(p.or()?))))
    }
}
