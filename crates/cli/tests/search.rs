//! End-to-end tests of `uavplan search`: option bounds, `--out` and what a bad path says.

mod common;

use common::*;

const SEARCH: &str = "scenarios/search/fig4-5.ron";

/// A fresh directory under the system's temporary one, for `name`.
fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("uavplan-search-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// `--steps` took any number though a file's `steps` must be in 1..=1000000.
#[test]
fn steps_are_bounded_as_in_a_scenario_file() {
    for value in ["1000001", "0", "-1", "99999999999999999999"] {
        let out = uavplan(&["search", SEARCH, "--steps", value]);
        assert_eq!(out.status.code(), Some(2), "{value}: {}", stderr(&out));
        assert_eq!(
            stderr(&out).lines().next().unwrap(),
            format!(
                "error: invalid value '{value}' for '--steps <STEPS>': must be a whole number \
                 from 1 to 1000000"
            )
        );
    }
    // 1000000 is a value: the heat map past it is what is refused, before the run.
    let dir = scratch("bound");
    let out = uavplan(&[
        "search",
        SEARCH,
        "--steps",
        "1000000",
        "--heatmaps",
        "1000001",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).starts_with(
            "error: --heatmaps asks for step 1000001, but --steps 1000000 ends the run at step \
             1000000\n"
        ),
        "{}",
        stderr(&out)
    );
}

/// `--heatmaps` past the end exited 1, where a bad option value exits 2. Past `--steps` it is
/// now a usage error; past the file's own steps, known only once it is read, it stays exit 1.
#[test]
fn a_heat_map_past_steps_is_a_usage_error() {
    let dir = scratch("past");
    let out_dir = dir.to_str().unwrap();
    let out = uavplan(&[
        "search",
        SEARCH,
        "--steps",
        "20",
        "--heatmaps",
        "5,100",
        "--out",
        out_dir,
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stdout(&out).is_empty());
    assert!(
        stderr(&out).starts_with(
            "error: --heatmaps asks for step 100, but --steps 20 ends the run at step 20\n\n\
             Usage: uavplan search "
        ),
        "{}",
        stderr(&out)
    );
    let out = uavplan(&["search", SEARCH, "--heatmaps", "501", "--out", out_dir]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        stderr(&out),
        format!(
            "error: --heatmaps asks for step 501, but the run ends at step 500 (the steps of \
             {SEARCH})\n"
        )
    );
    assert!(!dir.exists(), "nothing is written");
    let help = stdout(&uavplan(&["search", "--help"]));
    assert!(help.contains("known only once the file is read"), "{help}");
}

/// With `DIR/animation.svg` a directory, `--out DIR` wrote three heat maps, then failed and
/// printed nothing else. Now it fails before the run and writes nothing.
#[test]
fn out_checks_every_destination_before_writing_any() {
    let dir = scratch("blocked");
    std::fs::create_dir_all(dir.join("animation.svg")).unwrap();
    let out_dir = dir.to_str().unwrap();
    let out = uavplan(&["search", SEARCH, "--steps", "12", "--out", out_dir]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        stderr(&out),
        format!(
            "error: cannot write {}: it is a directory\n",
            dir.join("animation.svg").display()
        )
    );
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["animation.svg"], "no heat map was written");

    // A file where the directory should be.
    let file = dir.join("animation.svg/plain");
    std::fs::write(&file, "x").unwrap();
    let out = uavplan(&[
        "search",
        SEARCH,
        "--steps",
        "3",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        stderr(&out),
        format!("error: --out {}: not a directory\n", file.display())
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--out` said nothing of what it wrote.
#[test]
fn out_says_what_it_wrote_in_one_line() {
    let dir = scratch("wrote");
    let out_dir = dir.to_str().unwrap();
    let out = uavplan(&[
        "search", SEARCH, "--steps", "12", "--out", out_dir, "--format", "json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(
        stderr(&out),
        format!(
            "note: wrote 4 pictures to {out_dir}: heatmap-0.svg, heatmap-6.svg, \
             heatmap-12.svg, animation.svg\n"
        )
    );
    // stdout is the document alone.
    let doc: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(doc["steps"].as_array().unwrap().len(), 13);
    for name in [
        "heatmap-0.svg",
        "heatmap-6.svg",
        "heatmap-12.svg",
        "animation.svg",
    ] {
        assert!(dir.join(name).is_file(), "{name}");
    }
    // The start and the middle of one step are the same heat map, written once; the first
    // run's later ones go.
    let out = uavplan(&["search", SEARCH, "--steps", "1", "--out", out_dir]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(
        stderr(&out),
        format!(
            "note: wrote 3 pictures to {out_dir}: heatmap-0.svg, heatmap-1.svg, animation.svg\n\
             note: removed 2 heat maps of an earlier run from {out_dir}: heatmap-6.svg, \
             heatmap-12.svg\n"
        )
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `search /tmp/dir` said "unknown scenario format".
#[test]
fn a_directory_is_named_as_one() {
    let dir = scratch("directory");
    std::fs::create_dir_all(&dir).unwrap();
    let out = uavplan(&["search", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        stderr(&out),
        format!(
            "error: {}: is a directory, not a scenario file (.ron or .json)\n",
            dir.display()
        )
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A second, shorter run into the same `--out` left the first run's later heat maps beside
/// its own: they are removed, with a note, as `run` removes an earlier run's replans.
#[test]
fn out_into_an_earlier_runs_folder_leaves_only_this_runs_heat_maps() {
    let dir = scratch("earlier");
    let out_dir = dir.to_str().unwrap();
    let search = |steps: &str| uavplan(&["search", SEARCH, "--steps", steps, "--out", out_dir]);
    assert!(search("10").status.success());
    std::fs::write(dir.join("heatmap-07.svg"), "not ours").unwrap();
    let second = search("4");
    assert!(second.status.success(), "{}", stderr(&second));
    assert!(
        stderr(&second).contains("removed 2 heat maps of an earlier run from"),
        "{}",
        stderr(&second)
    );
    assert_eq!(
        names_in(&dir),
        [
            "animation.svg",
            "heatmap-0.svg",
            "heatmap-07.svg",
            "heatmap-2.svg",
            "heatmap-4.svg"
        ]
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
