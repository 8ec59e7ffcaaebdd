//! The `warpscope` binary: the command line lives in the library (`warpscope::cli`).

fn main() -> std::process::ExitCode {
    warpscope::cli::main()
}
