//! The connection rule of the random graphs: a Euclidean minimum spanning tree (so every node
//! is reachable), then the shortest remaining pairs until the wanted edge count.

use uavplan_geom::{Aabb, Orientation, Point, orientation};

/// Undirected edges `(i, j)` with `i < j`, sorted: the Euclidean minimum spanning tree of
/// `points` (Prim, `O(n^2)`), then the shortest other pairs (ties by index) until there are
/// `edges` in all. `edges` is clamped to `[n - 1, n (n - 1) / 2]`.
///
/// This is a radius graph whose radius is chosen to hit the edge count exactly, made
/// connected by the tree.
pub fn spanning_tree_plus_shortest_pairs(points: &[Point], edges: usize) -> Vec<(usize, usize)> {
    let n = points.len();
    if n < 2 {
        return Vec::new();
    }
    let edges = edges.clamp(n - 1, n * (n - 1) / 2);
    let length = |i: usize, j: usize| (points[i] - points[j]).norm();
    let mut chosen = vec![false; n * n];
    let mut result = Vec::with_capacity(edges);
    // Prim from node 0.
    let mut in_tree = vec![false; n];
    let mut best = vec![(f64::INFINITY, 0usize); n];
    in_tree[0] = true;
    for (j, best) in best.iter_mut().enumerate().skip(1) {
        *best = (length(0, j), 0);
    }
    for _ in 1..n {
        let next = (0..n)
            .filter(|&j| !in_tree[j])
            .min_by(|&a, &b| best[a].0.total_cmp(&best[b].0).then(a.cmp(&b)))
            .expect("a node is left");
        in_tree[next] = true;
        let (i, j) = (best[next].1.min(next), best[next].1.max(next));
        chosen[i * n + j] = true;
        result.push((i, j));
        for k in 0..n {
            if !in_tree[k] {
                let d = length(next, k);
                if d < best[k].0 {
                    best[k] = (d, next);
                }
            }
        }
    }
    let mut pairs: Vec<(f64, usize, usize)> = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .filter(|&(i, j)| !chosen[i * n + j])
        .map(|(i, j)| (length(i, j), i, j))
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    result.extend(
        pairs
            .iter()
            .take(edges - result.len())
            .map(|&(_, i, j)| (i, j)),
    );
    result.sort_unstable();
    result
}

/// Whether the closed segment `p q` meets the closed box. Exact: the boxes' overlap and the
/// box corners' sides of the segment's line (a separating-axis test with exact orientation).
pub fn segment_meets_box(p: Point, q: Point, region: Aabb) -> bool {
    if p.x.max(q.x) < region.min.x
        || p.x.min(q.x) > region.max.x
        || p.y.max(q.y) < region.min.y
        || p.y.min(q.y) > region.max.y
    {
        return false;
    }
    let corners = [
        region.min,
        Point::new(region.max.x, region.min.y),
        region.max,
        Point::new(region.min.x, region.max.y),
    ];
    let sides = corners.map(|c| orientation(p, q, c));
    let all = |side: Orientation| sides.iter().all(|&s| s == side);
    !(all(Orientation::CounterClockwise) || all(Orientation::Clockwise))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(p: (f64, f64), q: (f64, f64), meets: bool) {
        let region = Aabb {
            min: Point::new(0.4, 0.5),
            max: Point::new(0.8, 0.9),
        };
        let (p, q) = (Point::new(p.0, p.1), Point::new(q.0, q.1));
        assert_eq!(segment_meets_box(p, q, region), meets, "{p} {q}");
        assert_eq!(segment_meets_box(q, p, region), meets);
    }

    #[test]
    fn segments_and_the_box() {
        check((0.0, 0.0), (1.0, 1.0), true);
        check((0.5, 0.6), (0.6, 0.7), true);
        check((0.0, 0.0), (1.0, 0.0), false);
        check((0.0, 0.9), (0.4, 0.9), true);
        check((0.0, 0.0), (0.3, 1.0), false);
        // Passes the corner (0.8, 0.5) just outside.
        check((0.7, 0.3), (1.0, 0.6), false);
        check((0.7, 0.4), (0.9, 0.6), true);
        check((0.6, 0.7), (0.6, 0.7), true);
    }

    #[test]
    fn tree_then_shortest_pairs() {
        let points: Vec<Point> = [(0.0, 0.0), (1.0, 0.0), (3.0, 0.0), (10.0, 0.0)]
            .iter()
            .map(|&(x, y)| Point::new(x, y))
            .collect();
        assert_eq!(
            spanning_tree_plus_shortest_pairs(&points, 0),
            vec![(0, 1), (1, 2), (2, 3)]
        );
        assert_eq!(
            spanning_tree_plus_shortest_pairs(&points, 4),
            vec![(0, 1), (0, 2), (1, 2), (2, 3)]
        );
        assert_eq!(spanning_tree_plus_shortest_pairs(&points, 99).len(), 6);
    }
}
