//! Connected components by union-find (paper §5.1: the clusters are the components of
//! the similarity graph; §5.2: the trial clusters are the components of the trial graph).
//!
//! Both graphs are undirected here (see the `cluster` module docs): the segment relations
//! are symmetric by construction, so strongly connected and connected components coincide.

/// Disjoint sets over `0..n` with path halving and union by size.
pub struct UnionFind {
    parent: Vec<usize>,
    size: Vec<usize>,
}

impl UnionFind {
    /// `n` singleton sets.
    pub fn new(n: usize) -> UnionFind {
        UnionFind { parent: (0..n).collect(), size: vec![1; n] }
    }

    /// The representative of `x`'s set (`x < n`).
    pub fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] != x {
            self.parent[x] = self.parent[self.parent[x]];
            x = self.parent[x];
        }
        x
    }

    /// Joins the sets of `a` and `b` (both `< n`).
    pub fn union(&mut self, a: usize, b: usize) {
        let (mut a, mut b) = (self.find(a), self.find(b));
        if a == b {
            return;
        }
        if self.size[a] < self.size[b] {
            std::mem::swap(&mut a, &mut b);
        }
        self.parent[b] = a;
        self.size[a] += self.size[b];
    }

    /// Component id per element, numbered 0, 1, … in order of each component's smallest
    /// element (deterministic), and the number of components.
    pub fn labels(&mut self) -> (Vec<u32>, usize) {
        let n = self.parent.len();
        let mut id_of_root = vec![u32::MAX; n];
        let mut labels = Vec::with_capacity(n);
        let mut next = 0u32;
        for x in 0..n {
            let r = self.find(x);
            if id_of_root[r] == u32::MAX {
                id_of_root[r] = next;
                next += 1;
            }
            labels.push(id_of_root[r]);
        }
        (labels, next as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn components_are_numbered_by_first_element() {
        let mut uf = UnionFind::new(7);
        uf.union(5, 2);
        uf.union(6, 0);
        uf.union(2, 3);
        uf.union(3, 5);
        let (labels, n) = uf.labels();
        assert_eq!(labels, vec![0, 1, 2, 2, 3, 2, 0]);
        assert_eq!(n, 4);
        assert_eq!(UnionFind::new(0).labels(), (vec![], 0));
    }
}
