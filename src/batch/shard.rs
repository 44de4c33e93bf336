//! Shards of a sweep (docs/cluster.md): shard `K/M` runs the points `i ≡ K (mod M)` and records
//! what it ran in a manifest, `shard-K-of-M.json`, beside the point files.
//!
//! The sweep's identity is the **SHA-256 of the bytes of its `sweep.json`** — the self-contained
//! copy every run writes (base scenario inline and complete, overrides and axes as given;
//! [`SweepSpec::to_json_pretty`] and a line break). Two sweep files that differ only in how their
//! base is referenced (a path or the same scenario inline) or in white space are the same sweep;
//! any change of a value, a distribution parameter or a seed makes another one.
//!
//! Manifest (`format_version` 1):
//!
//! ```json
//! { "format": "rkhs-mrac sweep shard", "format_version": 1, "sweep": "robustness_mass_drag",
//!   "sweep_sha256": "9f86d0…", "shard": 1, "shards": 3, "points_total": 200,
//!   "points": [1, 4, 7, …], "tool": "rkhs-mrac 0.1.0" }
//! ```
//!
//! It is written (atomically) after the last point of the shard, so its presence means every
//! point it lists has its result file.

use crate::sim::limits;
use crate::sim::sweep::SweepSpec;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::fmt;

/// The `format` of a shard manifest.
pub const MANIFEST_FORMAT: &str = "rkhs-mrac sweep shard";

/// The manifest version this build writes and reads.
pub const MANIFEST_VERSION: u32 = 1;

/// Shard `index` of `count`: the points `i ≡ index (mod count)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// `K`, from 0.
    pub index: u64,
    /// `M`, at least 1.
    pub count: u64,
}

impl Shard {
    /// `K/M`, refused (with the reason) unless `K < M` and `1 ≤ M ≤` [`limits::SWEEP_POINTS`].
    pub fn new(index: u64, count: u64) -> Result<Self, String> {
        if count == 0 {
            return Err("the number of shards M must be ≥ 1, got 0".to_owned());
        }
        if count > limits::SWEEP_POINTS.max {
            return Err(format!(
                "the number of shards M {}",
                limits::SWEEP_POINTS.refusal(count)
            ));
        }
        if index >= count {
            return Err(format!(
                "shard K must be from 0 to M − 1 = {}, got {index}",
                count - 1
            ));
        }
        Ok(Self { index, count })
    }

    /// Whether point `i` belongs to this shard.
    pub fn has(&self, i: usize) -> bool {
        i as u64 % self.count == self.index
    }

    /// The points of this shard among `n`, in order.
    pub fn points(&self, n: usize) -> Vec<usize> {
        (0..n).filter(|&i| self.has(i)).collect()
    }

    /// `shard-K-of-M.json`.
    pub fn manifest_name(&self) -> String {
        format!("shard-{}-of-{}.json", self.index, self.count)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// `K` and `M` of a manifest file name `shard-K-of-M.json`, if it is one.
pub fn parse_manifest_name(name: &str) -> Option<(u64, u64)> {
    let rest = name.strip_prefix("shard-")?.strip_suffix(".json")?;
    let (k, m) = rest.split_once("-of-")?;
    Some((k.parse().ok()?, m.parse().ok()?))
}

/// The bytes of `sweep.json` for `spec`: the content the sweep hash is taken of.
pub fn sweep_file_text(spec: &SweepSpec) -> String {
    spec.to_json_pretty() + "\n"
}

/// Lower-case hex SHA-256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The sweep's content hash (module documentation).
pub fn sweep_hash(spec: &SweepSpec) -> String {
    sha256_hex(sweep_file_text(spec).as_bytes())
}

/// A shard manifest (module documentation).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Always [`MANIFEST_FORMAT`].
    pub format: String,
    /// Always [`MANIFEST_VERSION`].
    pub format_version: u32,
    /// The sweep's name.
    pub sweep: String,
    /// [`sweep_hash`] of the sweep.
    pub sweep_sha256: String,
    /// `K`.
    pub shard: u64,
    /// `M`.
    pub shards: u64,
    /// Points in the whole sweep.
    pub points_total: u64,
    /// The point indices this shard ran, in order.
    pub points: Vec<u64>,
    /// The program and version that wrote it.
    pub tool: String,
}

impl Manifest {
    /// The manifest of `shard` of `spec`.
    pub fn new(spec: &SweepSpec, shard: Shard) -> Self {
        Self {
            format: MANIFEST_FORMAT.to_owned(),
            format_version: MANIFEST_VERSION,
            sweep: spec.name().to_owned(),
            sweep_sha256: sweep_hash(spec),
            shard: shard.index,
            shards: shard.count,
            points_total: spec.n_points() as u64,
            points: shard
                .points(spec.n_points())
                .into_iter()
                .map(|i| i as u64)
                .collect(),
            tool: tool_version(),
        }
    }

