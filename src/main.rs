//! The `wobble` command line: headless screenshots, image comparison, the physics lab.

/// Counts live bytes per thread, so `wobble soak` can show memory is flat.
#[global_allocator]
static ALLOCATOR: wobble::platform::live_bytes::LiveBytes = wobble::platform::live_bytes::LiveBytes;

fn main() {
    // Like other command-line tools: output into a closed pipe (`wobble hash | head`) ends the
    // process quietly; Rust ignores SIGPIPE, and println! would panic on the write error.
    #[cfg(unix)]
    // SAFETY: restores one signal's default disposition before any other thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("wobble=warn"))
        .init();
    std::process::exit(wobble::platform::run_cli());
}
