//! The server against real requests: a temporary tree with the page, a `.git`, a `target/`,
//! dot-files and symlinks, asked over raw TCP so no client normalises the paths first.

use super::*;
use std::io::{Read, Write};
use std::net::{Ipv4Addr, TcpStream};

struct Tree {
    root: PathBuf,
}

impl Drop for Tree {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.root);
    }
}

fn write(root: &Path, path: &str, text: &str) {
    let file = root.join(path);
    std::fs::create_dir_all(file.parent().expect("a parent")).expect("mkdir");
    std::fs::write(file, text).expect("write");
}

fn tree() -> Tree {
    let root = std::env::temp_dir().join(format!("wobble-serve-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    for (path, text) in [
        ("index.html", "<html>page</html>"),
        ("web/main.js", "export {}"),
        ("web/wobble.css", "body {}"),
        ("web/.secret.js", "hidden"),
        ("pkg/wobble_bg.wasm", "\0asm"),
        ("pkg-gl/wobble_bg.wasm", "\0asm"),
        ("assets/scenes/basic.json", "{}"),
        ("assets/models/hero.glb", "glTF"),
        ("examples/embed/index.html", "<html>embed</html>"),
        ("examples/resolution_sweep.rs", "fn main() {}"),
        (".git/config", "[core]"),
        (".git/state.json", "[core]"),
        ("target/release/wobble", "ELF"),
        ("README.md", "# readme"),
        ("web/tests/page.test.mjs", "test"),
        ("web/package.json", "{}"),
        ("web/node_modules/binaryen/index.js", "big"),
        ("web/node_modules/ammojs-typed/ammo/ammo.wasm.js", "ammo"),
        ("Cargo.toml", "[package]"),
    ] {
        write(&root, path, text);
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::symlink;
        let outside = std::env::temp_dir().join(format!("wobble-outside-{}", std::process::id()));
        std::fs::write(&outside, "outside").expect("write");
        symlink(&outside, root.join("web/out.js")).expect("symlink");
        symlink(root.join(".git/state.json"), root.join("assets/git.json")).expect("symlink");
        symlink(root.join("web/main.js"), root.join("assets/main.js")).expect("symlink");
    }
    Tree { root }
}

/// Status line, headers and body of one raw request.
fn get(port: u16, method: &str, target: &str) -> (u16, String, String) {
    let mut stream = TcpStream::connect((Ipv4Addr::LOCALHOST, port)).expect("connect");
    write!(
        stream,
        "{method} {target} HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n"
    )
    .expect("send");
    let mut reply = String::new();
    stream.read_to_string(&mut reply).expect("read");
    let (head, body) = reply.split_once("\r\n\r\n").unwrap_or((&reply, ""));
    let status = head
        .split(' ')
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    (status, head.to_ascii_lowercase(), body.to_owned())
}

#[test]
fn serves_the_page_with_its_types_and_nothing_else() {
    let tree = tree();
    let server = start(&tree.root, IpAddr::V4(Ipv4Addr::LOCALHOST), 0).expect("start");
    let port = server.port;
    for (target, mime, body) in [
        ("/", "text/html", "<html>page</html>"),
        (
            "/index.html?scene=level#x",
            "text/html",
            "<html>page</html>",
        ),
        ("/web/main.js", "text/javascript", "export {}"),
        ("/web/wobble.css", "text/css", "body {}"),
        ("/pkg/wobble_bg.wasm", "application/wasm", "\0asm"),
        ("/pkg-gl/wobble_bg.wasm", "application/wasm", "\0asm"),
        ("/assets/scenes/basic.json", "application/json", "{}"),
        ("/assets/models/hero.glb", "model/gltf-binary", "glTF"),
        ("/examples/embed/", "text/html", "<html>embed</html>"),
        ("/web/%6dain.js", "text/javascript", "export {}"),
        ("/assets/main.js", "text/javascript", "export {}"),
        (
            "/web/node_modules/ammojs-typed/ammo/ammo.wasm.js",
            "text/javascript",
            "ammo",
        ),
    ] {
        let (status, head, got) = get(port, "GET", target);
        assert_eq!(status, 200, "{target}");
        assert!(
            head.contains(&format!("content-type: {mime}")),
            "{target}: {head}"
        );
        assert!(head.contains("x-content-type-options: nosniff"), "{target}");
        assert_eq!(got, body, "{target}");
    }
    // Big files too carry their length (not chunks): the page's progress bar needs it.
    let big = "\0".repeat(100_000);
    write(&tree.root, "pkg/big_bg.wasm", &big);
    let (status, head, got) = get(port, "GET", "/pkg/big_bg.wasm");
    assert_eq!((status, got.len()), (200, big.len()));
    assert!(head.contains("content-length: 100000"), "{head}");
    assert!(!head.contains("chunked"), "{head}");
    let refused = [
        "/.git/config",
        "/.git/",
        "/target/release/wobble",
        "/README.md",
        "/Cargo.toml",
        "/web/.secret.js",
        "/web/tests/page.test.mjs",
        "/web/package.json",
        "/web/node_modules/binaryen/index.js",
        "/web/",
        "/web",
        "/pkg/",
        "/examples/resolution_sweep.rs",
        "/../etc/passwd",
        "/web/../.git/config",
        "/web/../../../../etc/passwd",
        "/%2e%2e/%2e%2e/etc/passwd",
        "/web/%2E%2E/.git/config",
        "/web/%2e%2e%2f.git%2fconfig",
        "/web\\..\\.git\\config",
        "/web/..%5c.git%5cconfig",
        "//etc/passwd",
        "/etc/passwd",
        "/web//main.js",
        "/web/main.js%00.html",
        "/web/out.js",
        "/assets/git.json",
        "/nothing-here.html",
        "http://localhost/.git/config",
        "/web/%ff.js",
    ];
    for target in refused {
        let (status, _, body) = get(port, "GET", target);
        assert_eq!(status, 404, "{target} answered {status}: {body}");
        assert!(
            !body.contains("[core]") && !body.contains("ELF"),
            "{target}"
        );
    }
    let (status, _, body) = get(port, "HEAD", "/web/main.js");
    assert_eq!((status, body.as_str()), (200, ""));
    let (status, _, _) = get(port, "POST", "/web/main.js");
    assert_eq!(status, 405);
}
