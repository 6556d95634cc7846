//! One writer per output folder: a run holds an exclusive lock on its folder's `run.lock` for
//! its whole life (the operating system's advisory lock, `flock`, released when the process
//! ends however it ends), so that a second run on the same folder — with `--force` or not — is
//! refused before it touches a file, with the pid of the run that has it. The tasks of one
//! sweep's job array share the sweep folder (a shared lock) while each holds its own case.

use crate::error::{Error, Result};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

/// The lock file in an output folder (kept: removing it while a run holds it would let another
/// lock a new one).
pub const LOCK_FILE: &str = "run.lock";

/// How a folder is held.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LockMode {
    /// one writer, alone
    Exclusive,
    /// one of several writers that write apart (the tasks of a sweep); excludes an exclusive one
    Shared,
}

/// A held folder; the lock goes with the value (or the process).
#[derive(Debug)]
pub struct FolderLock {
    _file: std::fs::File,
    /// the folder
    pub dir: PathBuf,
}

/// Locks the folder `dir` (made if need be) as `mode` says, or refuses (exit 1) with the pid
/// and command line of the run that holds it.
pub fn lock_folder(dir: &Path, mode: LockMode) -> Result<FolderLock> {
    std::fs::create_dir_all(dir).map_err(Error::write(dir))?;
    let path = dir.join(LOCK_FILE);
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .read(true)
        .write(true)
        .open(&path)
        .map_err(Error::write(&path))?;
    let locked = match mode {
        LockMode::Exclusive => file.try_lock(),
        LockMode::Shared => file.try_lock_shared(),
    };
    match locked {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            let mut holder = String::new();
            let _ = file.read_to_string(&mut holder);
            let holder = holder.trim();
            return Err(Error::Other(format!(
                "{} is being written by another run ({}): one run per output folder; wait for it to end, or choose another --out",
                dir.display(),
                if holder.is_empty() {
                    "a sweep's tasks".to_string()
                } else {
                    holder.replace('\n', ", ")
                }
            )));
        }
        Err(std::fs::TryLockError::Error(e)) => return Err(Error::write(&path)(e)),
    }
    if mode == LockMode::Exclusive {
        // Who holds it, for the message of a run refused.
        let who = format!(
            "pid {}\n{}\n",
            std::process::id(),
            std::env::args().collect::<Vec<_>>().join(" ")
        );
        file.set_len(0)
            .and_then(|()| file.rewind())
            .and_then(|()| file.write_all(who.as_bytes()))
            .map_err(Error::write(&path))?;
    }
    Ok(FolderLock {
        _file: file,
        dir: dir.to_path_buf(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_writer_is_refused_with_the_first_ones_pid() {
        let dir = std::env::temp_dir().join(format!("shellcrack-lock-{}", std::process::id()));
        let first = lock_folder(&dir, LockMode::Exclusive).unwrap();
        let e = lock_folder(&dir, LockMode::Exclusive).unwrap_err().to_string();
        assert!(
            e.contains(&format!("pid {}", std::process::id())) && e.contains("one run per output folder"),
            "{e}"
        );
        assert!(
            lock_folder(&dir, LockMode::Shared).is_err(),
            "an exclusive lock keeps shared ones out"
        );
        drop(first);
        let a = lock_folder(&dir, LockMode::Shared).unwrap();
        let _b = lock_folder(&dir, LockMode::Shared).expect("shared locks coexist");
        assert!(lock_folder(&dir, LockMode::Exclusive).is_err());
        drop((a, _b));
        assert!(lock_folder(&dir, LockMode::Exclusive).is_ok());
        std::fs::remove_dir_all(dir).unwrap();
    }
}
