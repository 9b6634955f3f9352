//! Fuzz harness for every `core::api` POST operation, on stable Rust. A
//! robustness probe, not part of CI (README, "Robustness probes"):
//!
//! ```sh
//! cargo run --release -p gaitlab-core --example fuzz_api -- [--cases N] [--op NAME[,NAME…]] [--seed S] [--jobs J]
//! cargo run --release -p gaitlab-core --example fuzz_api -- --op NAME --seed S --case I   # replay one case
//! ```
//!
//! Each operation starts from its seeds (its request schema's example in
//! `openapi/openapi.json`, the golden inputs of `tests/golden/`, a few
//! variants, and each again with inline robot models) and calls it with
//! structured mutations of them (edge numbers, swapped types, dropped,
//! duplicate and unknown fields, truncated and extended arrays up to the
//! body limit, deep nesting, wrong enum tags, crossover between seeds) and
//! raw-byte mutations of the serialised text; the URDF import's document
//! and the F/T CSV body are also mutated as text. Case `i` of seed `S` is
//! always the same input, so any case replays with `--case i`.
//!
//! Every call goes through `ops::OPS` (`core::api::OPERATIONS`), the way the server and the WASM
//! bundle call core, under `catch_unwind` on a 2 MiB stack (a tokio
//! blocking thread's). The cases of one operation run in a child process
//! (under `ulimit -v`, so a runaway allocation aborts it instead of the
//! machine): a stack overflow, an abort or a stall (a case over
//! `--stall-s`) ends the child, the parent names the case and carries on
//! with the next ones. Counted per operation: replies by status, panics
//! (written minimised to `target/fuzz-crashes/`), statuses outside 2xx,
//! 400, 404, 413 and 422 (a 500 is a bug), replies that are not valid
//! JSON or not a well-formed problem, replies over 1 s and the 5 slowest
//! (written to `target/fuzz-slow/`). The exit status is non-zero when
//! anything but slowness was found.

mod mutate;
mod ops;

use mutate::{Dictionary, J, MAX_BODY, Rng};
use ops::{Input, Kind, OPS, Op};
use serde_json::{Value, json};
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

const USAGE: &str = "\
usage: fuzz_api [--cases N] [--op NAME[,NAME…]] [--seed S] [--jobs J] [--stall-s T] [--max-op-minutes M] [--mem-mb MB]
       fuzz_api --op NAME [--seed S] --case I     replay case I: run it, print the reply, write the input
       fuzz_api --list                            the operations

  --cases N           core calls per operation (default 100000)
  --op NAME,…         operations to run (default all; see --list)
  --seed S            the run's seed (default 1): case I of seed S is always the same input
  --jobs J            threads per operation (default 2)
  --stall-s T         a case running longer is a stall: the child is stopped and the case reported (default 60)
  --max-op-minutes M  stop an operation after M minutes and report how many cases ran (default 30)
  --mem-mb MB         address-space limit of the child process (default 4096)
  --max-restarts R    stop an operation after R crashes or stalls of its child (default 2000)";

/// Runs `$2…` under an address-space limit of `$1` kB, without core dumps.
const LIMITED: &str = "ulimit -c 0 2>/dev/null; ulimit -v \"$1\" 2>/dev/null; shift; exec \"$@\"";

/// Replies slower than this are counted (the brief of issue 10).
const SLOW: Duration = Duration::from_secs(1);
/// Stack of the threads that call core: tokio's blocking threads' default.
const STACK_BYTES: usize = 2 * 1024 * 1024;

#[derive(Clone)]
struct Args {
    cases: u64,
    ops: Vec<&'static Op>,
    seed: u64,
    jobs: usize,
    stall: Duration,
    max_op: Duration,
    mem_mb: u64,
    max_restarts: u32,
    case: Option<u64>,
    child_from: Option<u64>,
}

fn parse_args() -> Result<Option<Args>, String> {
    let mut args = Args {
        cases: 100_000,
        ops: OPS.iter().collect(),
        seed: 1,
        jobs: 2,
        stall: Duration::from_secs(60),
        max_op: Duration::from_secs(30 * 60),
        mem_mb: 4096,
        max_restarts: 2000,
        case: None,
        child_from: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or_else(|| format!("{flag} needs a value"));
        let number = |v: String| v.parse::<u64>().map_err(|e| format!("{flag} {v}: {e}"));
        match flag.as_str() {
            "--cases" => args.cases = number(value()?)?,
            "--seed" => args.seed = number(value()?)?,
            "--jobs" => args.jobs = number(value()?)?.clamp(1, 64) as usize,
            "--stall-s" => args.stall = Duration::from_secs(number(value()?)?.max(1)),
            "--max-op-minutes" => args.max_op = Duration::from_secs(60 * number(value()?)?.max(1)),
            "--mem-mb" => args.mem_mb = number(value()?)?.max(256),
            "--max-restarts" => args.max_restarts = number(value()?)?.min(1_000_000) as u32,
            "--case" => args.case = Some(number(value()?)?),
            "--child-from" => args.child_from = Some(number(value()?)?),
            "--op" => {
                let names = value()?;
                args.ops = names
                    .split(',')
                    .map(|n| OPS.iter().find(|o| o.name == n).ok_or_else(|| format!("no operation {n}; see --list")))
                    .collect::<Result<_, _>>()?;
            }
            "--list" => {
                for op in OPS.iter() {
                    println!("{:<28} POST {}", op.name, op.path);
                }
                return Ok(None);
            }
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(None);
            }
            other => return Err(format!("unknown argument {other}\n{USAGE}")),
        }
    }
    Ok(Some(args))
}

