//! The `aeroelm` binary: thin command-line front end over the library.

use aeroelm::bundled;
use aeroelm::http::AppState;
use aeroelm::http::replicas::ReplicaOptions;
use aeroelm::store::ModelStore;
use aeroelm::store::fs::{self, FsStore};
use aeroelm::store::pg::PgStore;
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

#[derive(Parser)]
#[command(
    name = "aeroelm",
    version,
    about = "ELM models of bridge-deck aerodynamics and flutter"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Serves the HTTP API (the default when no subcommand is given).
    Serve(Box<ServeArgs>),
    /// Exits 0 when GET /health/live answers 200 (the container's HEALTHCHECK; the slim
    /// runtime image has no curl).
    Healthcheck {
        /// Address of the server.
        #[arg(long, default_value = "127.0.0.1:8080")]
        addr: String,
    },
    /// Prints the OpenAPI contract (YAML) generated from the code: `openapi.yaml`.
    Openapi,
    /// Regenerates the bundled models (flat plate) into the models folder.
    BuildDefaultModels {
        /// Models folder.
        #[arg(long, env = "AEROELM_MODELS", default_value = "./models")]
        models: PathBuf,
    },
}

#[derive(clap::Args, Clone)]
struct ServeArgs {
    /// Listen address.
    #[arg(long, env = "AEROELM_ADDR", default_value = "0.0.0.0:8080")]
    addr: String,
    /// Models folder (with the database: models imported once into it, by id).
    #[arg(long, env = "AEROELM_MODELS", default_value = "./models")]
    models: PathBuf,
    /// Bearer token required for train, delete and job cancellation.
    #[arg(long, env = "AEROELM_TOKEN", hide_env_values = true)]
    token: Option<String>,
    /// Largest request body in bytes.
    #[arg(long, env = "AEROELM_BODY_LIMIT", default_value_t = 128 << 20)]
    body_limit: usize,
    /// Cores this replica's computations may use; default: what the system gives the
    /// process (a container's CPU quota included).
    #[arg(long, env = "AEROELM_CORES")]
    cores: Option<usize>,
    /// Heavy jobs (training, flutter) at once; default: the number of cores.
    #[arg(long, env = "AEROELM_WORKERS")]
    workers: Option<usize>,
    /// Seconds between SIGTERM (readiness turns 503) and closing the listener, so that a
    /// gateway stops routing here before connections are refused.
    #[arg(long, env = "AEROELM_DRAIN_SECONDS", default_value_t = 5.0)]
    drain_seconds: f64,
    /// Longest a synchronous analysis (large predictions, derivatives, flutter, compare) may
    /// take before it is cancelled and answered 504; e.g. `90s`, `5m`. Jobs and trainings
    /// are not bounded.
    #[arg(long, env = "AEROELM_ANALYSIS_TIMEOUT", default_value = "120s",
          value_parser = humantime::parse_duration)]
    analysis_timeout: std::time::Duration,
    /// Longest a client may take to send a request head (then it is disconnected) or pause
    /// within a body (then 408); e.g. `30s`.
    #[arg(long, env = "AEROELM_CLIENT_TIMEOUT", default_value = "30s",
          value_parser = humantime::parse_duration)]
    client_timeout: std::time::Duration,
    /// Browser origin allowed by CORS (repeat the flag, or comma-separate in the
    /// environment); none: CORS is off.
    #[arg(long = "cors-origin", env = "AEROELM_CORS_ORIGINS", value_delimiter = ',',
          value_parser = aeroelm::http::cors_origin)]
    cors_origins: Vec<axum::http::HeaderValue>,
    /// PostgreSQL URL (`postgres://user:password@host:port/db`): models (every version)
    /// and jobs in the database, shared by every replica on it. Without it the models
    /// folder is the store and jobs live in this process.
    #[arg(long, env = "AEROELM_DATABASE_URL", hide_env_values = true)]
    database_url: Option<String>,
    /// This replica's name in the job table; default: host name and process id.
    #[arg(long, env = "AEROELM_REPLICA")]
    replica: Option<String>,
    /// With the database: a running job whose replica sent no heartbeat for this long is
    /// failed (its replica is presumed dead); e.g. `15s`.
    #[arg(long, env = "AEROELM_JOB_HEARTBEAT_TIMEOUT", default_value = "15s",
          value_parser = humantime::parse_duration)]
    job_heartbeat_timeout: std::time::Duration,
    /// With the database: how long finished jobs stay visible; e.g. `24h`.
    #[arg(long, env = "AEROELM_JOB_RETENTION", default_value = "24h",
          value_parser = humantime::parse_duration)]
    job_retention: std::time::Duration,
}

impl Default for ServeArgs {
    fn default() -> Self {
        // The same defaults as the flags, environment included.
        match Cli::try_parse_from(["aeroelm", "serve"]).map(|c| c.command) {
            Ok(Some(Command::Serve(a))) => *a,
            _ => unreachable!("`serve` parses with its defaults"),
        }
    }
}

fn init_logging() {
    use std::io::IsTerminal;
    let filter =
        tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "info".into());
    let builder = tracing_subscriber::fmt().with_env_filter(filter);
    if std::io::stdout().is_terminal() {
        builder.init();
    } else {
        builder.json().init();
    }
}

