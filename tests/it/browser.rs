//! A headless Chromium driven over the DevTools protocol, for the HTML report's tests: the
//! browser started with `--remote-debugging-port=0` on a fresh profile, its port read from the
//! profile's `DevToolsActivePort`, a page opened with `Target.createTarget` and driven over its
//! websocket (`Runtime.evaluate`, `Input.dispatchMouseEvent`, `Input.dispatchKeyEvent`,
//! `Page.captureScreenshot`). Every read waits at most a minute, so a stuck browser fails the
//! test instead of hanging it.
//!
//! Without a browser on PATH (`chromium`, `chromium-browser`, `google-chrome`, or the one
//! `CHROMIUM` names) the tests skip and say so, unless `ADHFIT_REQUIRE_BROWSER=1` (CI), where a
//! missing browser fails them.

use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{json, Value};
use tungstenite::{Message, WebSocket};

/// How long one reply of the browser may take.
const WAIT: Duration = Duration::from_secs(60);

/// The browser's executable: `CHROMIUM`, else the first of the usual names on PATH.
fn executable() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .flat_map(|name| std::env::split_paths(&path).map(move |d| d.join(name)))
        .find(|p| p.is_file())
}

/// A running headless browser with one page.
pub(crate) struct Browser {
    child: Child,
    page: WebSocket<TcpStream>,
    next: u64,
    _profile: tempfile::TempDir,
}

/// Opens a websocket to `path` on the browser's `port`, with the read timeout.
fn socket(port: u16, path: &str) -> WebSocket<TcpStream> {
    let stream = TcpStream::connect(("127.0.0.1", port)).expect("connect to the browser");
    stream.set_read_timeout(Some(WAIT)).unwrap();
    let url = format!("ws://127.0.0.1:{port}{path}");
    tungstenite::client(url.as_str(), stream)
        .expect("the DevTools websocket")
        .0
}

/// Sends `method` with `params` as call `id` on `ws` and returns its result (events and other
/// replies are skipped); a protocol error panics with its message.
fn call(ws: &mut WebSocket<TcpStream>, id: u64, method: &str, params: Value) -> Value {
    let msg = json!({ "id": id, "method": method, "params": params });
    ws.send(Message::text(msg.to_string()))
        .expect("send to the browser");
    let start = Instant::now();
    loop {
        assert!(start.elapsed() < WAIT, "{method}: no reply in {WAIT:?}");
        let text = match ws.read().expect("read from the browser") {
            Message::Text(t) => t.to_string(),
            _ => continue,
        };
        let v: Value = serde_json::from_str(&text).unwrap();
        if v["id"].as_u64() != Some(id) {
            continue;
        }
        if let Some(e) = v.get("error") {
            panic!("{method}: {e}");
        }
        return v["result"].clone();
    }
}

/// The port and browser websocket path from `DevToolsActivePort` in the `profile` of the
/// browser `child`.
fn active_port(child: &mut Child, profile: &Path) -> (u16, String) {
    let file = profile.join("DevToolsActivePort");
    let start = Instant::now();
    loop {
        if let Ok(text) = std::fs::read_to_string(&file) {
            let mut lines = text.lines();
            if let (Some(port), Some(path)) = (lines.next(), lines.next()) {
                return (port.trim().parse().unwrap(), path.trim().to_string());
            }
        }
        if let Ok(Some(status)) = child.try_wait() {
            panic!("the browser exited ({status}) before opening its DevTools port");
        }
        assert!(start.elapsed() < WAIT, "no DevToolsActivePort in {WAIT:?}");
        std::thread::sleep(Duration::from_millis(50));
    }
}

