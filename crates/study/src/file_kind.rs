//! What a file brought in is, by its first bytes, whatever its name says:
//! a zip bundle, a gzip-compressed file or text.

/// A gzip stream's first two bytes.
pub const GZIP_MAGIC: [u8; 2] = [0x1f, 0x8b];
/// A zip archive's first four bytes: a local file header, or the end of
/// an empty archive.
const ZIP_MAGICS: [&[u8; 4]; 2] = [b"PK\x03\x04", b"PK\x05\x06"];
/// Enough of a file's start to tell its kind, bytes.
pub const HEAD_BYTES: usize = 4;

/// What a file is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// A zip archive: a collaborator's bundle.
    Bundle,
    /// Gzip-compressed: a `.csv.gz` recording or a backup.
    Gzip,
    /// Anything else: read as a Recording CSV.
    Text,
}

impl FileKind {
    /// The kind of a file whose first bytes are `head` (the first
    /// [`HEAD_BYTES`] are enough) and whose name is `name`. The bytes
    /// decide; a damaged zip named `.zip` is still meant as a bundle, so
    /// that the bundle's reader says what is wrong with it.
    pub fn of(head: &[u8], name: &str) -> FileKind {
        if ZIP_MAGICS.iter().any(|m| head.starts_with(&m[..])) {
            FileKind::Bundle
        } else if is_gzip(head) {
            FileKind::Gzip
        } else if name.to_ascii_lowercase().ends_with(".zip") {
            FileKind::Bundle
        } else {
            FileKind::Text
        }
    }
}

/// Whether `bytes` start as a gzip stream does.
pub fn is_gzip(bytes: &[u8]) -> bool {
    bytes.starts_with(&GZIP_MAGIC)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_bytes_decide_and_a_zip_name_only_where_they_say_nothing() {
        assert_eq!(FileKind::of(b"PK\x03\x04rest", "a.csv"), FileKind::Bundle);
        assert_eq!(FileKind::of(b"PK\x05\x06", "empty"), FileKind::Bundle);
        assert_eq!(FileKind::of(&[0x1f, 0x8b, 8, 0], "a.zip"), FileKind::Gzip);
        assert_eq!(FileKind::of(b"# ro", "bundle.ZIP"), FileKind::Bundle);
        assert_eq!(FileKind::of(b"host", "a.csv.gz"), FileKind::Text);
        assert_eq!(FileKind::of(b"", "a.csv"), FileKind::Text);
        assert!(is_gzip(&[0x1f, 0x8b]) && !is_gzip(&[0x1f]));
    }
}
