//! Structured mutations: a JSON tree that can hold what `serde_json::Value`
//! cannot (duplicate keys, raw tokens such as `NaN` or `1e999`, lone
//! surrogate escapes), the mutators over it, raw-byte mutations of the
//! serialised text, and text mutations of the URDF and CSV bodies.

use serde_json::Value;

/// SplitMix64: tiny, seedable, the same sequence on every platform and
/// version (a fuzz seed must replay the same case forever).
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64) < p
    }

    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// A JSON document as the fuzzer sees it.
#[derive(Debug, Clone, PartialEq)]
pub enum J {
    Null,
    Bool(bool),
    /// A token written as is: numbers, and anything a parser must refuse.
    Raw(String),
    Str(String),
    Arr(Vec<J>),
    /// Members in order; keys may repeat.
    Obj(Vec<(String, J)>),
    /// `leaf` inside `depth` arrays (or `{"a": …}` objects), kept flat so
    /// that writing and dropping 100,000 levels needs no recursion.
    Nest {
        depth: usize,
        arrays: bool,
        leaf: Box<J>,
    },
}

impl J {
    pub fn from_value(v: &Value) -> J {
        match v {
            Value::Null => J::Null,
            Value::Bool(b) => J::Bool(*b),
            Value::Number(n) => J::Raw(n.to_string()),
            Value::String(s) => J::Str(s.clone()),
            Value::Array(a) => J::Arr(a.iter().map(J::from_value).collect()),
            Value::Object(m) => J::Obj(m.iter().map(|(k, v)| (k.clone(), J::from_value(v))).collect()),
        }
    }

    pub fn write(&self, out: &mut String) {
        match self {
            J::Null => out.push_str("null"),
            J::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
            J::Raw(t) => out.push_str(t),
            J::Str(s) => write_str(s, out),
            J::Arr(items) => {
                out.push('[');
                for (i, item) in items.iter().enumerate() {
                    if i > 0 {
                        out.push(',');
                    }
                    item.write(out);
                }
                out.push(']');
            }
            J::Obj(members) => {
                out.push('{');
                for (i, (k, v)) in members.iter().enumerate() {
                    if i > 0 {
                        out.push(',');
                    }
                    write_str(k, out);
                    out.push(':');
                    v.write(out);
                }
                out.push('}');
            }
            J::Nest { depth, arrays, leaf } => {
                out.push_str(&(if *arrays { "[" } else { "{\"a\":" }).repeat(*depth));
                leaf.write(out);
                out.push_str(&(if *arrays { "]" } else { "}" }).repeat(*depth));
            }
        }
    }

    pub fn to_text(&self) -> String {
        let mut out = String::new();
        self.write(&mut out);
        out
    }

    fn children(&self) -> usize {
        match self {
            J::Arr(a) => a.len(),
            J::Obj(m) => m.len(),
            _ => 0,
        }
    }

    fn child_mut(&mut self, i: usize) -> &mut J {
        match self {
            J::Arr(a) => &mut a[i],
            J::Obj(m) => &mut m[i].1,
            _ => unreachable!("leaves have no children"),
        }
    }

    /// The node at `path` (child indices from the root).
    pub fn at_mut(&mut self, path: &[usize]) -> &mut J {
        path.iter().fold(self, |node, &i| node.child_mut(i))
    }

    pub fn at(&self, path: &[usize]) -> &J {
        path.iter().fold(self, |node, &i| match node {
            J::Arr(a) => &a[i],
            J::Obj(m) => &m[i].1,
            _ => unreachable!("leaves have no children"),
        })
    }

    /// Every node's path, in pre-order (the root's is empty).
    pub fn paths(&self) -> Vec<Vec<usize>> {
        fn walk(node: &J, path: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
            out.push(path.clone());
            for i in 0..node.children() {
                path.push(i);
                let child = match node {
                    J::Arr(a) => &a[i],
                    J::Obj(m) => &m[i].1,
                    _ => unreachable!("leaves have no children"),
                };
                walk(child, path, out);
                path.pop();
            }
        }
        let mut out = Vec::new();
        walk(self, &mut Vec::new(), &mut out);
        out
    }

