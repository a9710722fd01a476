//! An exclusive advisory lock on an output directory, so that two `studies run` (or `merge`)
//! never write into one directory at once.
//!
//! The lock is the OS file lock (`flock` on Unix, `LockFileEx` on Windows, through
//! [`std::fs::File::try_lock`]) on the file `.lock` inside the directory, which holds the pid of
//! its holder for the message of a refused second run. The OS drops the lock when its holder
//! exits, however it exits (`kill -9` included): a stale `.lock` file left by a killed run does
//! not block a later run or `--resume`. A holder that ends normally removes the file while it
//! still holds the lock; a process that locked the removed file meanwhile sees that the path no
//! longer names its file (device and inode differ) and starts over, so two processes never both
//! hold the lock of one directory.

use crate::error::Error;
use std::fs::File;
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

/// Name of the lock file inside a locked directory.
pub const LOCK_FILE: &str = ".lock";

/// A held lock; released when dropped (or when the process ends).
#[derive(Debug)]
pub struct DirLock {
    file: Option<File>,
    path: PathBuf,
}

impl Drop for DirLock {
    fn drop(&mut self) {
        if self.file.is_some() {
            // removed while still locked (see the module doc)
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

impl DirLock {
    /// Takes the lock of directory `dir` (which must exist), or fails at once with
    /// [`Error::Locked`] naming the holder's pid.
    pub fn acquire(dir: &Path) -> Result<Self, Error> {
        let path = dir.join(LOCK_FILE);
        loop {
            let lock = Self::try_once(dir, &path)?;
            if lock.still_named() {
                return Ok(lock);
            }
            // the holder we waited on removed the file: lock the new one
            lock.release_without_removing();
        }
    }

    fn try_once(dir: &Path, path: &Path) -> Result<Self, Error> {
        let path = path.to_path_buf();
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| Error::io(&path, e))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                let mut text = String::new();
                let _ = file.read_to_string(&mut text);
                return Err(Error::Locked {
                    dir: dir.to_path_buf(),
                    pid: text.trim().parse().ok(),
                });
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(Error::io(&path, e)),
        }
        let pid = format!("{}\n", std::process::id());
        file.set_len(0)
            .and_then(|_| file.rewind())
            .and_then(|_| file.write_all(pid.as_bytes()))
            .and_then(|_| file.flush())
            .map_err(|e| Error::io(&path, e))?;
        Ok(Self {
            file: Some(file),
            path,
        })
    }

    /// Whether `.lock` in the directory is still the file this lock holds.
    #[cfg(unix)]
    fn still_named(&self) -> bool {
        use std::os::unix::fs::MetadataExt;
        let (Some(f), Ok(p)) = (
            self.file.as_ref().and_then(|f| f.metadata().ok()),
            std::fs::metadata(&self.path),
        ) else {
            return false;
        };
        (f.dev(), f.ino()) == (p.dev(), p.ino())
    }

    #[cfg(not(unix))]
    fn still_named(&self) -> bool {
        self.path.is_file()
    }

    fn release_without_removing(mut self) {
        self.file.take();
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_is_refused_with_the_pid_and_a_released_one_is_retaken() {
        let tmp = tempfile::tempdir().unwrap();
        let first = DirLock::acquire(tmp.path()).unwrap();
        let e = DirLock::acquire(tmp.path()).unwrap_err();
        match &e {
            Error::Locked { pid, .. } => assert_eq!(*pid, Some(std::process::id())),
            other => panic!("{other}"),
        }
        assert!(e
            .to_string()
            .contains(&format!("pid {}", std::process::id())));
        drop(first);
        // a normal end removes the file
        assert!(!tmp.path().join(LOCK_FILE).exists());
        // a stale file of a killed holder (its pid inside, no lock) does not block
        std::fs::write(tmp.path().join(LOCK_FILE), "999999\n").unwrap();
        let again = DirLock::acquire(tmp.path()).unwrap();
        assert_eq!(
            std::fs::read_to_string(again.path()).unwrap(),
            format!("{}\n", std::process::id())
        );
    }
}
