//! Prints a benchmark scene as JSON (`{"obstacles":[[[x,y],...],...],"points":[[x,y],...]}`),
//! for measuring other visibility-graph builders on exactly the same input.
//!
//! `cargo run --release -p uavplan-costmap --example random_scene_json -- 200 > scene.json`

#![allow(clippy::print_stdout, reason = "the example's output is the JSON")]

use uavplan_costmap::random_scene::{RandomSceneParams, random_scene};
use uavplan_geom::Point;

fn point(p: &Point) -> String {
    format!("[{},{}]", p.x, p.y)
}

fn main() {
    let obstacles: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(200);
    let scene = random_scene(&RandomSceneParams::benchmark(obstacles, 2004));
    let polygons: Vec<String> = scene
        .obstacles
        .iter()
        .map(|(_, poly)| {
            format!(
                "[{}]",
                poly.vertices()
                    .iter()
                    .map(point)
                    .collect::<Vec<_>>()
                    .join(",")
            )
        })
        .collect();
    let points: Vec<String> = scene
        .vehicles
        .iter()
        .chain(&scene.targets)
        .map(|(_, p)| point(p))
        .collect();
    println!(
        "{{\"obstacles\":[{}],\"points\":[{}]}}",
        polygons.join(","),
        points.join(",")
    );
}
