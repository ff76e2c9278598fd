//! VMD-style residue shorthands, words of the selection language: `A:42`, `A:40-50`, `A:60B`,
//! `PROA:42` (a segment where the file has no chain identifiers), `42`, `40-50`; and the
//! residue-number words the parser shares with them (`60B`, `10:20`, `10-20`).

/// Residues as the shorthand names them (`A:42`, `A:40-50`, `A:60B`, `42`, `40-50`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Shorthand {
    /// The chain identifier, or the segment where the file has no chain identifiers.
    pub chain: Option<String>,
    /// The first residue number.
    pub first: i32,
    /// The last residue number.
    pub last: i32,
    /// The insertion code, for a single residue.
    pub insertion_code: Option<char>,
}

/// A residue number with an optional one-letter insertion code (`60`, `60B`, `-3`).
pub(super) fn number_and_code(s: &str) -> Option<(i32, Option<char>)> {
    let split = s.find(|c: char| c.is_ascii_alphabetic()).filter(|&i| i > 0).unwrap_or(s.len());
    let number = s[..split].parse().ok()?;
    let code = s[split..].chars().next();
    (s[split..].chars().count() <= 1).then_some((number, code))
}

/// A range written in one word, `10:20` or `10-20`; a minus after the first character
/// separates (the first number may be negative).
pub(super) fn split_range(s: &str) -> Option<(&str, &str)> {
    if let Some(pair) = s.split_once(':') {
        return Some(pair);
    }
    let i = s.get(1..)?.find('-')? + 1;
    Some((&s[..i], &s[i + 1..]))
}

impl Shorthand {
    /// Reads `A:42`, `A:40-50`, `A:60B`, `PROA:42`, `42`, `40-50`; None if the word is none.
    pub fn parse(word: &str) -> Option<Shorthand> {
        let (chain, numbers) = match word.split_once(':') {
            Some((chain, rest)) if !chain.is_empty() => (Some(chain.to_string()), rest),
            Some(_) => return None,
            None => (None, word),
        };
        let ((first, insertion_code), last) = match split_range(numbers) {
            Some((a, b)) => {
                let (a, _) = number_and_code(a).filter(|(_, c)| c.is_none())?;
                let (b, _) = number_and_code(b).filter(|(_, c)| c.is_none())?;
                ((a, None), b)
            }
            None => {
                let (n, code) = number_and_code(numbers)?;
                ((n, code), n)
            }
        };
        (first <= last).then_some(Shorthand { chain, first, last, insertion_code })
    }
}

impl std::fmt::Display for Shorthand {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some(chain) = &self.chain {
            write!(f, "{chain}:")?;
        }
        write!(f, "{}", self.first)?;
        if let Some(code) = self.insertion_code {
            write!(f, "{code}")?;
        }
        if self.last != self.first {
            write!(f, "-{}", self.last)?;
        }
        Ok(())
    }
}