fn main() {
    let args = match parse_args() {
        Ok(Some(a)) => a,
        Ok(None) => return,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let code = if let Some(from) = args.child_from {
        child(&args, args.ops[0], from)
    } else if let Some(case) = args.case {
        replay(&args, case)
    } else {
        parent(&args)
    };
    std::process::exit(code);
}

// ---------------------------------------------------------------------------
// Cases

/// What every operation's cases draw on.
struct Corpus {
    seeds: BTreeMap<&'static str, Vec<J>>,
    dict: Dictionary,
}

impl Corpus {
    fn load() -> Corpus {
        let spec = ops::spec();
        let mut strings = Vec::new();
        ops::spec_strings(&spec, &mut strings);
        let mut seeds = BTreeMap::new();
        let mut donors = Vec::new();
        for op in OPS.iter() {
            let s = ops::seeds(op, &spec);
            assert!(!s.is_empty(), "{}: no seeds (no spec example and no golden case)", op.name);
            for seed in &s {
                seed.strings(&mut strings);
                donors.push(seed.clone());
            }
            seeds.insert(op.name, s);
        }
        strings.retain(|s| s.len() < 1000);
        strings.sort();
        strings.dedup();
        Corpus { seeds, dict: Dictionary { strings, donors } }
    }
}

/// A generated case: the input, and the tree it was written from when the
/// text was not mutated further (the minimiser then works on the tree).
struct Case {
    input: Input,
    tree: Option<J>,
}

fn case_rng(seed: u64, op: &Op, index: u64) -> Rng {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in op.name.bytes() {
        h = (h ^ u64::from(b)).wrapping_mul(0x1000_0000_01b3);
    }
    let mut rng = Rng::new(seed ^ h ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    rng.next_u64();
    rng
}

/// Case `index` of `op` for the run's `seed`. The first cases are the
/// seeds themselves, unmutated (they must succeed: a check of the harness).
fn generate(corpus: &Corpus, op: &Op, seed: u64, index: u64) -> Case {
    let seeds = &corpus.seeds[op.name];
    let mut rng = case_rng(seed, op, index);
    let unmutated = (index as usize) < seeds.len();
    let mut doc = if unmutated { seeds[index as usize].clone() } else { rng.pick(seeds).clone() };
    match op.kind {
        Kind::Json | Kind::Urdf => {
            if !unmutated {
                let mut text_mutated = false;
                if op.kind == Kind::Urdf
                    && rng.chance(0.5)
                    && let J::Obj(members) = &mut doc
                    && let Some((_, J::Str(urdf))) = members.iter_mut().find(|(k, _)| k == "urdf")
                {
                    mutate::mutate_urdf(urdf, &mut rng);
                    text_mutated = true;
                }
                if !text_mutated || rng.chance(0.3) {
                    mutate::mutate_tree(&mut doc, &corpus.dict, &mut rng);
                }
            }
            let mut body = doc.to_text().into_bytes();
            let raw = !unmutated && rng.chance(0.12);
            if raw {
                mutate::mutate_bytes(&mut body, &mut rng);
            }
            Case { input: Input { body, query: None }, tree: (!raw).then_some(doc) }
        }
        Kind::FtCsv => {
            let (mut csv, mut query) = match &doc {
                J::Obj(m) => (
                    m.iter().find_map(
                        |(k, v)| if let (true, J::Str(s)) = (k == "csv", v) { Some(s.clone()) } else { None },
                    ),
                    m.iter().find(|(k, _)| k == "query").map(|(_, v)| v.clone()),
                ),
                _ => (None, None),
            };
            let mut csv = csv.take().unwrap_or_default();
            let mut query = query.take().unwrap_or(J::Obj(Vec::new()));
            if !unmutated {
                let which = rng.below(3);
                if which != 1 {
                    mutate::mutate_csv(&mut csv, &mut rng);
                }
                if which != 0 {
                    mutate::mutate_tree(&mut query, &corpus.dict, &mut rng);
                }
            }
            let mut body = csv.into_bytes();
            if !unmutated && rng.chance(0.12) {
                mutate::mutate_bytes(&mut body, &mut rng);
            }
            let mut query_text = query.to_text().into_bytes();
            let raw_query = !unmutated && rng.chance(0.05);
            if raw_query {
                mutate::mutate_bytes(&mut query_text, &mut rng);
            }
            Case { input: Input { body, query: Some(query_text) }, tree: (!raw_query).then_some(query) }
        }
    }
}

// ---------------------------------------------------------------------------
// One call

thread_local! {
    static PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Panics are recorded, not printed (the hook runs on the panicking thread).
fn install_panic_hook() {
    std::panic::set_hook(Box::new(|info| {
        let message = info.to_string();
        PANIC.with(|p| *p.borrow_mut() = Some(message));
    }));
}

/// What one call gave.
#[derive(Debug, Clone)]
enum Outcome {
    /// The status and, when the reply is not what it must be, why.
    Reply {
        status: u16,
        defect: Option<String>,
    },
    Panic(String),
}

fn run(op: &Op, input: &Input) -> Outcome {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| op.call(input))) {
        Ok(reply) => Outcome::Reply { status: reply.status, defect: reply_defect(&reply) },
        Err(_) => Outcome::Panic(PANIC.with(|p| p.borrow_mut().take()).unwrap_or_else(|| "panic".into())),
    }
}

/// Statuses a client mistake may get; anything else (a 500) is a bug.
fn allowed(status: u16) -> bool {
    (200..300).contains(&status) || matches!(status, 400 | 404 | 413 | 422)
}

/// Why a reply is malformed: not JSON (or not CSV text for a CSV 200), or
/// a problem without its own status.
fn reply_defect(reply: &gaitlab_core::api::Reply) -> Option<String> {
    if reply.content_type == gaitlab_core::api::json::CSV {
        return (reply.status != 200 || reply.body.is_empty()).then(|| "an empty or non-200 CSV reply".into());
    }
    let value: Value = match serde_json::from_str(&reply.body) {
        Ok(v) => v,
        Err(e) => return Some(format!("not JSON: {e}")),
    };
    if reply.is_problem() {
        if reply.content_type != "application/problem+json" {
            return Some(format!("a problem sent as {}", reply.content_type));
        }
        if value["status"] != json!(reply.status) || !value["code"].is_string() || !value["errors"].is_array() {
            return Some("a problem without matching status, code or errors".into());
        }
    } else if reply.content_type != "application/json" {
        return Some(format!("a success sent as {}", reply.content_type));
    }
    None
}

// ---------------------------------------------------------------------------
// Minimising a panicking input

/// Smallest input found that still panics, within a budget of calls and
/// seconds: the tree reduced node by node (or the bytes by chunks), then
/// long strings (a URDF, a CSV) by lines.
fn minimise(op: &Op, case: Case) -> Input {
    let deadline = Instant::now() + Duration::from_secs(60);
    let mut budget = 3000_u32;
    let mut panics = |input: &Input| -> bool {
        if budget == 0 || Instant::now() > deadline {
            return false;
        }
        budget -= 1;
        matches!(run(op, input), Outcome::Panic(_))
    };
    let Case { mut input, tree } = case;
    let place = |input: &Input, tree: &J| -> Input {
        let text = tree.to_text().into_bytes();
        if op.kind == Kind::FtCsv {
            Input { body: input.body.clone(), query: Some(text) }
        } else {
            Input { body: text, query: None }
        }
    };
    if let Some(mut tree) = tree {
        let mut progress = true;
        while progress {
            progress = false;
            for path in tree.paths().into_iter().rev() {
                for candidate in reductions(&tree, &path) {
                    let trial = place(&input, &candidate);
                    if panics(&trial) {
                        tree = candidate;
                        input = trial;
                        progress = true;
                        break;
                    }
                }
                if progress {
                    break;
                }
            }
        }
    } else {
        reduce_bytes(&mut input.body, |b| panics(&Input { body: b.to_vec(), query: input.query.clone() }));
    }
    if op.kind == Kind::FtCsv {
        let query = input.query.clone();
        reduce_lines(&mut input.body, |b| panics(&Input { body: b.to_vec(), query: query.clone() }));
    }
    input
}

/// Smaller trees: the node at `path` removed, emptied, halved or
/// replaced by its first child; a long string shortened by lines.
fn reductions(tree: &J, path: &[usize]) -> Vec<J> {
    let mut out = Vec::new();
    let node = tree.at(path);
    let mut with = |f: &dyn Fn(&mut J)| {
        let mut t = tree.clone();
        f(&mut t);
        out.push(t);
    };
    if let Some((&last, parent)) = path.split_last() {
        with(&|t: &mut J| match t.at_mut(parent) {
            J::Arr(a) => {
                a.remove(last);
            }
            J::Obj(m) => {
                m.remove(last);
            }
            _ => {}
        });
    }
    match node {
        J::Arr(a) if a.len() > 1 => {
            with(&|t: &mut J| {
                if let J::Arr(a) = t.at_mut(path) {
                    a.truncate(a.len() / 2);
                }
            });
            with(&|t: &mut J| *t.at_mut(path) = J::Arr(Vec::new()));
        }
        J::Nest { depth, arrays, leaf } if *depth > 1 => {
            let (depth, arrays, leaf) = (*depth / 2, *arrays, leaf.clone());
            with(&|t: &mut J| *t.at_mut(path) = J::Nest { depth, arrays, leaf: leaf.clone() });
        }
        J::Str(s) if s.len() > 64 => {
            let lines: Vec<&str> = s.split_inclusive(['\n', '>']).collect();
            let chunk = (lines.len() / 2).max(1);
            for start in (0..lines.len()).step_by(chunk) {
                let shorter: String = lines
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| *i < start || *i >= start + chunk)
                    .map(|(_, l)| *l)
                    .collect();
                with(&|t: &mut J| *t.at_mut(path) = J::Str(shorter.clone()));
            }
        }
        _ => {}
    }
    out
}

