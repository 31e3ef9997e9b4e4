//! The examples of `docs/scenario-format.md` are what the code reads: the RON example and its
//! JSON form load, validate and are the same scenario.

use std::path::Path;
use uavplan_mission::Scenario;

/// The code blocks of the document tagged with `language`, in order.
fn code_blocks(language: &str) -> Vec<String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenario-format.md");
    let text = std::fs::read_to_string(path).unwrap();
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in text.lines() {
        match &mut current {
            None if line == format!("```{language}") => current = Some(String::new()),
            Some(_) if line == "```" => blocks.extend(current.take()),
            Some(block) => {
                block.push_str(line);
                block.push('\n');
            }
            None => {}
        }
    }
    blocks
}

#[test]
fn the_example_and_its_json_form_are_the_same_valid_scenario() {
    let ron_example = &code_blocks("ron")[0];
    let json_example = &code_blocks("json")[0];
    let from_ron = Scenario::from_ron_str(ron_example, "example.ron").unwrap();
    let from_json = Scenario::from_json_str(json_example, "example.json").unwrap();
    assert_eq!(from_ron, from_json);
    assert_eq!(from_ron.events.len(), 3);
}

#[test]
fn the_one_vehicle_variant_fails_where_the_document_says() {
    let ron_example = &code_blocks("ron")[0];
    let variant = ron_example
        .lines()
        .filter(|line| !line.contains("(id: 2, position: (90.0, 5.0)"))
        .collect::<Vec<_>>()
        .join("\n")
        .replace("VehicleLost(2)", "VehicleLost(1)");
    let error = Scenario::from_ron_str(&variant, "example.ron").unwrap_err();
    let message = error.to_string();
    assert_eq!(
        message,
        "example.ron:12:5: event 2 at t=40: vehicle 1 is not in the scenario at that time"
    );
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenario-format.md"),
    )
    .unwrap();
    assert!(
        text.contains(&format!("`{message}`")),
        "the document quotes {message}"
    );
}

/// The JSON form of SAM sites, a fragment of an object: set into the example, it loads, and
/// gives one site of each kind.
#[test]
fn the_json_sam_sites_load_as_the_document_says() {
    let blocks = code_blocks("json");
    let fragment = blocks[1].trim_end();
    let text = blocks[0].replacen(
        "  \"events\"",
        &format!("{},\n  \"events\"", fragment.trim_start()),
        1,
    );
    let scenario = Scenario::from_json_str(&text, "sam.json").unwrap();
    let risks: Vec<_> = scenario.sam_sites.iter().map(|s| (s.id, s.risk)).collect();
    assert_eq!(
        risks,
        [
            (7, uavplan_mission::SamRisk::NoFly),
            (8, uavplan_mission::SamRisk::Risk { sigma: 0.4 })
        ]
    );
}
