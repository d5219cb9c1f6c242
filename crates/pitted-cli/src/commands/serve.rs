//! `pitted serve`: the interactive explorer (web/) served on 127.0.0.1 from files embedded in the
//! binary. The page, its script and the WebAssembly build of the model (web/pkg, built by
//! crates/pitted-wasm/build-web.sh and committed) are compiled in, so the binary needs nothing
//! else at run time.
//!
//! The server is a small HTTP/1.1 responder written for hostile clients (issue 11), on std's
//! sockets with `httparse` for the request head, because tiny_http had no bound on header lines,
//! no socket timeouts and answered requests one after another (one stalled body stopped every
//! other client):
//! - each connection has its own thread (at most [`MAX_CONNECTIONS`] at once; beyond that new
//!   connections wait in the kernel's queue), so a slow or stalled client delays nobody else;
//! - the request head is read within [`HEAD_DEADLINE`] (per read [`READ_TIMEOUT`]) and is at most
//!   [`MAX_HEAD_BYTES`] (431 otherwise), the target at most [`MAX_TARGET_BYTES`] (414);
//! - only GET and HEAD are answered (405 otherwise); a request body is never read into memory
//!   (after the answer, at most [`DRAIN_BYTES`] are read and discarded, so that the client sees
//!   the answer rather than a reset);
//! - the `Host` header (and the authority of an absolute target) must name 127.0.0.1, localhost
//!   or [::1] with the listening port, else 421: a page of another origin that rebinds its DNS
//!   name to 127.0.0.1 gets nothing;
//! - paths are matched exactly against the embedded list (no file system, no decoding), so no
//!   traversal is possible;
//! - every answer carries a Content-Security-Policy limited to the page's own files, `nosniff`,
//!   `no-referrer` and `Connection: close`.

use anyhow::{anyhow, Result};
use std::io::{Read, Write};
use std::net::{Shutdown, SocketAddr, TcpListener, TcpStream};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

/// Arguments of `pitted serve`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Port to listen on, on 127.0.0.1 only (0: any free port; the address is printed).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
}

macro_rules! web_file {
    ($path:literal, $mime:literal) => {
        (
            concat!("/", $path),
            $mime,
            include_bytes!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../web/", $path)) as &[u8],
        )
    };
}

/// The embedded files: URL path, content type, bytes.
pub const FILES: &[(&str, &str, &[u8])] = &[
    web_file!("index.html", "text/html; charset=utf-8"),
    web_file!("style.css", "text/css; charset=utf-8"),
    web_file!("app.js", "text/javascript; charset=utf-8"),
    web_file!("pkg/pitted_wasm.js", "text/javascript; charset=utf-8"),
    web_file!("pkg/pitted_wasm_bg.wasm", "application/wasm"),
    web_file!(
        "pkg/pitted_wasm_bg.wasm.js",
        "text/javascript; charset=utf-8"
    ),
];

/// Connections served at the same time; further ones wait in the listen queue.
pub const MAX_CONNECTIONS: usize = 256;
/// Largest request head (request line and headers), bytes.
pub const MAX_HEAD_BYTES: usize = 16 * 1024;
/// Largest request target, bytes.
pub const MAX_TARGET_BYTES: usize = 2048;
/// Most header fields in a request.
pub const MAX_HEADERS: usize = 64;
/// Time a client has to send its whole request head.
pub const HEAD_DEADLINE: Duration = Duration::from_secs(10);
/// Longest wait for one read of the request head.
pub const READ_TIMEOUT: Duration = Duration::from_secs(5);
/// Longest wait for one write of the answer, and for the whole answer [`WRITE_DEADLINE`].
pub const WRITE_TIMEOUT: Duration = Duration::from_secs(10);
/// Time a client has to receive the whole answer.
pub const WRITE_DEADLINE: Duration = Duration::from_secs(60);
/// Bytes of an unread request body read and discarded after the answer, at most.
pub const DRAIN_BYTES: usize = 256 * 1024;
/// Longest time spent discarding an unread request body after the answer.
pub const DRAIN_DEADLINE: Duration = Duration::from_secs(2);

