use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use crate::RecordError;

/// A file written beside its final name and moved into place only when complete: a run that
/// fails leaves no half-written output, and an earlier file of that name stays until the new
/// one is whole.
#[derive(Debug)]
pub struct AtomicFile {
    path: PathBuf,
    temp: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// The partial file's path for `path`.
    pub fn partial_path(path: &Path) -> PathBuf {
        let mut temp = path.as_os_str().to_owned();
        temp.push(".partial");
        PathBuf::from(temp)
    }

    /// Starts writing `path` (through `path` + `.partial`).
    pub fn create(path: &Path) -> Result<Self, RecordError> {
        let io = |source| RecordError::Io {
            path: path.to_owned(),
            source,
        };
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
        let temp = Self::partial_path(path);
        let file = File::create(&temp).map_err(io)?;
        Ok(Self {
            path: path.to_owned(),
            temp,
            writer: Some(BufWriter::with_capacity(1 << 16, file)),
        })
    }

    /// The buffered writer.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        self.writer.as_mut().expect("not finished")
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes, syncs and moves the file into place.
    pub fn finish(mut self) -> Result<PathBuf, RecordError> {
        let io = |source| RecordError::Io {
            path: self.path.clone(),
            source,
        };
        let writer = self.writer.take().expect("finished once");
        let file = writer.into_inner().map_err(|e| io(e.into_error()))?;
        file.sync_all().map_err(io)?;
        std::fs::rename(&self.temp, &self.path).map_err(io)?;
        Ok(self.path.clone())
    }

    /// An I/O error on this file.
    pub fn error(&self, source: std::io::Error) -> RecordError {
        RecordError::Io {
            path: self.path.clone(),
            source,
        }
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        // Not finished: an error or an abandoned run. Remove the partial file.
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writer().write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.writer().flush()
    }
}

impl Seek for AtomicFile {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        self.writer().seek(pos)
    }
}

/// The same promise for a file that another library opens and writes itself (the Rerun SDK):
/// it writes [`PartialPath::partial`], and [`PartialPath::finish`] moves it into place. Dropped
/// unfinished, it removes the partial file.
#[derive(Debug)]
pub struct PartialPath {
    path: PathBuf,
    partial: PathBuf,
    done: bool,
}

impl PartialPath {
    /// Reserves `path` (creating its folder); the writer is to write [`Self::partial`].
    pub fn new(path: &Path) -> Result<Self, RecordError> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|source| RecordError::Io {
                path: path.to_owned(),
                source,
            })?;
        }
        Ok(Self {
            path: path.to_owned(),
            partial: AtomicFile::partial_path(path),
            done: false,
        })
    }

    /// Where the writer writes.
    pub fn partial(&self) -> &Path {
        &self.partial
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Moves the complete file into place.
    pub fn finish(mut self) -> Result<PathBuf, RecordError> {
        std::fs::rename(&self.partial, &self.path).map_err(|source| RecordError::Io {
            path: self.path.clone(),
            source,
        })?;
        self.done = true;
        Ok(self.path.clone())
    }
}

impl Drop for PartialPath {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_file(&self.partial);
        }
    }
}
