//! Nothing a user types, imports or links can crash the core (issue 8). Seeded random and
//! mutated inputs — scenario files, sweep files and share-link fragments, built from the shipped
//! scenarios and sweeps — go in process through the paths the CLI and the app use: bounded read →
//! parse → validate → build → a few RK4 steps (and, for a share of them, the §7.5 diagnostics, a
//! centre relocation, the read model, the workbench's link command). For every input:
//!
//! * nothing panics (`catch_unwind` per input; the first failing input is written to a file);
//! * a refusal names where: `.` for the document as a whole (syntax, size) or a field path; a
//!   path of a validation error (no text position) resolves in the document (the input merged
//!   onto the defaults), a path of a parse error starts with a field of the format or a key the
//!   input wrote.
//!
//! Mutations: numbers → huge/tiny/negative/`-0`/1e308/integer edges/off-by-one around every
//! limit, strings, booleans, nulls, arrays of the wrong length, 3000-element lists, deep
//! nesting, deleted/renamed/unknown/duplicated fields, subtrees spliced from other files; then
//! text-level truncation, byte flips, token insertions and deletions. The build step stays cheap
//! (layouts of more than 125 centres are built for 2 % of inputs, more than 400 never here; the
//! regression corpus has the large ones), so 100 000 inputs take well under a minute on 2 cores.
//!
//! Longer runs: `RKHS_MRAC_FUZZ_INPUTS=2000000 RKHS_MRAC_FUZZ_SEED=7 cargo test --release --test
//! fuzz -- --nocapture` (see docs/robustness.md). The regression corpus,
//! `tests/data/fuzz-corpus/` (listed with the expected outcome in its `expected.txt`), holds the
//! inputs of issue 8 and every input this test ever found; each is refused at the listed path or
//! runs.

#![expect(
    clippy::expect_used,
    reason = "a test fails by panicking, with the message"
)]

mod common;

use nalgebra::Vector3;
use rkhs_mrac::input::read_bounded;
use rkhs_mrac::share::{self, ShareError};
use rkhs_mrac::sim::json::merge;
use rkhs_mrac::sim::rkhs::diagnostics::PlaneSlice;
use rkhs_mrac::sim::sweep::SweepSpec;
use rkhs_mrac::sim::{Scenario, ScenarioError, Simulation, limits};
use rkhs_mrac::workbench::{Command, Level, RunControl, Settings, Workbench};
use serde_json::{Map, Value, json};
use std::cell::RefCell;
use std::panic::{self, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

const DEFAULT_INPUTS: u64 = 100_000;
const DEFAULT_SEED: u64 = 0x2026_0008;
const WORKERS: u64 = 2;

/// Layouts above this many centres are built only occasionally (the Gram inverse is `O(N³)`).
const CHEAP_CENTERS: usize = 125;
/// Layouts above this many centres are not built here (the corpus has one).
const MAX_BUILT_CENTERS: usize = 400;
/// The §7.5 diagnostics are computed only where they are this cheap (centre–point pairs).
const CHEAP_DIAGNOSTIC_PAIRS: u64 = 2_000_000;

/// SplitMix64: a small, well-mixed, seedable generator (no dependency).
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        Self(seed)
    }

    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (`n ≥ 1`).
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }

    fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }
}

/// The shipped files every input starts from.
struct Seeds {
    scenarios: Vec<Value>,
    /// `(file name, text)` of `scenarios/`, for the sweeps' `base` paths.
    scenario_files: Vec<(String, String)>,
    sweeps: Vec<Value>,
    /// The default scenario with every field spelled out.
    template: Value,
    /// Dotted paths of every leaf of the template (for sweep axes and overrides).
    leaf_paths: Vec<String>,
}

impl Seeds {
    fn load() -> Self {
        let mut scenario_files = Vec::new();
        let mut scenarios = Vec::new();
        for (name, _) in common::default_scenarios() {
            let text = std::fs::read_to_string(common::root().join("scenarios").join(&name))
                .expect("scenario file");
            scenarios.push(serde_json::from_str(&text).expect("JSON"));
            scenario_files.push((name, text));
        }
        let mut sweeps = Vec::new();
        for entry in std::fs::read_dir(common::root().join("sweeps")).expect("sweeps/") {
            let path = entry.expect("entry").path();
            let text = std::fs::read_to_string(&path).expect("sweep file");
            sweeps.push(serde_json::from_str(&text).expect("JSON"));
        }
        sweeps.sort_by_key(Value::to_string);
        let template = serde_json::to_value(Scenario::default()).expect("serialises");
        let mut leaf_paths = Vec::new();
        leaves(&template, String::new(), &mut leaf_paths);
        Self {
            scenarios,
            scenario_files,
            sweeps,
            template,
            leaf_paths,
        }
    }

    /// The text of a sweep's `base` path (`../scenarios/<name>`), as the native loader would.
    fn base_text(&self, path: &str) -> Result<String, String> {
        let name = path.rsplit('/').next().unwrap_or(path);
        self.scenario_files
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, t)| t.clone())
            .ok_or_else(|| format!("cannot read {path}: no such file"))
    }
}

