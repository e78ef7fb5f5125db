//! The `aeroelm` binary: thin command-line front end over the library.

use aeroelm::bundled;
use aeroelm::store::ModelStore;
use aeroelm::store::fs::{self, FsStore};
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
        None => {
            eprintln!("the server arrives with the service issue; see `aeroelm --help`");
            ExitCode::FAILURE
        }
    }
}