    /// One node chosen uniformly (reservoir sampling, so a two-megabyte
    /// array costs one walk and no list of paths).
    pub fn random_path(&self, rng: &mut Rng) -> Vec<usize> {
        fn walk(node: &J, path: &mut Vec<usize>, seen: &mut u64, chosen: &mut Vec<usize>, rng: &mut Rng) {
            *seen += 1;
            if rng.next_u64().is_multiple_of(*seen) {
                chosen.clone_from(path);
            }
            for i in 0..node.children() {
                path.push(i);
                let child = match node {
                    J::Arr(a) => &a[i],
                    J::Obj(m) => &m[i].1,
                    _ => unreachable!("leaves have no children"),
                };
                walk(child, path, seen, chosen, rng);
                path.pop();
            }
        }
        let mut chosen = Vec::new();
        walk(self, &mut Vec::new(), &mut 0, &mut chosen, rng);
        chosen
    }

    /// Every string value and key in the tree (the dictionary of a seed).
    pub fn strings(&self, out: &mut Vec<String>) {
        match self {
            J::Str(s) => out.push(s.clone()),
            J::Arr(a) => a.iter().for_each(|v| v.strings(out)),
            J::Obj(m) => m.iter().for_each(|(k, v)| {
                out.push(k.clone());
                v.strings(out);
            }),
            _ => {}
        }
    }
}

fn write_str(s: &str, out: &mut String) {
    out.push_str(&serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into()));
}

/// Numbers that break arithmetic, counts and parsers.
const EDGE_NUMBERS: &[&str] = &[
    "0",
    "-0",
    "0.0",
    "-0.0",
    "1",
    "-1",
    "2",
    "3",
    "0.5",
    "-0.5",
    "1e-9",
    "-1e-9",
    "1e-308",
    "-1e-308",
    "5e-324",
    "2.2250738585072014e-308",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "-1.7976931348623157e308",
    "1e15",
    "1e19",
    "255",
    "256",
    "257",
    "1000",
    "65535",
    "65536",
    "100000",
    "1000000",
    "2147483647",
    "2147483648",
    "-2147483648",
    "4294967295",
    "4294967296",
    "9007199254740993",
    "9223372036854775807",
    "9223372036854775808",
    "-9223372036854775808",
    "18446744073709551615",
    "3.141592653589793",
    "-3.141592653589793",
    "6.283185307179586",
    "1.5707963267948966",
    "100.5",
];

/// Tokens a JSON parser must refuse or that overflow f64.
const BAD_TOKENS: &[&str] = &[
    "NaN",
    "-NaN",
    "Infinity",
    "-Infinity",
    "inf",
    "1e999",
    "-1e999",
    "1E+400",
    "1e-400",
    "18446744073709551616",
    "-9223372036854775809",
    "123456789012345678901234567890",
    "0.000000000000000000000000000000000000000000000001",
    "00",
    "01",
    "1.",
    ".5",
    "+1",
    "0x10",
    "1e",
    "--1",
    "\"\\ud800\"",
    "\"\\udfff\\ud800\"",
    "\"\\u0000\"",
    "undefined",
    "True",
    "nul",
];

/// Strings that numbers or names sometimes arrive as.
const EDGE_STRINGS: &[&str] = &[
    "",
    " ",
    "NaN",
    "Infinity",
    "-Infinity",
    "1e999",
    "0",
    "-1",
    "1",
    "null",
    "true",
    "left",
    "right",
    "both",
    "none",
    "forrest",
    "itu-biped",
    "../../../../etc/passwd",
    "%00",
    "\u{0}",
    "\u{feff}",
    "é",
    "\u{10ffff}",
    "a\nb",
    "<robot/>",
];

/// Integers a count or an index might take.
fn edge_count(rng: &mut Rng) -> String {
    let base: i64 = *rng.pick(&[0, 1, 2, 3, 4, 5, 6, 7, 10, 11, 50, 63, 64, 65, 100, 200, 201, 255, 256, 1000, 10_000]);
    match rng.below(4) {
        0 => (-base).to_string(),
        1 => (base * 10_i64.pow(rng.below(5) as u32)).to_string(),
        _ => base.to_string(),
    }
}

