//! Issue 10's abuse findings, each as a case against a release server
//! process on loopback (`target/release/gaitlab-server`, built by
//! `./dev.sh test`; `GAITLAB_SERVER_BIN` overrides): the answer (status,
//! problem+json, pointer), `/healthz` within 50 ms at the 99th percentile
//! while the abuse goes on, and the process's resident memory (read from
//! `/proc/PID/status`) under a stated bound. Every loop is bounded in count
//! and time, and every socket goes to 127.0.0.1.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use gaitlab_tests::repo_root;
use serde_json::{Value, json};
use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread;
use std::time::{Duration, Instant};

/// The release server binary.
fn server_bin() -> PathBuf {
    let path = std::env::var_os("GAITLAB_SERVER_BIN")
        .map_or_else(|| repo_root().join("target/release/gaitlab-server"), PathBuf::from);
    assert!(
        path.is_file(),
        "{} is missing: `cargo build --release -p gaitlab-server` (./dev.sh test does)",
        path.display()
    );
    path
}

/// A server process on a free loopback port, killed on drop.
struct Server {
    child: Child,
    addr: String,
}

impl Server {
    /// Starts the release binary with `flags` (and `ulimit -n` when given).
    fn start(flags: &[&str], fd_limit: Option<u32>) -> Server {
        let port = std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port();
        let addr = format!("127.0.0.1:{port}");
        let bin = server_bin();
        let mut cmd = match fd_limit {
            Some(n) => {
                let mut c = Command::new("bash");
                c.arg("-c").arg(format!("ulimit -n {n} && exec \"$0\" \"$@\"")).arg(&bin);
                c
            }
            None => Command::new(&bin),
        };
        let child = cmd
            .arg("--bind")
            .arg(&addr)
            .args(flags)
            .env("RUST_LOG", "warn")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let server = Server { child, addr };
        let start = Instant::now();
        while server.try_get("/healthz").map(|r| r.status) != Some(200) {
            assert!(start.elapsed() < Duration::from_secs(20), "the server did not start");
            thread::sleep(Duration::from_millis(20));
        }
        server
    }

    fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Resident memory \[bytes\] from `/proc/PID/status` (`VmRSS`).
    fn rss(&self) -> u64 {
        self.status_kb("VmRSS:") * 1024
    }

    /// The peak of [`Server::rss`] so far (`VmHWM`) \[bytes\].
    fn peak_rss(&self) -> u64 {
        self.status_kb("VmHWM:") * 1024
    }

    fn status_kb(&self, field: &str) -> u64 {
        let status = std::fs::read_to_string(format!("/proc/{}/status", self.pid())).unwrap();
        status
            .lines()
            .find_map(|l| l.strip_prefix(field))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
            .unwrap()
    }

    /// User + system CPU time so far \[s\], from `/proc/PID/stat`.
    fn cpu_s(&self) -> f64 {
        let stat = std::fs::read_to_string(format!("/proc/{}/stat", self.pid())).unwrap();
        let fields: Vec<&str> = stat.rsplit_once(')').unwrap().1.split_whitespace().collect();
        let ticks: f64 = fields[11].parse::<f64>().unwrap() + fields[12].parse::<f64>().unwrap();
        ticks / 100.0
    }

    fn try_get(&self, path: &str) -> Option<Answer> {
        send(&self.addr, &format!("GET {path} HTTP/1.1\r\nHost: t\r\nConnection: close\r\n\r\n").into_bytes())
    }

    fn get(&self, path: &str) -> Answer {
        self.try_get(path).unwrap_or_else(|| panic!("GET {path}: no answer"))
    }

    fn post(&self, path: &str, body: &Value) -> Answer {
        self.post_raw(path, "application/json", &serde_json::to_vec(body).unwrap())
    }

