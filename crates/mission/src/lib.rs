//! The BRAIN of uavplan; for now its scenario model (the types a scenario file is made of,
//! loading and saving them as RON or JSON, and their validation) and the replay of a
//! scenario's events on the cost map ([`replay()`]).
//!
//! A scenario is the world rectangle, the team, the targets and obstacles known at the
//! start, and a timeline of events (thesis sec. 2.1-2.3). `docs/scenario-format.md` describes
//! the file format and every validation rule. Loading always validates, and every error names
//! the file, the line and the column:
//!
//! ```
//! use uavplan_mission::{Event, Scenario, ScenarioError};
//!
//! let text = r#"(
//!   name: "example",
//!   world: (min: (0.0, 0.0), max: (100.0, 100.0)),
//!   vehicles: [(id: 1, position: (10.0, 5.0), speed: 0.25)],
//!   targets: [(id: 1, position: (50.0, 80.0), value: 100.0)],
//!   obstacles: [(id: 1, vertices: [(20.0, 20.0), (30.0, 20.0), (30.0, 30.0), (20.0, 30.0)])],
//!   events: [
//!     (time: 12.0, event: VehicleLost(1)),
//!     (time: 30.0, event: PopUpTarget((id: 14, position: (70.0, 60.0), value: 100.0))),
//!   ],
//! )"#;
//! let scenario = Scenario::from_ron_str(text, "example.ron")?;
//! assert!(scenario.validate().is_ok());
//! assert_eq!(scenario.events[0].event, Event::VehicleLost(1));
//!
//! // A target inside the obstacle is reported at the line where the target is written.
//! let bad = text.replace("(50.0, 80.0)", "(25.0, 25.0)");
//! let error = Scenario::from_ron_str(&bad, "bad.ron").unwrap_err();
//! assert_eq!(
//!     error.to_string(),
//!     "bad.ron:5:13: target 1: position (25.0, 25.0) is inside obstacle 1"
//! );
//! # Ok::<(), ScenarioError>(())
//! ```

/// `From` impls that wrap each cause in its variant. The errors of this crate write their
/// causes in their messages, so a variant must not also give its cause as `source()` (whoever
/// prints the chain would read it twice), which thiserror's `#[from]` would do.
macro_rules! from_causes {
    ($error:ty { $($variant:ident($cause:ty)),+ $(,)? }) => {
        $(impl From<$cause> for $error {
            fn from(cause: $cause) -> Self {
                Self::$variant(cause)
            }
        })+
    };
}

mod costmap_input;
mod load;
mod locate;
mod mission_run;
mod picture;
mod replay;
mod rover_run;
mod scenario;
mod search_scenario;
mod uncertainty;
mod validate;

pub use load::{
    Format, ScenarioError, SyntaxError, deserialize, hidden_sibling, utf8_text,
    without_byte_order_mark, write_atomically,
};
pub use locate::TextPosition;
pub use mission_run::{
    Assigner, CostMapMode, Earned, LeftOutReason, LostVehicle, MissionEnd, MissionError,
    MissionOptions, MissionReport, MissionState, PlannedRoute, ReplanRecord, ReplanSeconds,
    Trajectory, UnassignedTarget, Visit, run_mission, start_assignment_problem,
};
pub use picture::{
    PanelOptions, label_half_width, label_spot, sigma_opacity, timing_svg, trajectory_svg,
    trajectory_svg_with, xml_escape,
};
pub use replay::{PhaseSeconds, Replan, ReplayError, ReplayReport, ReplayStep, replay};
pub use rover_run::{
    DEFAULT_MIN_TURN_RADIUS, ESTIMATE_SLACK, LinkStats, MAX_DRIVE_CYCLES, ObstacleApproach,
    PIONEER_SIP_PERIOD, RegionCrossing, RegionKind, RoverDrive, RoverLink, RoverPlan,
    RoverRunError, RoverRunOptions, RoverRunReport, ServerStats, ServerTiming, lab_positioning,
    plan_rover_route, run_rover,
};
pub use scenario::{
    AfterTarget, DEFAULT_VEHICLE_KIND, Event, Obstacle, Position, SamRisk, SamSite, Scenario,
    Target, TimeWindow, TimedEvent, UncertaintyRegion, Vehicle, World,
};
pub use search_scenario::{SearchPart, SearchProblem, SearchScenario, SearchScenarioError};
pub use uncertainty::{MAX_SIGMA, UncertaintyField};
pub use validate::{EntityRef, MAX_COORDINATE, MAX_TIME, MIN_SPEED, ScenarioProblem};