/// What the mutators draw on beyond the seed itself.
pub struct Dictionary {
    /// Enum values, property names and example strings from the spec, and
    /// every string of every seed.
    pub strings: Vec<String>,
    /// Subtrees of every seed of every operation (a preset's inline model,
    /// a plan, a profile…), for crossover.
    pub donors: Vec<J>,
}

/// Budget for serialised size: the server's default body limit (a bigger
/// body is answered 413 before core sees it).
pub const MAX_BODY: usize = gaitlab_core::api::limits::DEFAULT_MAX_BODY_BYTES;

/// Applies 1–4 structural mutations to `doc`.
pub fn mutate_tree(doc: &mut J, dict: &Dictionary, rng: &mut Rng) {
    let n = 1 + rng.below(4).min(rng.below(4));
    for _ in 0..n {
        let path = doc.random_path(rng);
        mutate_node(doc, &path, dict, rng);
    }
}

fn mutate_node(doc: &mut J, path: &[usize], dict: &Dictionary, rng: &mut Rng) {
    // Structural edits of the parent (drop, duplicate, reorder) need it.
    if let Some((&last, parent_path)) = path.split_last()
        && rng.chance(0.15)
    {
        let parent = doc.at_mut(parent_path);
        match parent {
            J::Obj(m) => match rng.below(3) {
                0 => {
                    m.remove(last);
                }
                1 => {
                    let dup = m[last].clone();
                    m.insert(last + 1, dup);
                }
                _ => {
                    let (k, _) = &mut m[last];
                    *k = mangle_key(k, dict, rng);
                }
            },
            J::Arr(a) => match rng.below(3) {
                0 => {
                    a.remove(last);
                }
                1 => {
                    let dup = a[last].clone();
                    a.insert(last, dup);
                }
                _ => {
                    let j = rng.below(a.len());
                    a.swap(last, j);
                }
            },
            _ => {}
        }
        return;
    }
    // Extending an array needs the body's size, to stay under the limit.
    let size_now = if matches!(doc.at(path), J::Arr(_)) { doc.to_text().len() } else { 0 };
    let node = doc.at_mut(path);
    match rng.below(20) {
        // Numbers: edge values, scaling, sign.
        0..=5 => match node {
            J::Raw(t) => *t = mutate_number(t, rng),
            _ => *node = J::Raw(rng.pick(EDGE_NUMBERS).to_string()),
        },
        6 => *node = J::Raw(rng.pick(BAD_TOKENS).to_string()),
        // Types swapped.
        7 | 8 => *node = other_type(node, dict, rng),
        // Strings: enum tags and names swapped or mangled.
        9 | 10 => match node {
            J::Str(s) => *s = mutate_string(s, dict, rng),
            _ => *node = J::Str(mutate_string("", dict, rng)),
        },
        // Objects: unknown, missing and duplicate fields.
        11 | 12 => match node {
            J::Obj(m) if !m.is_empty() && rng.chance(0.4) => {
                m.remove(rng.below(m.len()));
            }
            J::Obj(m) => {
                let key = if rng.chance(0.5) {
                    rng.pick(&dict.strings).clone()
                } else {
                    format!("unknown_{}", rng.below(100))
                };
                let value = random_leaf(dict, rng);
                m.insert(rng.below(m.len() + 1), (key, value));
            }
            _ => *node = J::Obj(vec![("unknown".into(), node.clone())]),
        },
        // Arrays: truncated, extended (up to the body limit), edited.
        13..=15 => match node {
            J::Arr(a) => mutate_array(a, size_now, dict, rng),
            _ => *node = J::Arr(vec![node.clone(); rng.below(4)]),
        },
        // Deep nesting.
        16 => {
            let depth = *rng.pick(&[2, 10, 64, 126, 127, 128, 129, 200, 1000, 10_000, 100_000]);
            let leaf = std::mem::replace(node, J::Null);
            *node = nest(leaf, depth, rng.chance(0.5));
        }
        // Crossover: a subtree of another seed.
        17 | 18 => {
            let donor = rng.pick(&dict.donors);
            let sub = donor.at(&donor.random_path(rng)).clone();
            *node = sub;
        }
        _ => *node = random_leaf(dict, rng),
    }
}

