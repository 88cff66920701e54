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
    // Ctrl-C and SIGTERM stop a run or a sweep at the next step; its record is kept, marked
    // interrupted. Only those commands poll the flag: the others keep the signals' default
    // (they end at once; their outputs are staged and committed whole, so an interrupted one
    // leaves its target as it was). With the handler they ran on to the end and exited 0.
    if matches!(cli.command, args::Command::Run(_) | args::Command::Sweep(_)) {
        let _ = ctrlc::set_handler(|| {
            keel::runner::interrupt_flag().store(true, std::sync::atomic::Ordering::Relaxed);
        });
    }
    let mut warnings = Vec::new();
    let result = commands::run(&cli.command, &mut warnings);
    // The result on stdout, warnings (also those found before a failure) and errors on stderr.
    // A closed pipe (e.g. `| head`) is not an error of ours.
    if let Ok(out) = &result {
        let _ = writeln!(std::io::stdout(), "{out}");
    }
    let mut err = std::io::stderr().lock();
    for w in &warnings {
        let _ = writeln!(err, "warning: {w}");
    }
    match result {
        Ok(_) => ExitCode::SUCCESS,
        Err(e) => {
            let _ = writeln!(err, "error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
