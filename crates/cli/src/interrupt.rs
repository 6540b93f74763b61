//! SIGINT, SIGTERM and SIGHUP as a request to stop: [`install`] turns the first of them into a
//! flag that the run loop reads after every step ([`requested`]); the run then stops, removes
//! its partial outputs, and the binary exits with 128 + the signal's number (130, 143, 129).
//! A second signal while the first is being handled ends the process at once with the same
//! code (a run stuck in its clean-up can still be stopped; its temporary files may then stay).
//!
//! Without [`install`] (the library in tests and benchmarks) nothing is ever requested.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use signal_hook::consts::signal::{SIGHUP, SIGINT, SIGTERM};

/// The signal received (0: none).
static SIGNAL: AtomicUsize = AtomicUsize::new(0);
/// Set by the first signal: the next one ends the process.
static ARMED: AtomicBool = AtomicBool::new(false);

/// The signals that stop a run.
pub const SIGNALS: [i32; 3] = [SIGINT, SIGTERM, SIGHUP];

/// Installs the handlers for [`SIGNALS`].
///
/// # Errors
/// A handler could not be registered.
pub fn install() -> std::io::Result<()> {
    for signal in SIGNALS {
        // Order matters: the shutdown checks the flag the first signal sets after it.
        signal_hook::flag::register_conditional_shutdown(signal, exit_status(signal), &ARMED)?;
        signal_hook::flag::register_usize(signal, &SIGNAL, signal as usize)?;
        signal_hook::flag::register(signal, &ARMED)?;
    }
    Ok(())
}

/// The signal that asked the run to stop, if one has.
pub fn requested() -> Option<i32> {
    match SIGNAL.load(Ordering::Relaxed) {
        0 => None,
        s => i32::try_from(s).ok(),
    }
}

/// The exit code for a run stopped by `signal`: 128 + its number (SIGINT 130, SIGTERM 143,
/// SIGHUP 129), as a shell reports a process killed by it.
pub fn exit_code(signal: i32) -> u8 {
    u8::try_from(exit_status(signal)).unwrap_or(u8::MAX)
}

fn exit_status(signal: i32) -> i32 {
    128 + signal
}

/// The signal's name (`SIGINT`).
pub fn name(signal: i32) -> String {
    match signal {
        SIGINT => "SIGINT".to_owned(),
        SIGTERM => "SIGTERM".to_owned(),
        SIGHUP => "SIGHUP".to_owned(),
        other => format!("signal {other}"),
    }
}

/// For commands whose work does not poll [`requested`] (`compare`, `report`): a thread that
/// ends the process with the signal's exit code as soon as one is received.
pub fn exit_when_requested() {
    std::thread::spawn(|| {
        loop {
            if let Some(signal) = requested() {
                eprintln!("error: interrupted by {}", name(signal));
                std::process::exit(exit_status(signal));
            }
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_codes_are_128_plus_the_signal() {
        assert_eq!(exit_code(SIGINT), 130);
        assert_eq!(exit_code(SIGTERM), 143);
        assert_eq!(exit_code(SIGHUP), 129);
        assert_eq!(name(SIGHUP), "SIGHUP");
    }
}
