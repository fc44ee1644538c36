//! A static file server for the repository root, on loopback only.

use std::path::{Component, Path, PathBuf};
use std::sync::Arc;
use std::thread::JoinHandle;

/// A running server; the thread stops with the process.
pub struct Server {
    /// The port it listens on.
    pub port: u16,
    _thread: JoinHandle<()>,
}

fn mime(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js" | "mjs") => "text/javascript; charset=utf-8",
        Some("css") => "text/css; charset=utf-8",
        Some("wasm") => "application/wasm",
        Some("json") => "application/json",
        Some("png") => "image/png",
        Some("svg") => "image/svg+xml",
        _ => "application/octet-stream",
    }
}

/// Maps a URL path to a file under `root`; None for anything that escapes it.
fn resolve(root: &Path, url: &str) -> Option<PathBuf> {
    let path = url.split(['?', '#']).next().unwrap_or("/");
    let mut file = root.to_path_buf();
    for part in Path::new(path.trim_start_matches('/')).components() {
        match part {
            Component::Normal(p) => file.push(p),
            Component::CurDir => {}
            _ => return None,
        }
    }
    if file.is_dir() {
        file.push("index.html");
    }
    Some(file)
}

fn handle(root: &Path, request: tiny_http::Request) {
    let file = resolve(root, request.url()).filter(|f| f.is_file());
    let response = match file.as_ref().map(|f| (f, std::fs::read(f))) {
        Some((f, Ok(bytes))) => {
            let content_type = tiny_http::Header::from_bytes("Content-Type", mime(f));
            let no_cache = tiny_http::Header::from_bytes("Cache-Control", "no-store");
            let mut response = tiny_http::Response::from_data(bytes);
            for header in [content_type, no_cache].into_iter().flatten() {
                response.add_header(header);
            }
            response
        }
        _ => tiny_http::Response::from_string("not found").with_status_code(404),
    };
    // A client that hung up is not the server's problem.
    let _ = request.respond(response);
}

/// Starts serving `root` on 127.0.0.1:`port` (0 picks a free port) in a background thread.
pub fn start(root: &Path, port: u16) -> Result<Server, String> {
    let server = tiny_http::Server::http(("127.0.0.1", port))
        .map_err(|e| format!("cannot listen on 127.0.0.1:{port}: {e}"))?;
    let port = server
        .server_addr()
        .to_ip()
        .map(|a| a.port())
        .unwrap_or(port);
    let server = Arc::new(server);
    let root = root.to_path_buf();
    let thread = std::thread::spawn(move || {
        for request in server.incoming_requests() {
            handle(&root, request);
        }
    });
    Ok(Server {
        port,
        _thread: thread,
    })
}

/// Serves until the process is stopped.
pub fn serve_forever(root: &Path, port: u16) -> Result<(), String> {
    let server = start(root, port)?;
    println!(
        "Wobble is at http://127.0.0.1:{}/  (Ctrl-C stops the server)",
        server.port
    );
    server
        ._thread
        .join()
        .map_err(|_| "server thread panicked".to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_stay_inside_the_root() {
        let root = Path::new("/srv/wobble");
        assert_eq!(
            resolve(root, "/web/main.js?x=1"),
            Some(root.join("web/main.js"))
        );
        assert_eq!(resolve(root, "/../etc/passwd"), None);
        assert_eq!(resolve(root, "/web/../../x"), None);
    }

    #[test]
    fn wasm_is_served_as_wasm() {
        assert_eq!(mime(Path::new("pkg/wobble_bg.wasm")), "application/wasm");
    }
}
