//! Inputs read with a bound: a scene, gate file, grid, shard or summary is a regular file of at most a stated
//! size, so that a FIFO named `*.toml` does not block a run forever and an endless device file does not read
//! until memory runs out.

use std::io::{self, Read};
use std::path::Path;

/// Largest scene or grid file (bytes): a 1,024-point polygon takes about 50 kB.
pub const MAX_SCENE_BYTES: u64 = 4 << 20;
/// Largest gate file, summary or sweep table (bytes).
pub const MAX_TABLE_BYTES: u64 = 1 << 30;

/// Reads `path` as text if it is a regular file of at most `max` bytes; otherwise an error saying which.
pub fn read_text(path: &Path, max: u64) -> io::Result<String> {
    // Looked at before it is opened: opening a FIFO blocks until something writes to it.
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        let what = if meta.is_dir() { "a folder, not a file" } else { "a device, FIFO or socket, not a regular file" };
        return Err(io::Error::new(io::ErrorKind::InvalidInput, what));
    }
    if meta.len() > max {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{} bytes, more than the {max} bytes an input may have", meta.len()),
        ));
    }
    // The size was read before the bytes: a file that grows meanwhile is still cut at the bound.
    let file = std::fs::File::open(path)?;
    let mut text = String::new();
    file.take(max + 1).read_to_string(&mut text)?;
    if text.len() as u64 > max {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("more than {max} bytes (it grew while being read)"),
        ));
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_regular_files_within_the_bound_are_read() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("scene.toml");
        std::fs::write(&f, "name = \"s\"").unwrap();
        assert_eq!(read_text(&f, 100).unwrap(), "name = \"s\"");
        let big = read_text(&f, 4).unwrap_err();
        let folder = read_text(dir.path(), 100).unwrap_err();
        let device = read_text(Path::new("/dev/zero"), 100).unwrap_err();
        let fifo = dir.path().join("fifo.toml");
        assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
        let fifo = read_text(&fifo, 100).unwrap_err(); // returns at once: nothing opens the FIFO
        assert!(fifo.to_string().contains("not a regular file"), "{fifo}");
        for e in [&big, &folder, &device] {
            println!("{e}");
        }
        assert!(big.to_string().contains("more than the 4 bytes"));
        assert!(folder.to_string().contains("folder") || folder.kind() == io::ErrorKind::IsADirectory);
        assert!(device.to_string().contains("not a regular file"));
    }
}
