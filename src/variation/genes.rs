//! What every variation operator shares: the two halves of the paper's operator as code
//! (docs/experiment.md, "MAP-Elites"), which genes get noise ([`each_gene`]: all, or some
//! with probability 1/k) and what happens to a bounded gene pushed out of [−1, 1]
//! ([`apply_bounds`]: clamped or reflected), and which genes are bounded
//! ([`bounded_genes`]: v0, v1; phases and d never are). The names of the halves are
//! [`crate::mutation`]'s.

use rand::{Rng, RngExt};

use crate::controller::Gene;
use crate::mutation::{Bounds, GeneChoice, SomeK};

/// Calls `touch(i, rng)` for each of `n` genes that `choice` gives noise, in gene order:
/// every gene (all), or each with probability 1/k (`some_k` of `n`) and one uniformly
/// chosen gene when none was (some). The choice draws from `rng` between the touches.
pub(crate) fn each_gene<R: Rng + ?Sized>(
    choice: GeneChoice,
    n: usize,
    some_k: SomeK,
    rng: &mut R,
    mut touch: impl FnMut(usize, &mut R),
) {
    // k = 1 picks every gene: `all`, with its draws (no coin per gene).
    if choice == GeneChoice::All || some_k.of(n) <= 1 {
        for i in 0..n {
            touch(i, rng);
        }
        return;
    }
    let p = 1.0 / some_k.of(n) as f64;
    let mut any = false;
    for i in 0..n {
        if rng.random_bool(p) {
            touch(i, rng);
            any = true;
        }
    }
    if !any && n > 0 {
        let i = rng.random_range(0..n);
        touch(i, rng);
    }
}

/// `x` put back into [−1, 1] as `bounds` says: clamped (hard) or reflected (soft).
pub(crate) fn apply_bounds(bounds: Bounds, x: f64) -> f64 {
    match bounds {
        Bounds::Hard => clamp_unit(x),
        Bounds::Soft => reflect_unit(x),
    }
}

/// For each gene of `layout`, whether it is bounded to [−1, 1] (v0, v1).
pub(crate) fn bounded_genes(layout: &[Gene]) -> Vec<bool> {
    layout.iter().map(|g| g.kind.is_bounded()).collect()
}

/// Clamps into [−1, 1].
fn clamp_unit(x: f64) -> f64 {
    x.clamp(-1.0, 1.0)
}

/// Reflects into [−1, 1] as often as needed (a triangle wave of period 4): 1.3 → 0.7,
/// −2.5 → 0.5, 3.2 → −1.2 → −0.8.
fn reflect_unit(x: f64) -> f64 {
    if (-1.0..=1.0).contains(&x) {
        // Inside already: untouched (the fold below would round the last bit).
        return x;
    }
    let y = (x + 1.0).rem_euclid(4.0);
    (if y > 2.0 { 4.0 - y } else { y }) - 1.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn reflection_folds_like_a_triangle() {
        for (x, want) in [
            (0.3, 0.3),
            (1.0, 1.0),
            (-1.0, -1.0),
            (1.3, 0.7),
            (-1.3, -0.7),
            (2.5, -0.5),
            (-2.5, 0.5),
            (3.2, -0.8),
            (5.0, 1.0),
            (7.5, -0.5),
        ] {
            assert_abs_diff_eq!(reflect_unit(x), want, epsilon = 1e-12);
        }
    }
}
