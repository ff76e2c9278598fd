//! Why a structure file could not be loaded. Every variant names the file; parse errors name
//! the line where it is known.

/// Why a structure file could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file cannot be read.
    #[error("{path}: cannot read the file: {source}")]
    Io {
        /// The file.
        path: String,
        /// What the system said.
        #[source]
        source: std::io::Error,
    },
    #[error(
        "{path}: unknown file type {extension:?}; molfocus reads .pdb, .ent, .cif, .mmcif, .pdbx and .gro files, optionally compressed (.gz, .bz2, .xz, .zst)"
    )]
    /// The extension names no format molfocus reads.
    UnknownFormat {
        /// The file.
        path: String,
        /// Its extension.
        extension: String,
    },
    #[error("{path}: the file is larger than molfocus reads ({} GiB)", limit >> 30)]
    /// The file is larger than a structure file can be.
    TooLarge {
        /// The file.
        path: String,
        /// The most molfocus reads, bytes.
        limit: u64,
    },
    #[error("{path}: {source}")]
    /// A compressed file that cannot be undone: corrupt, truncated, or a decompression bomb.
    Decompress {
        /// The file.
        path: String,
        /// What went wrong.
        #[source]
        source: crate::compression::DecompressError,
    },
    #[error("{path}: {what}")]
    /// A tar archive that does not hold exactly one file.
    Archive {
        /// The file.
        path: String,
        /// What it holds.
        what: String,
    },
    #[error("{path}: {}", crate::compression::not_read(what))]
    /// An archive or compressed format molfocus does not read.
    Unsupported {
        /// The file.
        path: String,
        /// What its first bytes say it is.
        what: &'static str,
    },
    #[error("{path}:{line}: {message}")]
    /// A line that cannot be read.
    Line {
        /// The file.
        path: String,
        /// The line number, from 1.
        line: usize,
        /// What is wrong with it.
        message: String,
    },
    #[error("{path}: the file holds no atoms")]
    /// The file holds no atoms.
    Empty {
        /// The file.
        path: String,
    },
}