fn leaves(v: &Value, at: String, out: &mut Vec<String>) {
    match v {
        Value::Object(map) => {
            for (k, x) in map {
                let p = if at.is_empty() {
                    k.clone()
                } else {
                    format!("{at}.{k}")
                };
                leaves(x, p, out);
            }
        }
        Value::Array(xs) if !xs.is_empty() && !xs[0].is_array() => {
            for (i, x) in xs.iter().enumerate() {
                leaves(x, format!("{at}[{i}]"), out);
            }
        }
        _ => out.push(at),
    }
}

/// One generated input.
#[derive(Debug, Clone)]
enum Input {
    Scenario(Vec<u8>),
    Sweep(Vec<u8>),
    Link(String),
}

impl Input {
    fn kind(&self) -> &'static str {
        match self {
            Self::Scenario(_) => "scenario",
            Self::Sweep(_) => "sweep",
            Self::Link(_) => "link",
        }
    }

    fn bytes(&self) -> &[u8] {
        match self {
            Self::Scenario(b) | Self::Sweep(b) => b,
            Self::Link(s) => s.as_bytes(),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Mutations.

fn interesting_number(rng: &mut Rng) -> Value {
    let choices: [fn(&mut Rng) -> Value; 8] = [
        |r| {
            Value::from(*r.pick(&[
                0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 1e-9, 1e-300, 5e-324, 1e16, 1e308, -1e308, 4e9,
                1e-3, 40.0, 1e8, 1e9, 0.1,
            ]))
        },
        |r| {
            json!(*r.pick(&[
                0_u64,
                1,
                2,
                3,
                7,
                12,
                13,
                101,
                102,
                360,
                2000,
                2001,
                100_000,
                100_001,
                4_294_967_295,
                4_294_967_296,
                u64::MAX,
            ]))
        },
        |r| json!(*r.pick(&[i64::MIN, -1, -2_147_483_648])),
        |r| Value::from((r.unit() - 0.5) * 20.0),
        |r| Value::from((r.unit() - 0.5) * 10f64.powi(r.below(41) as i32 - 20)),
        |r| json!(r.below(30)),
        |r| Value::from(r.unit()),
        |r| Value::from(-r.unit() * 1e-6),
    ];
    rng.pick(&choices)(rng)
}

fn interesting_string(rng: &mut Rng) -> Value {
    let words = [
        "",
        "sine",
        "square",
        "triangle",
        "none",
        "loop",
        "figure_eight",
        "hover",
        "baseline",
        "mrac",
        "rkhs_cube",
        "rkhs_torus",
        "rkhs_custom",
        "1e5",
        "ünï\u{0}cøde\n",
        "../x.json",
        "rkhs.cube.n_per_axis",
        "rkhs.length_scale",
        "horizon_s",
    ];
    if rng.chance(0.05) {
        return Value::String("x".repeat(1 + rng.below(5000)));
    }
    Value::String((*rng.pick(&words)).to_owned())
}

fn random_centres(rng: &mut Rng, n: usize) -> Value {
    let scale = 10f64.powi(rng.below(13) as i32 - 6);
    let mut out: Vec<Value> = Vec::with_capacity(n);
    for _ in 0..n {
        if !out.is_empty() && rng.chance(0.05) {
            // A coinciding centre.
            let copy = out[rng.below(out.len())].clone();
            out.push(copy);
            continue;
        }
        let c: Vec<f64> = (0..3).map(|_| (rng.unit() - 0.5) * scale).collect();
        out.push(json!(c));
    }
    Value::Array(out)
}

/// `depth` levels of `[…]` or `{"a": …}` around a number (built directly: `json!` would copy
/// the inner value at every level).
fn nested(depth: usize, object: bool) -> Value {
    let mut v = json!(1);
    for _ in 0..depth {
        v = if object {
            Value::Object([("a".to_owned(), v)].into_iter().collect())
        } else {
            Value::Array(vec![v])
        };
    }
    v
}

/// A random node of `v` (the root included), by a random walk down.
fn random_node<'a>(v: &'a mut Value, rng: &mut Rng) -> &'a mut Value {
    let children = match &*v {
        Value::Object(map) => map.len(),
        Value::Array(xs) => xs.len(),
        _ => 0,
    };
    if children == 0 || rng.chance(0.15) {
        return v;
    }
    let i = rng.below(children);
    match v {
        Value::Object(map) => match map.values_mut().nth(i) {
            Some(child) => random_node(child, rng),
            None => panic!("child {i} of {children} exists"),
        },
        Value::Array(xs) => random_node(&mut xs[i], rng),
        _ => panic!("only objects and arrays have children"),
    }
}

