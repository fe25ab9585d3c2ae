//! One writer per study folder: the advisory lock on `OUT/.lock`.

use std::io::Write;
use std::path::Path;
use std::time::Instant;

use anyhow::{bail, Context, Result};

/// A study folder is written by one process at a time: an advisory lock on `OUT/.lock`, which
/// names its holder. Released when dropped (or when the process ends, however it ends).
///
/// The lock belongs to the open file, and a child process started by any thread while the lock
/// is held gets a copy of that file until it executes its program (the descriptor is
/// close-on-exec). So for a moment after a release the folder can still read as locked: in a
/// process that runs studies and spawns `git` on several threads, as the tests do. `acquire`
/// therefore retries for [`StudyLock::PATIENCE`] before it calls the folder in use.
pub struct StudyLock {
    _file: std::fs::File,
}

impl StudyLock {
    /// How long a lock held elsewhere is waited for: far longer than a child takes from its
    /// start to its program, far shorter than any study.
    const PATIENCE: std::time::Duration = std::time::Duration::from_secs(2);

    /// Takes `out`'s lock, or says who holds it (`vfbench play`'s sessions take it too).
    pub fn acquire(out: &Path) -> Result<StudyLock> {
        let path = out.join(".lock");
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .with_context(|| format!("opening {}", path.display()))?;
        if !try_lock_for(&file, Self::PATIENCE).with_context(|| format!("locking {}", path.display()))? {
            let holder = std::fs::read_to_string(&path).unwrap_or_default();
            bail!("{} is in use by another vfbench study ({}); wait for it or choose another --out", out.display(), holder.trim());
        }
        file.set_len(0).with_context(|| format!("writing {}", path.display()))?;
        let host = std::fs::read_to_string("/etc/hostname").unwrap_or_default();
        let since = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
        write!(file, "pid {} on {}, since Unix time {since} s", std::process::id(), host.trim())
            .with_context(|| format!("writing {}", path.display()))?;
        Ok(StudyLock { _file: file })
    }
}

/// Takes `file`'s exclusive advisory lock, retrying every 10 ms for up to `patience`: `true` once
/// taken, `false` if it is still held elsewhere then. An I/O error is returned as it is.
pub fn try_lock_for(file: &std::fs::File, patience: std::time::Duration) -> std::io::Result<bool> {
    let start = Instant::now();
    loop {
        match file.try_lock() {
            Ok(()) => return Ok(true),
            Err(std::fs::TryLockError::WouldBlock) if start.elapsed() < patience => {
                std::thread::sleep(std::time::Duration::from_millis(10));
            }
            Err(std::fs::TryLockError::WouldBlock) => return Ok(false),
            Err(std::fs::TryLockError::Error(e)) => return Err(e),
        }
    }
}
