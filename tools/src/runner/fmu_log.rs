//! FMU log messages. The importer forwards every fmi2CallbackLogger call to
//! the `log` crate with the instance name as target; errors are kept per
//! instance and thread (a sweep runs instances of the same name on several
//! threads; an FMU logs from the thread that called it) so a failed call
//! can say what the FMU said, warnings are shown.

use std::sync::Mutex;
use std::thread::ThreadId;

struct Capture(Mutex<Vec<(ThreadId, String, String)>>);

static CAPTURE: Capture = Capture(Mutex::new(Vec::new()));

/// The importer's callback logs with this module path; its own diagnostics
/// (extraction, library loading) use others and are not FMU messages.
const FMU_CALLBACK: &str = "logger";

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }

    fn log(&self, record: &log::Record) {
        if record.module_path() != Some(FMU_CALLBACK) {
            return;
        }
        let (instance, message) = (record.target().to_string(), record.args().to_string());
        match record.level() {
            log::Level::Error => {
                if let Ok(mut v) = self.0.lock() {
                    v.push((std::thread::current().id(), instance, message));
                }
            }
            log::Level::Warn => eprintln!("warning: {instance}: {message}"),
            _ => {}
        }
    }

    fn flush(&self) {}
}

pub fn install() {
    // Fails only if a logger is already set (a second run in one process).
    let _ = log::set_logger(&CAPTURE);
    log::set_max_level(log::LevelFilter::Warn);
}

/// The error messages `instance` logged on this thread since the last
/// call, oldest first.
pub fn take(instance: &str) -> Vec<String> {
    let Ok(mut v) = CAPTURE.0.lock() else {
        return Vec::new();
    };
    let me = std::thread::current().id();
    let (mine, rest): (Vec<_>, Vec<_>) = v
        .drain(..)
        .partition(|(thread, i, _)| *thread == me && i == instance);
    *v = rest;
    mine.into_iter().map(|(_, _, m)| m).collect()
}

/// Forget what this thread's instances logged (before a new design, so
/// that messages of an earlier failure are not attached to a later one).
pub fn clear_thread() {
    if let Ok(mut v) = CAPTURE.0.lock() {
        let me = std::thread::current().id();
        v.retain(|(thread, _, _)| *thread != me);
    }
}
