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
        "{path}: unknown file type {extension:?}; molfocus reads .pdb, .ent, .cif, .mmcif, .pdbx and .gro files, optionally gzipped (.gz)"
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
    #[error(
        "{path}: refused while inflating: {consumed} compressed bytes gave {inflated} bytes, more than a structure file holds (a gzip bomb, or not a structure)"
    )]
    /// Gzip data inflating far beyond what a structure file holds.
    Inflate {
        /// The file.
        path: String,
        /// Bytes inflated when it was refused.
        inflated: u64,
        /// Compressed bytes read by then.
        consumed: u64,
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
