//! A small reader of `scenarios/*.ron` for the benchmarks: the vehicles, every target
//! (those known at the start and those that pop up later), the obstacles and the no-fly SAM
//! sites, in the world's bounds. rhta may not depend on `uavplan-mission` (SPEC "Layers", dev-dependencies too), so
//! this reads just what the task assignment needs and builds the cost map through costmap;
//! SAM discs become the same 16-sided circumscribed polygons `uavplan-mission` uses.

use serde::Deserialize;
use serde::de::IgnoredAny;
use uavplan_costmap::{CostMap, Scene, VisibilityGraph};
use uavplan_geom::{Aabb, Point, Polygon};
use uavplan_rhta::{AfterTarget, DEFAULT_KIND, Problem, TargetSpec, TimeWindow, VehicleSpec};

#[derive(Deserialize)]
struct File {
    world: FileWorld,
    vehicles: Vec<FileVehicle>,
    targets: Vec<FileTarget>,
    #[serde(default)]
    obstacles: Vec<FileObstacle>,
    #[serde(default)]
    sam_sites: Vec<FileSam>,
    #[serde(default)]
    events: Vec<FileTimed>,
}

#[derive(Deserialize)]
struct FileWorld {
    min: (f64, f64),
    max: (f64, f64),
}

#[derive(Deserialize)]
struct FileVehicle {
    id: u32,
    position: (f64, f64),
    speed: f64,
    #[serde(default = "default_kind")]
    kind: String,
    #[serde(default)]
    available_at: f64,
}

fn default_kind() -> String {
    DEFAULT_KIND.to_owned()
}

#[derive(Deserialize)]
struct FileTarget {
    id: u32,
    position: (f64, f64),
    value: f64,
    #[serde(default)]
    kinds: Vec<String>,
    #[serde(default)]
    window: Option<FileWindow>,
    #[serde(default)]
    after: Vec<FileAfter>,
}

#[derive(Deserialize)]
struct FileWindow {
    open: f64,
    close: f64,
}

#[derive(Deserialize)]
struct FileAfter {
    target: u32,
    gap: f64,
}

#[derive(Deserialize)]
struct FileObstacle {
    id: u32,
    vertices: Vec<(f64, f64)>,
}

#[derive(Deserialize)]
struct FileSam {
    id: u32,
    position: (f64, f64),
    radius: f64,
    #[serde(default)]
    risk: Option<FileRisk>,
}

#[derive(Deserialize)]
enum FileRisk {
    NoFly,
    Risk {
        #[allow(dead_code)]
        sigma: f64,
    },
}

#[derive(Deserialize)]
struct FileTimed {
    #[allow(dead_code)]
    time: f64,
    event: FileEvent,
}

#[derive(Deserialize)]
#[allow(dead_code)]
enum FileEvent {
    PopUpTarget(FileTarget),
    PopUpObstacle(IgnoredAny),
    RemoveObstacle(IgnoredAny),
    RemoveTarget(IgnoredAny),
    VehicleLost(IgnoredAny),
    VehicleMoved(IgnoredAny),
}

/// The task-assignment problem of a scenario file, every target known at once.
pub(crate) fn load(path: &str) -> Problem {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let file: File = ron::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut targets = file.targets;
    for timed in file.events {
        if let FileEvent::PopUpTarget(t) = timed.event {
            targets.push(t);
        }
    }
    let point = |p: (f64, f64)| Point::new(p.0, p.1);
    let mut obstacles: Vec<(u32, Polygon)> = file
        .obstacles
        .iter()
        .map(|o| {
            let polygon = Polygon::new(o.vertices.iter().map(|&v| point(v)).collect()).unwrap();
            (o.id, polygon)
        })
        .collect();
    for sam in &file.sam_sites {
        if matches!(sam.risk, Some(FileRisk::Risk { .. })) {
            continue;
        }
        let sides = 16;
        let step = std::f64::consts::TAU / f64::from(sides);
        let circumradius = sam.radius / (step / 2.0).cos();
        let vertices = (0..sides)
            .map(|k| {
                let angle = step * f64::from(k);
                Point::new(
                    sam.position.0 + circumradius * angle.cos(),
                    sam.position.1 + circumradius * angle.sin(),
                )
            })
            .collect();
        obstacles.push((sam.id, Polygon::new(vertices).unwrap()));
    }
    let scene = Scene {
        vehicles: file
            .vehicles
            .iter()
            .map(|v| (v.id, point(v.position)))
            .collect(),
        targets: targets.iter().map(|t| (t.id, point(t.position))).collect(),
        obstacles,
        bounds: Some(Aabb {
            min: point(file.world.min),
            max: point(file.world.max),
        }),
    };
    let costs = CostMap::compute(&VisibilityGraph::build(&scene).unwrap());
    let vehicles = file
        .vehicles
        .into_iter()
        .map(|v| VehicleSpec {
            kind: v.kind,
            available_at: v.available_at,
            ..VehicleSpec::new(v.id, v.speed)
        })
        .collect();
    let targets = targets
        .into_iter()
        .map(|t| TargetSpec {
            id: t.id,
            value: t.value,
            kinds: t.kinds,
            window: t.window.map(|w| TimeWindow {
                open: w.open,
                close: w.close,
            }),
            after: t
                .after
                .into_iter()
                .map(|a| AfterTarget {
                    target: a.target,
                    gap: a.gap,
                })
                .collect(),
        })
        .collect();
    Problem::from_cost_map(&costs, vehicles, targets).unwrap()
}
