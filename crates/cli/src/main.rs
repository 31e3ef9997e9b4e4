//! The `uavplan` binary: logs as `RUST_LOG` asks, parses the command line and hands over to
//! the library.

fn main() -> std::process::ExitCode {
    uavplan::install_logging();
    uavplan::main_with_args(std::env::args_os())
}