/// Delta debugging by chunk removal.
fn reduce_bytes(bytes: &mut Vec<u8>, mut still: impl FnMut(&[u8]) -> bool) {
    let mut chunk = (bytes.len() / 2).max(1);
    loop {
        let mut i = 0;
        while i < bytes.len() {
            let mut trial = bytes.clone();
            trial.drain(i..(i + chunk).min(bytes.len()));
            if still(&trial) {
                *bytes = trial;
            } else {
                i += chunk;
            }
        }
        if chunk == 1 {
            break;
        }
        chunk /= 2;
    }
}

/// Delta debugging by whole lines (a CSV).
fn reduce_lines(bytes: &mut Vec<u8>, mut still: impl FnMut(&[u8]) -> bool) {
    let mut lines: Vec<Vec<u8>> = bytes.split_inclusive(|&b| b == b'\n').map(<[u8]>::to_vec).collect();
    let mut chunk = (lines.len() / 2).max(1);
    loop {
        let mut i = 0;
        while i < lines.len() {
            let trial: Vec<Vec<u8>> =
                lines.iter().enumerate().filter(|(j, _)| *j < i || *j >= i + chunk).map(|(_, l)| l.clone()).collect();
            if still(&trial.concat()) {
                lines = trial;
            } else {
                i += chunk;
            }
        }
        if chunk == 1 {
            break;
        }
        chunk /= 2;
    }
    *bytes = lines.concat();
}

