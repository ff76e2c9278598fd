//! Hybrid-36 numbers (Grosse-Kunstleve et al., the PDB's own extension for more than 99,999
//! atoms and 9,999 residues), as gemmi, OpenMM and CHARMM-GUI write them.
//!
//! A field of width `w` holds a plain decimal number up to `10^w - 1`; past that it counts on
//! in base 36 with upper-case letters first (`A0000` = 100,000 for `w = 5`) and then lower-case
//! ones (`a0000` = 100,000 + 26 * 36^4). The first letter is what tells the two apart from
//! decimal: a field whose first character is a letter is base 36.

/// Decodes a hybrid-36 field of `width` characters (already cut from the record; leading and
/// trailing blanks are allowed). `None` for a blank field or one that is no number at all,
/// such as VMD's `*****`.
pub fn decode(field: &[u8], width: u32) -> Option<i64> {
    let field = field.trim_ascii();
    let first = *field.first()?;
    if first.is_ascii_digit() || first == b'-' || first == b'+' {
        return std::str::from_utf8(field).ok()?.parse().ok();
    }
    if field.len() != width as usize {
        return None;
    }
    // n = base36(field) - 10 * 36^(w-1) + 10^w, plus 26 * 36^(w-1) for the lower-case block.
    let (digit, block): (fn(u8) -> Option<i64>, i64) = if first.is_ascii_uppercase() {
        (upper_digit, 0)
    } else if first.is_ascii_lowercase() {
        (lower_digit, 26 * 36i64.pow(width - 1))
    } else {
        return None;
    };
    let value = field.iter().try_fold(0i64, |value, &c| Some(value * 36 + digit(c)?))?;
    Some(value - 10 * 36i64.pow(width - 1) + 10i64.pow(width) + block)
}

fn upper_digit(c: u8) -> Option<i64> {
    match c {
        b'0'..=b'9' => Some((c - b'0') as i64),
        b'A'..=b'Z' => Some((c - b'A') as i64 + 10),
        _ => None,
    }
}

fn lower_digit(c: u8) -> Option<i64> {
    match c {
        b'0'..=b'9' => Some((c - b'0') as i64),
        b'a'..=b'z' => Some((c - b'a') as i64 + 10),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::decode;

    #[test]
    fn decimal_then_upper_then_lower_case() {
        assert_eq!(decode(b"    1", 5), Some(1));
        assert_eq!(decode(b"99999", 5), Some(99_999));
        assert_eq!(decode(b"A0000", 5), Some(100_000));
        assert_eq!(decode(b"A0001", 5), Some(100_001));
        assert_eq!(decode(b"ZZZZZ", 5), Some(100_000 + 26 * 36i64.pow(4) - 1));
        assert_eq!(decode(b"a0000", 5), Some(100_000 + 26 * 36i64.pow(4)));
        assert_eq!(decode(b"9999", 4), Some(9999));
        assert_eq!(decode(b"A000", 4), Some(10_000));
        assert_eq!(decode(b"A00A", 4), Some(10_010));
        assert_eq!(decode(b"  -3", 4), Some(-3));
        for bad in [&b"*****"[..], b"     ", b"A00", b"A0-00", b"Aa000", b""] {
            assert_eq!(decode(bad, 5), None, "{:?}", std::str::from_utf8(bad));
        }
    }

    /// gemmi's encoder (`encode_serial_in_hybrid36`) for the same numbers, worked by hand.
    #[test]
    fn values_gemmi_writes() {
        assert_eq!(decode(b"A0OXB", 5), Some(132_303));
        assert_eq!(decode(b"A1T5", 4), Some(12_345));
    }
}
