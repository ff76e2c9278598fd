//! Where the benchmarks find their inputs: the project's test files (the repository's
//! `tests/data`, which the shipped binary does not hold), in the folder `--data` names, else
//! `tests/data` under the working folder. A missing file is an error that says what to do.

use crate::structure::{Loaded, load_path};
use std::error::Error;
use std::path::PathBuf;
use std::sync::OnceLock;

static FOLDER: OnceLock<PathBuf> = OnceLock::new();

/// Takes `--data` (once, before any benchmark reads a file).
pub fn set_folder(folder: Option<PathBuf>) {
    let _ = FOLDER.set(folder.unwrap_or_else(|| PathBuf::from("tests/data")));
}

fn folder() -> &'static PathBuf {
    FOLDER.get_or_init(|| PathBuf::from("tests/data"))
}

/// The test file `name` (a path inside the data folder: `writers/water_box_gemmi.pdb.gz`).
pub fn file(name: &str) -> Result<PathBuf, String> {
    let path = folder().join(name);
    if !path.is_file() {
        return Err(format!(
            "{}: not found; the benchmarks read the molfocus repository's test files: run `molfocus bench` from the repository's root, or give --data PATH/TO/molfocus/tests/data",
            path.display()
        ));
    }
    Ok(path)
}

/// The test file `name`, read.
pub fn load(name: &str) -> Result<Loaded, Box<dyn Error>> {
    Ok(load_path(&file(name)?)?)
}
