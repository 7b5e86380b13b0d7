//! The `dircon` command line.
fn main() {
    eprintln!("dircon: not yet implemented");
    std::process::exit(1);
}
