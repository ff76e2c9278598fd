//! Fixed-capacity ASCII names (atom and residue names): no heap allocation per atom.

/// An ASCII name of at most `N` bytes, stored inline. Longer names are cut to `N` bytes.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct ShortName<const N: usize>([u8; N]);

impl<const N: usize> Default for ShortName<N> {
    fn default() -> Self {
        Self([0; N])
    }
}

impl<const N: usize> ShortName<N> {
    /// The name trimmed, its first N ASCII characters kept.
    pub fn new(name: &str) -> Self {
        let mut bytes = [0u8; N];
        let name = name.trim();
        for (len, c) in name.chars().filter(char::is_ascii).take(N).enumerate() {
            bytes[len] = c as u8;
        }
        Self(bytes)
    }

    /// The name's bytes, zero-padded.
    pub fn bytes(&self) -> [u8; N] {
        self.0
    }

    /// The name as text.
    pub fn as_str(&self) -> &str {
        let len = self.0.iter().position(|&b| b == 0).unwrap_or(N);
        // Only ASCII bytes are ever stored.
        std::str::from_utf8(&self.0[..len]).unwrap_or_default()
    }
}

impl<const N: usize> std::fmt::Display for ShortName<N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl<const N: usize> std::fmt::Debug for ShortName<N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}", self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::ShortName;

    #[test]
    fn trims_and_truncates() {
        assert_eq!(ShortName::<4>::new(" CA ").as_str(), "CA");
        assert_eq!(ShortName::<4>::new("HD11X").as_str(), "HD11");
        assert_eq!(ShortName::<5>::new("").as_str(), "");
        assert_eq!(ShortName::<4>::new("TIP3").as_str(), "TIP3");
    }
}