// ---------------------------------------------------------------------------
// Files

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| ops::repo_root().join("target"), PathBuf::from)
}

/// Writes an input as `<stem>.json` (or `<stem>.csv` and
/// `<stem>.query.json`); returns the body's path.
fn write_input(dir: &Path, stem: &str, op: &Op, input: &Input) -> PathBuf {
    let _ = std::fs::create_dir_all(dir);
    let ext = if op.kind == Kind::FtCsv { "csv" } else { "json" };
    let path = dir.join(format!("{stem}.{ext}"));
    let _ = std::fs::write(&path, &input.body);
    if let Some(q) = &input.query {
        let _ = std::fs::write(dir.join(format!("{stem}.query.json")), q);
    }
    path
}

/// How to send a written input to a running server.
fn curl(op: &Op, body: &Path, input: &Input) -> String {
    let query = input.query_string().map(|q| format!("?{q}")).unwrap_or_default();
    format!(
        "curl -s -X POST 'http://127.0.0.1:8080{}{query}' -H '{}' --data-binary @{}",
        op.path,
        op.header,
        body.display()
    )
}

fn replay_command(op: &Op, seed: u64, case: u64) -> String {
    format!("cargo run --release -p gaitlab-core --example fuzz_api -- --op {} --seed {seed} --case {case}", op.name)
}

// ---------------------------------------------------------------------------
// Replay one case

fn replay(args: &Args, case: u64) -> i32 {
    let op = args.ops[0];
    let corpus = Corpus::load();
    let generated = generate(&corpus, op, args.seed, case);
    let path = write_input(
        &target_dir().join("fuzz-cases"),
        &format!("{}-s{}-c{case}", op.name, args.seed),
        op,
        &generated.input,
    );
    println!("input ({} bytes): {}", generated.input.body.len(), path.display());
    println!("  {}", curl(op, &path, &generated.input));
    let started = Instant::now();
    let reply = op.call(&generated.input);
    let elapsed = started.elapsed();
    println!("status {} ({}) in {:.3} s", reply.status, reply.content_type, elapsed.as_secs_f64());
    let head: String = reply.body.chars().take(800).collect();
    println!("{head}{}", if reply.body.len() > head.len() { " …" } else { "" });
    0
}

// ---------------------------------------------------------------------------
// The child: runs one operation's cases, reports each on stdout

