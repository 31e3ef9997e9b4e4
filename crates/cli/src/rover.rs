//! `uavplan rover`: the rover experiment of thesis sec. 5.2 (Fig. 5-5). Plans with ARSP on a
//! scenario's uncertain visibility graph, drives a rover along the path (the simulated robot
//! server over loopback TCP by default, the simulated rover in process, or a Pioneer-class
//! robot or simulator at a TCP address), and prints the route, its length and variance and the
//! tracking error; with `--out`, writes a picture of the run (`rover.svg`).

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use serde::Serialize;
use uavplan_mission::{
    DEFAULT_MIN_TURN_RADIUS, LinkStats, ObstacleApproach, Position, RegionCrossing, RoverLink,
    RoverRunOptions, RoverRunReport, Scenario, label_half_width, label_spot, run_rover,
    sigma_opacity, xml_escape,
};

use uavplan_geom::Polygon;

use crate::Format;
use crate::output::count;

/// The arguments of `uavplan rover`.
#[derive(Debug, clap::Args)]
pub struct RoverArgs {
    /// The scenario (.ron or .json): one vehicle (the start), one target (the goal), and
    /// uncertainty regions (e.g. scenarios/fig5-5.ron).
    pub scenario: PathBuf,
    /// ARSP's weight on variance: the path minimises length + alpha * variance (sec. 3.5).
    #[arg(
        long,
        allow_negative_numbers = true,
        value_parser = crate::option_value::non_negative_number
    )]
    pub alpha: f64,
    /// The rover: `sim` (the simulated robot server over loopback TCP), `in-process` (the
    /// simulated rover, no TCP), or `tcp://HOST:PORT` (a Pioneer-class robot or MobileSim).
    #[arg(long, default_value = "sim", value_parser = parse_link, value_name = "LINK")]
    pub link: RoverLink,
    /// Seed of the positioning sensor's noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The rover's minimum turning radius, metres.
    #[arg(
        long,
        default_value_t = DEFAULT_MIN_TURN_RADIUS,
        value_name = "METRES",
        allow_negative_numbers = true,
        value_parser = crate::option_value::positive_number
    )]
    pub turn_radius: f64,
    /// How far the rover's centre keeps from every obstacle, metres: the planner plans round
    /// the obstacles grown by it (0, the thesis's plan, touches their corners).
    #[arg(
        long,
        default_value_t = 0.0,
        value_name = "METRES",
        allow_negative_numbers = true,
        value_parser = crate::option_value::non_negative_number
    )]
    pub clearance: f64,
    /// How long to wait for the robot (connection, handshake, each pose), seconds.
    #[arg(
        long,
        default_value_t = 1.0,
        value_name = "SECONDS",
        allow_negative_numbers = true,
        value_parser = crate::option_value::seconds
    )]
    pub timeout: f64,
    /// Write a picture of the run, `rover.svg`, into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

/// Parses `--link`: `sim`, `in-process` or `tcp://HOST:PORT`.
pub fn parse_link(text: &str) -> Result<RoverLink, String> {
    match text {
        "sim" => Ok(RoverLink::SimulatedServer),
        "in-process" => Ok(RoverLink::InProcess),
        _ => {
            let address = text.strip_prefix("tcp://").ok_or_else(|| {
                format!("`{text}`: expected `sim`, `in-process` or `tcp://HOST:PORT`")
            })?;
            match address.rsplit_once(':') {
                Some((host, port)) if !host.is_empty() && port.parse::<u16>().is_ok() => {
                    Ok(RoverLink::Tcp(address.to_owned()))
                }
                _ => Err(format!(
                    "`{text}`: expected tcp://HOST:PORT with a port number in 0-65535"
                )),
            }
        }
    }
}

