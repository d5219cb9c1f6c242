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

// ---------- hostile clients (issue 11) ----------

/// Sends `raw` bytes as they are and reads the whole answer (the server closes every
/// connection); returns the status code (0 when the connection ended without an answer).
fn raw_status(addr: &str, raw: &[u8]) -> u16 {
    let mut s = TcpStream::connect(addr).expect("connect");
    s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
    s.set_write_timeout(Some(Duration::from_secs(20))).unwrap();
    // the server may answer and close before the whole of a large request is written
    let _ = s.write_all(raw);
    let mut out = Vec::new();
    let _ = s.read_to_end(&mut out);
    status_of(&out)
}

fn status_of(answer: &[u8]) -> u16 {
    std::str::from_utf8(&answer[..answer.len().min(12)])
        .ok()
        .and_then(|l| l.strip_prefix("HTTP/1.1 "))
        .and_then(|l| l.get(..3))
        .and_then(|c| c.parse().ok())
        .unwrap_or(0)
}

/// A well-behaved client fetching the page every 50 ms until `stop`, and at least three times:
/// (answers, the slowest answer). Every answer must be 200 with the whole page. (At least three,
/// because an attack that the server disposes of within ~100 ms leaves time for only two: the
/// thousand concurrent requests once did, and the test failed on its count, not on the server.)
fn watch(addr: &str, stop: &std::sync::atomic::AtomicBool) -> (usize, Duration) {
    let page = web("index.html");
    let (mut n, mut slowest) = (0, Duration::ZERO);
    while n < 3 || !stop.load(std::sync::atomic::Ordering::Relaxed) {
        let t = std::time::Instant::now();
        let (status, _, body) = request(addr, "GET", "/");
        slowest = slowest.max(t.elapsed());
        assert_eq!(status, 200);
        assert_eq!(body, page);
        n += 1;
        std::thread::sleep(Duration::from_millis(50));
    }
    (n, slowest)
}

/// Runs `hostile` while a well-behaved client keeps fetching the page; the page must keep
/// coming, each time within `bound` (generous: the test machine may be loaded).
fn while_watched(addr: &str, hostile: impl FnOnce()) {
    let stop = std::sync::atomic::AtomicBool::new(false);
    let bound = Duration::from_secs(3);
    std::thread::scope(|s| {
        let w = s.spawn(|| watch(addr, &stop));
        hostile();
        stop.store(true, std::sync::atomic::Ordering::Relaxed);
        let (n, slowest) = w.join().expect("the watching client");
        assert!(
            slowest < bound,
            "an answer took {slowest:?} while under attack ({n} answers)"
        );
    });
}

#[cfg(target_os = "linux")]
fn resident_kib(server: &Server) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{}/status", server.0.id())).unwrap();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .expect("VmRSS")
}

#[test]
fn security_headers_and_head() {
    let (_server, addr) = start();
    for path in ["/", "/app.js", "/pkg/pitted_wasm_bg.wasm", "/nope"] {
        let (_, h, _) = request(&addr, "GET", path);
        let csp = header(&h, "content-security-policy").expect("CSP");
        for part in [
            "default-src 'none'",
            "script-src 'self' 'wasm-unsafe-eval'",
            "connect-src 'self'",
            "frame-ancestors 'none'",
        ] {
            assert!(csp.contains(part), "{path}: {csp}");
        }
        assert_eq!(header(&h, "x-content-type-options"), Some("nosniff"));
        assert_eq!(header(&h, "referrer-policy"), Some("no-referrer"));
    }
    let (status, h, body) = request(&addr, "HEAD", "/pkg/pitted_wasm_bg.wasm");
    assert_eq!(status, 200);
    assert!(body.is_empty());
    assert_eq!(
        header(&h, "content-length"),
        Some(web("pkg/pitted_wasm_bg.wasm").len().to_string().as_str())
    );
}

#[test]
fn foreign_hosts_and_traversal_are_refused() {
    let (_server, addr) = start();
    let port = addr.rsplit(':').next().unwrap().to_string();
    let get = |target: &str, host: &str| {
        raw_status(
            &addr,
            format!("GET {target} HTTP/1.1\r\nHost: {host}\r\n\r\n").as_bytes(),
        )
    };
    for host in [
        format!("127.0.0.1:{port}"),
        format!("localhost:{port}"),
        format!("[::1]:{port}"),
    ] {
        assert_eq!(get("/", &host), 200, "{host}");
    }
    let local = format!("127.0.0.1:{port}");
    for host in [
        "evil.example".to_string(),
        format!("evil.example:{port}"),
        "127.0.0.1".to_string(),
        format!("127.0.0.1:{}", port.parse::<u32>().unwrap() + 1),
        format!("localhost.evil.example:{port}"),
    ] {
        assert_eq!(get("/", &host), 421, "{host}");
    }
    assert_eq!(raw_status(&addr, b"GET / HTTP/1.1\r\n\r\n"), 400);
    assert_eq!(get("http://evil.example/", &local), 421);
    assert_eq!(get(&format!("http://{local}/app.js"), &local), 200);
    for target in [
        "/../Cargo.toml",
        "/../../../../etc/passwd",
        "/%2e%2e/Cargo.toml",
        "/%2E%2E%2FCargo.toml",
        "/pkg/..%2f..%2fCargo.toml",
        "/pkg%2f..%2f..%2fCargo.toml",
        "/..\\..\\Cargo.toml",
        "//etc/passwd",
        "/pkg/../index.html",
        "/index.html%00",
        "/web/index.html",
    ] {
        assert_eq!(get(target, &local), 404, "{target}");
    }
    assert_eq!(get("file:///etc/passwd", &local), 400);
    assert_eq!(get("*", &local), 400);
    let long = format!("/{}", "a".repeat(5000));
    assert_eq!(get(&long, &local), 414);
    let huge_header = format!(
        "GET / HTTP/1.1\r\nHost: {local}\r\nX-Big: {}\r\n\r\n",
        "b".repeat(20_000)
    );
    assert_eq!(raw_status(&addr, huge_header.as_bytes()), 431);
    assert_eq!(raw_status(&addr, b"\x00\xff\r\n\r\n"), 400);
    // a malformed line is answered at once, without waiting for the end of the head
    let t = std::time::Instant::now();
    assert_eq!(raw_status(&addr, b"\x00\xff garbage\r\n"), 400);
    assert!(t.elapsed() < Duration::from_secs(5), "{:?}", t.elapsed());
    // bare LF line ends are a complete head too
    let lf = format!("GET /app.js HTTP/1.1\nHost: {local}\n\n");
    assert_eq!(raw_status(&addr, lf.as_bytes()), 200);
}