/// One structural mutation somewhere in `doc`; `donors` are documents to splice from.
fn mutate_value(doc: &mut Value, rng: &mut Rng, donors: &[Value], explosive_lists: bool) {
    let op = rng.below(20);
    if op == 19 {
        // A custom layout of random (sometimes coinciding, sometimes extreme) centres.
        if let Value::Object(root) = doc {
            // Sometimes enough centres for the grid over them (≥ 64).
            let n = if rng.chance(0.3) {
                64 + rng.below(100)
            } else {
                1 + rng.below(40)
            };
            let rkhs = root.entry("rkhs").or_insert_with(|| json!({}));
            if let Value::Object(r) = rkhs {
                r.insert(
                    "custom".into(),
                    json!({ "centers": random_centres(rng, n) }),
                );
                if rng.chance(0.5) {
                    r.insert("length_scale".into(), interesting_number(rng));
                }
            }
            root.insert("controller".into(), json!({"kind": "rkhs_custom"}));
        }
        return;
    }
    let node = random_node(doc, rng);
    match op {
        0..=4 => *node = interesting_number(rng),
        5 => {
            if let Some(x) = node.as_f64() {
                let factor = *rng.pick(&[0.0, 0.5, 0.9, 1.1, 2.0, 10.0, -1.0, 1e3, 1e-3]);
                *node = Value::from(x * factor);
            } else {
                *node = interesting_number(rng);
            }
        }
        6 | 7 => *node = interesting_string(rng),
        8 => *node = rng.pick(&[json!(true), json!(false), Value::Null]).clone(),
        9 | 10 => match node {
            Value::Array(xs) => match rng.below(5) {
                0 => {
                    xs.pop();
                }
                1 => {
                    let extra = xs
                        .first()
                        .cloned()
                        .unwrap_or_else(|| interesting_number(rng));
                    xs.push(extra);
                }
                2 => xs.clear(),
                3 if explosive_lists => {
                    // A long list of small items (a long list of large ones only costs time).
                    let n = *rng.pick(&[3000_usize, 2001]);
                    let item = rng
                        .pick(&[json!([0.1, 0.2, 0.3]), json!(0.5), json!("sine")])
                        .clone();
                    *xs = vec![item; n];
                }
                _ => {
                    let item = xs.first().cloned().unwrap_or(Value::Null);
                    *xs = vec![item; 1 + rng.below(6)];
                }
            },
            other => {
                *other = rng
                    .pick(&[
                        json!([]),
                        json!([1, 2, 3]),
                        json!([[0.1, 0.2, 0.3]]),
                        json!([1, 2]),
                    ])
                    .clone();
            }
        },
        11 | 12 => match node {
            Value::Object(map) if !map.is_empty() => {
                let key = map
                    .keys()
                    .nth(rng.below(map.len()))
                    .cloned()
                    .unwrap_or_default();
                match rng.below(3) {
                    0 => {
                        map.remove(&key);
                    }
                    1 => {
                        if let Some(v) = map.remove(&key) {
                            map.insert(format!("{key}x"), v);
                        }
                    }
                    _ => {
                        map.insert("unknown_field".into(), interesting_number(rng));
                    }
                }
            }
            other => *other = json!({}),
        },
        13 => {
            let depth = *rng.pick(&[10_usize, 127, 129, 300, 1500]);
            *node = nested(depth, rng.chance(0.5));
        }
        _ => {
            // Splice a subtree of another file (often the same field of another scenario).
            let mut donor = rng.pick(donors).clone();
            *node = random_node(&mut donor, rng).clone();
        }
    }
}

const TOKENS: [&str; 18] = [
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    "\"",
    "NaN",
    "Infinity",
    "-",
    "1e999",
    "-1e999",
    "\\u0000",
    "\u{feff}",
    "/*",
    "\n",
    "null",
    "\"dt_s\": 0.002, ",
];

/// One byte-level mutation of a document's text.
fn mutate_text(bytes: &mut Vec<u8>, rng: &mut Rng) {
    if bytes.is_empty() {
        bytes.extend_from_slice(rng.pick(&TOKENS).as_bytes());
        return;
    }
    let at = rng.below(bytes.len() + 1);
    match rng.below(6) {
        0 => bytes.truncate(at),
        1 => {
            let i = at.min(bytes.len() - 1);
            bytes[i] = (rng.next() & 0xff) as u8;
        }
        2 => {
            let token = rng.pick(&TOKENS).as_bytes();
            bytes.splice(at..at, token.iter().copied());
        }
        3 => {
            let end = (at + 1 + rng.below(20)).min(bytes.len());
            bytes.drain(at.min(end)..end);
        }
        4 => {
            // A duplicated field right after the opening brace.
            if let Some(i) = bytes.iter().position(|&b| b == b'{') {
                let dups: &[&[u8]] = &[
                    b"\"horizon_s\": 1.0, ",
                    b"\"rkhs\": {}, ",
                    b"\"name\": \"dup\", ",
                ];
                let dup: &&[u8] = rng.pick(dups);
                bytes.splice(i + 1..i + 1, dup.iter().copied());
            }
        }
        _ => {
            let tail: &[&[u8]] = &[b"}", b" x", b",", b"\0"];
            let t: &&[u8] = rng.pick(tail);
            bytes.extend_from_slice(t);
        }
    }
}

fn scenario_input(rng: &mut Rng, seeds: &Seeds) -> Vec<u8> {
    let mut doc = match rng.below(10) {
        0 => json!({}),
        1 => seeds.template.clone(),
        _ => rng.pick(&seeds.scenarios).clone(),
    };
    for _ in 0..1 + rng.below(4) {
        mutate_value(&mut doc, rng, &seeds.scenarios, true);
    }
    let text = if rng.chance(0.5) {
        serde_json::to_string(&doc)
    } else {
        serde_json::to_string_pretty(&doc)
    };
    let mut bytes = text.expect("serialises").into_bytes();
    if rng.chance(0.3) {
        for _ in 0..1 + rng.below(3) {
            mutate_text(&mut bytes, rng);
        }
    }
    bytes
}

