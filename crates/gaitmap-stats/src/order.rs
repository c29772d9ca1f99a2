//! The partial order a parameter's significant comparisons imply, written in the paper's
//! notation beneath each effect-size table (docs/experiment.md, "Statistics", paper Table III):
//! `5 ≻ 7 ≻ 9`, `0.4 ≻ {0.8, 0.2} ≻ 0.1 ≻ 0.05`.
//!
//! The rule, chosen so the paper's own table comes out as printed:
//! 1. `x ≻ y` when the comparison of x and y is significant in x's favour.
//! 2. Values are grouped in braces when they are not significantly different from each
//!    other *and* stand in the same relation to every other value. (0.8 and 0.2 qualify:
//!    both are below 0.4 and above 0.1 and 0.05. 0.8 and 0.4 do not: 0.4 ≻ 0.8.)
//!    Braces list their members from the last value of the table down, as the paper's
//!    `{0.8, 0.2}` does.
//! 3. If the relation between the groups is transitive, it is a strict partial order and
//!    is written as the maximal chains of its Hasse diagram, best first, joined by `; `
//!    when there is more than one. Otherwise (significance need not be transitive) every
//!    significant relation is written on its own, `a ≻ b; b ≻ c`, so nothing is implied
//!    that was not found.
//! 4. Values without any significant difference are left out; with no significant pair at
//!    all there is no ordering, as for the paper's mutation types.
//!
//! This module only knows indices into the table order; labels come from the caller.

/// Which value beats which, significantly; indices are positions in the table order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Significance {
    n: usize,
    better: Vec<bool>,
}

impl Significance {
    /// No significant pairs among `n` values.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            better: vec![false; n * n],
        }
    }

    /// Records that `winner` is significantly better than `loser`.
    pub fn set_better(&mut self, winner: usize, loser: usize) {
        assert_ne!(winner, loser);
        self.better[winner * self.n + loser] = true;
        self.better[loser * self.n + winner] = false;
    }

    pub fn is_better(&self, x: usize, y: usize) -> bool {
        self.better[x * self.n + y]
    }

    pub fn len(&self) -> usize {
        self.n
    }

    pub fn is_empty(&self) -> bool {
        self.n == 0
    }
}

/// How to write the order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Notation {
    /// `0.4 ≻ {0.8, 0.2}`: Markdown and the terminal.
    Unicode,
    /// `0.4 \succ \left\lbrace 0.8, 0.2 \right\rbrace` (inside `$…$`), as the paper's source.
    Latex,
}

/// The order derived from a [`Significance`]: chains of brace groups, best first; each
/// group lists value indices in display order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PartialOrder {
    pub chains: Vec<Vec<Vec<usize>>>,
}

impl PartialOrder {
    /// Derives the order by the rule in the module documentation.
    pub fn from_significance(s: &Significance) -> Self {
        let n = s.len();
        let equivalent = |x: usize, y: usize| {
            !s.is_better(x, y)
                && !s.is_better(y, x)
                && (0..n).filter(|&z| z != x && z != y).all(|z| {
                    s.is_better(x, z) == s.is_better(y, z) && s.is_better(z, x) == s.is_better(z, y)
                })
        };
        // Brace groups, ordered by their first value in the table.
        let mut class_of = vec![usize::MAX; n];
        let mut classes: Vec<Vec<usize>> = Vec::new();
        for x in 0..n {
            if class_of[x] != usize::MAX {
                continue;
            }
            let members: Vec<usize> = (x..n)
                .filter(|&y| class_of[y] == usize::MAX && equivalent(x, y))
                .collect();
            for &y in &members {
                class_of[y] = classes.len();
            }
            classes.push(members);
        }
        // Members share their relations, so any representative answers for its group.
        let above = |c: usize, d: usize| s.is_better(classes[c][0], classes[d][0]);
        let k = classes.len();
        let related = |c: usize| (0..k).any(|d| above(c, d) || above(d, c));
        let transitive = (0..k)
            .all(|a| (0..k).all(|b| !above(a, b) || (0..k).all(|c| !above(b, c) || above(a, c))));

        let mut chains: Vec<Vec<usize>> = Vec::new();
        if transitive {
            let covers =
                |c: usize, d: usize| above(c, d) && !(0..k).any(|e| above(c, e) && above(e, d));
            for top in (0..k).filter(|&c| related(c) && !(0..k).any(|d| above(d, c))) {
                extend(&mut vec![top], k, &covers, &mut chains);
            }
        } else {
            for c in 0..k {
                for d in (0..k).filter(|&d| above(c, d)) {
                    chains.push(vec![c, d]);
                }
            }
        }
        let display = |c: usize| classes[c].iter().rev().copied().collect::<Vec<_>>();
        Self {
            chains: chains
                .into_iter()
                .map(|chain| chain.into_iter().map(display).collect())
                .collect(),
        }
    }