/// The Content-Security-Policy of every answer: scripts, styles, the wasm and its fetch from the
/// page's own origin only (`'wasm-unsafe-eval'` lets WebAssembly compile; the base64 copy of
/// the wasm is a classic script of the same origin), the `data:,` icon, nothing framed, no forms.
pub const CONTENT_SECURITY_POLICY: &str = "default-src 'none'; script-src 'self' \
    'wasm-unsafe-eval'; style-src 'self'; img-src 'self' data:; connect-src 'self'; \
    base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

/// The embedded file for a request path (query string and fragment ignored; `/` is index.html).
/// Paths are compared byte for byte with [`FILES`]: nothing is decoded or normalised.
pub fn lookup(url: &str) -> Option<(&'static str, &'static [u8])> {
    let path = url.split(['?', '#']).next().unwrap_or("/");
    let path = if path == "/" { "/index.html" } else { path };
    FILES
        .iter()
        .find(|(p, _, _)| *p == path)
        .map(|&(_, mime, bytes)| (mime, bytes))
}

/// Whether `authority` (a Host header's value or an absolute target's authority) names this
/// server: `127.0.0.1`, `localhost` or `[::1]` (case-insensitive), with `:port`, or without a
/// port when `port` is 80.
pub fn is_local_authority(authority: &str, port: u16) -> bool {
    let a = authority.to_ascii_lowercase();
    // the host, then "" or ":port"
    let (host, given) = if a.starts_with('[') {
        match a.find(']') {
            Some(k) => a.split_at(k + 1),
            None => return false,
        }
    } else {
        a.split_at(a.find(':').unwrap_or(a.len()))
    };
    let port_ok = match given {
        "" => port == 80,
        p => p.strip_prefix(':').is_some_and(|p| {
            !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()) && p.parse() == Ok(port)
        }),
    };
    matches!(host, "127.0.0.1" | "localhost" | "[::1]") && port_ok
}

/// One answer: status, content type, body, whether the body is sent (not for HEAD), and extra
/// headers.
struct Answer {
    status: u16,
    mime: &'static str,
    body: &'static [u8],
    send_body: bool,
    allow: bool,
}

impl Answer {
    fn error(status: u16, body: &'static str) -> Answer {
        Answer {
            status,
            mime: "text/plain; charset=utf-8",
            body: body.as_bytes(),
            send_body: true,
            allow: false,
        }
    }
}

fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        400 => "Bad Request",
        404 => "Not Found",
        405 => "Method Not Allowed",
        408 => "Request Timeout",
        414 => "URI Too Long",
        421 => "Misdirected Request",
        431 => "Request Header Fields Too Large",
        _ => "Error",
    }
}

/// What the request head says, or the error answer when it is malformed, too large or foreign.
fn answer_for(head: &[u8], port: u16) -> Answer {
    let mut headers = [httparse::EMPTY_HEADER; MAX_HEADERS];
    let mut req = httparse::Request::new(&mut headers);
    match req.parse(head) {
        Ok(httparse::Status::Complete(_)) => {}
        Ok(httparse::Status::Partial) => return Answer::error(400, "incomplete request\n"),
        Err(httparse::Error::TooManyHeaders) => {
            return Answer::error(431, "too many header fields\n")
        }
        Err(_) => return Answer::error(400, "malformed request\n"),
    }
    let (Some(method), Some(target)) = (req.method, req.path) else {
        return Answer::error(400, "malformed request\n");
    };
    if target.len() > MAX_TARGET_BYTES {
        return Answer::error(414, "request target too long\n");
    }
    let mut hosts = req
        .headers
        .iter()
        .filter(|h| h.name.eq_ignore_ascii_case("host"));
    let host = match (hosts.next(), hosts.next()) {
        (Some(h), None) => match std::str::from_utf8(h.value) {
            Ok(v) => v.trim(),
            Err(_) => return Answer::error(400, "malformed Host header\n"),
        },
        (None, _) => return Answer::error(400, "a Host header is required\n"),
        (Some(_), Some(_)) => return Answer::error(400, "more than one Host header\n"),
    };
    // origin form `/path`, or absolute form `http://authority/path` whose authority must be
    // local as well (RFC 9112 §3.2.2)
    let path = if target.starts_with('/') {
        target
    } else if let Some(rest) = target
        .get(..7)
        .filter(|s| s.eq_ignore_ascii_case("http://"))
        .map(|_| &target[7..])
    {
        let (authority, path) = rest.find('/').map_or((rest, "/"), |k| rest.split_at(k));
        if !is_local_authority(authority, port) {
            return Answer::error(421, "this server answers for 127.0.0.1 only\n");
        }
        path
    } else {
        return Answer::error(400, "unsupported request target\n");
    };
    if !is_local_authority(host, port) {
        return Answer::error(421, "this server answers for 127.0.0.1 only\n");
    }
    let send_body = match method {
        "GET" => true,
        "HEAD" => false,
        _ => {
            let mut a = Answer::error(405, "method not allowed\n");
            a.allow = true;
            return a;
        }
    };
    match lookup(path) {
        Some((mime, body)) => Answer {
            status: 200,
            mime,
            body,
            send_body,
            allow: false,
        },
        None => Answer {
            send_body,
            ..Answer::error(404, "not found\n")
        },
    }
}

