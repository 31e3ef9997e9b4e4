//! The `--out` folder of `run`, `search` and `rover`: its files are written all or none, so
//! that the folder holds one run's pictures, never some of this run's beside an earlier
//! run's.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::{Context, Result, bail};

/// Checks that `--out` `directory` can take files named `names`, before any is written: the
/// directory, if it exists, is a directory, and no name in it is taken by a directory (a link
/// is replaced, not followed: only a directory itself is in the way).
pub(crate) fn check_out_directory(directory: &Path, names: &[String]) -> Result<()> {
    match std::fs::metadata(directory) {
        Ok(metadata) if !metadata.is_dir() => {
            bail!("--out {}: not a directory", directory.display())
        }
        Ok(_) => {
            for name in names {
                let path = directory.join(name);
                if std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_dir()) {
                    bail!("cannot write {}: it is a directory", path.display());
                }
            }
        }
        // Not there yet (or not to be looked at: creating it says why).
        Err(_) => {}
    }
    Ok(())
}

/// Writes `files` (name, text) into `--out` `directory`, all of them or none: every
/// destination is checked first ([`check_out_directory`]) and the directory created; then
///
/// 1. each text is written to a temporary file beside its destination (and synced);
/// 2. each destination that exists is renamed aside, so that one that cannot be replaced
///    (a file of another user in a sticky directory, say) stops the write before any
///    destination has changed;
/// 3. the temporary files are renamed into place, and the set-aside files removed.
///
/// On an error in steps 1 to 3 every temporary file is removed, every set-aside file put
/// back, and every installed one removed: the folder is as it was. Only a crash in between
/// leaves temporary (`.NAME.PID-N.tmp`) or set-aside (`.NAME.PID-N.old`) files behind.
pub(crate) fn write_out_files(directory: &Path, files: &[(String, String)]) -> Result<()> {
    let names: Vec<String> = files.iter().map(|(name, _)| name.clone()).collect();
    check_out_directory(directory, &names)?;
    std::fs::create_dir_all(directory)
        .with_context(|| format!("cannot create {}", directory.display()))?;
    let mut write = OutWrite::default();
    let written = write.all(directory, files);
    if written.is_err() {
        write.undo();
    }
    written
}

/// What [`write_out_files`] has done so far, to undo it.
#[derive(Default)]
struct OutWrite {
    /// (temporary file, its destination), in the order of the files.
    staged: Vec<(PathBuf, PathBuf)>,
    /// (destination, where its earlier file was set aside).
    set_aside: Vec<(PathBuf, PathBuf)>,
    /// How many of `staged` are in place.
    installed: usize,
}

