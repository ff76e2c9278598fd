//! Splits a selection text into tokens, each with the column it starts at (1-based, in
//! characters), so that errors can point at the word.
//!
//! As in VMD: parentheses and comparison operators stand alone, a quote opens a string only at
//! the start of a token (so nucleic names like `O5'` read as words), and everything else up to
//! white space is one word.

use super::SelectionError;

/// What a token is.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum TokenKind {
    /// A bare word: a keyword, a value, a number or a shorthand (`A:42`).
    Word,
    /// A quoted string (VMD: a regular expression).
    Quoted,
    /// `(`.
    Open,
    /// `)`.
    Close,
    /// `<`, `<=`, `>`, `>=`, `==` (or `=`), `!=`.
    Compare(Comparison),
}

/// A numeric comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Comparison {
    /// `<`
    Less,
    /// `<=`
    LessOrEqual,
    /// `>`
    Greater,
    /// `>=`
    GreaterOrEqual,
    /// `==` or `=`
    Equal,
    /// `!=`
    NotEqual,
}

impl Comparison {
    /// Whether `a OP b` holds.
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Comparison::Less => a < b,
            Comparison::LessOrEqual => a <= b,
            Comparison::Greater => a > b,
            Comparison::GreaterOrEqual => a >= b,
            Comparison::Equal => a == b,
            Comparison::NotEqual => a != b,
        }
    }

    /// The operator as written.
    pub fn symbol(self) -> &'static str {
        match self {
            Comparison::Less => "<",
            Comparison::LessOrEqual => "<=",
            Comparison::Greater => ">",
            Comparison::GreaterOrEqual => ">=",
            Comparison::Equal => "==",
            Comparison::NotEqual => "!=",
        }
    }
}

/// One token of a selection text.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Token {
    pub kind: TokenKind,
    /// The word or the string's contents (without its quotes).
    pub text: String,
    /// Where it starts, 1-based, in characters.
    pub column: usize,
}

fn is_operator_char(c: char) -> bool {
    matches!(c, '<' | '>' | '=' | '!')
}

/// The tokens of `text`; an unterminated string or a stray `!` is an error at its column.
pub(super) fn tokenize(text: &str) -> Result<Vec<Token>, SelectionError> {
    let chars: Vec<char> = text.chars().collect();
    let mut tokens = Vec::new();
    let mut i = 0;
    let error =
        |column: usize, message: String| SelectionError::syntax(text, column, format!("{message} at column {column}"));
    while i < chars.len() {
        let c = chars[i];
        let column = i + 1;
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        let (kind, token_text, next) = match c {
            '(' => (TokenKind::Open, "(".to_string(), i + 1),
            ')' => (TokenKind::Close, ")".to_string(), i + 1),
            '"' | '\'' => {
                let end = chars[i + 1..]
                    .iter()
                    .position(|&d| d == c)
                    .ok_or_else(|| error(column, format!("the string opened by {c} is not closed")))?;
                (TokenKind::Quoted, chars[i + 1..i + 1 + end].iter().collect(), i + end + 2)
            }
            c if is_operator_char(c) => {
                let two: String = chars[i..(i + 2).min(chars.len())].iter().collect();
                let (comparison, len) = match two.as_str() {
                    "<=" => (Comparison::LessOrEqual, 2),
                    ">=" => (Comparison::GreaterOrEqual, 2),
                    "==" => (Comparison::Equal, 2),
                    "!=" => (Comparison::NotEqual, 2),
                    _ => match c {
                        '<' => (Comparison::Less, 1),
                        '>' => (Comparison::Greater, 1),
                        '=' => (Comparison::Equal, 1),
                        _ => return Err(error(column, "\"!\" must be followed by \"=\" (use \"not\")".into())),
                    },
                };
                (TokenKind::Compare(comparison), two[..len].to_string(), i + len)
            }
            _ => {
                let end = chars[i..]
                    .iter()
                    .position(|&d| d.is_whitespace() || d == '(' || d == ')' || is_operator_char(d))
                    .map_or(chars.len(), |n| i + n);
                (TokenKind::Word, chars[i..end].iter().collect(), end)
            }
        };
        tokens.push(Token { kind, text: token_text, column });
        i = next;
    }
    Ok(tokens)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<(TokenKind, String, usize)> {
        tokenize(text).unwrap().into_iter().map(|t| (t.kind, t.text, t.column)).collect()
    }

    #[test]
    fn words_strings_and_operators_with_their_columns() {
        use TokenKind::*;
        assert_eq!(
            kinds("name \"C.*\" and(z>=10)"),
            [
                (Word, "name".into(), 1),
                (Quoted, "C.*".into(), 6),
                (Word, "and".into(), 12),
                (Open, "(".into(), 15),
                (Word, "z".into(), 16),
                (Compare(Comparison::GreaterOrEqual), ">=".into(), 17),
                (Word, "10".into(), 19),
                (Close, ")".into(), 21),
            ]
        );
        assert_eq!(
            kinds("name O5' C3'"),
            [(Word, "name".into(), 1), (Word, "O5'".into(), 6), (Word, "C3'".into(), 10)]
        );
        assert_eq!(kinds("A:40-50 'x y'"), [(Word, "A:40-50".into(), 1), (Quoted, "x y".into(), 9)]);
        let unclosed = tokenize("name \"CA").unwrap_err().to_string();
        assert!(unclosed.contains("column 6") && unclosed.contains("not closed"), "{unclosed}");
        assert!(tokenize("z ! 3").unwrap_err().to_string().contains("column 3"));
    }
}