fn sweep_input(rng: &mut Rng, seeds: &Seeds) -> Vec<u8> {
    let mut doc = rng.pick(&seeds.sweeps).clone();
    for _ in 0..1 + rng.below(3) {
        let Value::Object(map) = &mut doc else { break };
        match rng.below(6) {
            0 => {
                // A new axis on a real or a misspelt field.
                let path = if rng.chance(0.8) {
                    rng.pick(&seeds.leaf_paths).clone()
                } else {
                    interesting_string(rng).as_str().unwrap_or("x").to_owned()
                };
                let n = 1 + rng.below(4);
                let values: Vec<Value> = (0..n)
                    .map(|_| {
                        if rng.chance(0.7) {
                            interesting_number(rng)
                        } else {
                            interesting_string(rng)
                        }
                    })
                    .collect();
                let mut axis = json!({"path": path, "values": values});
                if rng.chance(0.1) {
                    axis["cube_extent"] = interesting_number(rng);
                }
                if let Some(Value::Array(axes)) = map.get_mut("axes") {
                    axes.push(axis);
                }
            }
            1 => {
                let path = rng.pick(&seeds.leaf_paths).clone();
                let value = interesting_number(rng);
                let overrides = map.entry("overrides").or_insert_with(|| json!({}));
                if let Value::Object(o) = overrides {
                    o.insert(path, value);
                }
            }
            2 => {
                let mut base = rng.pick(&seeds.scenarios).clone();
                mutate_value(&mut base, rng, &seeds.scenarios, false);
                map.insert("base".into(), base);
            }
            _ => mutate_value(&mut doc, rng, &seeds.sweeps, false),
        }
    }
    trim_axes(&mut doc, rng);
    let mut bytes = serde_json::to_string(&doc)
        .expect("serialises")
        .into_bytes();
    if rng.chance(0.2) {
        mutate_text(&mut bytes, rng);
    }
    bytes
}

/// Keeps the point count of a sweep small (every point is validated on parsing), except for the
/// products beyond `SWEEP_POINTS`, which are refused before any point is made.
fn trim_axes(doc: &mut Value, rng: &mut Rng) {
    let Some(Value::Array(axes)) = doc.get_mut("axes") else {
        return;
    };
    let lens: Vec<usize> = axes
        .iter()
        .map(|a| {
            a.get("values")
                .and_then(Value::as_array)
                .map_or(1, Vec::len)
        })
        .collect();
    let points = lens
        .iter()
        .try_fold(1_usize, |n, &l| n.checked_mul(l.max(1)));
    if points.is_some_and(|p| p > 12 && p <= limits::SWEEP_POINTS.max_usize()) {
        let keep = 1 + rng.below(3);
        for axis in axes.iter_mut() {
            if let Some(Value::Array(values)) = axis.get_mut("values") {
                values.truncate(keep);
            }
        }
    }
}

fn link_input(rng: &mut Rng, seeds: &Seeds) -> String {
    let mut fragment = match rng.below(5) {
        0 | 1 => {
            // A delta of a few mutated top-level blocks, encoded as the app would.
            let mut doc = rng.pick(&seeds.scenarios).clone();
            for _ in 0..1 + rng.below(3) {
                mutate_value(&mut doc, rng, &seeds.scenarios, true);
            }
            let delta: Map<String, Value> = match &doc {
                Value::Object(map) => map
                    .iter()
                    .filter(|_| rng.chance(0.3))
                    .map(|(k, v)| (k.clone(), v.clone()))
                    .collect(),
                other => [("x".to_owned(), other.clone())].into_iter().collect(),
            };
            let json = serde_json::to_string(&delta).expect("serialises");
            format!("#s1={}", share::base64url_encode(json.as_bytes()))
        }
        2 => {
            let s: Scenario =
                Scenario::from_value(rng.pick(&seeds.scenarios).clone()).expect("shipped");
            share::encode_fragment(&s).expect("encodes")
        }
        3 => {
            let payload = match rng.below(3) {
                0 => nested(200 + rng.below(5000), rng.chance(0.5)).to_string(),
                1 => "[1,2,3]".to_owned(),
                _ => "\"text\"".to_owned(),
            };
            format!("#s1={}", share::base64url_encode(payload.as_bytes()))
        }
        _ => {
            let heads = [
                "#s1=", "s1=", "#s2=", "#s01=", "#=", "#s1", "", "#x=", "#s1==",
            ];
            let alphabet = b"ABCabc0123-_=%+/!#\xc3\xa9 ";
            let n = rng.below(120);
            let tail: Vec<u8> = (0..n).map(|_| *rng.pick(alphabet)).collect();
            format!("{}{}", rng.pick(&heads), String::from_utf8_lossy(&tail))
        }
    };
    if rng.chance(0.3) {
        let mut bytes = fragment.into_bytes();
        mutate_text(&mut bytes, rng);
        fragment = String::from_utf8_lossy(&bytes).into_owned();
    }
    if rng.chance(0.002) {
        fragment.push_str(&"A".repeat(limits::SHARE_FRAGMENT_CHARS.max_usize()));
    }
    fragment
}

