//! `pitted serve`: starts the server on a free port of 127.0.0.1, fetches the page and the wasm
//! over plain HTTP/1.1, checks status codes, content types and bytes, and stops it.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

/// Kills the server when the test ends, passed or not.
struct Server(Child);
impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn start() -> (Server, String) {
    let child = Command::new(assert_cmd::cargo::cargo_bin("pitted"))
        .args(["serve", "--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start pitted serve");
    let mut server = Server(child);
    let stdout = server.0.stdout.take().expect("stdout");
    let mut line = String::new();
    BufReader::new(stdout)
        .read_line(&mut line)
        .expect("read the address line");
    let url = line
        .split_whitespace()
        .find(|w| w.starts_with("http://"))
        .unwrap_or_else(|| panic!("no URL in {line:?}"))
        .trim_end_matches('/')
        .to_string();
    let addr = url.trim_start_matches("http://").to_string();
    assert!(
        addr.starts_with("127.0.0.1:"),
        "listens on loopback only: {addr}"
    );
    (server, addr)
}

/// One request; returns (status, headers lower-cased, body).
fn request(addr: &str, method: &str, path: &str) -> (u16, Vec<(String, String)>, Vec<u8>) {
    let mut s = TcpStream::connect(addr).expect("connect");
    s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
    write!(
        s,
        "{method} {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut raw = Vec::new();
    s.read_to_end(&mut raw).expect("read response");
    let split = raw
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("end of headers");
    let head = String::from_utf8_lossy(&raw[..split]).to_string();
    let body = raw[split + 4..].to_vec();
    let mut lines = head.lines();
    let status: u16 = lines
        .next()
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|c| c.parse().ok())
        .expect("status line");
    let headers = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(k, v)| (k.trim().to_ascii_lowercase(), v.trim().to_string()))
        .collect();
    (status, headers, body)
}

fn header<'a>(h: &'a [(String, String)], name: &str) -> Option<&'a str> {
    h.iter().find(|(k, _)| k == name).map(|(_, v)| v.as_str())
}

fn web(path: &str) -> Vec<u8> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../web")
        .join(path);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn serves_the_embedded_explorer() {
    let (_server, addr) = start();

    let (status, h, body) = request(&addr, "GET", "/");
    assert_eq!(status, 200);
    assert_eq!(header(&h, "content-type"), Some("text/html; charset=utf-8"));
    assert_eq!(body, web("index.html"));
    let page = String::from_utf8(body).unwrap();
    assert!(page.contains("pkg/pitted_wasm.js") && page.contains("app.js"));

    let (status, h, body) = request(&addr, "GET", "/index.html");
    assert_eq!(status, 200);
    assert_eq!(body, web("index.html"));
    assert!(header(&h, "content-type").unwrap().starts_with("text/html"));

    let (status, h, body) = request(&addr, "GET", "/pkg/pitted_wasm_bg.wasm");
    assert_eq!(status, 200);
    assert_eq!(header(&h, "content-type"), Some("application/wasm"));
    assert_eq!(&body[..4], b"\0asm");
    assert_eq!(
        header(&h, "content-length"),
        Some(body.len().to_string().as_str())
    );
    assert_eq!(body, web("pkg/pitted_wasm_bg.wasm"));

    for (path, mime) in [
        ("/app.js", "text/javascript; charset=utf-8"),
        ("/style.css", "text/css; charset=utf-8"),
        ("/pkg/pitted_wasm.js", "text/javascript; charset=utf-8"),
        (
            "/pkg/pitted_wasm_bg.wasm.js",
            "text/javascript; charset=utf-8",
        ),
    ] {
        let (status, h, body) = request(&addr, "GET", path);
        assert_eq!(status, 200, "{path}");
        assert_eq!(header(&h, "content-type"), Some(mime), "{path}");
        assert_eq!(body, web(&path[1..]), "{path}");
    }

    let (status, _, _) = request(&addr, "GET", "/nope.html");
    assert_eq!(status, 404);
    let (status, _, _) = request(&addr, "GET", "/../Cargo.toml");
    assert_eq!(status, 404);
    let (status, h, _) = request(&addr, "POST", "/");
    assert_eq!(status, 405);
    assert_eq!(header(&h, "allow"), Some("GET, HEAD"));
}

#[test]
fn refuses_a_port_in_use() {
    let (_server, addr) = start();
    let port = addr.rsplit(':').next().unwrap();
    let out = Command::new(assert_cmd::cargo::cargo_bin("pitted"))
        .args(["serve", "--port", port])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("cannot listen on 127.0.0.1:"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
}
