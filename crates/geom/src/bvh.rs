//! A static bounding-volume hierarchy over boxes, queried with segments.
//!
//! Built once by median splits on the longest axis (O(n log n)); rebuilt, not updated, when
//! the obstacle set changes, which is cheap at the sizes of a mission (thousands of boxes).

use crate::{Aabb, Point};

/// A binary tree of boxes over items `0..n`.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    nodes: Vec<BvhNode>,
    /// Item indices, permuted so that every leaf owns a contiguous range.
    items: Vec<u32>,
    /// Inflated box of each item, by item index.
    boxes: Vec<Aabb>,
}

#[derive(Clone, Debug)]
struct BvhNode {
    /// Inflated box of everything below.
    aabb: Aabb,
    /// A leaf has `count > 0` and owns `items[first..first + count]`; an inner node has
    /// `count == 0` and children `first` (left) and `right`.
    first: u32,
    count: u32,
    right: u32,
}

const LEAF_SIZE: usize = 4;

impl Bvh {
    /// Builds the tree over `boxes`; item `i` is `boxes[i]`.
    pub fn new(boxes: &[Aabb]) -> Bvh {
        let inflated: Vec<Aabb> = boxes.iter().map(|b| b.inflated()).collect();
        let mut items: Vec<u32> = (0..boxes.len() as u32).collect();
        let mut bvh = Bvh {
            nodes: Vec::with_capacity(2 * boxes.len().max(1)),
            items: Vec::new(),
            boxes: Vec::new(),
        };
        if !boxes.is_empty() {
            bvh.build(&inflated, &mut items, 0);
        }
        bvh.items = items;
        bvh.boxes = inflated;
        bvh
    }

    /// Number of items.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// Whether the tree holds no item.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    fn build(&mut self, boxes: &[Aabb], items: &mut [u32], offset: u32) -> u32 {
        let aabb = items
            .iter()
            .map(|&i| boxes[i as usize])
            .reduce(Aabb::union)
            .unwrap_or(boxes[0]);
        let index = self.nodes.len() as u32;
        self.nodes.push(BvhNode {
            aabb,
            first: offset,
            count: items.len() as u32,
            right: 0,
        });
        if items.len() <= LEAF_SIZE {
            return index;
        }
        let extent = aabb.max - aabb.min;
        let key = |i: &u32| {
            let c = boxes[*i as usize].centre();
            if extent.x >= extent.y { c.x } else { c.y }
        };
        let mid = items.len() / 2;
        items.select_nth_unstable_by(mid, |a, b| key(a).total_cmp(&key(b)));
        let (left, right) = items.split_at_mut(mid);
        let left_index = self.build(boxes, left, offset);
        let right_index = self.build(boxes, right, offset + mid as u32);
        let node = &mut self.nodes[index as usize];
        node.first = left_index;
        node.count = 0;
        node.right = right_index;
        index
    }

    /// Calls `visit` with every item whose box the closed segment `p-q` may touch, nearer
    /// subtrees (to `p`) first, until `visit` returns `true` ("stop").
    ///
    /// Returns `true` when a visit stopped the search.
    pub fn any_along_segment(
        &self,
        p: Point,
        q: Point,
        mut visit: impl FnMut(usize) -> bool,
    ) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let mut stack: Vec<u32> = Vec::with_capacity(32);
        stack.push(0);
        while let Some(index) = stack.pop() {
            let node = &self.nodes[index as usize];
            if !node.aabb.may_intersect_segment(p, q) {
                continue;
            }
            if node.count > 0 {
                let range = node.first as usize..(node.first + node.count) as usize;
                for &item in &self.items[range] {
                    if self.boxes[item as usize].may_intersect_segment(p, q) && visit(item as usize)
                    {
                        return true;
                    }
                }
            } else {
                let (left, right) = (node.first, node.right);
                let near_left = squared_distance(self.nodes[left as usize].aabb.centre(), p)
                    <= squared_distance(self.nodes[right as usize].aabb.centre(), p);
                // Pushed last is popped first.
                if near_left {
                    stack.push(right);
                    stack.push(left);
                } else {
                    stack.push(left);
                    stack.push(right);
                }
            }
        }
        false
    }

    /// Calls `visit` with every item whose box may contain `p`.
    pub fn for_each_containing(&self, p: Point, mut visit: impl FnMut(usize)) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack: Vec<u32> = vec![0];
        while let Some(index) = stack.pop() {
            let node = &self.nodes[index as usize];
            if !node.aabb.contains(p) {
                continue;
            }
            if node.count > 0 {
                let range = node.first as usize..(node.first + node.count) as usize;
                for &item in &self.items[range] {
                    if self.boxes[item as usize].contains(p) {
                        visit(item as usize);
                    }
                }
            } else {
                stack.push(node.first);
                stack.push(node.right);
            }
        }
    }
}

fn squared_distance(a: Point, b: Point) -> f64 {
    (a - b).norm_squared()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box(x: f64, y: f64) -> Aabb {
        Aabb {
            min: Point::new(x, y),
            max: Point::new(x + 1.0, y + 1.0),
        }
    }

    #[test]
    fn segment_query_finds_exactly_the_boxes_a_brute_force_finds() {
        let boxes: Vec<Aabb> = (0..40)
            .map(|i| unit_box((i % 8) as f64 * 2.0, (i / 8) as f64 * 2.0))
            .collect();
        let bvh = Bvh::new(&boxes);
        assert_eq!(bvh.len(), 40);
        let (p, q) = (Point::new(-1.0, 0.5), Point::new(16.0, 9.5));
        let mut found = Vec::new();
        bvh.any_along_segment(p, q, |i| {
            found.push(i);
            false
        });
        found.sort_unstable();
        let expected: Vec<usize> = (0..boxes.len())
            .filter(|&i| boxes[i].inflated().may_intersect_segment(p, q))
            .collect();
        assert_eq!(found, expected);
        assert!(!expected.is_empty());
    }

    #[test]
    fn point_query_and_early_stop() {
        let boxes: Vec<Aabb> = (0..10).map(|i| unit_box(i as f64 * 3.0, 0.0)).collect();
        let bvh = Bvh::new(&boxes);
        let mut hits = Vec::new();
        bvh.for_each_containing(Point::new(6.5, 0.5), |i| hits.push(i));
        assert_eq!(hits, vec![2]);
        let mut visited = 0;
        let stopped = bvh.any_along_segment(Point::new(-1.0, 0.5), Point::new(40.0, 0.5), |_| {
            visited += 1;
            true
        });
        assert!(stopped);
        assert_eq!(visited, 1);
        assert!(Bvh::new(&[]).is_empty());
    }
}
