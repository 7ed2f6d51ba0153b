//! The unused samples of a sorted stream during association (private): find the
//! nearest unused index on either side of a position and take one, each in
//! amortised near-constant time (two union-find "skip" arrays with path
//! halving, as in Tarjan's disjoint-set forests), so matching n samples is
//! O(n log n) for any tolerance, the bisections included.

/// Which of `0..len` are still unused.
pub(crate) struct UnusedIndices {
    /// `next[j]`: an index `>= j` no smaller than the first unused one at or
    /// after `j`; `len` when there is none. `next[len] == len`.
    next: Vec<usize>,
    /// `before[j]`: `1 + ` an index `< j` no larger than the last unused one
    /// before `j`; 0 when there is none. `before[0] == 0`.
    before: Vec<usize>,
    unused: usize,
}

impl UnusedIndices {
    /// All of `0..len` unused.
    pub(crate) fn new(len: usize) -> Self {
        Self {
            next: (0..=len).collect(),
            before: (0..=len).collect(),
            unused: len,
        }
    }

    /// The smallest unused index `>= k`.
    pub(crate) fn first_at_or_after(&mut self, k: usize) -> Option<usize> {
        let len = self.next.len() - 1;
        let mut j = k.min(len);
        while self.next[j] != j {
            let skip = self.next[self.next[j]];
            self.next[j] = skip;
            j = skip;
        }
        (j < len).then_some(j)
    }

    /// The largest unused index `< k`.
    pub(crate) fn last_before(&mut self, k: usize) -> Option<usize> {
        // `before` is indexed by one past the index: slot j+1 stands for j.
        let mut j = k.min(self.before.len() - 1);
        while self.before[j] != j {
            let skip = self.before[self.before[j]];
            self.before[j] = skip;
            j = skip;
        }
        j.checked_sub(1)
    }

    /// Marks `j` used (it must be unused).
    pub(crate) fn take(&mut self, j: usize) {
        self.next[j] = j + 1;
        self.before[j + 1] = j;
        self.unused -= 1;
    }

    /// How many are still unused.
    pub(crate) fn count(&self) -> usize {
        self.unused
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_and_takes_like_a_boolean_array() {
        let n = 50;
        let mut set = UnusedIndices::new(n);
        let mut used = vec![false; n];
        // A fixed scramble of the indices (37 is coprime to 50).
        for step in 0..n {
            let j = (step * 37) % n;
            for k in 0..=n {
                let after = (k..n).find(|&i| !used[i]);
                let before = (0..k).rev().find(|&i| !used[i]);
                assert_eq!(set.first_at_or_after(k), after, "after {k}");
                assert_eq!(set.last_before(k), before, "before {k}");
            }
            set.take(j);
            used[j] = true;
            assert_eq!(set.count(), used.iter().filter(|u| !**u).count());
        }
        assert_eq!(set.first_at_or_after(0), None);
        assert_eq!(set.last_before(n), None);
    }
}
