//! A scenario file with a typo anywhere, ASCII or not: loading it never panics, and a parse
//! error points into the file, at a line and column (in characters) that exist.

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
        let boundary = |mut i: usize| {
            i = i.min(text.len());
            while !text.is_char_boundary(i) {
                i -= 1;
            }
            i
        };
        let at = boundary(self.at);
        let end = boundary(at + self.length);
        format!("{}{}{}", &text[..at], self.with, &text[end..])
    }
}

/// What a typist's slip puts in: brackets, separators, parts of numbers and names, and a few
/// characters of more than one byte.
fn typo() -> impl Strategy<Value = Typo> {
    let piece = prop_oneof![
        Just(String::new()),
        prop::sample::select(vec![
            "(", ")", "[", "]", ",", ":", ".", "-", "+", "_", "e", "u8", "i", "0", "9", "1.5", "x",
            "Some", "\"", "//", "/*", " ", "\n", "\u{e9}", "\u{b5}", "\u{201c}",
        ])
        .prop_map(str::to_owned),
    ];
    (0..SHIPPED.len(), 0usize..4, piece).prop_map(|(at, length, with)| Typo { at, length, with })
}

proptest! {
    #[test]
    fn a_typo_gives_an_error_inside_the_file(typos in prop::collection::vec(typo(), 1..3)) {
        let text = typos.iter().fold(SHIPPED.to_owned(), |text, typo| typo.apply(&text));
        match Scenario::parse(&text, Format::Ron, Path::new("typo.ron")) {
            Err(ScenarioError::Parse { line, column, ref message, .. }) => {
                let lines: Vec<&str> = text.split('\n').collect();
                prop_assert!((1..=lines.len()).contains(&line), "line {line} of {}", lines.len());
                // Columns count characters (a typo may be `\u{201c}`, three bytes).
                let width = lines[line - 1].chars().count();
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