/// Protocol, one line each, from the worker threads:
/// `S <case>` before a call, `D <case> <status|0> <µs> <defect 0|1>`
/// after it (status 0: a panic), `X <case>` for a case over the body
/// limit (the server answers 413; core is not called), `F <json>` for a
/// finding, and `E <json>` at the end.
fn child(args: &Args, op: &'static Op, from: u64) -> i32 {
    install_panic_hook();
    let corpus = Corpus::load();
    let next = AtomicU64::new(from);
    let calls = AtomicU64::new(0);
    let written = AtomicU64::new(0);
    let out = std::io::stdout();
    let say = |line: String| {
        let mut lock = out.lock();
        let _ = writeln!(lock, "{line}");
        let _ = lock.flush();
    };
    std::thread::scope(|scope| {
        for _ in 0..args.jobs {
            let (corpus, next, calls, written, say) = (&corpus, &next, &calls, &written, &say);
            std::thread::Builder::new()
                .stack_size(STACK_BYTES)
                .spawn_scoped(scope, move || {
                    while calls.load(Ordering::SeqCst) < args.cases {
                        let index = next.fetch_add(1, Ordering::SeqCst);
                        let case = generate(corpus, op, args.seed, index);
                        if case.input.body.len() > MAX_BODY {
                            say(format!("X {index}"));
                            continue;
                        }
                        if calls.fetch_add(1, Ordering::SeqCst) >= args.cases {
                            break;
                        }
                        say(format!("S {index}"));
                        let started = Instant::now();
                        let outcome = run(op, &case.input);
                        let micros = started.elapsed().as_micros();
                        let (status, defect) = match &outcome {
                            Outcome::Reply { status, defect } => (*status, defect.clone()),
                            Outcome::Panic(_) => (0, None),
                        };
                        say(format!("D {index} {status} {micros} {}", u8::from(defect.is_some())));
                        let finding = match (&outcome, &defect) {
                            (Outcome::Panic(message), _) => Some(("panic", message.clone())),
                            (_, Some(d)) => Some(("invalid_reply", d.clone())),
                            _ if !allowed(status) => Some(("bad_status", format!("status {status}"))),
                            _ => None,
                        };
                        if let Some((kind, message)) = finding {
                            // Only the first few of each child are written.
                            let n = written.fetch_add(1, Ordering::SeqCst);
                            let file = (n < 20).then(|| {
                                let dir = target_dir().join("fuzz-crashes");
                                let stem = format!("{}-s{}-c{index}", op.name, args.seed);
                                let input = if kind == "panic" { minimise(op, case) } else { case.input };
                                let path = write_input(&dir, &stem, op, &input);
                                (path.display().to_string(), curl(op, &path, &input))
                            });
                            say(format!(
                                "F {}",
                                json!({"kind": kind, "case": index, "message": message,
                                       "file": file.as_ref().map(|f| &f.0), "curl": file.as_ref().map(|f| &f.1)})
                            ));
                        }
                    }
                })
                .expect("spawn a worker");
        }
    });
    say(format!("E {}", json!({"peak_rss_kb": peak_rss_kb()})));
    0
}

/// The process's peak resident set (Linux), in kB.
fn peak_rss_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

// ---------------------------------------------------------------------------
// The parent: one child per operation, restarted after a crash or a stall

#[derive(Debug, Default)]
struct OpReport {
    calls: u64,
    skipped_413: u64,
    statuses: BTreeMap<u16, u64>,
    panics: u64,
    bad_status: u64,
    invalid_reply: u64,
    over_1s: u64,
    /// (µs, case), slowest first, at most 5.
    slowest: Vec<(u64, u64)>,
    /// The first few findings of each signature, with their files.
    findings: Vec<Value>,
    /// How many findings had each signature (kind and place).
    signatures: BTreeMap<String, u64>,
    crashes: u64,
    stalls: u64,
    wall: Duration,
    peak_rss_kb: u64,
    stopped_early: Option<String>,
}

impl OpReport {
    fn record(&mut self, case: u64, status: u16, micros: u64, defect: bool) {
        self.calls += 1;
        if status == 0 {
            self.panics += 1;
        } else {
            *self.statuses.entry(status).or_default() += 1;
            if !allowed(status) {
                self.bad_status += 1;
            }
        }
        if defect {
            self.invalid_reply += 1;
        }
        if micros >= SLOW.as_micros() as u64 {
            self.over_1s += 1;
        }
        if self.slowest.len() < 5 || micros > self.slowest[4].0 {
            self.slowest.push((micros, case));
            self.slowest.sort_by(|a, b| b.cmp(a));
            self.slowest.truncate(5);
        }
    }

    fn bugs(&self) -> u64 {
        self.panics + self.bad_status + self.invalid_reply + self.crashes + self.stalls
    }

    /// Counts a finding under its signature; true for the first few of
    /// a signature (worth files and a line of their own).
    fn note(&mut self, finding: &Value) -> bool {
        let kind = finding["kind"].as_str().unwrap_or_default();
        let message = finding["message"].as_str().unwrap_or_default();
        // The place, without thread ids, sizes and case numbers.
        let place: String = first_line(&json!(message)).chars().filter(|c| !c.is_ascii_digit()).take(160).collect();
        let count = self.signatures.entry(format!("{kind}: {place}")).or_default();
        *count += 1;
        let first = *count <= 3;
        if first {
            self.findings.push(finding.clone());
        }
        first
    }
}

