//! The `studies` command; all of it lives in the `rmct-cli` crate.
fn main() -> std::process::ExitCode {
    rmct_cli::main()
}
