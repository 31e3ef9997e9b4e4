//! Running child processes: the workspace root, the `cargo` to call, and printing each command
//! before it runs.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, ExitStatus};

use anyhow::{Context as _, Result, bail};

/// The workspace root: the parent of xtask's own manifest directory.
pub(crate) fn workspace_root() -> PathBuf {
    let xtask_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    xtask_dir.parent().unwrap_or(xtask_dir).to_path_buf()
}

/// A `cargo` command: the cargo that runs xtask (`$CARGO`), else `cargo` from `PATH`.
pub(crate) fn cargo() -> Command {
    let program = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    Command::new(program)
}

/// How a command looks when typed: program file name, then the arguments, with the environment
/// variables it sets in front.
pub(crate) fn display(command: &Command) -> String {
    let mut words = Vec::new();
    for (key, value) in command.get_envs() {
        if let Some(value) = value {
            words.push(format!(
                "{}={}",
                key.to_string_lossy(),
                quote(&value.to_string_lossy())
            ));
        }
    }
    let program = Path::new(command.get_program())
        .file_name()
        .unwrap_or_else(|| command.get_program());
    words.push(os_word(program));
    words.extend(command.get_args().map(os_word));
    words.join(" ")
}

fn os_word(word: &OsStr) -> String {
    quote(&word.to_string_lossy())
}

/// Quotes a shell word when it holds characters the shell would interpret.
fn quote(word: &str) -> String {
    let plain = !word.is_empty()
        && word
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c));
    if plain {
        word.to_owned()
    } else {
        format!("'{}'", word.replace('\'', r"'\''"))
    }
}

/// Prints `$ command`, runs it with inherited stdio and returns its exit status.
pub(crate) fn status(command: &mut Command) -> Result<ExitStatus> {
    let shown = display(command);
    println!("$ {shown}");
    command
        .status()
        .with_context(|| format!("could not start `{shown}`"))
}

/// Prints `$ command`, runs it, and fails unless it exits with status 0.
pub(crate) fn run(command: &mut Command) -> Result<()> {
    let exit = status(command)?;
    if !exit.success() {
        bail!("`{}` exited with {exit}", display(command));
    }
    Ok(())
}

/// The exit code that forwards a child's exit status: its own code, or 1 when it was killed by a
/// signal or its code does not fit in a process exit code.
pub(crate) fn forwarded_exit_code(exit: ExitStatus) -> ExitCode {
    match exit.code() {
        Some(0) => ExitCode::SUCCESS,
        Some(code) => u8::try_from(code)
            .ok()
            .filter(|&code| code != 0)
            .map_or(ExitCode::FAILURE, ExitCode::from),
        None => ExitCode::FAILURE,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_shows_env_program_file_name_and_quoted_args() {
        let mut command = Command::new("/usr/bin/apt-get");
        command
            .env("DEBIAN_FRONTEND", "noninteractive")
            .args(["install", "-y", "it's here", ""]);
        assert_eq!(
            display(&command),
            r"DEBIAN_FRONTEND=noninteractive apt-get install -y 'it'\''s here' ''"
        );
    }

    #[test]
    fn workspace_root_holds_the_workspace_manifest() {
        assert!(workspace_root().join("xtask").join("Cargo.toml").is_file());
    }
}