    fn post_raw(&self, path: &str, content_type: &str, body: &[u8]) -> Answer {
        let mut req = format!(
            "POST {path} HTTP/1.1\r\nHost: t\r\nContent-Type: {content_type}\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
            body.len()
        )
        .into_bytes();
        req.extend_from_slice(body);
        send(&self.addr, &req).unwrap_or_else(|| panic!("POST {path}: no answer"))
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// One HTTP answer.
#[derive(Debug)]
struct Answer {
    status: u16,
    head: String,
    body: Vec<u8>,
}

impl Answer {
    fn header(&self, name: &str) -> Option<String> {
        let prefix = format!("{}:", name.to_ascii_lowercase());
        self.head.lines().find_map(|l| l.to_ascii_lowercase().strip_prefix(&prefix).map(|v| v.trim().to_string()))
    }

    fn json(&self) -> Value {
        serde_json::from_slice(&self.body)
            .unwrap_or_else(|e| panic!("not JSON ({e}): {:?} {}", self.head, String::from_utf8_lossy(&self.body)))
    }

    /// Asserts a problem+json answer of `status` and returns it.
    fn problem(&self, status: u16, what: &str) -> Value {
        assert_eq!(self.status, status, "{what}: {} {}", self.head, String::from_utf8_lossy(&self.body));
        let ct = self.header("content-type").unwrap_or_default();
        assert!(ct.starts_with("application/problem+json"), "{what}: content-type {ct:?}");
        let p = self.json();
        assert_eq!(p["status"], status, "{what}: {p}");
        p
    }

    fn pointers(&self) -> Vec<String> {
        self.json()["errors"]
            .as_array()
            .map(|e| e.iter().filter_map(|e| e["pointer"].as_str().map(String::from)).collect())
            .unwrap_or_default()
    }
}

/// Writes `request` on a new connection and reads the answer (the body by
/// `Content-Length`, or to the end); `None` when the connection is closed
/// with no answer. Reads time out after 60 s. The request is written from
/// a second thread while this one reads: a server that refuses a body
/// answers before reading it all and closes, and a write that then fails
/// must not hide the answer.
fn send(addr: &str, request: &[u8]) -> Option<Answer> {
    let mut s = TcpStream::connect(addr).ok()?;
    s.set_read_timeout(Some(Duration::from_secs(60))).ok()?;
    let mut writer = s.try_clone().ok()?;
    let request = request.to_vec();
    let sender = thread::spawn(move || {
        let _ = writer.write_all(&request);
    });
    let answer = read_answer(&mut s);
    let _ = s.shutdown(std::net::Shutdown::Both);
    let _ = sender.join();
    answer
}

fn read_answer(s: &mut TcpStream) -> Option<Answer> {
    let mut raw = Vec::new();
    let mut buf = [0u8; 65536];
    let mut head_end = None;
    loop {
        if let Some(end) = head_end {
            let head = String::from_utf8_lossy(&raw[..end]).to_ascii_lowercase();
            let len = head.lines().find_map(|l| l.strip_prefix("content-length:")).and_then(|v| v.trim().parse().ok());
            if len.is_some_and(|len: usize| raw.len() >= end + 4 + len) {
                break;
            }
        }
        match s.read(&mut buf) {
            Ok(0) | Err(_) => break,
            Ok(n) => raw.extend_from_slice(&buf[..n]),
        }
        if head_end.is_none() {
            head_end = raw.windows(4).position(|w| w == b"\r\n\r\n");
            // Skip an interim 100 Continue.
            if let Some(end) = head_end
                && raw.starts_with(b"HTTP/1.1 100")
            {
                raw.drain(..end + 4);
                head_end = raw.windows(4).position(|w| w == b"\r\n\r\n");
            }
        }
    }
    let end = head_end?;
    let head = String::from_utf8_lossy(&raw[..end]).into_owned();
    let status = head.split(' ').nth(1)?.parse().ok()?;
    Some(Answer { status, head, body: raw[end + 4..].to_vec() })
}

/// `/healthz` polled every 10 ms from another thread until stopped: the
/// latencies \[s\] and the failures.
struct HealthProbe {
    stop: Arc<AtomicBool>,
    handle: thread::JoinHandle<(Vec<f64>, usize)>,
}

impl HealthProbe {
    fn start(addr: &str) -> HealthProbe {
        let stop = Arc::new(AtomicBool::new(false));
        let (flag, addr) = (stop.clone(), addr.to_string());
        let handle = thread::spawn(move || {
            let (mut latencies, mut failures) = (Vec::new(), 0);
            let begin = Instant::now();
            while !flag.load(Ordering::Relaxed) && begin.elapsed() < Duration::from_secs(120) {
                let t = Instant::now();
                match send(&addr, b"GET /healthz HTTP/1.1\r\nHost: t\r\nConnection: close\r\n\r\n") {
                    Some(a) if a.status == 200 => latencies.push(t.elapsed().as_secs_f64()),
                    _ => failures += 1,
                }
                thread::sleep(Duration::from_millis(10));
            }
            (latencies, failures)
        });
        HealthProbe { stop, handle }
    }

    /// Stops the probe and asserts p99 < 50 ms and no failure.
    fn assert_healthy(self, what: &str) {
        self.stop.store(true, Ordering::Relaxed);
        let (mut l, failures) = self.handle.join().unwrap();
        assert!(l.len() >= 10, "{what}: only {} health probes", l.len());
        l.sort_by(f64::total_cmp);
        let p99 = l[(l.len() * 99).div_ceil(100) - 1];
        println!(
            "{what}: /healthz p50 {:.1} ms, p99 {:.1} ms over {} probes",
            l[l.len() / 2] * 1e3,
            p99 * 1e3,
            l.len()
        );
        assert_eq!(failures, 0, "{what}: {failures} health probes failed");
        assert!(p99 < 0.050, "{what}: /healthz p99 {:.1} ms ≥ 50 ms", p99 * 1e3);
    }
}

/// 1. A deeply nested URDF was a stack overflow that killed the process.
#[test]
fn f01_deep_urdf_is_a_422_and_the_server_lives() {
    let server = Server::start(&[], None);
    for depth in [4000, 100_000] {
        let urdf =
            format!("<robot name=\"t\"><link name=\"a\"/>{}{}</robot>", "<x>".repeat(depth), "</x>".repeat(depth));
        let a = server.post("/v1/robots/import/urdf", &json!({"urdf": urdf, "feet": []}));
        let p = a.problem(422, &format!("depth {depth}"));
        assert_eq!(p["code"], "invalid_urdf", "{p}");
    }
    assert_eq!(server.get("/healthz").status, 200);
}

/// CCGD at a 1 µm step on many targets: minutes of work the caps allow.
fn slow_com_ik() -> Value {
    // Each target 9 mm from the last: ~9,500 iterations of 1 µm each
    // (~40,000 for the first), ~25 ms per target in a release build, ~7 s
    // in all; 290 targets × 50,001 evaluations × 29 links is just under
    // the CoM IK work cap.
    let com: Vec<[f64; 3]> = (0..290).map(|k| [0.03 + 0.009 * f64::from(k % 2), 0.0, 0.70]).collect();
    json!({"robot": {"preset": "forrest"}, "ik": {"method": "ccgd", "step_m": 1e-6, "max_iterations": 50_000},
           "left_sole": {"xyz_m": [0, 0.12, 0]}, "right_sole": {"xyz_m": [0, -0.12, 0]}, "com_m": com})
}

/// 2. The solve timeout answered 503 but the solve went on, holding its
///    slot; SIGTERM left the process alive for minutes.
#[test]
fn f02_a_timed_out_solve_stops_and_frees_its_slot() {
    let server = Server::start(&["--solve-timeout-ms", "1000", "--max-concurrent-solves", "2"], None);
    let probe = HealthProbe::start(&server.addr);
    let started = Instant::now();
    let slow: Vec<_> = (0..2)
        .map(|_| {
            let addr = server.addr.clone();
            let body = serde_json::to_vec(&slow_com_ik()).unwrap();
            thread::spawn(move || {
                let mut req = format!(
                    "POST /v1/kinematics/com-ik HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n",
                    body.len()
                )
                .into_bytes();
                req.extend_from_slice(&body);
                (send(&addr, &req).unwrap(), started.elapsed())
            })
        })
        .collect();
    for h in slow {
        let (a, at) = h.join().unwrap();
        let p = a.problem(503, "slow com-ik");
        assert_eq!(p["code"], "solve_timeout", "{p}");
        assert!(a.header("retry-after").is_some(), "no Retry-After");
        println!("503 after {:.3} s (deadline 1 s)", at.as_secs_f64());
        // The 503 goes out once the solve has stopped: within 50 ms of the
        // deadline, plus scheduling slack on a loaded 2-core machine.
        assert!(at < Duration::from_millis(1500), "503 after {at:?}");
    }
    // Both slots are free: the CPU stays idle and a new solve runs at once.
    let cpu = server.cpu_s();
    thread::sleep(Duration::from_millis(500));
    let busy = server.cpu_s() - cpu;
    assert!(busy < 0.2, "{busy} s of CPU in 0.5 s after the 503s: a solve is still running");
    let t = Instant::now();
    let fk = server.post(
        "/v1/kinematics/com-ik",
        &json!({"robot": {"preset": "forrest"}, "ik": {"method": "newton"},
        "left_sole": {"xyz_m": [0, 0.12, 0]}, "right_sole": {"xyz_m": [0, -0.12, 0]}, "com_m": [[0.03, 0, 0.70]]}),
    );
    assert_eq!(fk.status, 200, "{}", String::from_utf8_lossy(&fk.body));
    assert!(t.elapsed() < Duration::from_millis(500), "a small solve waited {:?}", t.elapsed());
    probe.assert_healthy("two timed-out solves");
}

/// 2b. SIGTERM with a solve in flight: the grace period, then exit.
#[test]
fn f02_sigterm_exits_after_the_grace_period() {
    let mut server = Server::start(&["--solve-timeout-ms", "60000", "--shutdown-grace-ms", "500"], None);
    let addr = server.addr.clone();
    let body = serde_json::to_vec(&slow_com_ik()).unwrap();
    let client = thread::spawn(move || {
        let mut req = format!(
            "POST /v1/kinematics/com-ik HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n",
            body.len()
        )
        .into_bytes();
        req.extend_from_slice(&body);
        send(&addr, &req)
    });
    thread::sleep(Duration::from_millis(500));
    let t = Instant::now();
    let status = Command::new("kill").arg("-TERM").arg(server.pid().to_string()).status().unwrap();
    assert!(status.success());
    let exited = loop {
        if let Some(s) = server.child.try_wait().unwrap() {
            break s;
        }
        assert!(t.elapsed() < Duration::from_secs(5), "still alive {:?} after SIGTERM (grace 0.5 s)", t.elapsed());
        thread::sleep(Duration::from_millis(10));
    };
    println!("exited {:.3} s after SIGTERM with a solve in flight (grace 0.5 s): {exited}", t.elapsed().as_secs_f64());
    assert!(exited.success(), "{exited}");
    // The client got the cancelled solve's 503, or a closed connection.
    if let Some(a) = client.join().unwrap() {
        assert_eq!(a.status, 503, "{a:?}");
    }
}

/// 3. A tiny request asked for a 69 MB reply; clients that never read
///    their replies drove the memory to 2.4 GB.
#[test]
fn f03_replies_are_bounded_and_unread_replies_are_dropped() {
    let server =
        Server::start(&["--write-timeout-ms", "1000", "--solve-timeout-ms", "30000", "--reply-budget-mb", "64"], None);
    let huge = json!({"robot": {"preset": "forrest"}, "com_height_m": 0.7,
        "walk": {"steps": 290, "step_length_m": 0.2, "step_width_m": 0.24, "single_support_s": 0.8, "double_support_s": 0.2},
        "com_ik": {"method": "newton"}});
    let a = server.post("/v1/gait/plan", &huge);
    a.problem(422, "290-step plan with joints");
    println!("290-step plan with joints: 422 at {:?}", a.pointers());
    assert_eq!(a.pointers(), ["/walk/steps"]);

    // The largest accepted reply, asked for by 32 clients that never read.
    let big = json!({"robot": {"preset": "forrest"}, "com_height_m": 0.7,
        "walk": {"steps": 60, "step_length_m": 0.2, "step_width_m": 0.24, "single_support_s": 0.8, "double_support_s": 0.2}});
    let body = serde_json::to_vec(&big).unwrap();
    let size = server.post("/v1/gait/plan", &big).body.len();
    let before = server.rss();
    let probe = HealthProbe::start(&server.addr);
    let mut idle = Vec::new();
    for _ in 0..32 {
        let mut s = TcpStream::connect(&server.addr).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        let mut req = format!(
            "POST /v1/gait/plan HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n",
            body.len()
        )
        .into_bytes();
        req.extend_from_slice(&body);
        s.write_all(&req).unwrap();
        idle.push(s);
    }
    let mut peak = 0;
    let t = Instant::now();
    while t.elapsed() < Duration::from_secs(8) {
        peak = peak.max(server.rss());
        thread::sleep(Duration::from_millis(50));
    }
    probe.assert_healthy("32 clients not reading");
    println!(
        "reply {:.1} MB; RSS {:.0} MB before, peak {:.0} MB with 32 unread replies, {:.0} MB after",
        size as f64 / 1e6,
        before as f64 / 1e6,
        peak as f64 / 1e6,
        server.rss() as f64 / 1e6
    );
    // Bound: the 64 MiB reply budget, the replies waiting in the two solve
    // slots (and their serialisation, ×2 each), and 100 MB for the solves'
    // own work. Without the budget and the write timeout the 32 replies
    // stay in memory (32 × size).
    let bound = before + (64 << 20) + 4 * size as u64 + 100_000_000;
    assert!(peak < bound, "peak RSS {} MB over the bound of {} MB", peak >> 20, bound >> 20);
    drop(idle);
}

/// 3. One 58,400-sample ZMP QP peaked at ~620 MB, and peak memory grew
///    with the number of solve slots: solves now reserve their estimated
///    memory from the server's budget before they start.
#[test]
fn f03_solves_in_flight_stay_within_the_solve_memory_budget() {
    // Four 10-step ZMP QP plans at once (each estimated at 35 MB, measured
    // at 26 MB of heap: core/tests/solve_memory.rs), on four slots.
    let qp = json!({"robot": {"preset": "forrest"}, "com_height_m": 0.7, "generator": {"type": "zmp_qp"},
        "walk": {"steps": 10, "step_length_m": 0.2, "step_width_m": 0.24, "single_support_s": 0.8, "double_support_s": 0.2}});
    let four_at_once = |flags: &[&str]| {
        let server =
            Server::start(&[&["--max-concurrent-solves", "4", "--solve-timeout-ms", "30000"], flags].concat(), None);
        let before = server.peak_rss();
        let answers: Vec<u16> = thread::scope(|s| {
            let runs: Vec<_> = (0..4).map(|_| s.spawn(|| server.post("/v1/gait/plan", &qp).status)).collect();
            runs.into_iter().map(|r| r.join().unwrap()).collect()
        });
        assert_eq!(answers, [200; 4], "{flags:?}");
        (before, server.peak_rss())
    };
    let (before, budgeted) = four_at_once(&["--solve-memory-mb", "40"]);
    let (_, unbudgeted) = four_at_once(&[]);
    println!(
        "four ZMP QPs at once: peak RSS {:.0} MB with a 40 MiB solve budget (one at a time), {:.0} MB with the \
         default 1 GiB (all four together); {:.0} MB at start",
        budgeted as f64 / 1e6,
        unbudgeted as f64 / 1e6,
        before as f64 / 1e6
    );
    // Bound: the budget, the four replies (0.8 MB each, twice while they
    // are written) and 20 MB for the allocator's slack; four solves
    // together need about 100 MB.
    let bound = before + (40 << 20) + 8 * 800_000 + 20_000_000;
    assert!(budgeted < bound, "peak RSS {} MB over the bound of {} MB", budgeted >> 20, bound >> 20);
}

/// 4. Slowloris connections were never closed; at the fd limit, accept
///    failed and normal requests timed out.
#[test]
fn f04_idle_and_slow_connections_are_closed() {
    let server = Server::start(&["--idle-timeout-ms", "1000"], None);
    let probe = HealthProbe::start(&server.addr);
    let mut slow: Vec<TcpStream> = (0..200)
        .map(|_| {
            let mut s = TcpStream::connect(&server.addr).unwrap();
            s.write_all(b"GET /healthz HTTP/1.1\r\nHost: t\r\n").unwrap();
            s
        })
        .collect();
    thread::sleep(Duration::from_millis(1500));
    let t = Instant::now();
    for s in &mut slow {
        s.set_read_timeout(Some(Duration::from_secs(2))).unwrap();
        let mut buf = [0u8; 16];
        // Closed by the server: EOF (or a reset), not a read timeout.
        match s.read(&mut buf) {
            Ok(0) => {}
            Err(e) => assert!(e.kind() != std::io::ErrorKind::WouldBlock && e.kind() != std::io::ErrorKind::TimedOut),
            Ok(_) => {}
        }
    }
    assert!(t.elapsed() < Duration::from_secs(1), "slow connections still open after the idle timeout");
    probe.assert_healthy("200 slowloris connections");

    // 1,100 idle connections with `ulimit -n 1024`: those over the cap get
    // a prompt 503 problem, none hangs, and the server recovers.
    let server = Server::start(&["--idle-timeout-ms", "30000", "--max-connections", "300"], Some(1024));
    let t = Instant::now();
    let held: Vec<TcpStream> = (0..1100).filter_map(|_| TcpStream::connect(&server.addr).ok()).collect();
    println!("1,100 connections made in {:.3} s", t.elapsed().as_secs_f64());
    thread::sleep(Duration::from_millis(500));
    // Each connection is refused with a 503 problem, closed by the idle
    // timeout (those accepted first), or still open within the cap.
    let (mut refused, mut closed, mut open) = (0, 0, 0);
    for mut s in &held {
        s.set_nonblocking(true).unwrap();
        let mut buf = [0u8; 12];
        match s.read(&mut buf) {
            Ok(n) if buf[..n].starts_with(b"HTTP/1.1 503") => refused += 1,
            Ok(0) => closed += 1,
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => open += 1,
            other => panic!("unexpected answer on an idle connection: {other:?}"),
        }
    }
    println!("{} idle connections, cap 300: {refused} refused with 503, {closed} closed idle, {open} open", held.len());
    assert_eq!(held.len(), 1100, "connect failed");
    assert!(open <= 300, "{open} connections open over the cap of 300");
    assert!(refused >= 400, "only {refused} connections over the cap were refused");
    let over = server.try_get("/healthz").unwrap();
    over.problem(503, "a request over the connection cap");
    drop(held);
    thread::sleep(Duration::from_millis(200));
    assert_eq!(server.get("/healthz").status, 200, "the server did not recover");
}

/// 5. Imports bypassed the model caps.
#[test]
fn f05_imports_hold_the_model_caps() {
    let server = Server::start(&[], None);
    // Bare links (no inertia) keep 10,000 of them under the body limit.
    let chain = |n: usize, kind: &str| {
        let mut u = String::from("<robot name=\"big\"><link name=\"l0\"/>");
        for i in 1..n {
            u += &format!(
                "<link name=\"l{i}\"/><joint name=\"j{i}\" type=\"{kind}\"><parent link=\"l{}\"/><child link=\"l{i}\"/></joint>",
                i - 1
            );
        }
        u + "</robot>"
    };
    for (what, urdf) in [
        ("10,000 revolute links", chain(10_000, "revolute")),
        ("10,000 fixed links", chain(10_000, "fixed")),
        ("300 links", chain(300, "revolute")),
    ] {
        let a = server.post(
            "/v1/robots/import/urdf",
            &json!({"urdf": urdf, "feet": [{"side": "left", "link": "l1"}, {"side": "right", "link": "l2"}]}),
        );
        a.problem(422, what);
        println!("{what}: 422 at {:?}", a.pointers());
        assert_eq!(a.pointers(), ["/urdf"], "{what}");
    }
}

/// 6. `/docs` asked an online validator about the spec.
#[test]
fn f06_swagger_ui_has_no_online_validator() {
    let server = Server::start(&[], None);
    let init = server.get("/docs/swagger-initializer.js");
    assert_eq!(init.status, 200);
    let text = String::from_utf8_lossy(&init.body);
    assert!(text.contains("\"validatorUrl\": \"none\""), "{text}");
}

/// 7. Error bodies that were empty or plain text.
#[test]
fn f07_every_error_body_is_a_problem() {
    let web = tempdir_with_index();
    let server = Server::start(&["--web-dir", web.to_str().unwrap()], None);
    let long = format!("/{}", "a".repeat(300));
    for (what, a, status) in [
        ("a 300-character path", server.get(&long), 404),
        ("an unknown /v1 path", server.post("/v1/nothing/here", &json!({})), 404),
        ("a path that is not UTF-8", server.get("/v1/robots/%ff"), 404),
        ("a missing file under /docs", server.get("/docs/nothing.js"), 404),
        ("a GET on a POST route", server.get("/v1/gait/plan"), 405),
        (
            "a CSV over the body limit",
            server.post_raw("/v1/stability/ft-zmp/csv", "text/csv", &vec![b'0'; 3 << 20]),
            413,
        ),
        ("a 10 kB URI", server.get(&format!("/v1/robots/{}", "a".repeat(10_000))), 414),
    ] {
        a.problem(status, what);
    }
    let many_headers: String = (0..150).map(|i| format!("x-h{i}: v\r\n")).collect();
    let a = send(
        &server.addr,
        format!("GET /healthz HTTP/1.1\r\nHost: t\r\n{many_headers}Connection: close\r\n\r\n").as_bytes(),
    )
    .unwrap();
    a.problem(431, "150 headers");
    // Hyper's own answers: a broken request line, a head over its 1 MiB
    // buffer, a URI over its 64 KiB, more than 1,000 header lines.
    let huge_header = format!("GET /healthz HTTP/1.1\r\nHost: t\r\nX-Big: {}\r\n\r\n", "a".repeat(2 << 20));
    let huge_uri = format!("GET /{} HTTP/1.1\r\nHost: t\r\n\r\n", "a".repeat(70_000));
    let lines: String = (0..1200).map(|i| format!("x-{i}: v\r\n")).collect();
    let many_lines = format!("GET /healthz HTTP/1.1\r\nHost: t\r\n{lines}\r\n");
    for (what, raw, status) in [
        ("a request line that is not HTTP", "GARBAGE\r\n\r\n".to_string(), 400),
        ("a 2 MiB header", huge_header, 431),
        ("a 70 kB URI", huge_uri, 414),
        ("1,200 header lines", many_lines, 431),
    ] {
        send(&server.addr, raw.as_bytes()).unwrap_or_else(|| panic!("{what}: no answer")).problem(status, what);
    }
    let index = server.get("/");
    assert_eq!(index.status, 200);
}

fn tempdir_with_index() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gaitlab-hardening-web-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("index.html"), "<!doctype html><title>t</title>").unwrap();
    dir
}

