//! The files a command writes into its output folder, all or none: every target is checked before
//! the run (the folder can be created and written, no directory stands where a file goes), each
//! file is written to a temporary file beside its target, and only when all of them are written
//! are they renamed into place. A failure, or dropping the set before [`Outputs::commit`], removes
//! every temporary file that was created.

use std::fs::{File, OpenOptions};
use std::io::{self, Write as _};
use std::path::{Path, PathBuf};

/// A file of the output folder that could not be prepared, written or drawn; it names the path.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The output folder could not be created.
    #[error("cannot create the output folder {}: {source}", path.display())]
    CreateDir {
        /// The folder.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// A directory stands where an output file goes.
    #[error("cannot write {}: it is a directory", path.display())]
    IsADirectory {
        /// The output file's path.
        path: PathBuf,
    },
    /// A file could not be written (or its temporary file created or renamed).
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The output file's path.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// A plot could not be drawn.
    #[error("cannot draw {}: {message}", path.display())]
    Draw {
        /// The plot's path.
        path: PathBuf,
        /// What the plotting library said.
        message: String,
    },
    /// A name that is not one of the set's files (a mistake of the caller, not of the user).
    #[error("{} is not one of the files this command was set up to write", path.display())]
    NotInSet {
        /// The path asked for.
        path: PathBuf,
    },
    /// A file of the set was never written before the set was committed.
    #[error("{} was not written", path.display())]
    NotWritten {
        /// The output file's path.
        path: PathBuf,
    },
}

/// Creates `dir` if missing and checks that every `names` file can be written there: no
/// directory of that name is in the way and the folder accepts a new file.
pub fn check(dir: &Path, names: &[&str]) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir).map_err(|source| OutputError::CreateDir { path: dir.to_path_buf(), source })?;
    for name in names {
        let path = dir.join(name);
        if std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_dir()) {
            return Err(OutputError::IsADirectory { path });
        }
    }
    if let Some(first) = names.first() {
        // a probe: the temporary file of the first output, created and removed at once
        let target = dir.join(first);
        let tmp = temp_path(&target);
        create_new(&tmp).map_err(|source| OutputError::Write { path: target, source })?;
        let _ = std::fs::remove_file(&tmp);
    }
    Ok(())
}

/// The temporary file of `target`: `NAME.tmp-PID.EXT` beside it (the extension is kept last, the
/// plotting library picks the image format from it).
fn temp_path(target: &Path) -> PathBuf {
    let pid = std::process::id();
    let stem = target.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let name = match target.extension() {
        Some(ext) => format!("{stem}.tmp-{pid}.{}", ext.to_string_lossy()),
        None => format!("{stem}.tmp-{pid}"),
    };
    target.with_file_name(name)
}

fn create_new(path: &Path) -> io::Result<File> {
    OpenOptions::new().write(true).create_new(true).open(path)
}

#[derive(Debug)]
struct Entry {
    target: PathBuf,
    temp: Option<PathBuf>,
}

/// The set of files a command writes into one folder (see the module documentation).
#[derive(Debug)]
pub struct Outputs {
    entries: Vec<Entry>,
}

impl Outputs {
    /// Checks the targets (see [`check`]) and sets up the set of `names` in `dir`.
    pub fn prepare(dir: &Path, names: &[&str]) -> Result<Self, OutputError> {
        check(dir, names)?;
        let entries = names.iter().map(|n| Entry { target: dir.join(n), temp: None }).collect();
        Ok(Self { entries })
    }

    /// The final path of `name`.
    pub fn path(&self, name: &str) -> Option<&Path> {
        self.entries.iter().find(|e| e.target.file_name().is_some_and(|f| f == name)).map(|e| e.target.as_path())
    }

    /// Creates the temporary file of `name` and returns its entry and the open file.
    fn reserve(&mut self, name: &str) -> Result<(&mut Entry, File), OutputError> {
        let entry = self
            .entries
            .iter_mut()
            .find(|e| e.target.file_name().is_some_and(|f| f == name))
            .ok_or_else(|| OutputError::NotInSet { path: PathBuf::from(name) })?;
        if let Some(old) = entry.temp.take() {
            let _ = std::fs::remove_file(old);
        }
        let tmp = temp_path(&entry.target);
        let file = create_new(&tmp).map_err(|source| OutputError::Write { path: entry.target.clone(), source })?;
        entry.temp = Some(tmp);
        Ok((entry, file))
    }

    /// Writes `bytes` as the content of `name` (to its temporary file until [`Outputs::commit`]).
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<(), OutputError> {
        let (entry, mut file) = self.reserve(name)?;
        file.write_all(bytes)
            .and_then(|()| file.sync_all())
            .map_err(|source| OutputError::Write { path: entry.target.clone(), source })
    }

    /// Lets `draw` write the content of `name` to the temporary path it is given (an image whose
    /// format follows the extension); its error is reported with the final path.
    pub fn draw(
        &mut self,
        name: &str,
        draw: impl FnOnce(&Path) -> Result<(), Box<dyn std::error::Error>>,
    ) -> Result<(), OutputError> {
        let (entry, file) = self.reserve(name)?;
        drop(file);
        let tmp = entry.temp.clone().unwrap_or_default();
        draw(&tmp).map_err(|e| OutputError::Draw { path: entry.target.clone(), message: e.to_string() })
    }

    /// Renames every written file into place and returns the final paths, in the order of the
    /// names given to [`Outputs::prepare`]. A name never written is an error, and nothing is
    /// renamed then.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, OutputError> {
        if let Some(e) = self.entries.iter().find(|e| e.temp.is_none()) {
            return Err(OutputError::NotWritten { path: e.target.clone() });
        }
        let mut done = Vec::with_capacity(self.entries.len());
        for e in &mut self.entries {
            let Some(tmp) = e.temp.take() else { continue };
            if let Err(source) = std::fs::rename(&tmp, &e.target) {
                let _ = std::fs::remove_file(&tmp);
                return Err(OutputError::Write { path: e.target.clone(), source });
            }
            done.push(e.target.clone());
        }
        Ok(done)
    }
}

impl Drop for Outputs {
    fn drop(&mut self) {
        for e in &mut self.entries {
            if let Some(tmp) = e.temp.take() {
                let _ = std::fs::remove_file(tmp);
            }
        }
    }
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so a
/// failure never leaves a half-written file nor the temporary one; the error names `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let (dir, name) = match (path.parent(), path.file_name()) {
        (Some(d), Some(n)) => (d, n.to_string_lossy().into_owned()),
        _ => return Err(OutputError::NotInSet { path: path.to_path_buf() }),
    };
    let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
    let mut out = Outputs::prepare(dir, &[&name])?;
    out.write(&name, bytes)?;
    out.commit().map(|_| ())
}
