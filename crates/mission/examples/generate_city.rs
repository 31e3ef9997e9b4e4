//! Writes `scenarios/city-40.ron`: a grid-like city of 40 non-overlapping blocks, 4 vehicles,
//! 20 targets at street crossings and a handful of events.
//!
//! Deterministic: the same file every run. Run from the workspace root with
//! `cargo run -p uavplan-mission --example generate_city -- scenarios/city-40.ron`.

use std::path::PathBuf;
use uavplan_mission::{Event, Obstacle, Position, Scenario, Target, TimedEvent, Vehicle, World};

/// Blocks per row and rows of blocks.
const COLUMNS: u32 = 8;
const ROWS: u32 = 5;
/// Distance between the lower-left corners of neighbouring cells, in metres.
const PITCH: f64 = 25.0;
/// Lower-left corner of the first cell.
const ORIGIN: (f64, f64) = (10.0, 20.0);
/// A block is at most this wide and tall, which leaves streets at least 7 m wide.
const MAX_BLOCK: f64 = 18.0;

/// A small deterministic hash (SplitMix64's finaliser) that varies the blocks.
fn hash(seed: u64) -> u64 {
    let mut z = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The centre of the street crossing above and to the right of cell (`column`, `row`).
fn crossing(column: u32, row: u32) -> Position {
    let street = (PITCH + MAX_BLOCK) / 2.0;
    Position(
        ORIGIN.0 + f64::from(column) * PITCH + street,
        ORIGIN.1 + f64::from(row) * PITCH + street,
    )
}

fn block(column: u32, row: u32, id: u32) -> Obstacle {
    let x = ORIGIN.0 + f64::from(column) * PITCH;
    let y = ORIGIN.1 + f64::from(row) * PITCH;
    let h = hash(u64::from(id));
    let width = MAX_BLOCK - (h % 4) as f64;
    let height = MAX_BLOCK - ((h >> 8) % 4) as f64;
    let vertices = if h.is_multiple_of(5) {
        // An L-shaped block: the upper-right quarter is a courtyard open to the street.
        vec![
            Position(x, y),
            Position(x + width, y),
            Position(x + width, y + height / 2.0),
            Position(x + width / 2.0, y + height / 2.0),
            Position(x + width / 2.0, y + height),
            Position(x, y + height),
        ]
    } else {
        vec![
            Position(x, y),
            Position(x + width, y),
            Position(x + width, y + height),
            Position(x, y + height),
        ]
    };
    Obstacle { id, vertices }
}

fn city() -> Scenario {
    let obstacles: Vec<Obstacle> = (0..ROWS)
        .flat_map(|row| (0..COLUMNS).map(move |column| (column, row)))
        .zip(1..)
        .map(|((column, row), id)| block(column, row, id))
        .collect();

    let vehicles = [30.0, 80.0, 130.0, 180.0]
        .into_iter()
        .zip(1..)
        .map(|(x, id)| Vehicle::new(id, Position(x, 8.0), 0.25))
        .collect();

    // 20 of the 28 inner crossings, chosen by the hash; values from 50 to 200.
    let mut crossings: Vec<(u64, u32, u32)> = (0..ROWS - 1)
        .flat_map(|row| (0..COLUMNS - 1).map(move |column| (column, row)))
        .map(|(column, row)| (hash(1000 + u64::from(row * COLUMNS + column)), column, row))
        .collect();
    crossings.sort_unstable();
    let mut chosen: Vec<(u32, u32)> = crossings[..20].iter().map(|&(_, c, r)| (c, r)).collect();
    chosen.sort_unstable_by_key(|&(column, row)| (row, column));
    let targets = chosen
        .iter()
        .zip(1..)
        .map(|(&(column, row), id)| {
            Target::new(id, crossing(column, row), 50.0 * f64::from(1 + id % 4))
        })
        .collect();

    // A road block in the vertical street right of cell (3, 1), between two crossings.
    let street_x = crossing(3, 1).0;
    let block_y = ORIGIN.1 + PITCH + 4.0;
    let road_block = Obstacle {
        id: 41,
        vertices: vec![
            Position(street_x - 2.0, block_y),
            Position(street_x + 2.0, block_y),
            Position(street_x + 2.0, block_y + 6.0),
            Position(street_x - 2.0, block_y + 6.0),
        ],
    };
    let at = |time, event| TimedEvent { time, event };
    let events = vec![
        at(40.0, Event::VehicleLost(3)),
        at(100.0, Event::PopUpObstacle(road_block)),
        at(
            120.0,
            Event::PopUpTarget(Target::new(21, Position(crossing(6, 3).0, 145.0), 200.0)),
        ),
        at(150.0, Event::RemoveTarget(chosen.len() as u32 / 2)),
        at(
            200.0,
            Event::VehicleMoved {
                id: 1,
                position: crossing(0, 1),
            },
        ),
        at(300.0, Event::RemoveObstacle(41)),
    ];

    Scenario {
        name: "city-40".into(),
        world: World {
            min: Position(0.0, 0.0),
            max: Position(210.0, 150.0),
        },
        vehicles,
        targets,
        obstacles,
        sam_sites: Vec::new(),
        uncertainty_regions: Vec::new(),
        events,
    }
}

const HEADER: &str = "\
// A grid-like city: 8 x 5 blocks (40 obstacles, none overlapping; some L-shaped), 7 m or wider
// streets, 4 vehicles on the bottom street, 20 targets at street crossings, and a handful of
// events: a vehicle lost, a road block popping up and later cleared, a target found on the
// top street, a target removed, a vehicle moved. Units: metres and seconds.
//
// Generated by `cargo run -p uavplan-mission --example generate_city -- scenarios/city-40.ron`;
// edit the generator, not this file.
";

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path: PathBuf = std::env::args_os()
        .nth(1)
        .ok_or("usage: generate_city OUTPUT.ron")?
        .into();
    let scenario = city();
    if let Err(problems) = scenario.validate() {
        let problems: Vec<String> = problems.iter().map(ToString::to_string).collect();
        return Err(problems.join("\n").into());
    }
    std::fs::write(&path, format!("{HEADER}{}", scenario.to_ron_string()?))?;
    Ok(())
}
