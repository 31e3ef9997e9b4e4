//! A scenario file with a typo anywhere: loading it never panics, and a parse error points
//! into the file, at a line and column that exist.

use proptest::prelude::*;
use std::path::Path;
use uavplan_mission::{Format, Scenario, ScenarioError};

/// A shipped scenario with every kind of field: timing constraints, SAM sites, events.
const SHIPPED: &str = include_str!("../../../scenarios/fig5-4.ron");

/// One typo: `length` characters from `at` replaced by `with`.
#[derive(Clone, Debug)]
struct Typo {
    at: usize,
    length: usize,
    with: String,
}

impl Typo {
    fn apply(&self, text: &str) -> String {
        let at = self.at.min(text.len());
        let end = (at + self.length).min(text.len());
        format!("{}{}{}", &text[..at], self.with, &text[end..])
    }
}

/// What a typist's slip puts in: brackets, separators, parts of numbers and names.
fn typo() -> impl Strategy<Value = Typo> {
    let piece = prop_oneof![
        Just(String::new()),
        prop::sample::select(vec![
            "(", ")", "[", "]", ",", ":", ".", "-", "+", "_", "e", "u8", "i", "0", "9", "1.5", "x",
            "Some", "\"", "//", "/*", " ", "\n",
        ])
        .prop_map(str::to_owned),
    ];
    (0..SHIPPED.len(), 0usize..4, piece).prop_map(|(at, length, with)| Typo { at, length, with })
}

proptest! {
    #[test]
    fn a_typo_gives_an_error_inside_the_file(typos in prop::collection::vec(typo(), 1..3)) {
        let text = typos.iter().fold(SHIPPED.to_owned(), |text, typo| typo.apply(&text));
        // The shipped file is ASCII and so is every typo: every byte is a character.
        prop_assert!(text.is_ascii());
        match Scenario::parse(&text, Format::Ron, Path::new("typo.ron")) {
            Err(ScenarioError::Parse { line, column, ref message, .. }) => {
                let lines: Vec<&str> = text.split('\n').collect();
                prop_assert!((1..=lines.len()).contains(&line), "line {line} of {}", lines.len());
                let width = lines[line - 1].len();
                prop_assert!(
                    (1..=width + 1).contains(&column),
                    "column {column} of a line of {width}: {message}"
                );
                prop_assert!(!message.is_empty());
            }
            // A typo that still parses, or is caught by validation, or changes nothing.
            Err(ScenarioError::Invalid { .. }) | Ok(_) => {}
            Err(other) => prop_assert!(false, "unexpected error: {other}"),
        }
    }
}
