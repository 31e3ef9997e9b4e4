//! Axis-aligned bounding boxes and the conservative segment test used for culling.

use crate::Point;

/// Relative margin by which a box is grown before the segment test of broad-phase culling.
///
/// With [`crate::view::SLOPE_MARGIN`], one of the kernel's two culling tolerances (the crate's
/// docs list all four). It makes culling conservative: rounding in the
/// floating-point slab test can only keep a box that the segment misses, never drop one it
/// enters. The exact narrow phase then decides.
pub const BROAD_PHASE_MARGIN: f64 = 1e-9;

/// An axis-aligned box `[min, max]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower-left corner.
    pub min: Point,
    /// Upper-right corner.
    pub max: Point,
}

impl Aabb {
    /// The smallest box holding `points` (which must not be empty).
    pub fn from_points(points: &[Point]) -> Aabb {
        let mut min = points[0];
        let mut max = points[0];
        for p in &points[1..] {
            min.x = min.x.min(p.x);
            min.y = min.y.min(p.y);
            max.x = max.x.max(p.x);
            max.y = max.y.max(p.y);
        }
        Aabb { min, max }
    }

    /// The smallest box holding both.
    pub fn union(self, other: Aabb) -> Aabb {
        Aabb {
            min: Point::new(self.min.x.min(other.min.x), self.min.y.min(other.min.y)),
            max: Point::new(self.max.x.max(other.max.x), self.max.y.max(other.max.y)),
        }
    }

    /// Centre of the box.
    pub fn centre(self) -> Point {
        Point::new(
            (self.min.x + self.max.x) / 2.0,
            (self.min.y + self.max.y) / 2.0,
        )
    }

    /// Whether `p` lies in the closed box. Exact.
    pub fn contains(self, p: Point) -> bool {
        self.min.x <= p.x && p.x <= self.max.x && self.min.y <= p.y && p.y <= self.max.y
    }

    /// Whether the closed boxes overlap. Exact.
    pub fn intersects(self, other: Aabb) -> bool {
        self.min.x <= other.max.x
            && other.min.x <= self.max.x
            && self.min.y <= other.max.y
            && other.min.y <= self.max.y
    }

    /// The box grown by [`BROAD_PHASE_MARGIN`] relative to its size and distance from the
    /// origin, so the result is unaffected by scaling the scene.
    pub fn inflated(self) -> Aabb {
        let scale = (self.max.x - self.min.x)
            .max(self.max.y - self.min.y)
            .max(self.min.x.abs())
            .max(self.min.y.abs())
            .max(self.max.x.abs())
            .max(self.max.y.abs());
        let m = scale * BROAD_PHASE_MARGIN;
        Aabb {
            min: Point::new(self.min.x - m, self.min.y - m),
            max: Point::new(self.max.x + m, self.max.y + m),
        }
    }

    /// Conservative test: `false` only when the closed segment `p-q` certainly misses the
    /// box. Meant to be called on an [`Aabb::inflated`] box.
    pub fn may_intersect_segment(self, p: Point, q: Point) -> bool {
        // Separating axes x and y: the segment's own box.
        if p.x.max(q.x) < self.min.x
            || p.x.min(q.x) > self.max.x
            || p.y.max(q.y) < self.min.y
            || p.y.min(q.y) > self.max.y
        {
            return false;
        }
        // Separating axis: the segment's normal. All four corners strictly on one side.
        let d = q - p;
        let side = |c: Point| d.x * (c.y - p.y) - d.y * (c.x - p.x);
        let s = [
            side(self.min),
            side(self.max),
            side(Point::new(self.min.x, self.max.y)),
            side(Point::new(self.max.x, self.min.y)),
        ];
        !(s.iter().all(|&v| v > 0.0) || s.iter().all(|&v| v < 0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_box_tests() {
        let b = Aabb {
            min: Point::new(0., 0.),
            max: Point::new(1., 1.),
        };
        assert!(b.may_intersect_segment(Point::new(-1., 0.5), Point::new(2., 0.5)));
        assert!(!b.may_intersect_segment(Point::new(-1., 2.), Point::new(2., 2.)));
        // Diagonal that passes beside the corner (1, 0) without touching it.
        assert!(!b.may_intersect_segment(Point::new(1.5, -1.), Point::new(3., 0.5)));
        // Touching a corner counts: the test is closed.
        assert!(b.may_intersect_segment(Point::new(1., 1.), Point::new(2., 2.)));
        assert!(b.inflated().contains(Point::new(1.0 + 1e-12, 1.0)));
    }
}