fn generate(rng: &mut Rng, seeds: &Seeds) -> Input {
    match rng.below(100) {
        0..=69 => Input::Scenario(scenario_input(rng, seeds)),
        70..=74 => Input::Sweep(sweep_input(rng, seeds)),
        _ => Input::Link(link_input(rng, seeds)),
    }
}

// ---------------------------------------------------------------------------------------------
// Checks.

/// What happened to the inputs, for the summary line.
#[derive(Default)]
struct Tally {
    refused: AtomicU64,
    accepted: AtomicU64,
    built: AtomicU64,
    diagnosed: AtomicU64,
}

/// One step of an error's field path.
#[derive(Debug, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

/// The steps of a field path: words, JSON strings (keys that are not words) and `[k]` indices,
/// dot-separated. `None` if the path is not of that form.
fn steps(path: &str) -> Option<Vec<Step>> {
    let mut out = Vec::new();
    let mut rest = path;
    while !rest.is_empty() {
        if let Some(tail) = rest.strip_prefix('[') {
            let (digits, after) = tail.split_once(']')?;
            out.push(Step::Index(digits.parse().ok()?));
            rest = after;
        } else if rest.starts_with('"') {
            // The shortest prefix that is a whole JSON string.
            let end = (2..=rest.len())
                .filter(|&i| rest.is_char_boundary(i))
                .find(|&i| serde_json::from_str::<String>(&rest[..i]).is_ok())?;
            out.push(Step::Key(serde_json::from_str(&rest[..end]).ok()?));
            rest = &rest[end..];
        } else {
            let end = rest.find(['.', '[']).unwrap_or(rest.len());
            let word = &rest[..end];
            if word.is_empty() || !word.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return None;
            }
            out.push(Step::Key(word.to_owned()));
            rest = &rest[end..];
        }
        if let Some(after) = rest.strip_prefix('.') {
            rest = after;
            if rest.is_empty() {
                return None;
            }
        } else if !rest.is_empty() && !rest.starts_with('[') {
            return None;
        }
    }
    Some(out)
}

/// Follows a field path through a document.
fn resolve<'a>(doc: &'a Value, path: &str) -> Option<&'a Value> {
    steps(path)?.iter().try_fold(doc, |at, step| match step {
        Step::Key(k) => at.get(k),
        Step::Index(i) => at.get(i),
    })
}

/// The first key of a field path.
fn first_key(path: &str) -> Option<String> {
    match steps(path)?.into_iter().next()? {
        Step::Key(k) => Some(k),
        Step::Index(_) => None,
    }
}

/// A refusal of a scenario-shaped document `text` (parsed as `doc` when it is JSON at all).
fn check_refusal(e: &ScenarioError, text: &str, doc: Option<&Value>) -> Result<(), String> {
    if e.path.is_empty() || e.message.is_empty() {
        return Err(format!("a refusal without a path or message: {e:?}"));
    }
    if e.path == "." {
        return Ok(());
    }
    if e.position.is_none() {
        // A validation error, or one of a document built in memory: it names a field there.
        return match doc {
            Some(doc) if resolve(doc, &e.path).is_some() => Ok(()),
            _ => Err(format!("the path of `{e}` names no field of the document")),
        };
    }
    let Some(head) = first_key(&e.path) else {
        return Err(format!("the path of `{e}` is not a field path"));
    };
    let known = template().get(&head).is_some();
    if known || wrote_key(text, &head) {
        Ok(())
    } else {
        Err(format!(
            "the path of `{e}` names neither a field nor a key of the input"
        ))
    }
}

/// Whether `text` has the key `key` (spelled raw or with JSON escapes).
fn wrote_key(text: &str, key: &str) -> bool {
    let escaped = serde_json::to_string(key).unwrap_or_default();
    text.contains(&format!("\"{key}\"")) || text.contains(&escaped)
}

/// The default scenario, every field spelled out.
fn template() -> Value {
    thread_local! {
        static TEMPLATE: Value = serde_json::to_value(Scenario::default()).expect("serialises");
    }
    TEMPLATE.with(Clone::clone)
}

/// The input merged onto the defaults: the document a validation error's path is in.
fn merged_with_defaults(doc: &Value) -> Value {
    let mut merged = template();
    merge(&mut merged, doc.clone());
    merged
}

fn check_scenario(bytes: &[u8], rng: &mut Rng, tally: &Tally) -> Result<(), String> {
    let text = match read_bounded(bytes, "input") {
        Ok(text) => text,
        Err(message) if message.starts_with("input: ") => {
            tally.refused.fetch_add(1, Ordering::Relaxed);
            return Ok(());
        }
        Err(message) => return Err(format!("an unnamed read error: {message}")),
    };
    match Scenario::from_json(&text) {
        Err(e) => {
            tally.refused.fetch_add(1, Ordering::Relaxed);
            let doc = serde_json::from_str::<Value>(&text)
                .ok()
                .map(|d| merged_with_defaults(&d));
            check_refusal(&e, &text, doc.as_ref())
        }
        Ok(scenario) => exercise(scenario, rng, tally),
    }
}

