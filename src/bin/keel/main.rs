//! The `keel` binary: parses the command line, runs the library, prints, and maps errors to
//! exit codes (2 for bad input, 1 for a physical, simulation or output failure, 130 when
//! interrupted).

mod args;
mod commands;
mod signals;

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    // Ctrl-C and SIGTERM stop a run or a sweep (not a merge) at the next step; its record is
    // kept, marked interrupted. Only those poll the flag: the other commands keep the signals'
    // default and end at once (with the handler they ran on to the end and exited 0). Their
    // folders are staged and committed whole, so the target is left as it was; a `view`
    // recording or screenshot is written in place.
    let polls = match &cli.command {
        args::Command::Run(_) => true,
        args::Command::Sweep(a) => a.merge.is_empty(),
        _ => false,
    };
    if polls {
        // A signal the parent set to be ignored stays ignored (`nohup` ignores SIGHUP, a
        // shell's background job SIGINT): ctrlc takes SIGINT, SIGTERM and SIGHUP together, so
        // those ignored before are set back to ignored after.
        let ignored = signals::ignored();
        let _ = ctrlc::set_handler(|| {
            keel::runner::interrupt_flag().store(true, std::sync::atomic::Ordering::Relaxed);
        });
        signals::ignore(&ignored);
    }
    // `run` and `view` step their world on this thread: it takes its share of the vessels'
    // force models itself instead of handing them to the pool and waiting. (The other commands
    // do not join: a sweep's cases run on a pool of its own, and the rest start rayon's pool
    // only if they read a NetCDF-4 database, whose reader may use it.)
    let mut warnings = Vec::new();
    if matches!(cli.command, args::Command::Run(_) | args::Command::View(_)) {
        keel::sim::join_thread_pool();
        warnings.extend(keel::sim::pool_threads().1);
    } else {
        warnings.extend(keel::sim::cap_thread_pool());
    }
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