impl Browser {
    /// Starts the browser with a page of `width` × `height` CSS pixels; `None` (after saying
    /// so on stderr) if there is none and none is required.
    pub(crate) fn launch(width: u32, height: u32) -> Option<Self> {
        let required = std::env::var("ADHFIT_REQUIRE_BROWSER").is_ok_and(|v| v == "1");
        let Some(exe) = executable() else {
            assert!(
                !required,
                "ADHFIT_REQUIRE_BROWSER=1 but no chromium on PATH (apt-get install chromium)"
            );
            eprintln!("skipped: no chromium on PATH (set ADHFIT_REQUIRE_BROWSER=1 to require it)");
            return None;
        };
        let profile = tempfile::tempdir().unwrap();
        let mut child = Command::new(&exe)
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--no-first-run",
                "--no-default-browser-check",
                "--disable-extensions",
                "--disable-background-networking",
                "--remote-debugging-port=0",
                "--hide-scrollbars",
            ])
            .arg(format!("--window-size={width},{height}"))
            .arg(format!("--user-data-dir={}", profile.path().display()))
            .arg("about:blank")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| panic!("starting {}: {e}", exe.display()));
        let (port, browser_path) = active_port(&mut child, profile.path());
        let mut root = socket(port, &browser_path);
        let target = call(
            &mut root,
            1,
            "Target.createTarget",
            json!({"url": "about:blank"}),
        );
        let id = target["targetId"].as_str().unwrap().to_string();
        let page = socket(port, &format!("/devtools/page/{id}"));
        let _ = root.close(None);
        let mut b = Browser {
            child,
            page,
            next: 0,
            _profile: profile,
        };
        b.call(
            "Emulation.setDeviceMetricsOverride",
            json!({"width": width, "height": height, "deviceScaleFactor": 1, "mobile": false}),
        );
        Some(b)
    }

    /// A DevTools call on the page.
    pub(crate) fn call(&mut self, method: &str, params: Value) -> Value {
        self.next += 1;
        call(&mut self.page, self.next, method, params)
    }

    /// The value of the JavaScript expression `expr` (promises awaited); an exception panics.
    pub(crate) fn eval(&mut self, expr: &str) -> Value {
        let r = self.call(
            "Runtime.evaluate",
            json!({"expression": expr, "returnByValue": true, "awaitPromise": true}),
        );
        if let Some(e) = r.get("exceptionDetails") {
            panic!("{expr}: {e}");
        }
        r["result"]["value"].clone()
    }

    /// Opens the file `path` and waits until the report says it is drawn
    /// (`body[data-ready]`); returns how long that took.
    pub(crate) fn open(&mut self, path: &Path) -> Duration {
        let url = format!("file://{}", path.canonicalize().unwrap().display());
        let start = Instant::now();
        self.call("Page.navigate", json!({ "url": url }));
        loop {
            let ready = self.eval("document.body ? document.body.dataset.ready || '' : ''");
            if ready == "true" {
                return start.elapsed();
            }
            assert!(start.elapsed() < WAIT, "{url} not drawn in {WAIT:?}");
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// A left click at the page point (x, y) [CSS px].
    pub(crate) fn click(&mut self, x: f64, y: f64) {
        for kind in ["mousePressed", "mouseReleased"] {
            self.call(
                "Input.dispatchMouseEvent",
                json!({"type": kind, "x": x, "y": y, "button": "left", "clickCount": 1}),
            );
        }
    }

    /// Presses and releases the key `key` (a DOM key name: `ArrowRight`).
    pub(crate) fn key(&mut self, key: &str, code: u32) {
        for kind in ["rawKeyDown", "keyUp"] {
            self.call(
                "Input.dispatchKeyEvent",
                json!({"type": kind, "key": key, "code": key, "windowsVirtualKeyCode": code}),
            );
        }
    }

    /// A screenshot of the page as decoded RGBA pixels: (width, height, bytes).
    pub(crate) fn screenshot(&mut self) -> (u32, u32, Vec<u8>) {
        let r = self.call("Page.captureScreenshot", json!({"format": "png"}));
        let png = decode_base64(r["data"].as_str().unwrap());
        let decoder = png::Decoder::new(std::io::Cursor::new(png));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        buf.truncate(info.buffer_size());
        let rgba: Vec<u8> = match info.color_type {
            png::ColorType::Rgba => buf,
            png::ColorType::Rgb => buf
                .chunks(3)
                .flat_map(|p| [p[0], p[1], p[2], 255])
                .collect(),
            other => panic!("screenshot colour type {other:?}"),
        };
        (info.width, info.height, rgba)
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.page.close(None);
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Standard base64 (the screenshot's encoding) decoded.
fn decode_base64(s: &str) -> Vec<u8> {
    let val = |c: u8| -> Option<u32> {
        Some(u32::from(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return None,
        }))
    };
    let digits: Vec<u32> = s.bytes().filter_map(val).collect();
    let mut out = Vec::with_capacity(digits.len() * 3 / 4);
    for q in digits.chunks(4) {
        let n = q
            .iter()
            .enumerate()
            .fold(0u32, |n, (k, d)| n | d << (18 - 6 * k));
        out.extend(&[(n >> 16) as u8, (n >> 8) as u8, n as u8][..q.len() - 1]);
    }
    out
}