enum Msg {
    Line(String),
    Eof,
}

fn parent(args: &Args) -> i32 {
    let corpus = Corpus::load();
    let exe = std::env::current_exe().expect("the harness's own path");
    let log_dir = target_dir().join("fuzz-api");
    let _ = std::fs::create_dir_all(&log_dir);
    eprintln!(
        "fuzz_api: {} operation(s), {} calls each, seed {}, {} thread(s), stall {} s, ≤ {} min per operation",
        args.ops.len(),
        args.cases,
        args.seed,
        args.jobs,
        args.stall.as_secs(),
        args.max_op.as_secs() / 60
    );
    let total_start = Instant::now();
    let mut reports: Vec<(&Op, OpReport)> = Vec::new();
    for &op in &args.ops {
        let report = fuzz_op(args, &corpus, op, &exe, &log_dir);
        print_op(op, &report, args.seed);
        reports.push((op, report));
    }
    let total = total_start.elapsed();
    print_summary(&reports, total);
    write_report(args, &corpus, &reports, total);
    if reports.iter().any(|(_, r)| r.bugs() > 0) { 1 } else { 0 }
}

fn fuzz_op(args: &Args, corpus: &Corpus, op: &'static Op, exe: &Path, log_dir: &Path) -> OpReport {
    let mut report = OpReport::default();
    let started = Instant::now();
    let mut from = 0_u64;
    let mut restarts = 0;
    let stderr_path = log_dir.join(format!("{}.stderr", op.name));
    let mut last_progress = Instant::now();
    'children: while report.calls < args.cases {
        let remaining = args.cases - report.calls;
        let stderr = std::fs::File::create(&stderr_path).map(Stdio::from).unwrap_or_else(|_| Stdio::null());
        let mut child = Command::new("sh")
            .arg("-c")
            .arg(LIMITED)
            .arg("sh")
            .arg((args.mem_mb * 1024).to_string())
            .arg(exe)
            .args(["--op", op.name, "--seed", &args.seed.to_string(), "--jobs", &args.jobs.to_string()])
            .args(["--cases", &remaining.to_string(), "--child-from", &from.to_string()])
            .stdout(Stdio::piped())
            .stderr(stderr)
            .spawn()
            .expect("start the child");
        let stdout = child.stdout.take().expect("the child's stdout");
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines() {
                match line {
                    Ok(l) => {
                        if tx.send(Msg::Line(l)).is_err() {
                            return;
                        }
                    }
                    Err(_) => break,
                }
            }
            let _ = tx.send(Msg::Eof);
        });
        let mut in_flight: BTreeMap<u64, Instant> = BTreeMap::new();
        let mut max_index = from;
        let mut ended = false;
        loop {
            match rx.recv_timeout(Duration::from_millis(500)) {
                Ok(Msg::Line(line)) => {
                    let mut parts = line.splitn(2, ' ');
                    let (tag, rest) = (parts.next().unwrap_or(""), parts.next().unwrap_or(""));
                    match tag {
                        "S" => {
                            if let Ok(i) = rest.parse::<u64>() {
                                in_flight.insert(i, Instant::now());
                                max_index = max_index.max(i + 1);
                            }
                        }
                        "X" => {
                            report.skipped_413 += 1;
                            if let Ok(i) = rest.parse::<u64>() {
                                max_index = max_index.max(i + 1);
                            }
                        }
                        "D" => {
                            let f: Vec<u64> = rest.split(' ').filter_map(|x| x.parse().ok()).collect();
                            if let [case, status, micros, defect] = f[..] {
                                in_flight.remove(&case);
                                report.record(case, status as u16, micros, defect == 1);
                            }
                        }
                        "F" => {
                            if let Ok(mut v) = serde_json::from_str::<Value>(rest) {
                                v["replay"] = json!(replay_command(op, args.seed, v["case"].as_u64().unwrap_or(0)));
                                if report.note(&v) {
                                    eprintln!(
                                        "  {}: {} at case {}: {}",
                                        op.name,
                                        v["kind"],
                                        v["case"],
                                        first_line(&v["message"])
                                    );
                                }
                            }
                        }
                        "E" => {
                            if let Ok(v) = serde_json::from_str::<Value>(rest) {
                                report.peak_rss_kb = report.peak_rss_kb.max(v["peak_rss_kb"].as_u64().unwrap_or(0));
                            }
                            ended = true;
                        }
                        _ => {}
                    }
                }
                Ok(Msg::Eof) | Err(mpsc::RecvTimeoutError::Disconnected) => break,
                Err(mpsc::RecvTimeoutError::Timeout) => {}
            }
            if last_progress.elapsed() > Duration::from_secs(30) {
                last_progress = Instant::now();
                eprintln!(
                    "  {}: {} / {} calls, {:.0} s",
                    op.name,
                    report.calls,
                    args.cases,
                    started.elapsed().as_secs_f64()
                );
            }
            if let Some((&case, &since)) = in_flight.iter().min_by_key(|(_, t)| **t)
                && since.elapsed() > args.stall
            {
                let _ = child.kill();
                let _ = child.wait();
                report.stalls += 1;
                let input = generate(corpus, op, args.seed, case).input;
                let path = write_input(
                    &target_dir().join("fuzz-crashes"),
                    &format!("{}-s{}-c{case}-stall", op.name, args.seed),
                    op,
                    &input,
                );
                eprintln!("  {}: stall at case {case} (over {} s)", op.name, args.stall.as_secs());
                report.note(&json!({"kind": "stall", "case": case, "message": format!("no reply after {} s", args.stall.as_secs()),
                    "file": path.display().to_string(), "curl": curl(op, &path, &input), "replay": replay_command(op, args.seed, case)}));
                from = max_index;
                restarts += 1;
                if restarts > args.max_restarts {
                    report.stopped_early = Some(format!("more than {} stalls or crashes", args.max_restarts));
                    break 'children;
                }
                continue 'children;
            }
            if started.elapsed() > args.max_op {
                let _ = child.kill();
                let _ = child.wait();
                report.stopped_early = Some(format!("time limit of {} min", args.max_op.as_secs() / 60));
                break 'children;
            }
        }
        let status = child.wait().ok();
        if ended && status.is_some_and(|s| s.success()) {
            break;
        }
        // The child died: a stack overflow, an abort (allocation failure
        // under the address-space limit) or a signal. Name the case.
        let tail = std::fs::read_to_string(&stderr_path).unwrap_or_default();
        let tail: String = tail.lines().rev().take(3).collect::<Vec<_>>().join(" / ");
        let suspects: Vec<u64> = in_flight.keys().copied().collect();
        report.crashes += 1;
        // Which of the cases in flight it was, replayed alone (for the
        // first few crashes; later ones are counted only).
        let culprits = if suspects.len() == 1 {
            suspects.clone()
        } else if report.crashes <= 5 {
            suspects.iter().copied().filter(|&c| crashes_alone(args, op, exe, c)).collect()
        } else {
            Vec::new()
        };
        let message = format!("{tail} ({status:?})");
        for case in culprits.iter().copied() {
            let finding = json!({"kind": "crash", "case": case, "message": message, "replay": replay_command(op, args.seed, case)});
            if report.note(&finding) {
                let input = generate(corpus, op, args.seed, case).input;
                let path = write_input(
                    &target_dir().join("fuzz-crashes"),
                    &format!("{}-s{}-c{case}-crash", op.name, args.seed),
                    op,
                    &input,
                );
                eprintln!("  {}: the child died at case {case}: {tail}", op.name);
                if let Some(last) = report.findings.last_mut() {
                    last["file"] = json!(path.display().to_string());
                    last["curl"] = json!(curl(op, &path, &input));
                }
            }
        }
        if culprits.is_empty() {
            report.note(
                &json!({"kind": "crash", "case": null, "message": format!("{message}; in flight: {suspects:?}")}),
            );
        }
        from = max_index;
        restarts += 1;
        if restarts > args.max_restarts {
            report.stopped_early = Some(format!("more than {} stalls or crashes", args.max_restarts));
            break;
        }
    }
    report.wall = started.elapsed();
    report
}

