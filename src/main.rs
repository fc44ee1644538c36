//! The `wobble` command line: headless screenshots, image comparison, the physics lab.

fn main() {
    std::process::exit(wobble::platform::run_cli());
}