/// Reads the request head (up to the blank line) within the deadline and the size bound.
/// `Err(answer)` for a head that is too large or too slow; `Ok(None)` when the client went away.
fn read_head(stream: &mut TcpStream) -> Result<Option<Vec<u8>>, Answer> {
    let start = Instant::now();
    let mut head = Vec::with_capacity(1024);
    let mut buf = [0u8; 4096];
    loop {
        let left = HEAD_DEADLINE.saturating_sub(start.elapsed());
        if left.is_zero() {
            return Err(Answer::error(408, "request head not received in time\n"));
        }
        if stream
            .set_read_timeout(Some(left.min(READ_TIMEOUT)))
            .is_err()
        {
            return Ok(None);
        }
        // never read past the bound, so that nothing beyond the head is taken in
        let room = (MAX_HEAD_BYTES + 1 - head.len()).min(buf.len());
        match stream.read(&mut buf[..room]) {
            Ok(0) => return Ok(None),
            Ok(n) => {
                head.extend_from_slice(&buf[..n]);
                // a head can only have ended (or gone wrong) where a line ended
                if memchr::memchr(b'\n', &buf[..n]).is_some() {
                    let mut headers = [httparse::EMPTY_HEADER; MAX_HEADERS];
                    match httparse::Request::new(&mut headers).parse(&head) {
                        Ok(httparse::Status::Complete(end)) => {
                            head.truncate(end);
                            return Ok(Some(head));
                        }
                        Ok(httparse::Status::Partial) => {}
                        // malformed: answered from what there is, without waiting for more
                        Err(_) => return Ok(Some(head)),
                    }
                }
                if head.len() > MAX_HEAD_BYTES {
                    return Err(Answer::error(431, "request head too large\n"));
                }
            }
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) =>
            {
                return Err(Answer::error(408, "request head not received in time\n"));
            }
            Err(_) => return Ok(None),
        }
    }
}

/// Writes the answer within [`WRITE_DEADLINE`].
fn write_answer(stream: &mut TcpStream, a: &Answer) -> std::io::Result<()> {
    let mut head = format!(
        "HTTP/1.1 {} {}\r\nContent-Type: {}\r\nContent-Length: {}\r\nCache-Control: no-cache\r\n\
         Content-Security-Policy: {CONTENT_SECURITY_POLICY}\r\nX-Content-Type-Options: nosniff\r\n\
         Referrer-Policy: no-referrer\r\nCross-Origin-Resource-Policy: same-origin\r\n\
         X-Frame-Options: DENY\r\nConnection: close\r\n",
        a.status,
        reason(a.status),
        a.mime,
        a.body.len()
    );
    if a.allow {
        head.push_str("Allow: GET, HEAD\r\n");
    }
    head.push_str("\r\n");
    stream.set_write_timeout(Some(WRITE_TIMEOUT))?;
    let start = Instant::now();
    let body: &[u8] = if a.send_body { a.body } else { &[] };
    for part in [head.as_bytes(), body] {
        let mut rest = part;
        // write by write, so that a client reading a byte now and then cannot hold the
        // connection past the deadline
        while !rest.is_empty() {
            if start.elapsed() > WRITE_DEADLINE {
                return Err(std::io::ErrorKind::TimedOut.into());
            }
            match stream.write(rest) {
                Ok(0) => return Err(std::io::ErrorKind::WriteZero.into()),
                Ok(n) => rest = &rest[n..],
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => return Err(e),
            }
        }
    }
    stream.flush()
}