/// Whether case `case` alone kills a child (to tell which of the cases in
/// flight did).
fn crashes_alone(args: &Args, op: &Op, exe: &Path, case: u64) -> bool {
    let mut child = match Command::new("sh")
        .arg("-c")
        .arg(LIMITED)
        .arg("sh")
        .arg((args.mem_mb * 1024).to_string())
        .arg(exe)
        .args(["--op", op.name, "--seed", &args.seed.to_string(), "--jobs", "1", "--cases", "1"])
        .args(["--child-from", &case.to_string()])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
    {
        Ok(c) => c,
        Err(_) => return false,
    };
    let deadline = Instant::now() + args.stall;
    loop {
        match child.try_wait() {
            Ok(Some(status)) => return !status.success(),
            Ok(None) if Instant::now() > deadline => {
                let _ = child.kill();
                let _ = child.wait();
                return true;
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(50)),
            Err(_) => return false,
        }
    }
}

fn first_line(v: &Value) -> String {
    v.as_str().unwrap_or_default().lines().take(2).collect::<Vec<_>>().join(" ")
}

fn print_op(op: &Op, r: &OpReport, seed: u64) {
    let statuses: Vec<String> = r.statuses.iter().map(|(s, n)| format!("{s}: {n}")).collect();
    eprintln!(
        "{}: {} calls in {:.1} s ({:.0}/s), {{{}}}, panics {}, bad status {}, invalid replies {}, crashes {}, stalls {}, over 1 s {}, skipped as 413 {}, peak RSS {} MB{}",
        op.name,
        r.calls,
        r.wall.as_secs_f64(),
        r.calls as f64 / r.wall.as_secs_f64().max(1e-9),
        statuses.join(", "),
        r.panics,
        r.bad_status,
        r.invalid_reply,
        r.crashes,
        r.stalls,
        r.over_1s,
        r.skipped_413,
        r.peak_rss_kb / 1024,
        r.stopped_early.as_ref().map(|s| format!(", stopped early: {s}")).unwrap_or_default()
    );
    let slowest: Vec<String> =
        r.slowest.iter().map(|(us, case)| format!("case {case} {:.3} s", *us as f64 / 1e6)).collect();
    eprintln!("  slowest: {} (replay: --op {} --seed {seed} --case N)", slowest.join(", "), op.name);
}