/// 8–10. Valid JSON called malformed, invalid input accepted, pointers at
///       the wrong field (a sample of each; the rejection suites hold all).
#[test]
fn f08_to_f10_shape_errors_are_422_at_the_field() {
    let server = Server::start(&[], None);
    for (what, path, body, pointer) in [
        (
            "a 4-vector base position",
            "/v1/kinematics/forward",
            json!({"robot": {"preset": "forrest"}, "base": {"xyz_m": [0, 0, 0, 0]}}),
            "/base/xyz_m",
        ),
        ("an empty robot", "/v1/kinematics/forward", json!({"robot": {}}), "/robot"),
        ("an array for the request", "/v1/parallelogram/turn", json!([null, null]), ""),
        ("an array for the request", "/v1/kinematics/forward", json!([{"preset": "forrest"}]), ""),
        (
            "an absurd gravity",
            "/v1/stability/multibody-zmp",
            json!({"plan": {"robot": {"preset": "forrest"}, "walk": {"steps": 2, "step_length_m": 0.2, "step_width_m": 0.24, "single_support_s": 0.8, "double_support_s": 0.2}, "com_height_m": 0.7}, "gravity_mps2": 1e308}),
            "/gravity_mps2",
        ),
    ] {
        let a = server.post(path, &body);
        a.problem(422, what);
        assert!(a.pointers().iter().any(|p| p == pointer), "{what}: {:?} lacks {pointer:?}", a.pointers());
    }
}

