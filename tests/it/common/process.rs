//! The real `aeroelm` binary as a child process: for what only a process shows (signals,
//! SIGKILL, restarts, its log output).

use super::server::Client;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A running `aeroelm serve`.
pub struct Process {
    /// The child.
    pub child: Child,
    /// Requests to it.
    pub client: Client,
    /// `127.0.0.1:PORT`.
    pub addr: String,
}

impl std::ops::Deref for Process {
    type Target = Client;
    fn deref(&self) -> &Client {
        &self.client
    }
}

/// A loopback port free now (the OS picks it; nothing holds it after the call).
pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// Starts `aeroelm serve` on `models` with `args`, stdout and stderr appended to `log`
/// (JSON lines: the output is not a terminal), and waits until it is ready.
pub fn spawn(models: &Path, args: &[&str], log: &Path) -> Process {
    let addr = format!("127.0.0.1:{}", free_port());
    let out = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(log)
        .unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_aeroelm"))
        .args(["serve", "--addr", &addr])
        .arg("--models")
        .arg(models)
        .args(args)
        .env_remove("AEROELM_TOKEN")
        .env_remove("RUST_LOG")
        .stdin(Stdio::null())
        .stdout(out.try_clone().unwrap())
        .stderr(out)
        .spawn()
        .unwrap();
    let p = Process {
        child,
        client: Client {
            base: format!("http://{addr}"),
        },
        addr,
    };
    p.wait_ready(Duration::from_secs(30));
    p
}

/// A test that fails midway must not leave its server running.
impl Drop for Process {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Process {
    /// Waits until GET /health/ready answers 200.
    pub fn wait_ready(&self, within: Duration) {
        let start = Instant::now();
        while status(&self.addr, "/health/ready") != Some(200) {
            assert!(start.elapsed() < within, "server did not become ready");
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// SIGKILL, then reaps the child.
    pub fn kill(mut self) {
        self.child.kill().unwrap();
        self.child.wait().unwrap();
    }
}

/// Status of a GET over a bare socket; None when nothing answers (refused, reset, closed).
pub fn status(addr: &str, path: &str) -> Option<u16> {
    use std::io::{Read, Write};
    let mut s = std::net::TcpStream::connect(addr).ok()?;
    s.set_read_timeout(Some(Duration::from_secs(5))).ok()?;
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"
    )
    .ok()?;
    let mut buf = [0u8; 12];
    s.read_exact(&mut buf).ok()?;
    std::str::from_utf8(&buf[9..12]).ok()?.parse().ok()
}