#[test]
fn bodies_are_never_read_and_stalled_clients_delay_nobody() {
    let (server, addr) = start();
    let host = format!("Host: {addr}\r\n");
    while_watched(&addr, || {
        // a body announced as 93 GB (this aborted the server once)
        let t = std::time::Instant::now();
        let post = format!("POST / HTTP/1.1\r\n{host}Content-Length: 99999999999\r\n\r\n");
        assert_eq!(raw_status(&addr, post.as_bytes()), 405);
        assert!(t.elapsed() < Duration::from_secs(5), "{:?}", t.elapsed());
        // ... and one followed by 4 MB of it: answered, the rest discarded, not kept
        let mut big = post.into_bytes();
        big.extend_from_slice(&vec![b'x'; 4 << 20]);
        assert_eq!(raw_status(&addr, &big), 405);
        #[cfg(target_os = "linux")]
        assert!(
            resident_kib(&server) < 200 * 1024,
            "{} KiB",
            resident_kib(&server)
        );
        // a GET announcing a body it never sends is answered without waiting for it
        let get = format!("GET / HTTP/1.1\r\n{host}Content-Length: 1000000\r\n\r\n");
        assert_eq!(raw_status(&addr, get.as_bytes()), 200);

        // stalled bodies and slowloris heads, held open while the watcher is served
        let mut held = Vec::new();
        for k in 0..20 {
            let mut s = TcpStream::connect(&addr).unwrap();
            let head = if k % 2 == 0 {
                format!("POST / HTTP/1.1\r\n{host}Content-Length: 1000000\r\n\r\nabc")
            } else {
                format!("GET / HTTP/1.1\r\n{host}X-Slow: ")
            };
            s.write_all(head.as_bytes()).unwrap();
            held.push(s);
        }
        // one more slowloris client sends a byte of its head every 0.5 s: the head deadline
        // (10 s) ends it with 408, however active it is
        let mut slow = TcpStream::connect(&addr).unwrap();
        slow.write_all(b"GET / HTTP/1.1\r\n").unwrap();
        slow.set_read_timeout(Some(Duration::from_millis(500)))
            .unwrap();
        let t = std::time::Instant::now();
        let mut answer = Vec::new();
        let mut buf = [0u8; 4096];
        loop {
            assert!(t.elapsed() < Duration::from_secs(20), "never cut off");
            let _ = slow.write_all(b"X");
            match slow.read(&mut buf) {
                Ok(0) => break,
                Ok(n) => answer.extend_from_slice(&buf[..n]),
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
                Err(e) if e.kind() == std::io::ErrorKind::TimedOut => {}
                Err(_) => break,
            }
        }
        assert_eq!(status_of(&answer), 408);
        let took = t.elapsed();
        assert!(
            took > Duration::from_secs(8) && took < Duration::from_secs(14),
            "{took:?}"
        );
        drop(held);
    });
}

#[test]
fn a_thousand_concurrent_requests_are_all_answered() {
    let (_server, addr) = start();
    let n = 1000;
    let barrier = std::sync::Barrier::new(n);
    let ok = std::sync::atomic::AtomicUsize::new(0);
    let failures = std::sync::Mutex::new(Vec::new());
    let css = web("style.css");
    while_watched(&addr, || {
        std::thread::scope(|s| {
            for _ in 0..n {
                std::thread::Builder::new()
                    .stack_size(64 * 1024)
                    .spawn_scoped(s, || {
                        barrier.wait();
                        let (status, _, body) = request(&addr, "GET", "/style.css");
                        if status == 200 && body == css {
                            ok.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        } else {
                            failures.lock().unwrap().push((status, body.len()));
                        }
                    })
                    .expect("spawn a client");
            }
        });
    });
    let failures = failures.into_inner().unwrap();
    assert!(failures.is_empty(), "(status, body bytes): {failures:?}");
    assert_eq!(ok.into_inner(), n);
}
