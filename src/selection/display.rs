//! A parsed selection written back as text: the canonical form, which parses back to the same
//! expression (so that a selection can be shown, stored in a path file and read again).

use super::parser::{Expr, NumberValue};
use super::words::{Keyword, SameKey, TextField, spelling};

fn write_list<T: std::fmt::Display>(f: &mut std::fmt::Formatter<'_>, items: &[T], separator: &str) -> std::fmt::Result {
    for (i, item) in items.iter().enumerate() {
        if i > 0 {
            f.write_str(separator)?;
        }
        write!(f, "{item}")?;
    }
    Ok(())
}

impl std::fmt::Display for NumberValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.lo)?;
        if let Some(code) = self.insertion_code {
            write!(f, "{code}")?;
        }
        if self.hi != self.lo {
            write!(f, " to {}", self.hi)?;
        }
        Ok(())
    }
}

fn text_field_name(field: TextField) -> &'static str {
    spelling(Keyword::Text(field))
}

/// Canonical text: it parses back to the same expression (every operand of `and`, `or`, `not`,
/// `within` and `same` in parentheses where it holds an operator).
impl std::fmt::Display for Expr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let grouped = |f: &mut std::fmt::Formatter<'_>, e: &Expr| match e {
            Expr::And(_) | Expr::Or(_) | Expr::Within { .. } | Expr::Same(..) => write!(f, "({e})"),
            _ => write!(f, "{e}"),
        };
        match self {
            Expr::Word(word) => f.write_str(spelling(Keyword::Word(*word))),
            Expr::Text(field, patterns) => {
                write!(f, "{} ", text_field_name(*field))?;
                write_list(f, patterns, " ")
            }
            Expr::Number(field, values) => {
                write!(f, "{} ", spelling(Keyword::Number(*field)))?;
                write_list(f, values, " ")
            }
            Expr::Compare(field, op, v) => {
                write!(f, "{} {} {}", spelling(Keyword::Number(*field)), op.symbol(), v)
            }
            Expr::Residues(shorthand) => write!(f, "{shorthand}"),
            Expr::Not(e) => {
                f.write_str("not ")?;
                grouped(f, e)
            }
            Expr::And(terms) | Expr::Or(terms) => {
                let separator = if matches!(self, Expr::And(_)) { " and " } else { " or " };
                for (i, term) in terms.iter().enumerate() {
                    if i > 0 {
                        f.write_str(separator)?;
                    }
                    grouped(f, term)?;
                }
                Ok(())
            }
            Expr::Within { distance, exclusive, of } => {
                let word = if *exclusive { "exwithin" } else { "within" };
                write!(f, "{word} {distance} of ")?;
                grouped(f, of)
            }
            Expr::Same(key, of) => {
                let key = match key {
                    SameKey::Residue => "residue",
                    SameKey::ResidueNumber => "resid",
                    SameKey::Text(field) => text_field_name(*field),
                };
                write!(f, "same {key} as ")?;
                grouped(f, of)
            }
        }
    }
}