/// Ends the connection after the answer: our side is shut, then what the client still sends
/// (an unread body) is discarded, bounded in bytes and time, so that closing does not reset the
/// connection before the client has read the answer.
fn linger(stream: &mut TcpStream) {
    if stream.shutdown(Shutdown::Write).is_err() {
        return;
    }
    let start = Instant::now();
    let mut buf = [0u8; 8192];
    let mut drained = 0;
    while drained < DRAIN_BYTES {
        let left = DRAIN_DEADLINE.saturating_sub(start.elapsed());
        if left.is_zero() || stream.set_read_timeout(Some(left)).is_err() {
            return;
        }
        match stream.read(&mut buf) {
            Ok(0) | Err(_) => return,
            Ok(n) => drained += n,
        }
    }
}

fn serve_connection(mut stream: TcpStream, port: u16) {
    let _ = stream.set_nodelay(true);
    let answer = match read_head(&mut stream) {
        Ok(Some(head)) => answer_for(&head, port),
        Ok(None) => return,
        Err(answer) => answer,
    };
    // a client that went away or stalls is not an error of the server
    if write_answer(&mut stream, &answer).is_ok() {
        linger(&mut stream);
    }
}

/// Counts the connections being served; `acquire` waits while [`MAX_CONNECTIONS`] are.
struct Slots {
    busy: Mutex<usize>,
    freed: Condvar,
}

impl Slots {
    fn acquire(&self) {
        let mut busy = self.busy.lock().unwrap_or_else(|e| e.into_inner());
        while *busy >= MAX_CONNECTIONS {
            busy = self.freed.wait(busy).unwrap_or_else(|e| e.into_inner());
        }
        *busy += 1;
    }
    fn release(&self) {
        let mut busy = self.busy.lock().unwrap_or_else(|e| e.into_inner());
        *busy -= 1;
        self.freed.notify_one();
    }
}

/// Releases a connection's slot however its thread ends.
struct SlotGuard(Arc<Slots>);
impl Drop for SlotGuard {
    fn drop(&mut self) {
        self.0.release();
    }
}

/// Connections the kernel queues before they are accepted.
pub const LISTEN_BACKLOG: i32 = 1024;

/// Raises the listen queue from std's 128 to [`LISTEN_BACKLOG`] (the kernel caps it at
/// `net.core.somaxconn`). With 128, a burst of a thousand connections overflows the queue, the
/// kernel falls back to SYN cookies, and the first bytes a client sent with its handshake can be
/// lost: its request then arrives without its method. Listening again on a listening socket only
/// changes the queue's length (Linux, BSDs); where it fails the default stays.
fn widen_backlog(listener: &TcpListener) {
    #[cfg(unix)]
    {
        use std::os::unix::io::AsRawFd;
        // SAFETY: `listen` on the descriptor the listener owns, open for the whole call.
        let _ = unsafe { libc::listen(listener.as_raw_fd(), LISTEN_BACKLOG) };
    }
    #[cfg(not(unix))]
    let _ = listener;
}

