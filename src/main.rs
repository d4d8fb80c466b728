//! The `fuzzynav` binary: parses the command line and hands it to the library.

use clap::Parser;

fn main() -> std::process::ExitCode {
    let cli = fuzzynav::cli::Cli::parse();
    match fuzzynav::cli::dispatch(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        // `fuzzynav run X --json | head -1`: the reader has what it wanted.
        Err(error) if fuzzynav::cli::is_stdout_closed(&error) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
