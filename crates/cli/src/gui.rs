//! `uavplan gui`: serves the scenario GUI (`uavplan-gui`, thesis sec. 5.1.3) on a local
//! address and prints where to open it.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};

/// The arguments of `uavplan gui`.
#[derive(Debug, clap::Args)]
pub struct GuiArgs {
    /// The address to listen on. Anything but a loopback address lets other machines open
    /// and save scenarios.
    #[arg(long, value_name = "ADDR", default_value = "127.0.0.1:8080")]
    pub listen: SocketAddr,
    /// The folder of scenarios the page may open and save (and nothing outside it).
    #[arg(long, value_name = "DIR", default_value = "scenarios")]
    pub dir: PathBuf,
}

/// Runs `uavplan gui` until interrupted.
pub fn run(args: &GuiArgs) -> Result<ExitCode> {
    let app = uavplan_gui::router(&args.dir)?;
    if !args.listen.ip().is_loopback() {
        eprintln!(
            "warning: listening on {}, which is not a loopback address: other machines can \
             open and save the scenarios in {}",
            args.listen,
            args.dir.display()
        );
    }
    let runtime = tokio::runtime::Runtime::new().context("cannot start the async runtime")?;
    runtime.block_on(async {
        let listener = tokio::net::TcpListener::bind(args.listen)
            .await
            .with_context(|| format!("cannot listen on {}", args.listen))?;
        let address = listener.local_addr()?;
        crate::print_text(&format!(
            "uavplan gui: open http://{address}/ (scenarios in {}; Ctrl-C stops)\n",
            args.dir.display()
        ))?;
        axum::serve(listener, app)
            .with_graceful_shutdown(async {
                let _ = tokio::signal::ctrl_c().await;
            })
            .await
            .context("the server stopped")
    })?;
    Ok(ExitCode::SUCCESS)
}