impl OutWrite {
    fn all(&mut self, directory: &Path, files: &[(String, String)]) -> Result<()> {
        for (name, text) in files {
            let path = directory.join(name);
            let temporary = sibling(&path, "tmp");
            self.staged.push((temporary.clone(), path.clone()));
            stage(&temporary, text.as_bytes())
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
        for (_, path) in &self.staged {
            if std::fs::symlink_metadata(path).is_ok() {
                let aside = sibling(path, "old");
                std::fs::rename(path, &aside)
                    .with_context(|| format!("cannot replace {}", path.display()))?;
                self.set_aside.push((path.clone(), aside));
            }
        }
        for (temporary, path) in &self.staged {
            std::fs::rename(temporary, path)
                .with_context(|| format!("cannot write {}", path.display()))?;
            self.installed += 1;
        }
        for (_, aside) in std::mem::take(&mut self.set_aside) {
            // Best effort: every file of this run is in place.
            let _ = std::fs::remove_file(aside);
        }
        Ok(())
    }

    /// Puts the folder back as it was (best effort: the error being returned is the one that
    /// matters).
    fn undo(&mut self) {
        for (index, (temporary, path)) in self.staged.iter().enumerate() {
            let _ = std::fs::remove_file(if index < self.installed {
                path
            } else {
                temporary
            });
        }
        for (path, aside) in &self.set_aside {
            let _ = std::fs::rename(aside, path);
        }
    }
}

/// Writes and syncs `bytes` to a new file `path`.
fn stage(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write as _;
    let mut file = std::fs::File::create(path)?;
    file.write_all(bytes)?;
    file.sync_all()
}

/// A hidden name beside `path` for this process: `.NAME.PID-N.SUFFIX`.
fn sibling(path: &Path, suffix: &str) -> PathBuf {
    // Distinguishes the files of one write from each other; the pid, from other processes.
    static FILES: AtomicU64 = AtomicU64::new(0);
    let mut name = OsString::from(".");
    name.push(path.file_name().unwrap_or_default());
    name.push(format!(
        ".{}-{}.{suffix}",
        std::process::id(),
        FILES.fetch_add(1, Ordering::Relaxed)
    ));
    path.with_file_name(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn listing(directory: &Path) -> Vec<(String, String)> {
        let mut files: Vec<(String, String)> = std::fs::read_dir(directory)
            .unwrap()
            .map(|entry| {
                let entry = entry.unwrap();
                (
                    entry.file_name().to_string_lossy().into_owned(),
                    std::fs::read_to_string(entry.path()).unwrap(),
                )
            })
            .collect();
        files.sort();
        files
    }

    fn files(names: &[&str], text: &str) -> Vec<(String, String)> {
        names
            .iter()
            .map(|name| ((*name).to_owned(), text.to_owned()))
            .collect()
    }

    #[test]
    fn every_file_is_written_and_earlier_ones_replaced() {
        let directory = std::env::temp_dir().join(format!("uavplan-out-{}-a", std::process::id()));
        let _ = std::fs::remove_dir_all(&directory);
        write_out_files(&directory, &files(&["a.svg", "b.svg"], "first")).unwrap();
        write_out_files(&directory, &files(&["a.svg", "b.svg"], "second")).unwrap();
        assert_eq!(listing(&directory), files(&["a.svg", "b.svg"], "second"));
        std::fs::remove_dir_all(&directory).unwrap();
    }

    /// A file that cannot be written leaves the folder as it was: here the second file's
    /// temporary name is too long for the file system, after the first file was staged.
    #[test]
    fn a_file_that_cannot_be_written_leaves_the_folder_as_it_was() {
        let directory = std::env::temp_dir().join(format!("uavplan-out-{}-b", std::process::id()));
        let _ = std::fs::remove_dir_all(&directory);
        write_out_files(&directory, &files(&["a.svg"], "earlier")).unwrap();
        let long = format!("{}.svg", "x".repeat(245));
        let error = write_out_files(&directory, &files(&["a.svg", &long], "later")).unwrap_err();
        assert!(format!("{error:#}").contains("cannot write"), "{error:#}");
        assert_eq!(listing(&directory), files(&["a.svg"], "earlier"));
        std::fs::remove_dir_all(&directory).unwrap();
    }

    /// An error after some destinations were set aside and some installed puts every one
    /// back.
    #[test]
    fn undo_puts_back_what_was_set_aside_and_removes_what_was_installed() {
        let directory = std::env::temp_dir().join(format!("uavplan-out-{}-c", std::process::id()));
        let _ = std::fs::remove_dir_all(&directory);
        write_out_files(&directory, &files(&["a.svg", "b.svg"], "earlier")).unwrap();
        let mut write = OutWrite::default();
        for name in ["a.svg", "b.svg", "c.svg"] {
            let path = directory.join(name);
            let temporary = sibling(&path, "tmp");
            stage(&temporary, b"later").unwrap();
            write.staged.push((temporary, path));
        }
        for name in ["a.svg", "b.svg"] {
            let (path, aside) = (directory.join(name), sibling(&directory.join(name), "old"));
            std::fs::rename(&path, &aside).unwrap();
            write.set_aside.push((path, aside));
        }
        let (temporary, path) = &write.staged[0];
        std::fs::rename(temporary, path).unwrap();
        write.installed = 1;
        write.undo();
        assert_eq!(listing(&directory), files(&["a.svg", "b.svg"], "earlier"));
        std::fs::remove_dir_all(&directory).unwrap();
    }
}
