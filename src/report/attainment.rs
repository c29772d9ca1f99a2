//! Attainment surfaces of 2-D point sets under maximisation: the boundary of the region
//! that at least k of n points dominate (docs/experiment.md, "Figures", the shaded
//! "half-dominated" areas of the paper's "Precision and coverage" figure, where k = ⌈n/2⌉
//! is the median attainment surface).
//!
//! A point z is *attained* by a run p when p weakly dominates it (p ≥ z in both
//! objectives). The k-attained region {z : at least k points weakly dominate z} is a
//! staircase whose outer corners are returned here. k = 1 gives the Pareto front of the
//! points, k = n their componentwise minimum. Pure geometry: no plotting, no I/O.

/// A point of the objective plane, both coordinates maximised: `(x, y)`.
pub(crate) type Point = (f64, f64);

/// The outer corners of the region attained by at least `k` of `points`, ordered by
/// increasing x (so by decreasing y). Every corner is itself attained by at least `k`
/// points, and no corner weakly dominates another.
///
/// Empty when `k` is 0 or exceeds the number of points. Points with a NaN coordinate are
/// ignored (they dominate nothing and are dominated by nothing).
pub(crate) fn attainment_surface(points: &[Point], k: usize) -> Vec<Point> {
    let points: Vec<Point> = points
        .iter()
        .copied()
        .filter(|(x, y)| !x.is_nan() && !y.is_nan())
        .collect();
    if k == 0 || k > points.len() {
        return Vec::new();
    }
    // A corner's x is some point's x: sweep the candidate x from the right. For x, the
    // points with px ≥ x attain (x, y) for every y up to the k-th largest of their ys.
    let mut xs: Vec<f64> = points.iter().map(|p| p.0).collect();
    xs.sort_by(|a, b| b.total_cmp(a));
    xs.dedup();
    let mut corners = Vec::new();
    let mut best_y = f64::NEG_INFINITY;
    for &x in &xs {
        let mut ys: Vec<f64> = points.iter().filter(|p| p.0 >= x).map(|p| p.1).collect();
        if ys.len() < k {
            continue;
        }
        ys.sort_by(|a, b| b.total_cmp(a));
        let y = ys[k - 1];
        // Moving left only adds points, so y never falls; a corner needs a strict rise,
        // otherwise the corner to its right already dominates it.
        if y > best_y {
            corners.push((x, y));
            best_y = y;
        }
    }
    corners.reverse();
    corners
}

/// The median attainment surface: corners attained by at least half of the points,
/// k = ⌈n/2⌉.
pub(crate) fn median_attainment_surface(points: &[Point]) -> Vec<Point> {
    let n = points
        .iter()
        .filter(|(x, y)| !x.is_nan() && !y.is_nan())
        .count();
    attainment_surface(points, n.div_ceil(2))
}