/// `uavplan rover --format json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RoverDoc {
    /// The scenario's name.
    pub scenario: String,
    /// The alpha planned with.
    pub alpha: f64,
    /// The clearance planned with, metres.
    pub clearance: f64,
    /// `sim`, `in-process` or `tcp://HOST:PORT`.
    pub link: String,
    /// The planned waypoints, `[x, y]`, start first.
    pub path: Vec<Position>,
    /// The path's length, metres.
    pub length: f64,
    /// ARSP's mean cost of the path.
    pub mean: f64,
    /// ARSP's cost variance of the path.
    pub variance: f64,
    /// ARSP's objective, mean + alpha * variance.
    pub objective: f64,
    /// The path's index among ARSP's distinct routes over alpha, by length (0: shortest).
    pub route_index: usize,
    /// How many distinct routes there are.
    pub route_count: usize,
    /// The uncertainty regions the path crosses.
    pub regions: Vec<RegionCrossing>,
    /// The largest cross-track error of the drive, metres.
    pub max_cross_track: f64,
    /// The mean cross-track error, metres.
    pub mean_cross_track: f64,
    /// The largest distance between the filter's estimate and the true position, metres.
    pub max_estimate_error: f64,
    /// Control cycles.
    pub cycles: usize,
    /// Robot seconds driven.
    pub duration: f64,
    /// Distance from the end of the drive to the goal, metres.
    pub distance_to_goal: f64,
    /// The obstacle the drive came nearest, `{"id": ID, "distance": D}` (D negative: it
    /// entered the obstacle that deep); null without obstacles.
    pub closest_obstacle: Option<ObstacleApproach>,
    /// The driven trajectory, `[x, y]`, one point per control cycle.
    pub trajectory: Vec<Position>,
    /// What went over the link.
    pub link_stats: LinkStats,
}

impl RoverDoc {
    /// The document of a run.
    pub fn of(report: &RoverRunReport) -> RoverDoc {
        let (plan, drive) = (&report.plan, &report.drive);
        RoverDoc {
            scenario: report.scenario.clone(),
            alpha: plan.alpha,
            clearance: plan.clearance,
            link: report.link.link.clone(),
            path: plan.waypoints.clone(),
            length: plan.length,
            mean: plan.mean,
            variance: plan.variance,
            objective: plan.objective,
            route_index: plan.route_index,
            route_count: plan.route_count,
            regions: plan.regions.clone(),
            max_cross_track: drive.max_cross_track,
            mean_cross_track: drive.mean_cross_track,
            max_estimate_error: drive.max_estimate_error,
            cycles: drive.cycles,
            duration: drive.duration,
            distance_to_goal: drive.distance_to_goal,
            closest_obstacle: drive.closest_obstacle,
            trajectory: drive.trajectory.clone(),
            link_stats: report.link.clone(),
        }
    }
}

/// The text form of a run.
pub fn rover_text(report: &RoverRunReport) -> String {
    let (plan, drive, link) = (&report.plan, &report.drive, &report.link);
    let mut text = String::new();
    let _ = write!(text, "{}: alpha {}", report.scenario, plan.alpha);
    if plan.clearance > 0.0 {
        let _ = write!(text, ", clearance {} m", plan.clearance);
    }
    let _ = writeln!(text, ", link {}", link.link);
    let waypoints: Vec<String> = plan
        .waypoints
        .iter()
        .map(|p| format!("({:.3}, {:.3})", p.0, p.1))
        .collect();
    let _ = writeln!(
        text,
        "route {} of {} (by length): {}",
        plan.route_index + 1,
        plan.route_count,
        waypoints.join(" -> ")
    );
    let _ = writeln!(
        text,
        "length {:.3} m  mean {:.3}  variance {:.3}  objective {:.3}",
        plan.length, plan.mean, plan.variance, plan.objective
    );
    for region in &plan.regions {
        let _ = writeln!(
            text,
            "{} {} (sigma {}): {:.3} m inside",
            region.kind, region.id, region.sigma, region.length_inside
        );
    }
    let _ = writeln!(
        text,
        "drive: {}, {:.1} s, {:.3} m driven, stopped {:.3} m from the goal",
        count(drive.cycles, "cycle"),
        drive.duration,
        drive.driven_length,
        drive.distance_to_goal
    );
    let _ = writeln!(
        text,
        "cross-track error: max {:.3} m, mean {:.3} m; filter error max {:.2} mm",
        drive.max_cross_track,
        drive.mean_cross_track,
        drive.max_estimate_error * 1e3
    );
    if let Some(closest) = drive.closest_obstacle {
        let _ = if closest.distance < 0.0 && -closest.distance < 0.0005 {
            // It would read "went 0.000 m into it".
            writeln!(
                text,
                "obstacle {}: the drive went less than 0.001 m into it",
                closest.id
            )
        } else if closest.distance < 0.0 {
            writeln!(
                text,
                "obstacle {}: the drive went {:.3} m into it",
                closest.id, -closest.distance
            )
        } else {
            writeln!(
                text,
                "obstacle {}: the drive came within {:.3} m of it, the nearest",
                closest.id, closest.distance
            )
        };
    }
    let _ = write!(
        text,
        "link: {}, {}, {}",
        count(link.poses, "pose"),
        count(link.fixes, "fix"),
        count(link.dropouts, "dropout")
    );
    if !link.robot_identity.is_empty() {
        let _ = write!(
            text,
            "; robot {}; {}, {} bad, {}, {} malformed",
            link.robot_identity.join(" "),
            count(link.frames, "frame"),
            link.bad_frames,
            count(link.garbage_bytes, "garbage byte"),
            link.malformed_packets
        );
    }
    if let Some(server) = &link.server {
        let _ = write!(
            text,
            "; server sent {}, got {}{}",
            count(server.sips_sent, "packet"),
            count(server.commands, "command"),
            if server.closed_by_client {
                ", closed by the client"
            } else {
                ""
            }
        );
    }
    text.push('\n');
    text
}

