//! A private throw-away PostgreSQL cluster for one test: `initdb` into a temporary
//! folder, `pg_ctl` on a free loopback port (as the unprivileged `postgres` user when
//! the tests run as root: PostgreSQL refuses to run as root), stopped and removed on drop.
//!
//! Where no PostgreSQL binaries exist the tests that need one are skipped with a loud
//! message, unless `AEROELM_PG_REQUIRED=1` (CI) makes that a failure.

use super::process::free_port;
use std::path::PathBuf;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// A running cluster.
pub struct Cluster {
    dir: PathBuf,
    bin: PathBuf,
    port: u16,
    /// `postgres://aeroelm@127.0.0.1:PORT/postgres`.
    pub url: String,
}

/// The folder of `initdb` and `pg_ctl`: `AEROELM_PG_BIN`, else the newest
/// `/usr/lib/postgresql/*/bin`, else `pg_config --bindir`.
fn bin_dir() -> Option<PathBuf> {
    if let Ok(d) = std::env::var("AEROELM_PG_BIN") {
        return Some(PathBuf::from(d));
    }
    let mut found: Vec<PathBuf> = std::fs::read_dir("/usr/lib/postgresql")
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path().join("bin")))
        .filter(|b| b.join("initdb").exists())
        .collect();
    found.sort();
    if let Some(b) = found.pop() {
        return Some(b);
    }
    let out = Command::new("pg_config").arg("--bindir").output().ok()?;
    let b = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    b.join("initdb").exists().then_some(b)
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

impl Cluster {
    /// Starts a cluster, or None (after a loud message) where PostgreSQL is missing.
    pub fn start(name: &str) -> Option<Cluster> {
        let Some(bin) = bin_dir() else {
            assert!(
                std::env::var("AEROELM_PG_REQUIRED").as_deref() != Ok("1"),
                "AEROELM_PG_REQUIRED=1 but no PostgreSQL binaries were found"
            );
            eprintln!(
                "\n*** SKIPPED {name}: no PostgreSQL binaries (initdb, pg_ctl) found; \
                 install PostgreSQL or set AEROELM_PG_BIN ***\n"
            );
            return None;
        };
        let dir = super::fresh_dir(&format!("pg-{name}"));
        if is_root() {
            let ok = Command::new("chown")
                .args(["-R", "postgres:postgres"])
                .arg(&dir)
                .status()
                .is_ok_and(|s| s.success());
            assert!(ok, "chown of the cluster folder to postgres failed");
        }
        let port = free_port();
        let c = Cluster {
            url: format!("postgres://aeroelm@127.0.0.1:{port}/postgres"),
            dir,
            bin,
            port,
        };
        let data = c.data();
        let out = c.run(
            "initdb",
            &[
                "-D",
                &data,
                "-U",
                "aeroelm",
                "--auth=trust",
                "-E",
                "UTF8",
                "--no-sync",
            ],
        );
        assert!(out.status.success(), "initdb: {}", text(&out));
        c.pg_ctl_start();
        Some(c)
    }

    fn data(&self) -> String {
        self.dir.join("data").display().to_string()
    }

    /// Runs a PostgreSQL binary (as `postgres` when root).
    fn run(&self, program: &str, args: &[&str]) -> Output {
        let exe = self.bin.join(program);
        let mut cmd = if is_root() {
            let mut c = Command::new("runuser");
            c.args(["-u", "postgres", "--"]).arg(&exe);
            c
        } else {
            Command::new(&exe)
        };
        cmd.args(args).current_dir(&self.dir).output().unwrap()
    }

    fn pg_ctl_start(&self) {
        let opts = format!(
            "-p {} -k {} -c listen_addresses=127.0.0.1 -c fsync=off -c max_connections=200",
            self.port,
            self.dir.display()
        );
        let log = self.dir.join("postgres.log").display().to_string();
        let out = self.run(
            "pg_ctl",
            &[
                "-D",
                &self.data(),
                "-o",
                &opts,
                "-l",
                &log,
                "-w",
                "-t",
                "60",
                "start",
            ],
        );
        assert!(
            out.status.success(),
            "pg_ctl start: {}\n{}",
            text(&out),
            std::fs::read_to_string(&log).unwrap_or_default()
        );
        self.wait_accepting(Duration::from_secs(30));
    }

    fn wait_accepting(&self, within: Duration) {
        let start = Instant::now();
        while std::net::TcpStream::connect(("127.0.0.1", self.port)).is_err() {
            assert!(
                start.elapsed() < within,
                "PostgreSQL did not accept connections"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// Stops the server (fast shutdown: sessions are disconnected).
    pub fn stop(&self) {
        let out = self.run("pg_ctl", &["-D", &self.data(), "-m", "fast", "-w", "stop"]);
        assert!(out.status.success(), "pg_ctl stop: {}", text(&out));
    }

    /// Damages one byte of model `id`'s stored bytes (every version, or `version`)
    /// through `psql`, as a fault on disk would; answers the rows changed.
    pub fn damage(&self, id: &str, version: Option<u64>) -> usize {
        let only = version.map_or(String::new(), |v| format!(" AND version = {v}"));
        let sql = format!(
            "UPDATE model_versions SET bytes = overlay(bytes placing '\\x00'::bytea \
             from 200 for 1) WHERE id = '{id}'{only}"
        );
        let out = Command::new(self.bin.join("psql"))
            .args(["-h", "127.0.0.1", "-p", &self.port.to_string()])
            .args(["-U", "aeroelm", "-d", "postgres", "-At", "-c", &sql])
            .output()
            .unwrap();
        assert!(out.status.success(), "psql: {}", text(&out));
        let answer = String::from_utf8_lossy(&out.stdout);
        answer.trim().trim_start_matches("UPDATE ").parse().unwrap()
    }

    /// Starts it again on the same port, with the same data.
    pub fn restart(&self) {
        self.pg_ctl_start();
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = self.run(
            "pg_ctl",
            &["-D", &self.data(), "-m", "immediate", "-w", "stop"],
        );
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}