fn mangle_key(key: &str, dict: &Dictionary, rng: &mut Rng) -> String {
    match rng.below(6) {
        0 => key.to_uppercase(),
        1 => format!("{key}_"),
        2 => key.chars().rev().collect(),
        3 => String::new(),
        4 => format!(" {key}"),
        _ => rng.pick(&dict.strings).clone(),
    }
}

fn mutate_number(token: &str, rng: &mut Rng) -> String {
    let x: f64 = token.parse().unwrap_or(1.0);
    match rng.below(9) {
        0 | 1 => rng.pick(EDGE_NUMBERS).to_string(),
        2 => edge_count(rng),
        3 => fmt_f64(-x),
        4 => fmt_f64(x * 10f64.powi(rng.below(13) as i32 - 6)),
        5 => fmt_f64(x + *rng.pick(&[1.0, -1.0, 1e-12, -1e-12, 0.5])),
        6 => fmt_f64(x * (1.0 + 1e-15)),
        7 => fmt_f64(x * *rng.pick(&[2.0, 0.5, 1e3, 1e-3, 1e6])),
        _ => rng.pick(BAD_TOKENS).to_string(),
    }
}

fn fmt_f64(x: f64) -> String {
    if x.is_finite() { format!("{x:?}") } else { "1e308".into() }
}

fn mutate_string(s: &str, dict: &Dictionary, rng: &mut Rng) -> String {
    match rng.below(10) {
        0..=3 => rng.pick(&dict.strings).clone(),
        4 => rng.pick(EDGE_STRINGS).to_string(),
        5 => s.to_uppercase(),
        6 => format!("{s}{}", rng.pick(&["x", " ", "_", "\u{0}", "é", "-1"])),
        7 => s.chars().take(rng.below(s.chars().count() + 1)).collect(),
        8 => "a".repeat(*rng.pick(&[256, 4096, 65_536, 1_000_000])),
        _ => format!("{s}{s}"),
    }
}

fn random_leaf(dict: &Dictionary, rng: &mut Rng) -> J {
    match rng.below(8) {
        0 => J::Null,
        1 => J::Bool(rng.chance(0.5)),
        2 | 3 => J::Raw(rng.pick(EDGE_NUMBERS).to_string()),
        4 => J::Str(rng.pick(&dict.strings).clone()),
        5 => J::Arr(Vec::new()),
        6 => J::Obj(Vec::new()),
        _ => J::Str(rng.pick(EDGE_STRINGS).to_string()),
    }
}

fn other_type(node: &J, dict: &Dictionary, rng: &mut Rng) -> J {
    loop {
        let candidate = match rng.below(7) {
            0 => J::Null,
            1 => J::Bool(true),
            2 => J::Raw(rng.pick(EDGE_NUMBERS).to_string()),
            3 => J::Str(match node {
                J::Raw(t) => t.clone(),
                _ => rng.pick(&dict.strings).clone(),
            }),
            4 => J::Arr(vec![node.clone()]),
            5 => J::Obj(vec![("value".into(), node.clone())]),
            _ => match node {
                J::Arr(a) if !a.is_empty() => a[0].clone(),
                J::Obj(m) if !m.is_empty() => m[0].1.clone(),
                _ => J::Arr(Vec::new()),
            },
        };
        if std::mem::discriminant(&candidate) != std::mem::discriminant(node) {
            return candidate;
        }
    }
}

fn mutate_array(a: &mut Vec<J>, size_now: usize, dict: &Dictionary, rng: &mut Rng) {
    match rng.below(8) {
        0 => a.clear(),
        1 => a.truncate(rng.below(a.len() + 1)),
        2 | 3 if !a.is_empty() => {
            // Extend by repeating an element, to a length that keeps the
            // body under the limit most of the time (and over it now and
            // then: core never sees those, the harness skips them).
            let item = a[rng.below(a.len())].clone();
            let item_len = item.to_text().len() + 1;
            let room = MAX_BODY.saturating_sub(size_now.max(256)) / item_len;
            let want = *rng.pick(&[10, 100, 1000, 10_000, 100_000, 1_000_000, usize::MAX]);
            let extra = want.min(room.max(1));
            a.extend(std::iter::repeat_n(item, extra));
        }
        4 => {
            let at = rng.below(a.len() + 1);
            a.insert(at, random_leaf(dict, rng));
        }
        5 => a.reverse(),
        6 if !a.is_empty() => {
            let i = rng.below(a.len());
            a.push(a[i].clone());
        }
        _ => a.push(J::Arr(a.clone())),
    }
}