fn print_summary(reports: &[(&Op, OpReport)], total: Duration) {
    println!();
    println!(
        "{:<28} {:>8} {:>8} {:>6} {:>6} {:>6} {:>8} {:>6} {:>6} {:>7} {:>6} {:>6} {:>7} {:>9} {:>8} {:>7}",
        "operation",
        "calls",
        "2xx",
        "400",
        "404",
        "413",
        "422",
        "other",
        "panic",
        "invalid",
        "crash",
        "stall",
        ">1s",
        "slowest_s",
        "wall_s",
        "rss_MB"
    );
    for (op, r) in reports {
        let count = |f: &dyn Fn(u16) -> bool| r.statuses.iter().filter(|(s, _)| f(**s)).map(|(_, n)| n).sum::<u64>();
        println!(
            "{:<28} {:>8} {:>8} {:>6} {:>6} {:>6} {:>8} {:>6} {:>6} {:>7} {:>6} {:>6} {:>7} {:>9.3} {:>8.1} {:>7}",
            op.name,
            r.calls,
            count(&|s| (200..300).contains(&s)),
            count(&|s| s == 400),
            count(&|s| s == 404),
            count(&|s| s == 413),
            count(&|s| s == 422),
            count(&|s| !allowed(s)),
            r.panics,
            r.invalid_reply,
            r.crashes,
            r.stalls,
            r.over_1s,
            r.slowest.first().map_or(0.0, |s| s.0 as f64 / 1e6),
            r.wall.as_secs_f64(),
            r.peak_rss_kb / 1024
        );
    }
    let calls: u64 = reports.iter().map(|(_, r)| r.calls).sum();
    let bugs: u64 = reports.iter().map(|(_, r)| r.bugs()).sum();
    println!("total: {calls} calls in {:.1} s, {bugs} finding(s)", total.as_secs_f64());
    for (op, r) in reports {
        for (signature, n) in &r.signatures {
            println!("  {}: {n} × {signature}", op.name);
        }
        for f in &r.findings {
            println!("  {} {} case {}: {}", op.name, f["kind"], f["case"], first_line(&f["message"]));
            if let Some(c) = f["curl"].as_str() {
                println!("    {c}");
            }
            if let Some(c) = f["replay"].as_str() {
                println!("    {c}");
            }
        }
    }
}

/// `target/fuzz-api/report.json`, and the slowest inputs in `target/fuzz-slow/`.
fn write_report(args: &Args, corpus: &Corpus, reports: &[(&Op, OpReport)], total: Duration) {
    let slow_dir = target_dir().join("fuzz-slow");
    let ops: Vec<Value> = reports
        .iter()
        .map(|(op, r)| {
            let slowest: Vec<Value> = r
                .slowest
                .iter()
                .enumerate()
                .map(|(rank, (us, case))| {
                    let input = generate(corpus, op, args.seed, *case).input;
                    let path = write_input(&slow_dir, &format!("{}-{}", op.name, rank + 1), op, &input);
                    json!({"case": case, "seconds": *us as f64 / 1e6, "bytes": input.body.len(), "file": path.display().to_string(),
                           "curl": curl(op, &path, &input)})
                })
                .collect();
            json!({"op": op.name, "calls": r.calls, "statuses": r.statuses, "panics": r.panics, "bad_status": r.bad_status,
                   "invalid_reply": r.invalid_reply, "over_1s": r.over_1s, "skipped_413": r.skipped_413,
                   "wall_s": r.wall.as_secs_f64(), "peak_rss_kb": r.peak_rss_kb, "stopped_early": r.stopped_early,
                   "crashes": r.crashes, "stalls": r.stalls, "signatures": r.signatures,
                   "slowest": slowest, "findings": r.findings})
        })
        .collect();
    let report =
        json!({"seed": args.seed, "cases": args.cases, "jobs": args.jobs, "wall_s": total.as_secs_f64(), "ops": ops});
    let path = target_dir().join("fuzz-api/report.json");
    let _ = std::fs::write(&path, serde_json::to_string_pretty(&report).unwrap_or_default());
    println!("report: {}; slowest inputs: {}", path.display(), slow_dir.display());
}