/// Pixels per metre and the margin of [`scenario_svg`].
struct Frame {
    scale: f64,
    min: (f64, f64),
    max_y: f64,
}

impl Frame {
    fn point(&self, p: Position) -> (f64, f64) {
        (
            (p.0 - self.min.0) * self.scale,
            (self.max_y - p.1) * self.scale,
        )
    }

    fn points(&self, points: &[Position]) -> String {
        points
            .iter()
            .map(|&p| {
                let (x, y) = self.point(p);
                format!("{x:.1},{y:.1}")
            })
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// The width and height, in pixels, of [`scenario_svg`]'s documents for `scenario` at
/// `width` pixels wide, with or without the legend.
pub fn scenario_svg_size(scenario: &Scenario, width: f64, legend: bool) -> (f64, f64) {
    let world = scenario.world;
    let (w, h) = (world.max.0 - world.min.0, world.max.1 - world.min.1);
    (width, width / w * h + header(legend))
}

/// Room above the world in [`scenario_svg`]: the title, and the legend's line.
fn header(legend: bool) -> f64 {
    if legend { 46.0 } else { 28.0 }
}

/// A picture of a rover scenario, `width` pixels wide, as a standalone SVG document: the
/// obstacles and no-fly SAM sites (grey), the uncertainty regions and risk SAM sites shaded
/// by sigma (the darker, the more uncertain) with each sigma written where no obstacle
/// covers it, the start (green) and the
/// goal (red); with a run, its planned path (blue) and the driven trajectory (black). With
/// `legend`, a line under the title says what is drawn (a figure of several panels says it
/// once, in its own title).
pub fn scenario_svg(
    scenario: &Scenario,
    run: Option<&RoverRunReport>,
    title: &str,
    width: f64,
    legend: bool,
) -> String {
    let world = scenario.world;
    let frame = Frame {
        scale: width / (world.max.0 - world.min.0),
        min: (world.min.0, world.min.1),
        max_y: world.max.1,
    };
    let (_, height) = scenario_svg_size(scenario, width, legend);
    let header = header(legend);
    let mut svg = format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}"><title>{title}</title><rect width="100%" height="100%" fill="#ffffff"/><text x="4" y="18" font-family="sans-serif" font-size="14">{title}</text>"##,
        title = xml_escape(title),
    );
    if legend {
        let _ = write!(
            svg,
            r##"<text x="4" y="37" font-family="sans-serif" font-size="11" fill="#404040">{}{}green: start; red: goal; &#963;: sd of cost per metre</text>"##,
            if run.is_some() {
                "blue dashed: planned path; black: driven; "
            } else {
                ""
            },
            match run {
                Some(run) if run.plan.clearance > 0.0 => "grey dashed: clearance; ",
                _ => "",
            }
        );
    }
    let floor_box = format!(
        r#"x="0" y="0" width="{width:.1}" height="{:.1}""#,
        height - header
    );
    let _ = write!(
        svg,
        r##"<g transform="translate(0,{header})"><rect {floor_box} fill="none" stroke="#000000"/>"##
    );
    // Areas may reach past the world's border: drawn within it, as the rover sees them.
    let _ = write!(
        svg,
        r##"<clipPath id="floor-clip"><rect {floor_box}/></clipPath><g clip-path="url(#floor-clip)">"##
    );
    // What the planner sees: the uncertainty regions and the risk SAM sites (each a region of
    // its sigma), the obstacles and the no-fly SAM sites (each an obstacle).
    let regions = scenario.uncertain_areas();
    let obstacles = scenario.keep_out_areas();
    let max_sigma = regions.iter().map(|r| r.1).fold(0.0, f64::max);
    for (vertices, sigma) in &regions {
        let _ = write!(
            svg,
            r##"<polygon points="{}" fill="#d55e00" fill-opacity="{:.2}" stroke="#d55e00"/>"##,
            frame.points(vertices),
            sigma_opacity(*sigma, max_sigma)
        );
    }
    for vertices in &obstacles {
        let _ = write!(
            svg,
            r##"<polygon points="{}" fill="#606060" stroke="#303030"/>"##,
            frame.points(vertices)
        );
    }
    // The obstacles as the planner saw them, grown by the run's clearance.
    let clearance = run.map_or(0.0, |run| run.plan.clearance);
    if clearance > 0.0 {
        for vertices in &obstacles {
            let grown = Polygon::new(vertices.iter().map(Position::point).collect())
                .ok()
                .and_then(|polygon| polygon.grown(clearance).ok());
            // The run grew every obstacle, so there is always one.
            if let Some(grown) = grown {
                let outline: Vec<Position> = grown
                    .vertices()
                    .iter()
                    .map(|p| Position(p.x, p.y))
                    .collect();
                let _ = write!(
                    svg,
                    r##"<polygon points="{}" fill="none" stroke="#303030" stroke-dasharray="4 3"/>"##,
                    frame.points(&outline)
                );
            }
        }
    }
    svg.push_str("</g>");
    // Each region's sigma where no obstacle hides it, in the world, over the obstacles.
    let outside = scenario.world.surround();
    let keep_out: Vec<&[Position]> = obstacles
        .iter()
        .chain(&outside)
        .map(Vec::as_slice)
        .collect();
    for (vertices, sigma) in &regions {
        let label = format!("&#963;={sigma}");
        let half_width = label_half_width(&label, 12.0) / frame.scale;
        let (x, y) = frame.point(label_spot(vertices, &keep_out, half_width));
        let _ = write!(
            svg,
            r##"<text x="{x:.1}" y="{:.1}" font-family="sans-serif" font-size="12" text-anchor="middle">{label}</text>"##,
            y + 4.0,
        );
    }
    if let Some(run) = run {
        let _ = write!(
            svg,
            r##"<polyline points="{}" fill="none" stroke="#0072b2" stroke-width="3" stroke-dasharray="8 4"/><polyline points="{}" fill="none" stroke="#000000" stroke-width="1.5"/>"##,
            frame.points(&run.plan.waypoints),
            frame.points(&run.drive.trajectory)
        );
    }
    for vehicle in &scenario.vehicles {
        let (x, y) = frame.point(vehicle.position);
        let _ = write!(
            svg,
            r##"<circle cx="{x:.1}" cy="{y:.1}" r="6" fill="#009e73"/>"##
        );
    }
    for target in &scenario.targets {
        let (x, y) = frame.point(target.position);
        let _ = write!(
            svg,
            r##"<rect x="{:.1}" y="{:.1}" width="12" height="12" fill="#cc0000"/>"##,
            x - 6.0,
            y - 6.0
        );
    }
    svg.push_str("</g></svg>\n");
    svg
}

