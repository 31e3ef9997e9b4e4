//! The `--out` folder of `run`, `search` and `rover`: a command's files are written all or
//! none, so that its pictures are never some of this run's beside an earlier run's of the
//! same names.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use uavplan_mission::hidden_sibling;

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
        // Not there yet: creating it makes it.
        Err(error) if error.kind() == std::io::ErrorKind::NotFound => {}
        // Never to be made (a file on its way: "Not a directory"), or not to be looked at.
        Err(error) => bail!("--out {}: {error}", directory.display()),
    }
    Ok(())
}

/// Writes `files` (name, text) into `--out` `directory`, all of them or none: every
/// destination is checked first ([`check_out_directory`]) and the directory created; then
///
/// 1. each text is written to a new temporary file beside its destination (and synced);
/// 2. each destination that exists is kept aside under a second name (a hard link, or a copy
///    where links are refused), so that it can be put back;
/// 3. each temporary file is renamed over its destination (a destination is never missing,
///    even after a crash), and the kept files are removed.
///
/// On an error in steps 1 to 3 (a destination that cannot be replaced, such as another
/// user's file in a sticky folder, fails its rename) every installed file is put back from
/// what was kept (or removed, where nothing was there), and every temporary and kept file
/// removed: the folder's files are as they were. Only a crash in between leaves temporary
/// (`.NAME.PID-N.tmp`) or kept (`.NAME.PID-N.old`) files behind. A destination that was a
/// link may come back as a copy of what it pointed to.
pub(crate) fn write_out_files(directory: &Path, files: &[(String, String)]) -> Result<()> {
    let names: Vec<String> = files.iter().map(|(name, _)| name.clone()).collect();
    check_out_directory(directory, &names)?;
    std::fs::create_dir_all(directory)
        .with_context(|| format!("cannot create {}", directory.display()))?;
    let mut write = StagedWrite::default();
    let written = write.write_all(directory, files);
    if written.is_err() {
        write.undo();
    }
    written
}

/// One destination of [`write_out_files`], and what has been done for it so far.
struct Staged {
    /// The new text's temporary file.
    temporary: PathBuf,
    /// Where it goes.
    destination: PathBuf,
    /// The destination's earlier file, kept under this name; `None` where there was none.
    kept: Option<PathBuf>,
}

/// What [`write_out_files`] has done so far, to undo it.
#[derive(Default)]
struct StagedWrite {
    /// In the order of the files.
    staged: Vec<Staged>,
    /// How many of `staged` are in place.
    installed: usize,
}

impl StagedWrite {
    fn write_all(&mut self, directory: &Path, files: &[(String, String)]) -> Result<()> {
        for (name, text) in files {
            let destination = directory.join(name);
            let temporary = hidden_sibling(&destination, "tmp")
                .with_context(|| format!("cannot write {}", destination.display()))?;
            self.staged.push(Staged {
                temporary: temporary.clone(),
                destination: destination.clone(),
                kept: None,
            });
            stage(&temporary, text.as_bytes())
                .with_context(|| format!("cannot write {}", destination.display()))?;
        }
        for staged in &mut self.staged {
            if std::fs::symlink_metadata(&staged.destination).is_ok() {
                let kept = hidden_sibling(&staged.destination, "old").with_context(|| {
                    format!(
                        "cannot keep {} to put it back",
                        staged.destination.display()
                    )
                })?;
                std::fs::hard_link(&staged.destination, &kept)
                    .or_else(|_| std::fs::copy(&staged.destination, &kept).map(|_| ()))
                    .with_context(|| {
                        format!(
                            "cannot keep {} to put it back",
                            staged.destination.display()
                        )
                    })?;
                staged.kept = Some(kept);
            }
        }
        for staged in &self.staged {
            std::fs::rename(&staged.temporary, &staged.destination)
                .with_context(|| format!("cannot replace {}", staged.destination.display()))?;
            self.installed += 1;
        }
        for kept in self.staged.iter().filter_map(|s| s.kept.as_ref()) {
            // Best effort: every file of this run is in place.
            let _ = std::fs::remove_file(kept);
        }
        Ok(())
    }

