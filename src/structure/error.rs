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
    /// pdbtbx's messages, which quote the offending line.
    #[error("{path}: not a readable {format} file:\n{message}")]
    Parse { path: String, format: &'static str, message: String },
    #[error("{path}:{line}: {message}")]
    Line { path: String, line: usize, message: String },
    #[error("{path}: the file holds no atoms")]
    Empty { path: String },
}