fn nest(leaf: J, depth: usize, arrays: bool) -> J {
    J::Nest { depth, arrays, leaf: Box::new(leaf) }
}

/// Raw-byte mutations of serialised text, for the parsers.
pub fn mutate_bytes(bytes: &mut Vec<u8>, rng: &mut Rng) {
    for _ in 0..1 + rng.below(3) {
        let n = bytes.len();
        match rng.below(10) {
            0 => bytes.truncate(rng.below(n + 1)),
            1 if n > 0 => {
                let i = rng.below(n);
                bytes[i] ^= 1 << rng.below(8);
            }
            2 if n > 0 => {
                let i = rng.below(n);
                bytes[i] = *rng.pick(&[0x00, 0xff, 0xc3, 0x80, b'"', b'\\', b'{', b'[', b']', b'}', b',', b':']);
            }
            3 => {
                let i = rng.below(n + 1);
                const JUNK: &[&[u8]] = &[
                    &[0xef, 0xbb, 0xbf],
                    b"/*x*/",
                    b"\n\t ",
                    b"\xed\xa0\x80",
                    b"\xf4\x90\x80\x80",
                    b"\xc0\xaf",
                    b"\"",
                    b"\\u",
                    b"-",
                    b"e9999",
                    b"}}]]",
                ];
                let junk = *rng.pick(JUNK);
                bytes.splice(i..i, junk.iter().copied());
            }
            4 if n > 0 => {
                let i = rng.below(n);
                let len = rng.below((n - i).min(64) + 1);
                bytes.drain(i..i + len);
            }
            5 if n > 0 => {
                let i = rng.below(n);
                let len = rng.below((n - i).min(64) + 1);
                let chunk: Vec<u8> = bytes[i..i + len].to_vec();
                bytes.splice(i..i, chunk);
            }
            6 => {
                let at = if rng.chance(0.5) { 0 } else { n };
                bytes.splice(at..at, [0xef, 0xbb, 0xbf]);
            }
            7 => {
                const TAILS: &[&[u8]] = &[b" ", b"x", b"{}", b"\0", b"\n\n"];
                let tail: &[u8] = TAILS[rng.below(TAILS.len())];
                bytes.extend_from_slice(tail);
            }
            8 if n > 0 => {
                // A digit becomes a letter, or a letter a digit.
                let i = rng.below(n);
                bytes[i] = if bytes[i].is_ascii_digit() { b'e' } else { b'9' };
            }
            _ => {}
        }
    }
}