    /// Puts the folder back as it was (best effort: the error being returned is the one that
    /// matters).
    fn undo(&mut self) {
        for (index, staged) in self.staged.iter().enumerate() {
            let installed = index < self.installed;
            match (&staged.kept, installed) {
                (Some(kept), true) => {
                    let _ = std::fs::rename(kept, &staged.destination);
                }
                (None, true) => {
                    let _ = std::fs::remove_file(&staged.destination);
                }
                (kept, false) => {
                    let _ = std::fs::remove_file(&staged.temporary);
                    if let Some(kept) = kept {
                        let _ = std::fs::remove_file(kept);
                    }
                }
            }
        }
    }
}

/// Writes and syncs `bytes` to a new file `path` (never one that is there already, nor
/// through a link someone left at the name).
fn stage(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write as _;
    let mut file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)?;
    file.write_all(bytes)?;
    file.sync_all()
}

/// Removes from `directory` the pictures `PREFIX<n>.svg` (`n` written as the commands write
/// it: decimal digits, no leading zero) that are not among `written`: those of an earlier
/// run, so that the folder holds one run's (`replan-<k>.svg` of a run with more replans,
/// `heatmap-<step>.svg` of a longer search). Returns their names, by `n`.
pub(crate) fn remove_earlier_pictures(
    directory: &Path,
    prefix: &str,
    written: &[String],
) -> Result<Vec<String>> {
    let number = |name: &str| -> Option<u64> {
        let digits = name.strip_prefix(prefix)?.strip_suffix(".svg")?;
        let plain = !digits.is_empty()
            && digits.bytes().all(|b| b.is_ascii_digit())
            && (digits == "0" || !digits.starts_with('0'));
        plain.then(|| digits.parse().ok()).flatten()
    };
    let mut stale = Vec::new();
    for entry in std::fs::read_dir(directory)
        .with_context(|| format!("cannot read {}", directory.display()))?
    {
        let entry = entry.with_context(|| format!("cannot read {}", directory.display()))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let is_file = entry.file_type().is_ok_and(|t| !t.is_dir());
        if is_file && number(&name).is_some() && !written.contains(&name) {
            std::fs::remove_file(entry.path())
                .with_context(|| format!("cannot remove {}", entry.path().display()))?;
            stale.push(name);
        }
    }
    stale.sort_by_key(|name| number(name));
    Ok(stale)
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

    /// An error after the earlier files were kept and some new ones installed puts every
    /// earlier file back and removes the new ones, whichever step it came at.
    #[test]
    fn undo_puts_back_what_was_kept_and_removes_what_is_new() {
        let directory = std::env::temp_dir().join(format!("uavplan-out-{}-c", std::process::id()));
        for installed in 0..=3 {
            let _ = std::fs::remove_dir_all(&directory);
            write_out_files(&directory, &files(&["a.svg", "b.svg"], "earlier")).unwrap();
            let mut write = StagedWrite::default();
            for name in ["a.svg", "b.svg", "c.svg"] {
                let destination = directory.join(name);
                let temporary = hidden_sibling(&destination, "tmp").unwrap();
                stage(&temporary, b"later").unwrap();
                let kept = (name != "c.svg").then(|| {
                    let kept = hidden_sibling(&destination, "old").unwrap();
                    std::fs::hard_link(&destination, &kept).unwrap();
                    kept
                });
                write.staged.push(Staged {
                    temporary,
                    destination,
                    kept,
                });
            }
            for staged in &write.staged[..installed] {
                std::fs::rename(&staged.temporary, &staged.destination).unwrap();
            }
            write.installed = installed;
            write.undo();
            assert_eq!(
                listing(&directory),
                files(&["a.svg", "b.svg"], "earlier"),
                "{installed} installed"
            );
        }
        std::fs::remove_dir_all(&directory).unwrap();
    }
}
