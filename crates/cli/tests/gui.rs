//! End-to-end tests of `uavplan gui`'s options: what `--listen` and `--dir` take and say.

mod common;

use std::io::{BufRead as _, BufReader};
use std::process::{Command, Stdio};

use common::*;

/// The warning of an address other machines can reach names the port the system chose for
/// port 0, as the line to open does (it said "listening on 0.0.0.0:0").
#[test]
fn the_warning_of_an_open_address_names_the_bound_port() {
    let (line, output) = first_line_of_gui("0.0.0.0:0");
    let port = line
        .strip_prefix("uavplan gui: open http://0.0.0.0:")
        .and_then(|rest| rest.split('/').next())
        .unwrap_or_else(|| panic!("{line}"));
    assert_ne!(port, "0");
    assert!(
        stderr(&output).starts_with(&format!("warning: listening on 0.0.0.0:{port}, which")),
        "{}",
        stderr(&output)
    );
}

/// The first line `uavplan gui --listen ADDRESS` prints, and its output once stopped (the
/// server runs until stopped: this stops it after that line).
fn first_line_of_gui(address: &str) -> (String, std::process::Output) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_uavplan"))
        .args(["gui", "--listen", address])
        .current_dir(root())
        .env_remove("RUST_LOG")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let mut line = String::new();
    let read = BufReader::new(child.stdout.take().expect("piped")).read_line(&mut line);
    child.kill().expect("the server is still running");
    let output = child.wait_with_output().expect("the server ends");
    assert!(read.is_ok(), "{}", stderr(&output));
    (line, output)
}

/// `gui --listen localhost:8080` was refused ("invalid socket address syntax").
#[test]
fn listen_takes_a_host_name() {
    let (line, output) = first_line_of_gui("localhost:0");
    assert!(
        line.starts_with("uavplan gui: open http://127.0.0.1:"),
        "{line}{}",
        stderr(&output)
    );

    for (value, says) in [
        ("localhost", "cannot resolve it ("),
        ("no-such-host.invalid:8080", "cannot resolve it ("),
    ] {
        let out = uavplan(&["gui", "--listen", value]);
        assert_eq!(out.status.code(), Some(2), "{value}");
        let first = stderr(&out).lines().next().unwrap_or_default().to_owned();
        assert!(
            first.starts_with(&format!(
                "error: invalid value '{value}' for '--listen <ADDR>': {says}"
            )) && first.ends_with(
                "use an IP address and port such as 127.0.0.1:8080, or a host name and port \
                 such as localhost:8080"
            ),
            "{first}"
        );
    }
}

/// `gui` where there is no `scenarios/` said "scenarios: not a folder of scenarios".
#[test]
fn a_missing_folder_is_named_and_the_default_is_explained() {
    let dir = std::env::temp_dir().join(format!("uavplan-gui-nowhere-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_uavplan"))
        .args(["gui", "--listen", "127.0.0.1:0"])
        .current_dir(&dir)
        .env_remove("RUST_LOG")
        .output()
        .expect("the binary runs");
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        stderr(&out),
        "error: scenarios: no such folder of scenarios: `scenarios` is the default of --dir, \
         the repository's folder of scenarios; run `uavplan gui` in the repository's root, or \
         give --dir DIR\n"
    );
    let out = uavplan(&["gui", "--dir", "no/such/folder", "--listen", "127.0.0.1:0"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        stderr(&out),
        "error: no/such/folder: no such folder of scenarios\n"
    );
    let out = uavplan(&["gui", "--dir", "README.md", "--listen", "127.0.0.1:0"]);
    assert_eq!(
        stderr(&out),
        "error: README.md: not a folder of scenarios but a file\n"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