/// Runs `pitted serve` until the process is stopped.
pub fn run(args: Args) -> Result<()> {
    let listener = TcpListener::bind(("127.0.0.1", args.port))
        .map_err(|e| anyhow!("cannot listen on 127.0.0.1:{}: {e}", args.port))?;
    widen_backlog(&listener);
    let addr: SocketAddr = listener.local_addr()?;
    {
        let mut out = std::io::stdout().lock();
        writeln!(out, "pitted explorer at http://{addr}/ (Ctrl-C stops)")?;
        out.flush()?;
    }
    let port = addr.port();
    let slots = Arc::new(Slots {
        busy: Mutex::new(0),
        freed: Condvar::new(),
    });
    for stream in listener.incoming() {
        // accept errors (a connection reset while queued, a momentary lack of descriptors) end
        // that connection only
        let Ok(stream) = stream else {
            std::thread::sleep(Duration::from_millis(10));
            continue;
        };
        slots.acquire();
        let guard = SlotGuard(Arc::clone(&slots));
        let spawned = std::thread::Builder::new()
            .name("pitted-serve".into())
            .stack_size(256 * 1024)
            .spawn(move || {
                let _guard = guard;
                serve_connection(stream, port);
            });
        // no thread to be had: the connection is dropped (closed), its slot freed with the
        // closure; the server goes on
        if spawned.is_err() {
            std::thread::sleep(Duration::from_millis(10));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookup_maps_paths_and_types() {
        assert_eq!(lookup("/").unwrap().0, "text/html; charset=utf-8");
        assert_eq!(
            lookup("/index.html?x=1").unwrap().0,
            "text/html; charset=utf-8"
        );
        let (mime, wasm) = lookup("/pkg/pitted_wasm_bg.wasm").unwrap();
        assert_eq!(mime, "application/wasm");
        assert_eq!(&wasm[..4], b"\0asm");
        assert!(lookup("/../Cargo.toml").is_none());
        assert!(lookup("/nope").is_none());
    }

    #[test]
    fn local_authorities() {
        for ok in [
            "127.0.0.1:8080",
            "localhost:8080",
            "LocalHost:8080",
            "[::1]:8080",
        ] {
            assert!(is_local_authority(ok, 8080), "{ok}");
        }
        assert!(is_local_authority("localhost", 80));
        assert!(is_local_authority("[::1]", 80));
        for bad in [
            "localhost",
            "127.0.0.1",
            "localhost:8081",
            "localhost:08080x",
            "localhost:",
            "evil.example:8080",
            "127.0.0.1.evil.example:8080",
            "localhost.:8080",
            "[::1]8080",
            "[::2]:8080",
            "127.0.0.2:8080",
            "localhost:8080:8080",
            "localhost:+8080",
            "",
        ] {
            assert!(!is_local_authority(bad, 8080), "{bad}");
        }
    }

    fn status(head: &str) -> u16 {
        answer_for(head.as_bytes(), 8080).status
    }

    #[test]
    fn answers_by_method_host_and_target() {
        let h = "Host: 127.0.0.1:8080\r\n\r\n";
        assert_eq!(status(&format!("GET / HTTP/1.1\r\n{h}")), 200);
        assert_eq!(status(&format!("HEAD /app.js HTTP/1.1\r\n{h}")), 200);
        assert!(!answer_for(format!("HEAD / HTTP/1.1\r\n{h}").as_bytes(), 8080).send_body);
        for m in [
            "POST", "PUT", "DELETE", "OPTIONS", "PATCH", "TRACE", "CONNECT",
        ] {
            assert_eq!(status(&format!("{m} / HTTP/1.1\r\n{h}")), 405, "{m}");
        }
        assert_eq!(status("GET / HTTP/1.1\r\nHost: evil.example\r\n\r\n"), 421);
        assert_eq!(status("GET / HTTP/1.1\r\n\r\n"), 400);
        assert_eq!(
            status("GET / HTTP/1.1\r\nHost: localhost:8080\r\nHost: evil\r\n\r\n"),
            400
        );
        assert_eq!(
            status(&format!("GET http://evil.example/ HTTP/1.1\r\n{h}")),
            421
        );
        assert_eq!(
            status(&format!("GET http://localhost:8080/app.js HTTP/1.1\r\n{h}")),
            200
        );
        assert_eq!(
            status(&format!("GET https://localhost:8080/ HTTP/1.1\r\n{h}")),
            400
        );
        assert_eq!(status(&format!("GET * HTTP/1.1\r\n{h}")), 400);
        for t in [
            "/../Cargo.toml",
            "/%2e%2e/Cargo.toml",
            "/pkg/..%2f..%2fCargo.toml",
            "/pkg%2fpitted_wasm.js",
            "//etc/passwd",
            "/./index.html",
        ] {
            assert_eq!(status(&format!("GET {t} HTTP/1.1\r\n{h}")), 404, "{t}");
        }
        let long = format!("GET /{} HTTP/1.1\r\n{h}", "a".repeat(MAX_TARGET_BYTES));
        assert_eq!(status(&long), 414);
        let many: String = (0..MAX_HEADERS + 1)
            .map(|k| format!("X-{k}: v\r\n"))
            .collect();
        assert_eq!(status(&format!("GET / HTTP/1.1\r\n{many}{h}")), 431);
        assert_eq!(status("GARBAGE\r\n\r\n"), 400);
    }
}
