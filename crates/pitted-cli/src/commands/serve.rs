//! `pitted serve`: the interactive explorer (web/) served on 127.0.0.1 from files embedded in the
//! binary. The page, its script and the WebAssembly build of the model (web/pkg, built by
//! crates/pitted-wasm/build-web.sh and committed) are compiled in, so the binary needs nothing
//! else at run time.

use anyhow::{anyhow, Result};
use std::io::Write;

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

/// The embedded file for a request path (query string ignored; `/` is index.html).
pub fn lookup(url: &str) -> Option<(&'static str, &'static [u8])> {
    let path = url.split(['?', '#']).next().unwrap_or("/");
    let path = if path == "/" { "/index.html" } else { path };
    FILES
        .iter()
        .find(|(p, _, _)| *p == path)
        .map(|&(_, mime, bytes)| (mime, bytes))
}

fn header(name: &str, value: &str) -> tiny_http::Header {
    tiny_http::Header::from_bytes(name.as_bytes(), value.as_bytes())
        .expect("static header is valid")
}

/// Runs `pitted serve` until the process is stopped.
pub fn run(args: Args) -> Result<()> {
    let server = tiny_http::Server::http(("127.0.0.1", args.port))
        .map_err(|e| anyhow!("cannot listen on 127.0.0.1:{}: {e}", args.port))?;
    let addr = server
        .server_addr()
        .to_ip()
        .ok_or_else(|| anyhow!("the server has no IP address"))?;
    {
        let mut out = std::io::stdout().lock();
        writeln!(out, "pitted explorer at http://{addr}/ (Ctrl-C stops)")?;
        out.flush()?;
    }
    for request in server.incoming_requests() {
        let method = request.method().clone();
        let response = match method {
            tiny_http::Method::Get | tiny_http::Method::Head => match lookup(request.url()) {
                // Content-Length rather than chunked transfer, for every size
                Some((mime, bytes)) => tiny_http::Response::from_data(bytes)
                    .with_chunked_threshold(usize::MAX)
                    .with_header(header("Content-Type", mime))
                    .with_header(header("Cache-Control", "no-cache"))
                    .with_header(header("X-Content-Type-Options", "nosniff")),
                None => tiny_http::Response::from_data(&b"not found\n"[..])
                    .with_status_code(404)
                    .with_header(header("Content-Type", "text/plain; charset=utf-8")),
            },
            _ => tiny_http::Response::from_data(&b"method not allowed\n"[..])
                .with_status_code(405)
                .with_header(header("Allow", "GET, HEAD"))
                .with_header(header("Content-Type", "text/plain; charset=utf-8")),
        };
        // a client that went away is not an error of the server
        let _ = request.respond(response);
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
}
