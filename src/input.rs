//! Reading the input files a user names (scenes, sweep files, tests tables,
//! force–displacement files, element lists, lessons): regular files only — a device, a pipe
//! or a folder is refused before a byte is read, so that `/dev/zero` does not fill the memory
//! and a FIFO does not hang — at most [`MAX_INPUT_BYTES`], as UTF-8 text with a leading
//! byte-order mark stripped.

use std::io::Read;
use std::path::Path;

/// The largest input file read [bytes]: these files are text of a few kB to a few MB (an
/// element list of 10⁵ elements is about 5 MB); 256 MiB leaves room and bounds the rest.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// The byte-order mark a spreadsheet or an editor may put at the start of a UTF-8 file.
const BOM: char = '\u{feff}';

/// Why an input file is refused before it is read, as an I/O error of kind `InvalidInput`
/// (its message names what is wrong; the caller names the file).
fn refused(message: String) -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::InvalidInput, message)
}

/// Checks that `path` is a regular file of at most `limit` bytes; returns its size [bytes].
pub fn check_regular(path: &Path, limit: u64) -> std::io::Result<u64> {
    let meta = std::fs::metadata(path)?;
    let kind = meta.file_type();
    if !kind.is_file() {
        let what = if kind.is_dir() {
            "a folder"
        } else {
            "a device, a pipe or a socket"
        };
        return Err(refused(format!("not a regular file ({what})")));
    }
    if meta.len() > limit {
        return Err(refused(format!(
            "{} bytes, more than the {} bytes an input file may have",
            meta.len(),
            limit
        )));
    }
    Ok(meta.len())
}

/// The text of the input file `path`: a regular file of at most [`MAX_INPUT_BYTES`], UTF-8,
/// its byte-order mark stripped.
pub fn read_text(path: &Path) -> std::io::Result<String> {
    check_regular(path, MAX_INPUT_BYTES)?;
    let mut bytes = Vec::new();
    // A file that grows while it is read stops at the limit (and is refused below).
    std::fs::File::open(path)?
        .take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(refused(format!(
            "more than the {MAX_INPUT_BYTES} bytes an input file may have"
        )));
    }
    let text = String::from_utf8(bytes)
        .map_err(|e| refused(format!("not UTF-8 text (byte {} is not)", e.utf8_error().valid_up_to())))?;
    Ok(strip_bom(text))
}

/// `text` without a leading byte-order mark.
pub fn strip_bom(text: String) -> String {
    match text.strip_prefix(BOM) {
        Some(rest) => rest.to_string(),
        None => text,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_folders_and_pipes_are_refused_before_reading() {
        for p in ["/dev/zero", "/dev/urandom", "/dev/null"] {
            if Path::new(p).exists() {
                let e = read_text(Path::new(p)).unwrap_err();
                assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput);
                assert!(e.to_string().contains("not a regular file"), "{p}: {e}");
            }
        }
        let e = read_text(&std::env::temp_dir()).unwrap_err();
        assert!(e.to_string().contains("a folder"), "{e}");
    }

    #[test]
    fn a_byte_order_mark_is_stripped_and_other_text_kept() {
        let dir = std::env::temp_dir().join(format!("shellcrack-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("t.csv");
        std::fs::write(&p, "\u{feff}name,µ ✓\n").unwrap();
        assert_eq!(read_text(&p).unwrap(), "name,µ ✓\n");
        std::fs::write(&p, [0xff, 0xfe, b'a']).unwrap();
        assert!(read_text(&p).unwrap_err().to_string().contains("not UTF-8"));
        assert!(check_regular(&p, 2).unwrap_err().to_string().contains("3 bytes"));
        std::fs::remove_dir_all(dir).unwrap();
    }
}
