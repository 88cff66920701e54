//! The `keel` binary: parses the command line, runs the library, prints, and maps errors to
//! exit codes (2 for bad input, 1 for a physical, simulation or output failure, 130 when
//! interrupted).

mod args;
mod commands;

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    // Ctrl-C and SIGTERM stop a run at the next step; its record is kept, marked interrupted.
    let _ = ctrlc::set_handler(|| {
        keel::runner::interrupt_flag().store(true, std::sync::atomic::Ordering::Relaxed);
    });
    match commands::run(&cli.command) {
        Ok(out) => {
            // A closed pipe (e.g. `| head`) is not an error of ours.
            let _ = writeln!(std::io::stdout(), "{out}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
