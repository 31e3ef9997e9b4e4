//! Flies a scenario and prints its replans: `cargo run -p uavplan-mission --example fly -- FILE`.

#![allow(clippy::print_stdout, reason = "an example prints")]

use uavplan_mission::{CostMapMode, MissionOptions, Scenario, run_mission};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).ok_or("usage: fly SCENARIO")?;
    let scenario = Scenario::load(std::path::Path::new(&path))?;
    for mode in [CostMapMode::Incremental, CostMapMode::Scratch] {
        let options = MissionOptions {
            costmap: mode,
            ..MissionOptions::default()
        };
        let report = run_mission(&scenario, &options)?;
        println!("{mode:?}: end {:?} at {:.1}", report.end, report.end_time);
        for replan in &report.replans {
            println!(
                "  t={:7.1} {:40} {:?} vis {:.4} dij {:.4} rhta {:.4} paths {:.5}",
                replan.time,
                replan.trigger,
                replan.assignment,
                replan.seconds.visibility,
                replan.seconds.dijkstra,
                replan.seconds.assignment,
                replan.seconds.paths
            );
        }
        println!(
            "  visited {:?}",
            report
                .visited
                .iter()
                .map(|v| (v.target, v.vehicle))
                .collect::<Vec<_>>()
        );
        println!("  unassigned {:?}", report.unassigned);
    }
    Ok(())
}
