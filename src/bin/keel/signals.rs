//! Which of the signals that stop a run its parent set to be ignored, so that they stay
//! ignored when the run's handler is installed (POSIX: a process started with a signal ignored
//! should keep it ignored unless it has reason not to).

/// The signals the run's handler takes (ctrlc's with its `termination` feature).
#[cfg(unix)]
const STOPPING: [libc::c_int; 3] = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP];

/// The stopping signals now set to be ignored.
#[cfg(unix)]
pub fn ignored() -> Vec<libc::c_int> {
    STOPPING
        .into_iter()
        .filter(|&sig| {
            // SAFETY: a zeroed sigaction is a valid value to be written into; a null new action
            // only reads the current one.
            let mut old: libc::sigaction = unsafe { std::mem::zeroed() };
            let r = unsafe { libc::sigaction(sig, std::ptr::null(), &mut old) };
            r == 0 && old.sa_sigaction == libc::SIG_IGN
        })
        .collect()
}

/// Sets `signals` to be ignored.
#[cfg(unix)]
pub fn ignore(signals: &[libc::c_int]) {
    for &sig in signals {
        // SAFETY: SIG_IGN is a valid disposition for these signals.
        unsafe {
            libc::signal(sig, libc::SIG_IGN);
        }
    }
}

/// Elsewhere (Windows' console events) there is nothing to keep.
#[cfg(not(unix))]
pub fn ignored() -> Vec<i32> {
    Vec::new()
}

/// Elsewhere: nothing to do.
#[cfg(not(unix))]
pub fn ignore(_: &[i32]) {}