/// Text mutations of a URDF document: nesting, huge attribute values,
/// many elements, broken structure, entities.
pub fn mutate_urdf(urdf: &mut String, rng: &mut Rng) {
    for _ in 0..1 + rng.below(3) {
        match rng.below(12) {
            // An attribute value replaced.
            0..=2 => {
                if let Some((start, end)) = random_attribute_value(urdf, rng) {
                    let value = match rng.below(9) {
                        0 => rng.pick(EDGE_NUMBERS).to_string(),
                        1 => rng.pick(&["nan", "NaN", "inf", "-inf", "1e999", "", " ", "0x1p3", "1,5"]).to_string(),
                        2 => "9".repeat(*rng.pick(&[400, 10_000, 100_000])),
                        3 => "1 ".repeat(*rng.pick(&[2, 4, 7, 1000, 100_000])),
                        4 => {
                            format!("{} {} {}", rng.pick(EDGE_NUMBERS), rng.pick(EDGE_NUMBERS), rng.pick(EDGE_NUMBERS))
                        }
                        5 => "a".repeat(*rng.pick(&[1000, 100_000])),
                        6 => rng
                            .pick(&["revolute", "continuous", "prismatic", "fixed", "floating", "planar", "x"])
                            .to_string(),
                        7 => rng
                            .pick(&["&amp;", "&lt;", "&#0;", "&#x10FFFF;", "&#xD800;", "&undefined;", "&"])
                            .to_string(),
                        _ => urdf_name(urdf, rng),
                    };
                    urdf.replace_range(start..end, &value);
                }
            }
            // An element repeated (duplicate names, or renamed: many links).
            3 | 4 => {
                if let Some((start, end)) = random_element(urdf, rng) {
                    let element = urdf[start..end].to_string();
                    let copies = *rng.pick(&[1, 2, 10, 100, 255, 256, 1000, 10_000]);
                    let rename = rng.chance(0.5);
                    let mut block = String::new();
                    for i in 0..copies {
                        if block.len() + element.len() > MAX_BODY {
                            break;
                        }
                        if rename {
                            block.push_str(&element.replacen("name=\"", &format!("name=\"c{i}_"), 1));
                        } else {
                            block.push_str(&element);
                        }
                    }
                    urdf.insert_str(end, &block);
                }
            }
            // An element removed.
            5 => {
                if let Some((start, end)) = random_element(urdf, rng) {
                    urdf.replace_range(start..end, "");
                }
            }
            // Deep nesting inside the robot or around an element.
            6 => {
                let depth = *rng.pick(&[10, 100, 256, 1000, 10_000, 100_000]);
                let tag = *rng.pick(&["link", "robot", "a", "origin", "joint", "inertial"]);
                let open = format!("<{tag}>").repeat(depth);
                let close = format!("</{tag}>").repeat(depth);
                let at = urdf.find('>').map_or(0, |i| i + 1);
                let (o, c) = if rng.chance(0.8) { (open, close) } else { (open, String::new()) };
                urdf.insert_str(at, &format!("{o}{c}"));
            }
            // Cycles and dangling references: a parent or child renamed.
            7 => {
                let names = urdf_names(urdf);
                if names.len() >= 2 {
                    let from = rng.pick(&names).clone();
                    let to = rng.pick(&names).clone();
                    if let Some(i) = urdf.find(&format!("link=\"{from}\"")) {
                        urdf.replace_range(i..i + from.len() + 7, &format!("link=\"{to}\""));
                    }
                }
            }
            // Structure broken: a truncation, a stray tag, an entity bomb,
            // a declaration, CDATA.
            8 => {
                let mut at = rng.below(urdf.len() + 1);
                while !urdf.is_char_boundary(at) {
                    at -= 1;
                }
                urdf.truncate(at);
            }
            9 => {
                let junk = *rng.pick(&[
                    "</link>",
                    "<link>",
                    "<!-- x --",
                    "<![CDATA[<joint>]]>",
                    "<?pi x?>",
                    "<link name=\"\"/>",
                    "<joint name=\"j\" type=\"revolute\"/>",
                    "\u{0}",
                ]);
                let at = random_boundary(urdf, rng);
                urdf.insert_str(at, junk);
            }
            10 => {
                let doctype = "<?xml version=\"1.0\"?><!DOCTYPE robot [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;\"><!ENTITY c \"&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;\"><!ENTITY d \"&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;\"><!ENTITY e \"&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;\"><!ENTITY f \"&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;\">]>";
                let body = urdf.trim_start_matches(|c| c != '<').to_string();
                let body = body.replacen("name=\"", "name=\"&f;", 1);
                *urdf = format!("{doctype}{body}");
            }
            _ => {
                let decl = *rng.pick(&[
                    "<?xml version=\"1.0\" encoding=\"UTF-16\"?>",
                    "<?xml version=\"2.0\"?>",
                    "\u{feff}",
                    "<?xml version=\"1.0\"?><?xml version=\"1.0\"?>",
                ]);
                urdf.insert_str(0, decl);
            }
        }
    }
}

/// Byte range of a random attribute's value (inside its quotes).
fn random_attribute_value(text: &str, rng: &mut Rng) -> Option<(usize, usize)> {
    let starts: Vec<usize> = text.match_indices("=\"").map(|(i, _)| i + 2).collect();
    let start = *rng.pick(&starts_or_none(&starts)?);
    let end = start + text[start..].find('"')?;
    Some((start, end))
}

fn starts_or_none(v: &[usize]) -> Option<Vec<usize>> {
    if v.is_empty() { None } else { Some(v.to_vec()) }
}

