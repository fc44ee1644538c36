//! A static file server for the page only: `index.html`, `web/`, `pkg/`, `assets/` and
//! `examples/`, by an allowlist of folders and file types. Everything else is a 404.

use std::net::IpAddr;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::thread::JoinHandle;

/// A running server; the thread stops with the process.
pub struct Server {
    /// The port it listens on.
    pub port: u16,
    _thread: JoinHandle<()>,
}

/// Top-level folders the page needs (the peers bench loads ammo.js from `web/node_modules`).
const SERVED_FOLDERS: [&str; 5] = ["web", "pkg", "pkg-gl", "assets", "examples"];

/// The MIME type of a file the page may load; None for any other type (never served).
fn mime(path: &Path) -> Option<&'static str> {
    Some(match path.extension().and_then(|e| e.to_str())? {
        "html" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "css" => "text/css; charset=utf-8",
        "wasm" => "application/wasm",
        "json" => "application/json",
        "png" => "image/png",
        "jpg" | "jpeg" => "image/jpeg",
        "svg" => "image/svg+xml",
        "glb" => "model/gltf-binary",
        "gltf" => "model/gltf+json",
        "bin" => "application/octet-stream",
        _ => return None,
    })
}

/// Whether a path relative to the root (as `/`-free parts) is one the page may load.
fn allowed(parts: &[&str]) -> bool {
    let hidden = parts.iter().any(|p| p.is_empty() || p.starts_with('.'));
    let public = match parts {
        ["index.html"] => true,
        // The tests, npm's files and every package but the bench's ammo.js stay private.
        ["web", "tests", ..] | ["web", "package.json" | "package-lock.json"] => false,
        ["web", "node_modules", package, ..] => *package == "ammojs-typed",
        [folder, _, ..] => SERVED_FOLDERS.contains(folder),
        _ => false,
    };
    public && !hidden
}

/// Maps a request target to a file under `root` (already canonical); None for anything not
/// served: outside the allowlist, dot-files, traversal in any spelling, symlinks that lead out.
fn resolve(root: &Path, target: &str) -> Option<PathBuf> {
    let path = target.split(['?', '#']).next()?;
    let decoded = percent_encoding::percent_decode_str(path)
        .decode_utf8()
        .ok()?;
    if decoded.contains(['\\', '\0']) {
        return None;
    }
    let relative = decoded.strip_prefix('/')?;
    let mut parts: Vec<&str> = relative.split('/').collect();
    // "/" and "dir/" mean the folder's index.html.
    if parts.last() == Some(&"") {
        parts.pop();
        parts.push("index.html");
    }
    if !allowed(&parts) {
        return None;
    }
    let mut file = root.to_path_buf();
    file.extend(&parts);
    if file.is_dir() {
        file.push("index.html");
    }
    // Symlinks are followed, then the real path must pass the same checks.
    let real = file.canonicalize().ok()?;
    let real_parts: Vec<&str> = real
        .strip_prefix(root)
        .ok()?
        .iter()
        .map(|p| p.to_str())
        .collect::<Option<_>>()?;
    (allowed(&real_parts) && real.is_file() && mime(&real).is_some()).then_some(real)
}

fn not_found() -> tiny_http::ResponseBox {
    tiny_http::Response::from_string("not found\n")
        .with_status_code(404)
        .boxed()
}

fn respond(root: &Path, request: &tiny_http::Request) -> tiny_http::ResponseBox {
    if !matches!(
        request.method(),
        tiny_http::Method::Get | tiny_http::Method::Head
    ) {
        return tiny_http::Response::from_string("only GET and HEAD\n")
            .with_status_code(405)
            .boxed();
    }
    let Some(file) = resolve(root, request.url()) else {
        return not_found();
    };
    let (Some(content_type), Ok(bytes)) = (mime(&file), std::fs::read(&file)) else {
        return not_found();
    };
    // A length rather than chunks, so the page can show download progress.
    let mut response = tiny_http::Response::from_data(bytes).with_chunked_threshold(usize::MAX);
    for (name, value) in [
        ("Content-Type", content_type),
        ("Cache-Control", "no-store"),
        ("X-Content-Type-Options", "nosniff"),
    ] {
        if let Ok(header) = tiny_http::Header::from_bytes(name, value) {
            response.add_header(header);
        }
    }
    response.boxed()
}

/// Starts serving the page under `root` on `host`:`port` (0 picks a free port) in a
/// background thread.
pub fn start(root: &Path, host: IpAddr, port: u16) -> Result<Server, String> {
    let root = root
        .canonicalize()
        .map_err(|e| format!("{}: {e}", root.display()))?;
    let server = tiny_http::Server::http((host, port))
        .map_err(|e| format!("cannot listen on {host}:{port}: {e}"))?;
    let port = server
        .server_addr()
        .to_ip()
        .map(|a| a.port())
        .unwrap_or(port);
    let server = Arc::new(server);
    let thread = std::thread::spawn(move || {
        for request in server.incoming_requests() {
            let response = respond(&root, &request);
            // A client that hung up is not the server's problem.
            let _ = request.respond(response);
        }
    });
    Ok(Server {
        port,
        _thread: thread,
    })
}

/// Serves until the process is stopped; warns when `host` is reachable from other machines.
pub fn serve_forever(root: &Path, host: IpAddr, port: u16) -> Result<(), String> {
    let server = start(root, host, port)?;
    if !host.is_loopback() {
        eprintln!(
            "xtask: warning: listening on {host}, not loopback: anyone who can reach this \
             machine can load the page (only index.html, web/, pkg/, assets/, examples/)"
        );
    }
    let shown = match host {
        IpAddr::V6(h) => format!("[{h}]"),
        IpAddr::V4(h) => h.to_string(),
    };
    println!(
        "Wobble is at http://{shown}:{}/  (Ctrl-C stops the server)",
        server.port
    );
    server
        ._thread
        .join()
        .map_err(|_| "server thread panicked".to_owned())
}

#[cfg(test)]
mod tests;
