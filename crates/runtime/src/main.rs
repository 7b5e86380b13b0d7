//! Real-time trajectory streaming to MIT drivers (not yet built).
fn main() {
    eprintln!("runtime: not yet implemented");
    std::process::exit(1);
}