fn check_sweep(bytes: &[u8], rng: &mut Rng, seeds: &Seeds, tally: &Tally) -> Result<(), String> {
    let Ok(text) = std::str::from_utf8(bytes) else {
        tally.refused.fetch_add(1, Ordering::Relaxed);
        return Ok(());
    };
    match SweepSpec::from_json_with(text, |base| seeds.base_text(base)) {
        Err(e) => {
            tally.refused.fetch_add(1, Ordering::Relaxed);
            // Sweep paths also quote override paths (`overrides["horizon_s"]`): the first step
            // is enough here.
            let head = first_key(&e.path).unwrap_or_else(|| {
                e.path
                    .split(['.', '['])
                    .next()
                    .unwrap_or_default()
                    .to_owned()
            });
            let fields = [
                "schema_version",
                "name",
                "description",
                "base",
                "overrides",
                "axes",
            ];
            if e.message.is_empty() {
                Err(format!("a sweep refusal without a message: {e:?}"))
            } else if e.path == "." || fields.contains(&head.as_str()) || wrote_key(text, &head) {
                Ok(())
            } else {
                Err(format!("the sweep refusal `{e}` names no field"))
            }
        }
        Ok(spec) => {
            if rng.chance(0.2) {
                // The self-contained copy reproduces the sweep.
                let copy = SweepSpec::from_json(&spec.to_json_pretty())
                    .map_err(|e| format!("sweep.json of a valid sweep is refused: {e}"))?;
                if copy.n_points() != spec.n_points() {
                    return Err("sweep.json has another number of points".to_owned());
                }
            }
            let point = spec
                .point(rng.below(spec.n_points()))
                .map_err(|e| format!("a point of a validated sweep is refused: {e}"))?;
            exercise(point.scenario, rng, tally)
        }
    }
}

fn check_link(fragment: &str, rng: &mut Rng, tally: &Tally) -> Result<(), String> {
    let decoded = share::decode_fragment(fragment);
    if rng.chance(0.003) {
        // The app's path: the workbench takes the link and leaves a notice if it is unusable.
        let mut wb = Workbench::new(Settings::default());
        wb.apply(Command::Control(RunControl::LoadLink(fragment.to_owned())));
        let notice = wb.notice().ok_or("no notice after a link")?;
        let refused = decoded.is_err();
        if refused != (notice.level == Level::Warning) {
            return Err(format!("link notice {notice:?} for {decoded:?}"));
        }
        wb.apply(Command::Control(RunControl::Step(0.003)));
    }
    match decoded {
        Ok(scenario) => exercise(scenario, rng, tally),
        Err(ShareError::Scenario(e)) => {
            tally.refused.fetch_add(1, Ordering::Relaxed);
            let payload = fragment.split_once('=').map_or("", |(_, p)| p);
            let delta = share::base64url_decode(payload)
                .ok()
                .and_then(|b| serde_json::from_slice::<Value>(&b).ok());
            let doc = delta.map(|d| merged_with_defaults(&d));
            let text = doc.as_ref().map(Value::to_string).unwrap_or_default();
            check_refusal(&e, &text, doc.as_ref())
        }
        Err(other) => {
            tally.refused.fetch_add(1, Ordering::Relaxed);
            if other.to_string().is_empty() {
                Err(format!("a link refusal without a message: {other:?}"))
            } else {
                Ok(())
            }
        }
    }
}

