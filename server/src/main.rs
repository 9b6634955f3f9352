//! `gaitlab-server`: serve the API and the calculator page, or print the
//! OpenAPI spec.

use clap::{Parser, Subcommand};
use gaitlab_server::{Config, openapi, serve};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;
use tracing_subscriber::EnvFilter;

#[derive(Parser)]
#[command(version, about = "gaitlab's HTTP API and calculator page")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Address to listen on.
    #[arg(long, env = "GAITLAB_BIND", default_value = "127.0.0.1:8080")]
    bind: SocketAddr,
    /// Directory of the built calculator page (web/dist), served at `/`.
    #[arg(long, env = "GAITLAB_WEB_DIR")]
    web_dir: Option<PathBuf>,
    /// Largest request body in bytes.
    #[arg(long, env = "GAITLAB_MAX_BODY_BYTES", default_value_t = gaitlab_core::api::limits::DEFAULT_MAX_BODY_BYTES)]
    max_body_bytes: usize,
    /// Solves that may run at once (default: the number of CPU cores).
    #[arg(long, env = "GAITLAB_MAX_CONCURRENT_SOLVES")]
    max_concurrent_solves: Option<usize>,
    /// Longest a solve may take, queueing included, in milliseconds.
    #[arg(long, env = "GAITLAB_SOLVE_TIMEOUT_MS", default_value_t = 10_000)]
    solve_timeout_ms: u64,
    /// Longest wait for a request's headers, idle keep-alive included, in milliseconds.
    #[arg(long, env = "GAITLAB_IDLE_TIMEOUT_MS", default_value_t = 10_000)]
    idle_timeout_ms: u64,
    /// Longest wait for a request's body after its headers, in milliseconds (then 408).
    #[arg(long, env = "GAITLAB_BODY_TIMEOUT_MS", default_value_t = 10_000)]
    body_timeout_ms: u64,
    /// Longest a reply's write may stall on a client that does not read, in milliseconds.
    #[arg(long, env = "GAITLAB_WRITE_TIMEOUT_MS", default_value_t = 10_000)]
    write_timeout_ms: u64,
    /// Most open connections (keep it below the process's file-descriptor limit); more get 503.
    #[arg(long, env = "GAITLAB_MAX_CONNECTIONS", default_value_t = 512)]
    max_connections: usize,
    /// Memory for solves in flight, in MiB; each reserves its estimated peak before it starts.
    #[arg(long, env = "GAITLAB_SOLVE_MEMORY_MB", default_value_t = 1024)]
    solve_memory_mb: usize,
    /// Memory for reply bodies in flight, in MiB; a reply waits for room (503 at its deadline).
    #[arg(long, env = "GAITLAB_REPLY_BUDGET_MB", default_value_t = 512)]
    reply_budget_mb: usize,
    /// After SIGTERM or Ctrl-C, how long in-flight requests may finish before their solves are cancelled, in milliseconds.
    #[arg(long, env = "GAITLAB_SHUTDOWN_GRACE_MS", default_value_t = 10_000)]
    shutdown_grace_ms: u64,
}

#[derive(Subcommand)]
enum Command {
    /// Serve the API (the default).
    Serve,
    /// Print the OpenAPI spec (what `openapi/openapi.json` holds) and exit.
    Openapi,
}

#[tokio::main]
async fn main() -> std::io::Result<()> {
    let cli = Cli::parse();
    if let Some(Command::Openapi) = cli.command {
        let spec = openapi().to_pretty_json().map_err(std::io::Error::other)?;
        println!("{spec}");
        return Ok(());
    }
    tracing_subscriber::fmt()
        .with_env_filter(EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info,tower_http=debug")))
        .init();
    let defaults = Config::default();
    let config = Config {
        max_body_bytes: cli.max_body_bytes,
        max_concurrent_solves: cli.max_concurrent_solves.unwrap_or(defaults.max_concurrent_solves),
        solve_timeout: Duration::from_millis(cli.solve_timeout_ms),
        web_dir: cli.web_dir,
        idle_timeout: Duration::from_millis(cli.idle_timeout_ms),
        body_timeout: Duration::from_millis(cli.body_timeout_ms),
        write_timeout: Duration::from_millis(cli.write_timeout_ms),
        max_connections: cli.max_connections,
        solve_memory_bytes: cli.solve_memory_mb.saturating_mul(1 << 20),
        reply_budget_bytes: cli.reply_budget_mb.saturating_mul(1 << 20),
        shutdown_grace: Duration::from_millis(cli.shutdown_grace_ms),
    };
    if let Some(dir) = &config.web_dir
        && !dir.join("index.html").is_file()
    {
        tracing::warn!("{} has no index.html; build the page with ./dev.sh serve", dir.display());
    }
    let listener = tokio::net::TcpListener::bind(cli.bind).await?;
    tracing::info!("gaitlab listening on http://{}", listener.local_addr()?);
    serve(listener, config, shutdown_signal()).await?;
    tracing::info!("gaitlab stopped");
    // Solves cancelled at the end of the grace period may still be
    // unwinding on blocking threads: do not wait for them.
    std::process::exit(0)
}

/// Resolves on SIGINT (Ctrl-C) or SIGTERM; in-flight requests then get
/// the shutdown grace period.
async fn shutdown_signal() {
    let ctrl_c = async {
        if tokio::signal::ctrl_c().await.is_err() {
            std::future::pending::<()>().await;
        }
    };
    #[cfg(unix)]
    let terminate = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let terminate = std::future::pending::<()>();
    tokio::select! {
        () = ctrl_c => tracing::info!("SIGINT: shutting down"),
        () = terminate => tracing::info!("SIGTERM: shutting down"),
    }
}
