//! `runtime`: see the library's documentation and `runtime --help`.
fn main() -> std::process::ExitCode {
    runtime::app::main()
}
