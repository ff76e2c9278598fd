use std::process::ExitCode;

fn main() -> ExitCode {
    molfocus::cli::main()
}
