//! The `molfocus` command: the viewer, and headless rendering, comparison, recording and
//! benchmarks (`molfocus --help`).

use std::process::ExitCode;

fn main() -> ExitCode {
    molfocus::cli::main()
}
