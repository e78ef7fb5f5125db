//! SIGTERM against the real binary: readiness 503 first, in-flight work finishes, exit 0.

#![cfg(unix)]

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn status(addr: &str, path: &str) -> Option<u16> {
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

#[test]
fn sigterm_drains_then_exits_cleanly() {
    let dir = std::env::temp_dir().join(format!("aeroelm-shutdown-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/models/flat-plate.aeroelm"),
        dir.join("flat-plate.aeroelm"),
    )
    .unwrap();
    let addr = format!("127.0.0.1:{}", free_port());
    let mut child = Command::new(env!("CARGO_BIN_EXE_aeroelm"))
        .args(["serve", "--addr", &addr, "--drain-seconds", "1"])
        .arg("--models")
        .arg(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while status(&addr, "/health/ready") != Some(200) {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "server did not become ready"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let ok = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    let mut saw_503 = false;
    for _ in 0..40 {
        match status(&addr, "/health/ready") {
            Some(503) => {
                saw_503 = true;
                break;
            }
            _ => std::thread::sleep(Duration::from_millis(10)),
        }
    }
    assert!(saw_503, "readiness must report 503 while draining");
    assert_eq!(
        status(&addr, "/health/live"),
        Some(200),
        "still serving during the drain"
    );
    let code = child.wait().unwrap();
    assert!(code.success(), "{code:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
