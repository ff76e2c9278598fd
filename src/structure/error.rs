//! Why a structure file could not be loaded. Every variant names the file; parse errors name
//! the line where it is known.

#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("{path}: cannot read the file: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error(
        "{path}: unknown file type {extension:?}; molfocus reads .pdb, .ent, .cif, .mmcif, .pdbx and .gro files, optionally gzipped (.gz)"
    )]
    UnknownFormat { path: String, extension: String },
    #[error("{path}: the file is larger than molfocus reads ({} GiB)", limit >> 30)]
    TooLarge { path: String, limit: u64 },
    #[error(
        "{path}: refused while inflating: {consumed} compressed bytes gave {inflated} bytes, more than a structure file holds (a gzip bomb, or not a structure)"
    )]
    Inflate { path: String, inflated: u64, consumed: u64 },
    #[error("{path}:{line}: {message}")]
    Line { path: String, line: usize, message: String },
    #[error("{path}: the file holds no atoms")]
    Empty { path: String },
}
