//! The truth: targets that stay put or drive back and forth along a polyline road with a
//! bounded random perturbation of their position (sec. 4.4.3).

use crate::config::{Motion, Road, TargetSpec};
use crate::grid::{Grid, Position};
use rand::{Rng, RngExt};

/// A target as the simulation moves it.
#[derive(Clone, Debug, PartialEq)]
pub struct TargetState {
    /// Its id.
    pub id: u32,
    /// Where it is now.
    pub position: Position,
    road: Option<RoadProgress>,
}

/// How far along its road a moving target is.
#[derive(Clone, Debug, PartialEq)]
struct RoadProgress {
    road: Road,
    /// Cumulative length at each waypoint.
    lengths: Vec<f64>,
    /// Distance along the road from the first waypoint.
    along: f64,
    /// Driving towards the last waypoint.
    forward: bool,
}

impl RoadProgress {
    fn total(&self) -> f64 {
        self.lengths.last().copied().unwrap_or(0.0)
    }

    /// The point of the road at distance `along` from its start.
    fn point_at(&self, along: f64) -> Position {
        let points = &self.road.waypoints;
        let segment = self
            .lengths
            .windows(2)
            .position(|w| along <= w[1])
            .unwrap_or(points.len().saturating_sub(2));
        let (a, b) = (points[segment], points[segment + 1]);
        let span = self.lengths[segment + 1] - self.lengths[segment];
        let t = if span > 0.0 {
            ((along - self.lengths[segment]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        Position(a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
    }
}

impl TargetState {
    /// The target at the start of the mission.
    pub fn new(spec: &TargetSpec) -> TargetState {
        match &spec.motion {
            Motion::Static(position) => TargetState {
                id: spec.id,
                position: *position,
                road: None,
            },
            Motion::Road(road) => {
                let mut lengths = vec![0.0];
                for pair in road.waypoints.windows(2) {
                    let last = lengths.last().copied().unwrap_or(0.0);
                    lengths.push(last + pair[0].distance(pair[1]));
                }
                TargetState {
                    id: spec.id,
                    position: road.waypoints[0],
                    road: Some(RoadProgress {
                        road: road.clone(),
                        lengths,
                        along: 0.0,
                        forward: true,
                    }),
                }
            }
        }
    }

    /// Whether it moves.
    pub fn is_moving(&self) -> bool {
        self.road.is_some()
    }

    /// One step: `speed` along the road, turning back at either end, then the perturbation;
    /// the result is kept in the world.
    pub fn step(&mut self, grid: &Grid, rng: &mut impl Rng) {
        let Some(progress) = &mut self.road else {
            return;
        };
        let total = progress.total();
        // Back and forth along the road is forward along the road unfolded into a loop of
        // twice its length (out, then back): a step of any length, even many times the
        // road's, lands where the bounces off the ends would.
        let period = 2.0 * total;
        let unfolded = if progress.forward {
            progress.along
        } else {
            period - progress.along
        };
        let u = (unfolded + progress.road.speed).rem_euclid(period);
        progress.forward = u <= total;
        progress.along = if progress.forward { u } else { period - u }.clamp(0.0, total);
        let nominal = progress.point_at(progress.along);
        let noise = progress.road.noise;
        let offset = if noise > 0.0 {
            Position(
                rng.random_range(-noise..=noise),
                rng.random_range(-noise..=noise),
            )
        } else {
            Position(0.0, 0.0)
        };
        self.position = grid.clamp(Position(nominal.0 + offset.0, nominal.1 + offset.1));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// The positions of a noiseless target on the road `waypoints` at `speed`, after each of
    /// `steps` steps.
    fn road_positions(
        grid: &Grid,
        waypoints: Vec<Position>,
        speed: f64,
        steps: usize,
    ) -> Vec<Position> {
        let spec = TargetSpec {
            id: 1,
            motion: Motion::Road(Road {
                waypoints,
                speed,
                noise: 0.0,
            }),
        };
        let mut target = TargetState::new(&spec);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        (0..steps)
            .map(|_| {
                target.step(grid, &mut rng);
                target.position
            })
            .collect()
    }

    #[test]
    fn a_road_is_driven_back_and_forth() {
        let grid = Grid {
            width: 20,
            height: 20,
        };
        let seen = road_positions(
            &grid,
            vec![Position(0.0, 0.0), Position(4.0, 0.0), Position(4.0, 4.0)],
            3.0,
            6,
        );
        assert_eq!(
            seen,
            [
                Position(3.0, 0.0),
                Position(4.0, 2.0),
                Position(4.0, 3.0),
                Position(4.0, 0.0),
                Position(1.0, 0.0),
                Position(2.0, 0.0),
            ]
        );
    }

    /// A step of more than about three times the road bounced four times and then stuck
    /// the target at an end, still counted as moving.
    #[test]
    fn a_step_longer_than_the_road_still_bounces() {
        let grid = Grid {
            width: 20,
            height: 20,
        };
        let seen = road_positions(
            &grid,
            vec![Position(5.0, 5.0), Position(15.0, 5.0)],
            93.0,
            3,
        );
        // A step of 93 is 4 round trips of 20 and 13 more: from the start, 10 out and 3
        // back (x = 12); then 7 back, the round trips and 6 out (x = 11); then 4 out, the
        // round trips and 9 back (x = 6).
        assert_eq!(
            seen,
            [Position(12.0, 5.0), Position(11.0, 5.0), Position(6.0, 5.0)]
        );
    }
}