/// The region between the reference point `origin` and the surface `corners` (as returned
/// by [`attainment_surface`]) as a closed polygon, for shading: from `origin` up to the
/// first corner's height, along the staircase, and down to the origin's height.
pub(crate) fn dominated_polygon(corners: &[Point], origin: Point) -> Vec<Point> {
    let Some((&first, &last)) = corners.first().zip(corners.last()) else {
        return Vec::new();
    };
    let mut polygon = vec![origin, (origin.0, first.1)];
    for (i, &(x, y)) in corners.iter().enumerate() {
        polygon.push((x, y));
        if let Some(&(_, next_y)) = corners.get(i + 1) {
            polygon.push((x, next_y));
        }
    }
    polygon.push((last.0, origin.1));
    polygon
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (coverage, precision) of six runs, worked by hand in the brief.
    const SIX: [Point; 6] = [
        (0.2, 0.9),
        (0.4, 0.8),
        (0.5, 0.5),
        (0.6, 0.6),
        (0.7, 0.3),
        (0.3, 0.7),
    ];

    /// Brute force: how many points weakly dominate z.
    fn attained_by(points: &[Point], z: Point) -> usize {
        points.iter().filter(|p| p.0 >= z.0 && p.1 >= z.1).count()
    }

    #[test]
    fn median_of_the_six_hand_worked_runs() {
        let corners = attainment_surface(&SIX, 3);
        assert_eq!(corners, [(0.2, 0.7), (0.3, 0.6), (0.4, 0.5), (0.5, 0.3)]);
        assert_eq!(median_attainment_surface(&SIX), corners);
        // Each corner is attained by exactly 3 runs: nudging it up or right loses one.
        for &(x, y) in &corners {
            assert_eq!(attained_by(&SIX, (x, y)), 3, "({x}, {y})");
            assert!(attained_by(&SIX, (x + 1e-9, y)) < 3 || attained_by(&SIX, (x, y + 1e-9)) < 3);
        }
    }

    #[test]
    fn k_one_is_the_pareto_front() {
        // Of SIX, (0.3, 0.7) is dominated by (0.4, 0.8) and (0.5, 0.5) by (0.6, 0.6).
        assert_eq!(
            attainment_surface(&SIX, 1),
            [(0.2, 0.9), (0.4, 0.8), (0.6, 0.6), (0.7, 0.3)]
        );
        // Worked by hand: (1, 3), (2, 2), (3, 1) are the front; (1, 1) and (2, 1) are not.
        let points = [(1.0, 1.0), (1.0, 3.0), (2.0, 2.0), (2.0, 1.0), (3.0, 1.0)];
        assert_eq!(
            attainment_surface(&points, 1),
            [(1.0, 3.0), (2.0, 2.0), (3.0, 1.0)]
        );
    }

    #[test]
    fn k_n_is_the_componentwise_minimum() {
        assert_eq!(attainment_surface(&SIX, 6), [(0.2, 0.3)]);
        let points = [(4.0, 1.0), (2.0, 5.0), (3.0, 3.0)];
        assert_eq!(attainment_surface(&points, 3), [(2.0, 1.0)]);
    }

    #[test]
    fn second_attainment_of_three_points() {
        // (1, 4), (2, 3), (4, 1), by hand: two of them weakly dominate (1, 3), (2, 1).
        let points = [(1.0, 4.0), (2.0, 3.0), (4.0, 1.0)];
        assert_eq!(attainment_surface(&points, 2), [(1.0, 3.0), (2.0, 1.0)]);
        // Median of three is k = 2.
        assert_eq!(median_attainment_surface(&points), [(1.0, 3.0), (2.0, 1.0)]);
    }

    #[test]
    fn ties_and_duplicates_count_every_run() {
        // Two identical runs attain their point twice; a run on the same vertical line
        // counts for the lower corner.
        let points = [(1.0, 2.0), (1.0, 2.0), (1.0, 1.0)];
        assert_eq!(attainment_surface(&points, 2), [(1.0, 2.0)]);
        assert_eq!(attainment_surface(&points, 3), [(1.0, 1.0)]);
        assert_eq!(attainment_surface(&points, 1), [(1.0, 2.0)]);
    }

    #[test]
    fn degenerate_inputs() {
        assert!(attainment_surface(&[], 1).is_empty());
        assert!(attainment_surface(&SIX, 0).is_empty());
        assert!(attainment_surface(&SIX, 7).is_empty());
        assert_eq!(attainment_surface(&[(0.5, 0.25)], 1), [(0.5, 0.25)]);
        assert!(median_attainment_surface(&[]).is_empty());
        let with_nan = [(f64::NAN, 1.0), (1.0, 1.0), (2.0, f64::NAN)];
        assert_eq!(attainment_surface(&with_nan, 1), [(1.0, 1.0)]);
        assert_eq!(median_attainment_surface(&with_nan), [(1.0, 1.0)]);
    }

    #[test]
    fn corners_agree_with_brute_force_on_a_grid() {
        // Every point of a fine grid is attained by ≥ k runs exactly when some corner
        // weakly dominates it.
        let points: Vec<Point> = (0..9)
            .map(|i| {
                let t = f64::from(i);
                ((t * 0.37).sin().abs(), (t * 0.91).cos().abs())
            })
            .collect();
        for k in 1..=points.len() {
            let corners = attainment_surface(&points, k);
            for i in 0..=50 {
                for j in 0..=50 {
                    let z = (f64::from(i) / 50.0, f64::from(j) / 50.0);
                    let inside = corners.iter().any(|c| c.0 >= z.0 && c.1 >= z.1);
                    assert_eq!(inside, attained_by(&points, z) >= k, "k {k}, z {z:?}");
                }
            }
        }
    }

    #[test]
    fn polygon_follows_the_staircase() {
        let corners = [(0.2, 0.7), (0.3, 0.6), (0.5, 0.3)];
        assert_eq!(
            dominated_polygon(&corners, (0.0, 0.0)),
            [
                (0.0, 0.0),
                (0.0, 0.7),
                (0.2, 0.7),
                (0.2, 0.6),
                (0.3, 0.6),
                (0.3, 0.3),
                (0.5, 0.3),
                (0.5, 0.0)
            ]
        );
        assert!(dominated_polygon(&[], (0.0, 0.0)).is_empty());
    }
}
