//! Writing results to disk: whole files and whole lines only, and every error naming the
//! operation and the path.
//!
//! | need | function | on failure (a full disk, a folder in the way) |
//! |---|---|---|
//! | a folder and its parents | [`create_dir_all`] | the folder named |
//! | a file replaced as a whole (pages, JSON, CSV, forces) | [`write_whole`] | the file named; the old content kept, the temporary removed |
//! | a line appended to a log of records (trials.jsonl) | [`WholeLines::append`] | the file named; the file cut back to its last whole line |
//!
//! The libraries write every result through here, so an error that reaches the user says which
//! file could not be written, and an interrupted or failed write never leaves half a record.
//!
//! Paths: every default folder of the commands is [`in_repository`] (the same folder from any
//! working directory), and records and pages name a folder by [`name_in_repository`] (from the
//! repository's root, whatever directory it was given from).

use std::io::Write;
use std::path::{Path, PathBuf};

/// `rel` in the repository, the same from any working directory (the commands' defaults).
pub fn in_repository(rel: impl AsRef<Path>) -> PathBuf {
    vfbench_sim::repo_root().join(rel)
}

/// How `path` is named in records and pages: relative to the repository's root when it lies in
/// the repository (from whatever working directory it was given), as given otherwise.
pub fn name_in_repository(path: &Path) -> String {
    let resolved = |p: &Path| p.canonicalize().or_else(|_| std::path::absolute(p)).unwrap_or_else(|_| p.to_path_buf());
    match resolved(path).strip_prefix(resolved(&vfbench_sim::repo_root())) {
        Ok(rel) if rel.as_os_str().is_empty() => ".".into(),
        Ok(rel) => rel.display().to_string(),
        Err(_) => path.display().to_string(),
    }
}

/// An I/O error with the operation that failed and the path it failed on (the operating
/// system's error is its source: `{:#}` prints both, as the binary does).
#[derive(Debug, thiserror::Error)]
#[error("{operation} {}", path.display())]
pub struct FileError {
    /// What was being done ("writing", "creating the folder", "appending to", ...).
    pub operation: &'static str,
    /// The file or folder.
    pub path: PathBuf,
    /// The operating system's error.
    #[source]
    pub source: std::io::Error,
}

impl FileError {
    fn new(operation: &'static str, path: &Path, source: std::io::Error) -> FileError {
        FileError { operation, path: path.to_path_buf(), source }
    }
}

/// `std::fs::create_dir_all`, its error naming the folder.
pub fn create_dir_all(dir: &Path) -> Result<(), FileError> {
    std::fs::create_dir_all(dir).map_err(|e| FileError::new("creating the folder", dir, e))
}

/// Writes `contents` as the whole of `path`: into a temporary file beside it, then renamed over
/// it, so that a reader (or a failure) sees the old file or the new one, never a part. On
/// failure the temporary file is removed and the error names the file.
pub fn write_whole(path: &Path, contents: impl AsRef<[u8]>) -> Result<(), FileError> {
    write_whole_with(path, contents.as_ref(), |tmp| std::fs::File::create(tmp))
}

/// [`write_whole`] with the temporary file opened by `open` (a test passes one that fails).
fn write_whole_with<W: Write>(path: &Path, contents: &[u8], open: impl FnOnce(&Path) -> std::io::Result<W>) -> Result<(), FileError> {
    let tmp = temporary_beside(path);
    let written = open(&tmp).and_then(|mut file| {
        file.write_all(contents)?;
        file.flush()
    });
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(FileError::new("writing", path, e));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        FileError::new("replacing", path, e)
    })
}

