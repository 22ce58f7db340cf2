//! Ctrl-C (SIGINT) and a timeout's or a scheduler's SIGTERM: what the run
//! has on disk for the time being — the folders the `fmi` importer unpacks
//! each FMU into (`$TMPDIR/fmi-rs*`, removed when the FMU is dropped, which
//! a signal would skip) and the temporary output file — is removed, then
//! the process exits 130 or 143, as shells report those signals.
//!
//! A path is tracked from its creation ([`creating`]) until it is gone
//! ([`Tracked`] dropped); the handler waits for a creation in progress so
//! that no folder is made after it cleaned up.

use std::path::{Path, PathBuf};
use std::sync::{Mutex, Once, RwLock};

use signal_hook::consts::{SIGINT, SIGTERM};
use signal_hook::iterator::Signals;

static PATHS: Mutex<Vec<(u64, PathBuf)>> = Mutex::new(Vec::new());
static NEXT: Mutex<u64> = Mutex::new(0);
/// Read-held while a tracked path is being created; the handler takes it
/// for writing and never gives it back.
static CREATING: RwLock<()> = RwLock::new(());

/// Start the signal thread (once per process).
pub fn install() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // Without the thread, a signal ends the process as before.
        let Ok(mut signals) = Signals::new([SIGINT, SIGTERM]) else {
            return;
        };
        std::thread::spawn(move || {
            if let Some(signal) = signals.forever().next() {
                let _no_more = CREATING.write().unwrap_or_else(|e| e.into_inner());
                remove_all();
                std::process::exit(128 + signal);
            }
        });
    });
}

fn remove_all() {
    let paths = PATHS.lock().unwrap_or_else(|e| e.into_inner());
    for (_, p) in paths.iter() {
        if p.is_dir() {
            let _ = std::fs::remove_dir_all(p);
        } else {
            let _ = std::fs::remove_file(p);
        }
    }
}

/// A path removed on a signal while this lives.
#[derive(Debug)]
pub struct Tracked(u64);

impl Drop for Tracked {
    fn drop(&mut self) {
        let mut paths = PATHS.lock().unwrap_or_else(|e| e.into_inner());
        paths.retain(|(id, _)| *id != self.0);
    }
}

/// Run `create`, which makes something on disk, and track the path that
/// `path_of` finds in its result, with no signal handled in between.
pub fn creating<T, E>(
    create: impl FnOnce() -> Result<T, E>,
    path_of: impl FnOnce(&T) -> &Path,
) -> Result<(T, Tracked), E> {
    let _creating = CREATING.read().unwrap_or_else(|e| e.into_inner());
    let made = create()?;
    let id = {
        let mut next = NEXT.lock().unwrap_or_else(|e| e.into_inner());
        *next += 1;
        *next
    };
    PATHS
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .push((id, path_of(&made).to_path_buf()));
    Ok((made, Tracked(id)))
}