/// Byte range of a random `<link …>…</link>` or `<joint …>…</joint>`
/// element (or a self-closing one).
fn random_element(text: &str, rng: &mut Rng) -> Option<(usize, usize)> {
    let tag = *rng.pick(&["link", "joint", "inertial", "collision", "origin", "limit", "mass"]);
    let open = format!("<{tag}");
    let starts: Vec<usize> = text
        .match_indices(&open)
        .map(|(i, _)| i)
        .filter(|&i| text[i + open.len()..].starts_with([' ', '>', '/']))
        .collect();
    let start = *rng.pick(&starts_or_none(&starts)?);
    let head_end = start + text[start..].find('>')? + 1;
    if text[..head_end].ends_with("/>") {
        return Some((start, head_end));
    }
    let close = format!("</{tag}>");
    let end = head_end + text[head_end..].find(&close)? + close.len();
    Some((start, end))
}

/// A position just before a `<`.
fn random_boundary(text: &str, rng: &mut Rng) -> usize {
    let starts: Vec<usize> = text.match_indices('<').map(|(i, _)| i).collect();
    if starts.is_empty() { 0 } else { *rng.pick(&starts) }
}

fn urdf_names(text: &str) -> Vec<String> {
    text.match_indices("name=\"")
        .filter_map(|(i, _)| {
            let rest = &text[i + 6..];
            rest.find('"').map(|e| rest[..e].to_string())
        })
        .take(1000)
        .collect()
}

fn urdf_name(text: &str, rng: &mut Rng) -> String {
    let names = urdf_names(text);
    if names.is_empty() { "x".into() } else { rng.pick(&names).clone() }
}

/// Text mutations of an F/T CSV body: cells, rows, columns.
pub fn mutate_csv(csv: &mut String, rng: &mut Rng) {
    let mut lines: Vec<String> = csv.lines().map(str::to_string).collect();
    if lines.is_empty() {
        lines.push(String::new());
    }
    for _ in 0..1 + rng.below(3) {
        let n = lines.len();
        match rng.below(10) {
            // A cell replaced.
            0..=2 => {
                let i = rng.below(n);
                let mut cells: Vec<String> = lines[i].split(',').map(str::to_string).collect();
                let j = rng.below(cells.len());
                cells[j] = match rng.below(4) {
                    0 => rng.pick(BAD_TOKENS).to_string(),
                    1 => rng.pick(EDGE_STRINGS).to_string(),
                    _ => rng.pick(EDGE_NUMBERS).to_string(),
                };
                lines[i] = cells.join(",");
            }
            // Rows repeated, up to the body limit.
            3 | 4 => {
                let i = rng.below(n);
                let row = lines[i].clone();
                let want = *rng.pick(&[10, 1000, 100_000, 200_001, usize::MAX]);
                let room = MAX_BODY.saturating_sub(csv.len()) / (row.len() + 1);
                lines.extend(std::iter::repeat_n(row, want.min(room.max(1))));
            }
            // A row removed or a column dropped.
            5 => {
                lines.remove(rng.below(n));
            }
            6 => {
                let j = rng.below(lines[0].split(',').count());
                for line in &mut lines {
                    let mut cells: Vec<&str> = line.split(',').collect();
                    if j < cells.len() && (rng.chance(0.9) || cells.len() == 1) {
                        cells.remove(j);
                    }
                    *line = cells.join(",");
                }
            }
            // A column duplicated or a cell appended.
            7 => {
                let i = rng.below(n);
                let mut cells: Vec<String> = lines[i].split(',').map(str::to_string).collect();
                let j = rng.below(cells.len());
                let c = cells[j].clone();
                cells.push(c);
                lines[i] = cells.join(",");
            }
            8 => {
                let i = rng.below(n + 1);
                let junk = rng.pick(&["#", "", ",,,,", "\r", "t_s", "\"0\",1", "0;1;2"]);
                lines.insert(i, junk.to_string());
            }
            _ => lines.swap(rng.below(n), rng.below(n)),
        }
        if lines.is_empty() {
            lines.push(String::new());
        }
    }
    let sep = if rng.chance(0.1) { "\r\n" } else { "\n" };
    *csv = lines.join(sep);
    if rng.chance(0.8) {
        csv.push_str(sep);
    }
}
