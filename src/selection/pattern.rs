//! Values of text fields: a word matched exactly, a shell glob (`C*`, `H?1`, `[NO]*`, as
//! MDAnalysis reads them) or, in quotes, a regular expression matched against the whole value
//! (VMD's `name "C.*"`).

use regex::{Regex, RegexBuilder};

/// How a text value matches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PatternKind {
    /// The value itself.
    Exact,
    /// A shell glob: `*` any run, `?` one character, `[...]` one of a set.
    Glob,
    /// A regular expression (in quotes), anchored at both ends as VMD anchors it.
    Regex,
}

/// One value of a text field.
#[derive(Clone, Debug)]
pub struct Pattern {
    /// How it matches.
    pub kind: PatternKind,
    /// As written (without quotes).
    pub text: String,
    regex: Option<Regex>,
}

impl PartialEq for Pattern {
    fn eq(&self, other: &Self) -> bool {
        self.kind == other.kind && self.text == other.text
    }
}

/// Compiled regular expressions are capped, so that no pattern can take unbounded memory.
const REGEX_SIZE_LIMIT: usize = 1 << 20;

fn glob_to_regex(glob: &str) -> String {
    let mut out = String::with_capacity(glob.len() * 2);
    let mut in_set = false;
    for c in glob.chars() {
        match c {
            '*' if !in_set => out.push_str(".*"),
            '?' if !in_set => out.push('.'),
            '[' if !in_set => {
                in_set = true;
                out.push('[');
            }
            ']' if in_set => {
                in_set = false;
                out.push(']');
            }
            '!' if in_set && out.ends_with('[') => out.push('^'),
            c if in_set && c != '\\' && c != '[' => out.push(c),
            c => out.push_str(&regex::escape(&c.to_string())),
        }
    }
    if in_set {
        out.push(']');
    }
    out
}

impl Pattern {
    /// A bare word: a glob if it holds `*`, `?` or `[`, the value itself otherwise. With
    /// `ignore_case`, matching ignores case (element symbols).
    pub fn word(text: &str, ignore_case: bool) -> Result<Pattern, String> {
        if text.contains(['*', '?', '[']) {
            Self::compiled(PatternKind::Glob, text, &glob_to_regex(text), ignore_case)
        } else {
            let text = if ignore_case { text.to_ascii_uppercase() } else { text.to_string() };
            Ok(Pattern { kind: PatternKind::Exact, text, regex: None })
        }
    }

    /// A quoted string: a regular expression over the whole value.
    pub fn regex(text: &str, ignore_case: bool) -> Result<Pattern, String> {
        Self::compiled(PatternKind::Regex, text, text, ignore_case)
    }

    fn compiled(kind: PatternKind, text: &str, source: &str, ignore_case: bool) -> Result<Pattern, String> {
        let regex = RegexBuilder::new(&format!("^(?:{source})$"))
            .case_insensitive(ignore_case)
            .size_limit(REGEX_SIZE_LIMIT)
            .build()
            .map_err(|e| match e {
                regex::Error::CompiledTooBig(_) => "the pattern is too large".to_string(),
                e => format!("the pattern does not read: {}", e.to_string().lines().last().unwrap_or("")),
            })?;
        Ok(Pattern { kind, text: text.to_string(), regex: Some(regex) })
    }

    /// Whether `value` matches. An exact pattern made with `ignore_case` expects `value` in
    /// upper case.
    pub fn matches(&self, value: &str) -> bool {
        match &self.regex {
            Some(regex) => regex.is_match(value),
            None => self.text == value,
        }
    }
}

impl std::fmt::Display for Pattern {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.kind {
            PatternKind::Regex => write!(f, "\"{}\"", self.text),
            _ => f.write_str(&self.text),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn globs_and_regexes_match_whole_values() {
        let glob = Pattern::word("C*", false).unwrap();
        assert!(glob.matches("CA") && glob.matches("C") && !glob.matches("OC1"));
        let set = Pattern::word("[NO]?", false).unwrap();
        assert!(set.matches("OG") && set.matches("NZ") && !set.matches("CA") && !set.matches("N"));
        let not_set = Pattern::word("[!C]*", false).unwrap();
        assert!(not_set.matches("N") && !not_set.matches("CB"));
        let dot = Pattern::word("C.", false).unwrap();
        assert!(dot.kind == PatternKind::Exact && !dot.matches("CA"));
        let regex = Pattern::regex("C.*", false).unwrap();
        assert!(regex.matches("CA") && !regex.matches("OCA"), "anchored at both ends");
        let prime = Pattern::word("C?'", false).unwrap();
        assert!(prime.matches("C3'") && !prime.matches("C3*"));
        let element = Pattern::word("cl", true).unwrap();
        assert!(element.matches("CL"));
        assert!(Pattern::regex("(", false).unwrap_err().contains("does not read"));
        assert!(Pattern::regex("a{1000}{1000}", false).unwrap_err().contains("too large"));
    }
}