    /// True when no value is significantly better than another.
    pub fn is_empty(&self) -> bool {
        self.chains.is_empty()
    }

    /// Writes the order with `labels[i]` naming value i; empty when there is no order.
    pub fn render(&self, labels: &[String], notation: Notation) -> String {
        let (succ, open, close) = match notation {
            Notation::Unicode => (" ≻ ", "{", "}"),
            Notation::Latex => (" \\succ ", "\\left\\lbrace ", " \\right\\rbrace"),
        };
        let group = |members: &Vec<usize>| {
            let names: Vec<&str> = members.iter().map(|&i| labels[i].as_str()).collect();
            if names.len() == 1 {
                names[0].to_string()
            } else {
                format!("{open}{}{close}", names.join(", "))
            }
        };
        self.chains
            .iter()
            .map(|chain| chain.iter().map(group).collect::<Vec<_>>().join(succ))
            .collect::<Vec<_>>()
            .join("; ")
    }
}

/// Every maximal path down the cover relation `covers` from `path`'s last class, into
/// `out`.
fn extend(
    path: &mut Vec<usize>,
    k: usize,
    covers: &dyn Fn(usize, usize) -> bool,
    out: &mut Vec<Vec<usize>>,
) {
    let last = *path.last().expect("paths start non-empty");
    let below: Vec<usize> = (0..k).filter(|&d| covers(last, d)).collect();
    if below.is_empty() {
        out.push(path.clone());
    }
    for d in below {
        path.push(d);
        extend(path, k, covers, out);
        path.pop();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn order(n: usize, wins: &[(usize, usize)]) -> String {
        let mut s = Significance::new(n);
        for &(w, l) in wins {
            s.set_better(w, l);
        }
        let labels: Vec<String> = (0..n)
            .map(|i| ((b'a' + i as u8) as char).to_string())
            .collect();
        PartialOrder::from_significance(&s).render(&labels, Notation::Unicode)
    }

    #[test]
    fn unrelated_values_are_left_out() {
        // a ≻ b; c differs from neither, so it is not braced with either of them.
        assert_eq!(order(3, &[(0, 1)]), "a ≻ b");
    }

    #[test]
    fn a_partial_order_is_written_as_its_maximal_chains() {
        // a above everything, b ≻ d, c unrelated to b and d.
        assert_eq!(
            order(4, &[(0, 1), (0, 2), (0, 3), (1, 3)]),
            "a ≻ b ≻ d; a ≻ c"
        );
        // Two incomparable values with equal relations share a brace at the bottom.
        assert_eq!(order(3, &[(0, 1), (0, 2)]), "a ≻ {c, b}");
    }

    #[test]
    fn non_transitive_significance_is_not_chained() {
        // a ≻ b and b ≻ c but a vs c not significant: writing a ≻ b ≻ c would claim a ≻ c.
        assert_eq!(order(3, &[(0, 1), (1, 2)]), "a ≻ b; b ≻ c");
        // A cycle likewise.
        assert_eq!(order(3, &[(0, 1), (1, 2), (2, 0)]), "a ≻ b; b ≻ c; c ≻ a");
    }
}
