//! Reading a user's data file without the ways a path can hang or exhaust memory.

use std::io::Read;
use std::path::Path;

/// The largest data file (TOML, URDF) read: 64 MiB, far above any body, cockpit, scenario or
/// URDF file of this kind.
pub const MAX_DATA_FILE_BYTES: u64 = 64 << 20;

/// Reads a text file that must be a regular file of at most [`MAX_DATA_FILE_BYTES`]: a device
/// (`/dev/zero` never ends), a FIFO (blocks until a writer comes) or a directory is refused with
/// [`std::io::ErrorKind::InvalidInput`] before it is read, as is a larger file.
pub fn read_text(path: &Path) -> std::io::Result<String> {
    read_text_at_most(path, MAX_DATA_FILE_BYTES)
}

fn read_text_at_most(path: &Path, max_bytes: u64) -> std::io::Result<String> {
    let refuse = |why: String| std::io::Error::new(std::io::ErrorKind::InvalidInput, why);
    // Checked before opening: opening a FIFO blocks until a writer comes.
    if !std::fs::metadata(path)?.is_file() {
        return Err(refuse("not a regular file".into()));
    }
    let file = std::fs::File::open(path)?;
    let mut text = String::new();
    file.take(max_bytes + 1).read_to_string(&mut text)?;
    if text.len() as u64 > max_bytes {
        return Err(refuse(format!("larger than {max_bytes} bytes")));
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::ErrorKind;

    #[test]
    fn only_regular_files_up_to_the_limit_are_read() {
        let dir = std::env::temp_dir().join(format!("dhm-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("a.toml");
        std::fs::write(&file, "x = 1\n").unwrap();
        assert_eq!(read_text(&file).unwrap(), "x = 1\n");
        assert_eq!(read_text_at_most(&file, 6).unwrap(), "x = 1\n");
        let e = read_text_at_most(&file, 5).unwrap_err();
        assert!(e.kind() == ErrorKind::InvalidInput && e.to_string().contains("larger than 5 bytes"), "{e}");
        let e = read_text(&dir).unwrap_err();
        assert!(e.kind() == ErrorKind::InvalidInput || e.kind() == ErrorKind::IsADirectory, "{e}");
        #[cfg(unix)]
        {
            // A device that never ends is refused before a byte is read (this returns at once).
            let e = read_text(Path::new("/dev/zero")).unwrap_err();
            assert!(e.kind() == ErrorKind::InvalidInput && e.to_string().contains("not a regular file"), "{e}");
            // A FIFO without a writer is refused before it is opened (opening it would block).
            let fifo = dir.join("fifo");
            if std::process::Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success()) {
                let e = read_text(&fifo).unwrap_err();
                assert!(e.kind() == ErrorKind::InvalidInput, "{e}");
            }
        }
        assert_eq!(read_text(&dir.join("missing.toml")).unwrap_err().kind(), ErrorKind::NotFound);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
