//! `uavplan gui`: serves the scenario GUI (`uavplan-gui`, thesis sec. 5.1.3) on a local
//! address and prints where to open it.

use std::net::{SocketAddr, ToSocketAddrs as _};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, anyhow};
use uavplan_gui::GuiError;

/// The arguments of `uavplan gui`.
#[derive(Debug, clap::Args)]
pub struct GuiArgs {
    /// The address to listen on: an IP address and port, or a host name and port
    /// (`localhost:8080`, resolved to its first address, IPv4 first). Anything but a loopback
    /// address lets other machines open and save scenarios.
    #[arg(
        long,
        value_name = "ADDR",
        default_value = "127.0.0.1:8080",
        value_parser = listen_address
    )]
    pub listen: SocketAddr,
    /// The folder of scenarios the page may open and save (and nothing outside it).
    #[arg(long, value_name = "DIR", default_value = "scenarios")]
    pub dir: PathBuf,
}

/// The value of `--listen`: an IP address and port, or a host name and port resolved.
fn listen_address(text: &str) -> Result<SocketAddr, String> {
    if let Ok(address) = text.parse() {
        return Ok(address);
    }
    let advice = "use an IP address and port such as 127.0.0.1:8080, or a host name and port \
                  such as localhost:8080";
    let resolved: Vec<SocketAddr> = text
        .to_socket_addrs()
        .map_err(|error| format!("cannot resolve it ({error}): {advice}"))?
        .collect();
    resolved
        .iter()
        .find(|address| address.is_ipv4())
        .or(resolved.first())
        .copied()
        .ok_or_else(|| format!("it resolves to no address: {advice}"))
}

/// Runs `uavplan gui` until interrupted.
pub fn run(args: &GuiArgs) -> Result<ExitCode> {
    let app = uavplan_gui::router(&args.dir).map_err(|error| match error {
        GuiError::NoFolder(_) if args.dir == Path::new("scenarios") => anyhow!(
            "{error}: `scenarios` is the default of --dir, the repository's folder of \
             scenarios; run `uavplan gui` in the repository's root, or give --dir DIR"
        ),
        other => other.into(),
    })?;
    let runtime = tokio::runtime::Runtime::new().context("cannot start the async runtime")?;
    runtime.block_on(async {
        let listener = tokio::net::TcpListener::bind(args.listen)
            .await
            .with_context(|| format!("cannot listen on {}", args.listen))?;
        // The bound address, with the port the system chose for port 0.
        let address = listener.local_addr()?;
        if !address.ip().is_loopback() {
            eprintln!(
                "warning: listening on {address}, which is not a loopback address: other \
                 machines can open and save the scenarios in {}",
                args.dir.display()
            );
        }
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