/// Runs `uavplan rover`.
pub fn run(args: &RoverArgs) -> Result<ExitCode> {
    let scenario = crate::load(&args.scenario)?;
    let timeout = crate::seconds_option("timeout", args.timeout)?;
    let mut options = RoverRunOptions::new(args.alpha, args.link.clone());
    options.seed = args.seed;
    options.min_turn_radius = args.turn_radius;
    options.clearance = args.clearance;
    options.link_config.timeout = timeout;
    // An --out that cannot take the picture is said before the drive, not after it.
    if let Some(directory) = &args.out {
        crate::check_out_directory(directory, &["rover.svg".to_owned()])?;
    }
    let report =
        run_rover(&scenario, &options).with_context(|| args.scenario.display().to_string())?;
    // The result first: the drive is done whatever happens to its picture.
    match args.format {
        Format::Json => crate::print_json(&RoverDoc::of(&report))?,
        Format::Text => crate::print_text(&rover_text(&report))?,
    }
    if let Some(directory) = &args.out {
        let clearance = if report.plan.clearance > 0.0 {
            format!(", clearance {} m", report.plan.clearance)
        } else {
            String::new()
        };
        let title = format!(
            "{}: alpha = {}{clearance} (route {} of {}, length {:.2} m, variance {:.2})",
            report.scenario,
            report.plan.alpha,
            report.plan.route_index + 1,
            report.plan.route_count,
            report.plan.length,
            report.plan.variance
        );
        let svg = scenario_svg(&scenario, Some(&report), &title, 720.0, true);
        crate::write_out_files(directory, &[("rover.svg".to_owned(), svg)])?;
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The planner takes a no-fly SAM site for an obstacle and a risk site for a region of
    /// its sigma: the picture draws them so, each sigma over the obstacles.
    #[test]
    fn sam_sites_are_drawn_as_the_planner_sees_them() {
        let scenario = Scenario::from_ron_str(
            r#"(
              name: "rover with SAM sites",
              world: (min: (0.0, 0.0), max: (6.0, 8.0)),
              vehicles: [(id: 1, position: (1.0, 0.8), speed: 0.25, kind: "rover")],
              targets: [(id: 1, position: (4.0, 7.4), value: 100.0)],
              obstacles: [(id: 1, vertices: [(2.0, 3.0), (3.0, 3.0), (3.0, 4.0)])],
              uncertainty_regions: [
                (id: 1, vertices: [(0.5, 5.0), (1.5, 5.0), (1.5, 6.0), (0.5, 6.0)], sigma: 0.3),
              ],
              sam_sites: [
                (id: 2, position: (4.5, 2.0), radius: 0.5),
                (id: 3, position: (4.5, 5.0), radius: 0.6, risk: Risk(sigma: 0.2)),
              ],
            )"#,
            "sam.ron",
        )
        .unwrap();
        let svg = scenario_svg(&scenario, None, "sam", 600.0, true);
        // The region and the risk site shaded, the obstacle and the no-fly site grey.
        assert_eq!(svg.matches("<polygon").count(), 4);
        assert_eq!(svg.matches("fill=\"#d55e00\"").count(), 2);
        assert_eq!(svg.matches("fill=\"#606060\"").count(), 2);
        // Shaded as every picture shades a sigma (`sigma_opacity`): the region's 0.3, the
        // largest, 0.12 + 0.38; the risk site's 0.2, 0.12 + 0.38 x 2/3.
        assert!(svg.contains("fill-opacity=\"0.50\""), "{svg}");
        assert!(svg.contains("fill-opacity=\"0.37\""), "{svg}");
        let last_obstacle = svg.rfind("fill=\"#606060\"").unwrap();
        for sigma in ["&#963;=0.3<", "&#963;=0.2<"] {
            assert!(svg.find(sigma).expect(sigma) > last_obstacle, "{sigma}");
        }
    }

    #[test]
    fn links_parse_and_bad_links_are_named() {
        assert_eq!(parse_link("sim"), Ok(RoverLink::SimulatedServer));
        assert_eq!(parse_link("in-process"), Ok(RoverLink::InProcess));
        assert_eq!(
            parse_link("tcp://localhost:8101"),
            Ok(RoverLink::Tcp("localhost:8101".to_owned()))
        );
        assert_eq!(
            parse_link("tcp://[::1]:8101"),
            Ok(RoverLink::Tcp("[::1]:8101".to_owned()))
        );
        for bad in [
            "serial",
            "tcp://host",
            "tcp://:8101",
            "tcp://host:99999",
            "",
        ] {
            let error = parse_link(bad).unwrap_err();
            assert!(error.contains(&format!("`{bad}`")), "{error}");
        }
    }
}