/// Builds a valid scenario (cheaply) and takes a few steps; sometimes more.
fn exercise(scenario: Scenario, rng: &mut Rng, tally: &Tally) -> Result<(), String> {
    tally.accepted.fetch_add(1, Ordering::Relaxed);
    let n = scenario.n_centers();
    if n > MAX_BUILT_CENTERS || (n > CHEAP_CENTERS && !rng.chance(0.02)) {
        return Ok(());
    }
    let doc = serde_json::to_value(&scenario).map_err(|e| e.to_string())?;
    let d = &scenario.diagnostics;
    let points = u64::from(d.grid_per_axis).pow(3) + u64::from(d.curve_samples);
    let cheap_diagnostics = (n as u64).max(1) * points <= CHEAP_DIAGNOSTIC_PAIRS;
    let mut sim = match Simulation::new(scenario) {
        Ok(sim) => sim,
        Err(e) => {
            // A model that cannot be built (coinciding centres, an ill-conditioned Gram matrix)
            // names the layout.
            return if resolve(&doc, &e.path).is_some() && !e.message.is_empty() {
                Ok(())
            } else {
                Err(format!("a build refusal names no field: {e}"))
            };
        }
    };
    tally.built.fetch_add(1, Ordering::Relaxed);
    sim.advance(3);
    let _ = sim.sample();
    let _ = sim.center_weight_norms();
    let _ = sim.n_active_centers();
    if rng.chance(0.01) && cheap_diagnostics {
        tally.diagnosed.fetch_add(1, Ordering::Relaxed);
        let _ = sim.static_diagnostics();
    }
    if rng.chance(0.05) && sim.n_centers() > 0 {
        let index = rng.below(sim.n_centers() + 1);
        let scale = 10f64.powi(rng.below(9) as i32 - 4);
        let p = Vector3::new(rng.unit() - 0.5, rng.unit() - 0.5, rng.unit() - 0.5) * scale;
        let _ = sim.relocate_center(index, p);
        sim.advance(2);
    }
    if rng.chance(0.02) {
        let _ = sim.user_curve(16);
        let _ = sim.user_velocity_curve(16);
        let slice = PlaneSlice {
            u: 0,
            w: 1,
            offset_mps: 0.0,
            lo: [-1.0, -1.0],
            hi: [1.0, 1.0],
            cells: [8, 8],
        };
        let _ = sim.power_function_slice(&slice);
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// The loop.

thread_local! {
    /// The message of the last panic on this thread (fuzz workers only).
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// A panic hook that keeps the fuzz workers quiet (their panics are caught and reported as a
/// failing input) and leaves every other thread's panics to the default hook.
fn install_quiet_hook() {
    let default = panic::take_hook();
    panic::set_hook(Box::new(move |info| {
        let worker = std::thread::current()
            .name()
            .is_some_and(|n| n.starts_with("fuzz-"));
        if worker {
            let location = info
                .location()
                .map(|l| format!(" at {}:{}", l.file(), l.line()))
                .unwrap_or_default();
            let payload = info
                .payload()
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| info.payload().downcast_ref::<String>().cloned())
                .unwrap_or_default();
            LAST_PANIC.with(|p| *p.borrow_mut() = Some(format!("{payload}{location}")));
        } else {
            default(info);
        }
    }));
}

fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(default)
}

/// Checks one input; `Err` says what went wrong (a panic included).
fn check(input: &Input, rng: &mut Rng, seeds: &Seeds, tally: &Tally) -> Result<(), String> {
    let outcome = panic::catch_unwind(AssertUnwindSafe(|| match input {
        Input::Scenario(bytes) => check_scenario(bytes, rng, tally),
        Input::Sweep(bytes) => check_sweep(bytes, rng, seeds, tally),
        Input::Link(fragment) => check_link(fragment, rng, tally),
    }));
    match outcome {
        Ok(result) => result,
        Err(_) => {
            let why = LAST_PANIC
                .with(|p| p.borrow_mut().take())
                .unwrap_or_default();
            Err(format!("panicked: {why}"))
        }
    }
}

/// Writes a failing input where the developer can find it; returns the path.
fn save_failure(input: &Input, seed: u64, index: u64) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fuzz-failures");
    let _ = std::fs::create_dir_all(&dir);
    let ext = if matches!(input, Input::Link(_)) {
        "txt"
    } else {
        "json"
    };
    let path = dir.join(format!("{}-seed{seed}-{index}.{ext}", input.kind()));
    let _ = std::fs::write(&path, input.bytes());
    path
}