    /// Reads a manifest and checks it is one and consistent: the format, `K < M`, and `points`
    /// exactly the `i ≡ K (mod M)` below `points_total` (≤ [`limits::SWEEP_POINTS`]).
    pub fn from_json(text: &str) -> Result<Self, String> {
        let m: Self = serde_json::from_str(text).map_err(|e| e.to_string())?;
        if m.format != MANIFEST_FORMAT || m.format_version != MANIFEST_VERSION {
            return Err(format!(
                "not a shard manifest of this version: format {:?} version {} (expected {MANIFEST_FORMAT:?} version {MANIFEST_VERSION})",
                m.format, m.format_version
            ));
        }
        limits::SWEEP_POINTS
            .check("points_total", m.points_total)
            .map_err(|e| e.to_string())?;
        let shard = Shard::new(m.shard, m.shards).map_err(|e| format!("shard: {e}"))?;
        let expected = shard.points(m.points_total as usize);
        let listed = m.points.iter().map(|&i| i as usize);
        if m.points.len() != expected.len() || !listed.eq(expected.iter().copied()) {
            return Err(format!(
                "points: shard {shard} of {total} points must list the points i with i mod {count} = {index}, {n} of them",
                total = m.points_total,
                count = shard.count,
                index = shard.index,
                n = expected.len()
            ));
        }
        Ok(m)
    }

    /// Pretty JSON with a final line break.
    pub fn to_json_pretty(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default() + "\n"
    }

    /// The shard it describes (checked by [`Manifest::from_json`]).
    pub fn shard(&self) -> Shard {
        Shard {
            index: self.shard,
            count: self.shards,
        }
    }
}

/// `rkhs-mrac <version>`.
pub fn tool_version() -> String {
    format!("rkhs-mrac {}", env!("CARGO_PKG_VERSION"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_points() {
        let shards: Vec<Shard> = (0..3).map(|k| Shard::new(k, 3).unwrap()).collect();
        let mut all: Vec<usize> = shards.iter().flat_map(|s| s.points(10)).collect();
        assert_eq!(shards[1].points(10), [1, 4, 7]);
        all.sort_unstable();
        assert_eq!(all, (0..10).collect::<Vec<_>>());
        assert!(
            Shard::new(3, 3)
                .unwrap_err()
                .contains("from 0 to M − 1 = 2, got 3")
        );
        assert!(Shard::new(0, 0).is_err());
        assert_eq!(parse_manifest_name("shard-2-of-7.json"), Some((2, 7)));
        assert_eq!(parse_manifest_name("shard-2-of-7.json.tmp"), None);
        assert_eq!(
            Shard::new(2, 7).unwrap().manifest_name(),
            "shard-2-of-7.json"
        );
    }

    #[test]
    fn sha256_of_a_known_text() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn manifests_with_wrong_points_are_refused() {
        let m = Manifest {
            format: MANIFEST_FORMAT.to_owned(),
            format_version: 1,
            sweep: "s".into(),
            sweep_sha256: "0".into(),
            shard: 1,
            shards: 3,
            points_total: 8,
            points: vec![1, 4],
            tool: tool_version(),
        };
        let e = Manifest::from_json(&m.to_json_pretty()).unwrap_err();
        assert!(e.starts_with("points: shard 1/3 of 8 points"), "{e}");
        let good = Manifest {
            points: vec![1, 4],
            points_total: 7,
            ..m
        };
        assert_eq!(Manifest::from_json(&good.to_json_pretty()).unwrap(), good);
    }
}
