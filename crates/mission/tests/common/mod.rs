//! Helpers shared by the mission crate's integration tests.

use std::path::Path;

use uavplan_mission::Scenario;

/// A scenario of the workspace's `scenarios/` folder, loaded and validated.
pub(crate) fn shipped(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name);
    Scenario::load(&path).unwrap()
}
