//! A growable bit set of symbols, kept per node so that passes can skip
//! subexpressions that do not depend on what they are looking for.

use super::expr::SymId;

/// A set of symbols, one bit per [`SymId`].
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SymSet {
    words: Vec<u64>,
}

impl SymSet {
    /// The set of one symbol.
    pub fn single(s: SymId) -> SymSet {
        let mut set = SymSet::default();
        set.insert(s);
        set
    }

    /// Adds `s`.
    pub fn insert(&mut self, s: SymId) {
        let (w, b) = (s.0 as usize / 64, s.0 % 64);
        if self.words.len() <= w {
            self.words.resize(w + 1, 0);
        }
        self.words[w] |= 1 << b;
    }

    /// Whether `s` is in the set.
    pub fn contains(&self, s: SymId) -> bool {
        let (w, b) = (s.0 as usize / 64, s.0 % 64);
        self.words.get(w).is_some_and(|x| x & (1 << b) != 0)
    }

    /// Whether the set has no symbol.
    pub fn is_empty(&self) -> bool {
        self.words.iter().all(|&w| w == 0)
    }

    /// Whether the two sets share a symbol.
    pub fn intersects(&self, other: &SymSet) -> bool {
        self.words.iter().zip(&other.words).any(|(a, b)| a & b != 0)
    }

    /// Adds every symbol of `other`.
    pub fn union_with(&mut self, other: &SymSet) {
        if self.words.len() < other.words.len() {
            self.words.resize(other.words.len(), 0);
        }
        for (a, b) in self.words.iter_mut().zip(&other.words) {
            *a |= b;
        }
    }

    /// The union of `sets`.
    pub fn union_all<'a>(sets: impl IntoIterator<Item = &'a SymSet>) -> SymSet {
        let mut out = SymSet::default();
        for s in sets {
            out.union_with(s);
        }
        out
    }

    /// The symbols, by increasing id.
    pub fn iter(&self) -> impl Iterator<Item = SymId> + '_ {
        self.words.iter().enumerate().flat_map(|(w, &bits)| {
            (0..64).filter(move |b| bits & (1u64 << b) != 0).map(move |b| SymId((w * 64 + b) as u32))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn insert_contains_union() {
        let mut a = SymSet::single(SymId(3));
        a.insert(SymId(130));
        assert!(a.contains(SymId(3)) && a.contains(SymId(130)) && !a.contains(SymId(4)));
        let b = SymSet::single(SymId(64));
        assert!(!a.intersects(&b));
        let u = SymSet::union_all([&a, &b]);
        assert_eq!(u.iter().collect::<Vec<_>>(), vec![SymId(3), SymId(64), SymId(130)]);
        assert!(u.intersects(&b));
    }
}