/// `DIR/.NAME.tmp-PID`: hidden, in the same folder (so the rename stays on one file system),
/// and one per process (two processes never write each other's).
fn temporary_beside(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// Where [`WholeLines`] appends: a writer that can be cut back to a length.
pub trait Truncate: Write {
    /// Cuts the target back to `len` bytes.
    fn truncate_to(&mut self, len: u64) -> std::io::Result<()>;
}

impl Truncate for std::fs::File {
    fn truncate_to(&mut self, len: u64) -> std::io::Result<()> {
        self.set_len(len)
    }
}

/// A file of records, one per line, appended to one whole line at a time: a line that cannot be
/// written in full (a full disk) is cut off again, so the file keeps whole lines only, and the
/// error names the file.
pub struct WholeLines<W: Truncate = std::fs::File> {
    target: W,
    path: PathBuf,
    len: u64,
}

impl WholeLines<std::fs::File> {
    /// Opens `path` (which must exist) for appending.
    pub fn open(path: &Path) -> Result<WholeLines, FileError> {
        let file = std::fs::OpenOptions::new().append(true).open(path).map_err(|e| FileError::new("opening", path, e))?;
        let len = file.metadata().map_err(|e| FileError::new("reading the size of", path, e))?.len();
        Ok(WholeLines::over(file, path, len))
    }
}

impl<W: Truncate> WholeLines<W> {
    /// Appends to `target`, which holds `len` bytes and is called `path` in errors.
    pub fn over(target: W, path: &Path, len: u64) -> WholeLines<W> {
        WholeLines { target, path: path.to_path_buf(), len }
    }

    /// Appends `line` and a newline, flushed; on failure the target is cut back to what it held.
    pub fn append(&mut self, line: &str) -> Result<(), FileError> {
        let mut bytes = Vec::with_capacity(line.len() + 1);
        bytes.extend_from_slice(line.as_bytes());
        bytes.push(b'\n');
        let written = self.target.write_all(&bytes).and_then(|()| self.target.flush());
        if let Err(e) = written {
            if let Err(cut) = self.target.truncate_to(self.len) {
                log::warn!("{}: could not cut back a partly written line ({cut}); the next resume skips it", self.path.display());
            }
            return Err(FileError::new("appending to", &self.path, e));
        }
        self.len += bytes.len() as u64;
        Ok(())
    }

    /// The target (for a test's inspection).
    pub fn target(&self) -> &W {
        &self.target
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A disk with room for `room` more bytes: a write past it writes what fits, then fails as
    /// a full disk does.
    struct SmallDisk<W> {
        inner: W,
        room: usize,
    }

    impl<W: Write> Write for SmallDisk<W> {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            if self.room == 0 {
                return Err(std::io::Error::from(std::io::ErrorKind::StorageFull));
            }
            let n = self.inner.write(&buf[..buf.len().min(self.room)])?;
            self.room -= n;
            Ok(n)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            self.inner.flush()
        }
    }

    impl Truncate for SmallDisk<Vec<u8>> {
        fn truncate_to(&mut self, len: u64) -> std::io::Result<()> {
            self.inner.truncate(len as usize);
            Ok(())
        }
    }

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("vfbench-files-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn paths_in_the_repository_are_named_from_its_root_from_any_directory() {
        let root = vfbench_sim::repo_root();
        assert_eq!(name_in_repository(&in_repository("results/study")), "results/study");
        assert_eq!(name_in_repository(&root.join("results").join("..").join("results/study")), "results/study");
        assert_eq!(name_in_repository(&root.join("no/such/folder")), "no/such/folder");
        assert_eq!(name_in_repository(&root), ".");
        let outside = std::env::temp_dir().join("elsewhere");
        assert_eq!(name_in_repository(&outside), outside.display().to_string());
        assert!(in_repository("results").is_absolute() || root.is_relative());
    }

    #[test]
    fn a_line_that_does_not_fit_is_cut_off_and_the_file_named() {
        let path = Path::new("study/trials.jsonl");
        let mut log = WholeLines::over(SmallDisk { inner: b"{\"id\":1}\n".to_vec(), room: 14 }, path, 9);
        log.append("{\"id\":2}").unwrap();
        let e = log.append("{\"id\":3}").unwrap_err();
        assert_eq!(log.target().inner, b"{\"id\":1}\n{\"id\":2}\n", "only whole lines are left");
        assert_eq!(e.source.kind(), std::io::ErrorKind::StorageFull);
        assert_eq!(e.to_string(), "appending to study/trials.jsonl");
        // The disk freed again, the next line follows the last whole one.
        log.target.room = 100;
        log.append("{\"id\":3}").unwrap();
        assert_eq!(log.target().inner, b"{\"id\":1}\n{\"id\":2}\n{\"id\":3}\n");
    }

    #[test]
    fn a_whole_file_that_does_not_fit_leaves_the_old_one_and_no_temporary() {
        let dir = scratch("full");
        let path = dir.join("report.md");
        std::fs::write(&path, "old").unwrap();
        let e = write_whole_with(&path, &[b'x'; 100], |tmp| Ok(SmallDisk { inner: std::fs::File::create(tmp)?, room: 10 })).unwrap_err();
        assert_eq!(e.to_string(), format!("writing {}", path.display()));
        assert_eq!(e.source.kind(), std::io::ErrorKind::StorageFull);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "the temporary file is removed");
        write_whole(&path, "new").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_folder_in_the_way_is_named_with_the_operation() {
        let dir = scratch("folder");
        let in_the_way = dir.join("forces");
        std::fs::create_dir_all(in_the_way.join("inner")).unwrap();
        let e = write_whole(&in_the_way, "x").unwrap_err();
        assert_eq!(e.to_string(), format!("replacing {}", in_the_way.display()));
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "the temporary file is removed");
        let file = dir.join("a-file");
        std::fs::write(&file, "").unwrap();
        let e = create_dir_all(&file.join("sub")).unwrap_err();
        assert_eq!(e.to_string(), format!("creating the folder {}", file.join("sub").display()));
        assert_eq!(e.source.kind(), std::io::ErrorKind::NotADirectory);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