/// 11. No early 413 on a declared length; no security headers; cheap
///     requests queued behind heavy ones.
#[test]
fn f11_early_413_security_headers_and_a_cheap_lane() {
    let server = Server::start(&["--solve-timeout-ms", "5000", "--max-concurrent-solves", "2"], None);
    // A declared 10 GB body: answered before any body byte is sent.
    let a = send(&server.addr, b"POST /v1/gait/plan HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\nContent-Length: 10000000000\r\n\r\n")
        .unwrap();
    a.problem(413, "a declared 10 GB body");
    // Expect: 100-continue over the limit: 413, never 100 Continue.
    let mut s = TcpStream::connect(&server.addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    s.write_all(b"POST /v1/gait/plan HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\nContent-Length: 3000000\r\nExpect: 100-continue\r\n\r\n").unwrap();
    let mut first = [0u8; 12];
    s.read_exact(&mut first).unwrap();
    assert_eq!(&first, b"HTTP/1.1 413", "{}", String::from_utf8_lossy(&first));

    let h = server.get("/healthz");
    for (name, value) in
        [("x-content-type-options", "nosniff"), ("x-frame-options", "DENY"), ("referrer-policy", "no-referrer")]
    {
        assert_eq!(h.header(name).as_deref(), Some(value.to_ascii_lowercase().as_str()), "{name}");
    }
    assert!(h.header("content-security-policy").is_some_and(|v| v.contains("default-src 'self'")));

    // Two heavy solves hold both solve slots; forward kinematics still
    // answers at once.
    let heavy: Vec<_> = (0..2)
        .map(|_| {
            let addr = server.addr.clone();
            let body = serde_json::to_vec(&slow_com_ik()).unwrap();
            thread::spawn(move || {
                let mut req = format!("POST /v1/kinematics/com-ik HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n", body.len()).into_bytes();
                req.extend_from_slice(&body);
                send(&addr, &req)
            })
        })
        .collect();
    thread::sleep(Duration::from_millis(300));
    let t = Instant::now();
    let fk = server.post("/v1/kinematics/forward", &json!({"robot": {"preset": "forrest"}}));
    let waited = t.elapsed();
    assert_eq!(fk.status, 200);
    println!("forward kinematics with both solve slots busy: {:.1} ms", waited.as_secs_f64() * 1e3);
    assert!(waited < Duration::from_millis(500), "forward kinematics waited {waited:?} behind heavy solves");
    for h in heavy {
        let _ = h.join();
    }
}