#[test]
fn field_paths_read_one_way() {
    let key = |k: &str| Step::Key(k.to_owned());
    assert_eq!(
        steps("rkhs.custom.centers[3][1]"),
        Some(vec![
            key("rkhs"),
            key("custom"),
            key("centers"),
            Step::Index(3),
            Step::Index(1)
        ])
    );
    assert_eq!(
        steps(r#"inner_loop."[ead.zone""#),
        Some(vec![key("inner_loop"), key("[ead.zone")])
    );
    assert_eq!(steps(r#""""#), Some(vec![key("")]));
    assert_eq!(steps("rkhs..cube"), None);
    assert_eq!(steps("rkhs.cube.?"), None);
}

#[test]
fn mutated_scenarios_sweeps_and_links_never_panic_and_refusals_name_the_field() {
    let inputs = env_u64("RKHS_MRAC_FUZZ_INPUTS", DEFAULT_INPUTS);
    let seed = env_u64("RKHS_MRAC_FUZZ_SEED", DEFAULT_SEED);
    let seeds = Seeds::load();
    install_quiet_hook();
    let tally = Tally::default();
    let start = Instant::now();
    let failures: Vec<String> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..WORKERS)
            .map(|w| {
                let (seeds, tally) = (&seeds, &tally);
                std::thread::Builder::new()
                    .name(format!("fuzz-{w}"))
                    .spawn_scoped(scope, move || {
                        // Input i depends on (seed, i) alone: the same inputs whatever the split.
                        for i in (w..inputs).step_by(WORKERS as usize) {
                            let mut rng = Rng::new(seed ^ i.wrapping_mul(0xa076_1d64_78bd_642f));
                            let input = generate(&mut rng, seeds);
                            if let Err(why) = check(&input, &mut rng, seeds, tally) {
                                let file = save_failure(&input, seed, i);
                                return Some(format!(
                                    "input {i} (seed {seed}, {}): {why}\n  saved as {}",
                                    input.kind(),
                                    file.display()
                                ));
                            }
                        }
                        None
                    })
                    .expect("a worker thread")
            })
            .collect();
        workers
            .into_iter()
            .filter_map(|w| w.join().ok().flatten())
            .collect()
    });
    let seconds = start.elapsed().as_secs_f64();
    let count = |c: &AtomicU64| c.load(Ordering::Relaxed);
    println!(
        "fuzz: {inputs} inputs (seed {seed}) in {seconds:.1} s: {} refused, {} accepted, {} built and stepped, {} with diagnostics",
        count(&tally.refused),
        count(&tally.accepted),
        count(&tally.built),
        count(&tally.diagnosed),
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // The generator reaches every stage (a fuzzer whose inputs are all refused tests nothing).
    if inputs >= 10_000 {
        assert!(
            count(&tally.built) * 20 > inputs,
            "too few inputs were built"
        );
        assert!(
            count(&tally.refused) * 5 > inputs,
            "too few inputs were refused"
        );
        assert!(
            count(&tally.diagnosed) > 0,
            "no input reached the diagnostics"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// The regression corpus.

/// What a corpus file must do.
#[derive(Debug)]
enum Expect {
    /// Valid: it runs (built, stepped, diagnostics computed).
    Runs,
    /// Refused, with this field path (`.` for the document).
    Refused(String),
    /// A link refused before any scenario exists (damaged, too long, not a link).
    LinkRefused,
}

fn corpus() -> Vec<(String, String, Expect)> {
    let dir = common::root().join("tests/data/fuzz-corpus");
    let manifest = std::fs::read_to_string(dir.join("expected.txt")).expect("expected.txt");
    manifest
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|line| {
            let parts: Vec<&str> = line.split_whitespace().collect();
            let expect = match parts.as_slice() {
                [_, _, "runs"] => Expect::Runs,
                [_, "link", "refused"] => Expect::LinkRefused,
                [_, _, "refused", path] => Expect::Refused((*path).to_owned()),
                _ => panic!("expected.txt: cannot read `{line}`"),
            };
            (parts[0].to_owned(), parts[1].to_owned(), expect)
        })
        .collect()
}

#[test]
fn the_regression_corpus_is_refused_with_the_listed_path_or_runs() {
    let seeds = Seeds::load();
    let dir = common::root().join("tests/data/fuzz-corpus");
    let entries = corpus();
    assert!(entries.len() >= 20, "{} corpus entries", entries.len());
    let mut listed: Vec<&str> = entries.iter().map(|(f, _, _)| f.as_str()).collect();
    listed.push("expected.txt");
    for file in std::fs::read_dir(&dir).expect("corpus dir") {
        let name = file
            .expect("entry")
            .file_name()
            .to_string_lossy()
            .into_owned();
        assert!(
            listed.contains(&name.as_str()),
            "{name} is not in expected.txt"
        );
    }
    for (file, kind, expect) in &entries {
        let bytes = std::fs::read(dir.join(file)).expect("corpus file");
        let outcome =
            panic::catch_unwind(AssertUnwindSafe(|| corpus_outcome(&bytes, kind, &seeds)));
        let outcome = outcome.unwrap_or_else(|_| panic!("{file}: panicked"));
        match (expect, outcome) {
            (Expect::Runs, Outcome::Ran) => {}
            (Expect::LinkRefused, Outcome::LinkRefused(e)) if !e.to_string().is_empty() => {}
            (Expect::Refused(path), Outcome::Refused(e))
                if path
                    .strip_suffix('*')
                    .map_or(e.path == *path, |prefix| e.path.starts_with(prefix)) => {}
            (expect, got) => panic!("{file}: expected {expect:?}, got {got:?}"),
        }
    }
}

#[derive(Debug)]
enum Outcome {
    Ran,
    Refused(ScenarioError),
    LinkRefused(ShareError),
}

/// A corpus file through the whole path, diagnostics and 100 steps included.
fn corpus_outcome(bytes: &[u8], kind: &str, seeds: &Seeds) -> Outcome {
    let scenario = match kind {
        "scenario" => {
            let text = match read_bounded(bytes, "file") {
                Ok(t) => t,
                Err(m) => return Outcome::Refused(ScenarioError::new(".", m)),
            };
            match Scenario::from_json(&text) {
                Ok(s) => s,
                Err(e) => return Outcome::Refused(e),
            }
        }
        "sweep" => {
            let text = String::from_utf8_lossy(bytes);
            match SweepSpec::from_json_with(&text, |base| seeds.base_text(base)) {
                Ok(spec) => match spec.point(0) {
                    Ok(p) => p.scenario,
                    Err(e) => return Outcome::Refused(e),
                },
                Err(e) => return Outcome::Refused(e),
            }
        }
        "link" => {
            let fragment = String::from_utf8_lossy(bytes).trim().to_owned();
            let mut wb = Workbench::new(Settings::default());
            wb.apply(Command::Control(RunControl::LoadLink(fragment.clone())));
            let decoded = share::decode_fragment(&fragment);
            let notice = wb.notice().expect("a notice after a link");
            assert_eq!(
                notice.level == Level::Warning,
                decoded.is_err(),
                "{fragment}: {notice:?}"
            );
            match decoded {
                Ok(s) => s,
                Err(ShareError::Scenario(e)) => return Outcome::Refused(e),
                Err(other) => return Outcome::LinkRefused(other),
            }
        }
        other => panic!("unknown corpus kind {other}"),
    };
    match Simulation::new(scenario) {
        Ok(mut sim) => {
            let _ = sim.static_diagnostics();
            sim.advance(100);
            Outcome::Ran
        }
        Err(e) => Outcome::Refused(e),
    }
}
