//! The `aeroelm` binary: thin command-line front end over the library.

use aeroelm::bundled;
use aeroelm::store::format;
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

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
    /// Regenerates the bundled models (flat plate) into the models folder.
    BuildDefaultModels {
        /// Models folder.
        #[arg(long, env = "AEROELM_MODELS", default_value = "./models")]
        models: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::BuildDefaultModels { models }) => {
            let stored = bundled::build_flat_plate();
            let bytes = match format::encode(&stored) {
                Ok(b) => b,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::FAILURE;
                }
            };
            let path = models.join(format!("{}.aeroelm", stored.id));
            if let Err(e) =
                std::fs::create_dir_all(&models).and_then(|_| std::fs::write(&path, &bytes))
            {
                eprintln!("error: writing {}: {e}", path.display());
                return ExitCode::FAILURE;
            }
            println!("wrote {} ({} bytes)", path.display(), bytes.len());
            ExitCode::SUCCESS
        }
        None => {
            eprintln!("the server arrives with the service issue; see `aeroelm --help`");
            ExitCode::FAILURE
        }
    }
}
