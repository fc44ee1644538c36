//! The `wobble` command line: headless screenshots, image comparison, the physics lab.

/// Counts live bytes per thread, so `wobble soak` can show memory is flat.
#[global_allocator]
static ALLOCATOR: wobble::platform::live_bytes::LiveBytes = wobble::platform::live_bytes::LiveBytes;

fn main() {
    std::process::exit(wobble::platform::run_cli());
}