fn serve(args: ServeArgs) -> ExitCode {
    init_logging();
    let available = std::thread::available_parallelism().map_or(1, |n| n.get());
    let cores = args.cores.unwrap_or(available).clamp(1, available.max(1));
    let workers = args.workers.unwrap_or(cores).max(1);
    let config = aeroelm::http::Config {
        token: args.token.clone().filter(|t| !t.is_empty()),
        body_limit: args.body_limit,
        workers,
        queue: 4 * workers,
        // Leave a core for predictions while a job runs (2 cores here: 1 thread per job).
        job_threads: (cores / workers).max(1).min(cores.saturating_sub(1).max(1)),
        // A job alone may use every core (BENCHMARKS.md: predictions' p99 under it).
        solo_threads: cores,
        analysis_timeout: args.analysis_timeout,
        client_timeout: args.client_timeout,
        cors_origins: args.cors_origins.clone(),
    };
    let rt = match tokio::runtime::Runtime::new() {
        Ok(rt) => rt,
        Err(e) => {
            eprintln!("error: starting the runtime: {e}");
            return ExitCode::FAILURE;
        }
    };
    rt.block_on(async move {
        let listener = match tokio::net::TcpListener::bind(&args.addr).await {
            Ok(l) => l,
            Err(e) => {
                eprintln!("error: binding {}: {e}", args.addr);
                return ExitCode::FAILURE;
            }
        };
        let head_timeout = config.client_timeout;
        let state = match state(&args, config) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::FAILURE;
            }
        };
        let app = aeroelm::http::router(state.clone());
        let (loader, runner) = (state.clone(), app.clone());
        tokio::spawn(async move {
            loader.load().await;
            // Jobs are taken only once this replica holds the models.
            if let Some(shared) = &loader.shared {
                shared.start(loader.clone(), runner);
            }
        });
        let grace = std::time::Duration::from_secs_f64(args.drain_seconds.clamp(0.0, 3600.0));
        let shutdown = async move {
            shutdown_signal().await;
            tracing::info!(
                seconds = grace.as_secs_f64(),
                "draining: readiness 503, then closing the listener"
            );
            state.drain();
            tokio::time::sleep(grace).await;
        };
        aeroelm::http::serve(listener, app, head_timeout, shutdown).await;
        ExitCode::SUCCESS
    })
}

/// The server's state over the database when one is configured, else over the folder.
fn state(args: &ServeArgs, config: aeroelm::http::Config) -> Result<Arc<AppState>, String> {
    let Some(url) = &args.database_url else {
        let store = FsStore::open(&args.models).map_err(|e| e.to_string())?;
        tracing::info!(addr = %args.addr, models = %args.models.display(), "listening");
        return Ok(AppState::new(Arc::new(store), config));
    };
    let db = PgStore::new(url, 2 * config.workers + 4).map_err(|e| e.to_string())?;
    // The folder's models (the image's bundled ones) seed the database. A file that does
    // not load seeds nothing, and says why (as the folder store does at start).
    let seeds = match FsStore::open(&args.models) {
        Ok(folder) => {
            let loaded = folder.load_all();
            for s in &loaded.skipped {
                tracing::warn!(file = %s.file, reason = %s.reason, "seed model file skipped");
            }
            loaded.models
        }
        Err(e) => {
            tracing::warn!(folder = %args.models.display(), error = %e, "no seed models");
            Vec::new()
        }
    };
    let host = std::fs::read_to_string("/etc/hostname").unwrap_or_default();
    let replica = (args.replica.clone()).unwrap_or_else(|| {
        format!("{}-{}", host.trim(), std::process::id())
            .trim_start_matches('-')
            .to_string()
    });
    tracing::info!(addr = %args.addr, replica = %replica, "listening; store: database");
    let options = ReplicaOptions {
        replica,
        heartbeat_timeout: args.job_heartbeat_timeout,
        job_retention: args.job_retention,
    };
    Ok(AppState::replicated(db, config, options, seeds))
}

async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        if let Ok(mut s) = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate())
        {
            s.recv().await;
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! { _ = ctrl_c => {}, _ = term => {} }
}

fn healthcheck(addr: &str) -> ExitCode {
    use std::io::{Read, Write};
    let probe = || -> std::io::Result<bool> {
        let mut s = std::net::TcpStream::connect(addr)?;
        s.set_read_timeout(Some(std::time::Duration::from_secs(2)))?;
        s.write_all(b"GET /health/live HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n")?;
        let mut head = [0u8; 12];
        s.read_exact(&mut head)?;
        Ok(head.starts_with(b"HTTP/1.1 200"))
    };
    match probe() {
        Ok(true) => ExitCode::SUCCESS,
        _ => ExitCode::FAILURE,
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Serve(args)) => serve(*args),
        Some(Command::Healthcheck { addr }) => healthcheck(&addr),
        Some(Command::Openapi) => {
            print!("{}", aeroelm::http::openapi::yaml());
            ExitCode::SUCCESS
        }
        Some(Command::BuildDefaultModels { models }) => {
            let stored = bundled::build_flat_plate();
            match FsStore::open(&models).and_then(|s| s.put(&stored)) {
                Ok(()) => {
                    println!("wrote {}/{}.{}", models.display(), stored.id, fs::EXTENSION);
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        None => serve(ServeArgs::default()),
    }
}
