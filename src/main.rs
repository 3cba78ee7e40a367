//! The `swish` binary: the command line in `swish::cli`.

fn main() -> std::process::ExitCode {
    swish::cli::main()
}
