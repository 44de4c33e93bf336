//! Monte Carlo axes: an axis whose values are drawn from a distribution instead of listed
//! (docs/sweeps.md, "Monte Carlo axes").
//!
//! ```json
//! { "path": "plant.mass_kg", "uniform": [0.9, 1.1], "samples": 200, "seed": 1 }
//! { "path": "plant.drag", "normal": [0.1, 0.02], "samples": 200, "seed": 2 }
//! { "path": "rkhs.length_scale", "log_uniform": [0.4, 1.6], "samples": 200, "seed": 3 }
//! ```
//!
//! * Exactly one of `values`, `uniform`, `normal`, `log_uniform` per axis; a distribution needs
//!   `samples` (1 … [`limits::MC_SAMPLES`]) and `seed` (an unsigned 64-bit integer) and takes no
//!   `cube_extent`.
//! * **Drawn together.** All Monte Carlo axes of a sweep form *one* dimension of the cartesian
//!   product — draw `k` sets every Monte Carlo field to its `k`-th value — so they must agree on
//!   `samples`. The dimension sits where the first Monte Carlo axis is written; grid axes vary
//!   around it as usual. (A control engineer expects 200 draws of (mass, drag) to be 200 runs,
//!   not 200² — the spec of issue 10 is silent on several axes; this is the choice.)
//! * **The generator** is SplitMix64 (Steele, Lea & Flood 2014), one stream per axis seeded by its
//!   `seed`: `state += 0x9E3779B97F4A7C15; z = state; z = (z ^ (z >> 30)) · 0xBF58476D1CE4E5B9;
//!   z = (z ^ (z >> 27)) · 0x94D049BB133111EB; return z ^ (z >> 31)` (wrapping arithmetic). A
//!   uniform `u ∈ [0, 1)` is `(next >> 11) · 2⁻⁵³`.
//!   * `uniform [lo, hi]`: `lo + (hi − lo)·u` (needs `lo < hi`);
//!   * `log_uniform [lo, hi]`: `exp(ln lo + (ln hi − ln lo)·u)` (needs `0 < lo < hi`);
//!   * `normal [mean, sd]`: Box–Muller from two uniforms per draw, `u₁` then `u₂`:
//!     `mean + sd·√(−2 ln(1 − u₁))·cos(2π u₂)` (the sine half is not used; needs `sd ≥ 0`).
//!
//!   `ln`, `exp` and `cos` come from the `libm` crate (a pure-Rust port of musl's), not the
//!   platform's maths library, so the same file gives bit-identical draws natively, on WASI and in
//!   the browser.
//! * **Labels.** The Monte Carlo axes together add `draw=<k>` to a point's label
//!   (`kind=sine,draw=17`); the drawn values are in its scenario and in the summary's axis
//!   columns.
//! * A drawn value that the scenario refuses (a negative mass from a wide normal) is reported
//!   against its draw: `axes[0].normal (draw 17): …`.

use super::SweepAxis;
use crate::limits;
use crate::scenario::ScenarioError;
use serde_json::Value;

/// SplitMix64: a 64-bit state, advanced by the golden-ratio increment and mixed (module docs).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A stream seeded by `seed`.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64-bit output.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in `[0, 1)`: the top 53 bits times 2⁻⁵³.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1_u64 << 53) as f64)
    }
}

/// The distribution of a Monte Carlo axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    /// Uniform on `[lo, hi)`.
    Uniform {
        /// Lower end (included).
        lo: f64,
        /// Upper end (excluded).
        hi: f64,
    },
    /// Normal with mean and standard deviation.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation (≥ 0).
        sd: f64,
    },
    /// `exp` of a uniform on `[ln lo, ln hi)`.
    LogUniform {
        /// Lower end (> 0, included).
        lo: f64,
        /// Upper end (excluded).
        hi: f64,
    },
}

impl Distribution {
    /// One draw from `rng` (module docs).
    pub fn draw(&self, rng: &mut SplitMix64) -> f64 {
        match *self {
            Self::Uniform { lo, hi } => lo + (hi - lo) * rng.next_f64(),
            Self::LogUniform { lo, hi } => {
                let (a, b) = (libm::log(lo), libm::log(hi));
                libm::exp(a + (b - a) * rng.next_f64())
            }
            Self::Normal { mean, sd } => {
                let u1 = rng.next_f64();
                let u2 = rng.next_f64();
                let radius = libm::sqrt(-2.0 * libm::log(1.0 - u1));
                mean + sd * radius * libm::cos(2.0 * std::f64::consts::PI * u2)
            }
        }
    }

    /// `n` draws from a stream seeded by `seed`.
    pub fn sample(&self, seed: u64, n: usize) -> Vec<f64> {
        let mut rng = SplitMix64::new(seed);
        (0..n).map(|_| self.draw(&mut rng)).collect()
    }
}

/// The axes' values (listed or drawn) and how they combine into dimensions of the product.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct ResolvedAxes {
    /// `values[a]`: the values of axis `a`, listed or drawn.
    pub values: Vec<Vec<Value>>,
    /// The dimensions of the cartesian product, slowest first: each lists its axes (one for a
    /// grid axis; every Monte Carlo axis together in one).
    pub dims: Vec<Vec<usize>>,
    /// `monte_carlo[a]`: whether axis `a` is drawn.
    pub monte_carlo: Vec<bool>,
}

/// Checks every axis's form and draws the Monte Carlo ones (module docs).
pub(super) fn resolve(axes: &[SweepAxis]) -> Result<ResolvedAxes, ScenarioError> {
    let mut out = ResolvedAxes {
        values: Vec::with_capacity(axes.len()),
        dims: Vec::new(),
        monte_carlo: Vec::with_capacity(axes.len()),
    };
    let mut mc_dim: Option<(usize, usize, u64)> = None; // (dim, first axis, samples)
    for (a, axis) in axes.iter().enumerate() {
        match distribution(a, axis)? {
            None => {
                if axis.values.is_empty() {
                    return Err(ScenarioError::new(
                        format!("axes[{a}].values"),
                        "must list at least one value, got none",
                    ));
                }
                for (field, given) in [("samples", axis.samples), ("seed", axis.seed)] {
                    if given.is_some() {
                        return Err(ScenarioError::new(
                            format!("axes[{a}].{field}"),
                            "only allowed with uniform, normal or log_uniform",
                        ));
                    }
                }
                out.values.push(axis.values.clone());
                out.monte_carlo.push(false);
                out.dims.push(vec![a]);
            }
            Some(dist) => {
                let (samples, seed) = mc_counts(a, axis)?;
                match mc_dim {
                    Some((dim, first, n)) => {
                        if n != samples {
                            return Err(ScenarioError::new(
                                format!("axes[{a}].samples"),
                                format!(
                                    "must equal axes[{first}].samples ({n}): Monte Carlo axes are drawn together, got {samples}"
                                ),
                            ));
                        }
                        out.dims[dim].push(a);
                    }
                    None => {
                        mc_dim = Some((out.dims.len(), a, samples));
                        out.dims.push(vec![a]);
                    }
                }
                let drawn = dist.sample(seed, samples as usize);
                out.values
                    .push(drawn.into_iter().map(Value::from).collect());
                out.monte_carlo.push(true);
            }
        }
    }
    Ok(out)
}

/// The axis's distribution, if it has one; its parameters checked.
fn distribution(a: usize, axis: &SweepAxis) -> Result<Option<Distribution>, ScenarioError> {
    let given: Vec<(&str, [f64; 2])> = [
        ("uniform", axis.uniform),
        ("normal", axis.normal),
        ("log_uniform", axis.log_uniform),
    ]
    .into_iter()
    .filter_map(|(name, p)| p.map(|p| (name, p)))
    .collect();
    let Some(&(name, [p, q])) = given.first() else {
        return Ok(None);
    };
    let at = |field: &str| format!("axes[{a}].{field}");
    if let Some((other, _)) = given.get(1) {
        return Err(ScenarioError::new(
            at(other),
            format!("an axis has one distribution, and this one already has {name}"),
        ));
    }
    if !axis.values.is_empty() {
        return Err(ScenarioError::new(
            at("values"),
            format!("an axis lists values or draws them ({name}), not both"),
        ));
    }
    if axis.cube_extent.is_some() {
        return Err(ScenarioError::new(
            at("cube_extent"),
            "only allowed on an axis that lists its values",
        ));
    }
    if !(p.is_finite() && q.is_finite()) {
        return Err(ScenarioError::new(
            at(name),
            format!("must be two finite numbers, got [{p}, {q}]"),
        ));
    }
    let dist = match name {
        "uniform" if p < q => Distribution::Uniform { lo: p, hi: q },
        "log_uniform" if 0.0 < p && p < q => Distribution::LogUniform { lo: p, hi: q },
        "normal" if q >= 0.0 => Distribution::Normal { mean: p, sd: q },
        "uniform" => {
            return Err(ScenarioError::new(
                at(name),
                format!("needs lo < hi, got [{p}, {q}]"),
            ));
        }
        "log_uniform" => {
            return Err(ScenarioError::new(
                at(name),
                format!("needs 0 < lo < hi, got [{p}, {q}]"),
            ));
        }
        _ => {
            return Err(ScenarioError::new(
                at(name),
                format!("needs sd ≥ 0, got [{p}, {q}]"),
            ));
        }
    };
    Ok(Some(dist))
}

/// `samples` (bounded by [`limits::MC_SAMPLES`]) and `seed` of a Monte Carlo axis.
fn mc_counts(a: usize, axis: &SweepAxis) -> Result<(u64, u64), ScenarioError> {
    let samples = axis.samples.ok_or_else(|| {
        ScenarioError::new(
            format!("axes[{a}].samples"),
            "is required with a distribution",
        )
    })?;
    if samples == 0 {
        return Err(ScenarioError::new(
            format!("axes[{a}].samples"),
            "must be ≥ 1, got 0",
        ));
    }
    limits::MC_SAMPLES.check(&format!("axes[{a}].samples"), samples)?;
    let seed = axis.seed.ok_or_else(|| {
        ScenarioError::new(
            format!("axes[{a}].seed"),
            "is required with a distribution (any integer from 0 to 18446744073709551615)",
        )
    })?;
    Ok((samples, seed))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// SplitMix64's published outputs for seed 1234567 (the reference C code of
    /// prng.di.unimi.it/splitmix64.c, as quoted by many ports).
    #[test]
    fn splitmix64_matches_the_reference() {
        let mut rng = SplitMix64::new(1_234_567);
        let first: Vec<u64> = (0..5).map(|_| rng.next_u64()).collect();
        assert_eq!(
            first,
            [
                6_457_827_717_110_365_317,
                3_203_168_211_198_807_973,
                9_817_491_932_198_370_423,
                4_593_380_528_125_082_431,
                16_408_922_859_458_223_821
            ]
        );
    }

    /// The first draws of seed 42, exact to the bit. The uniform and normal vectors were computed
    /// independently (Python's integers and `math` module, the algorithm as written in
    /// docs/sweeps.md) and agree to the bit; for the log-uniform one glibc's `exp`/`log` differ
    /// from `libm`'s in the last bit or two of three of the four draws (Python gave
    /// …5381, …64715, …2083) — the very difference that `libm` removes between platforms. The
    /// same vectors are checked on wasm32-wasip1 (docs/sweeps.md).
    #[test]
    fn first_draws_of_seed_42_are_the_documented_vector() {
        assert_eq!(
            Distribution::Uniform { lo: 0.9, hi: 1.1 }.sample(42, 4),
            [
                1.0483129757543648,
                0.9319820785753841,
                0.9557202260510278,
                0.9688381433047275
            ]
        );
        assert_eq!(
            Distribution::LogUniform { lo: 0.01, hi: 1.0 }.sample(42, 4),
            [
                0.30417937103114634,
                0.020884341480253803,
                0.0360746611551647,
                0.04879568657142079
            ]
        );
        assert_eq!(
            Distribution::Normal { mean: 1.0, sd: 0.1 }.sample(42, 4),
            [
                1.088224890622227,
                0.9549150124281139,
                1.0188352634115931,
                1.0219586379190762
            ]
        );
    }

    #[test]
    fn draws_stay_in_their_support_and_repeat() {
        let u = Distribution::Uniform { lo: 0.9, hi: 1.1 }.sample(7, 1000);
        assert!(u.iter().all(|x| (0.9..1.1).contains(x)));
        assert_eq!(
            u,
            Distribution::Uniform { lo: 0.9, hi: 1.1 }.sample(7, 1000)
        );
        let l = Distribution::LogUniform { lo: 0.01, hi: 1.0 }.sample(7, 1000);
        assert!(l.iter().all(|x| (0.01..=1.0).contains(x)));
        let n = Distribution::Normal { mean: 2.0, sd: 0.5 }.sample(7, 20_000);
        let mean = n.iter().sum::<f64>() / n.len() as f64;
        let var = n.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n.len() - 1) as f64;
        assert!((mean - 2.0).abs() < 0.02, "{mean}");
        assert!((var.sqrt() - 0.5).abs() < 0.02, "{var}");
    }

    fn sweep(axes: serde_json::Value) -> Result<super::super::SweepSpec, ScenarioError> {
        let text = serde_json::json!({"schema_version": 1, "name": "mc",
            "base": {"horizon_s": 1.0}, "axes": axes});
        super::super::SweepSpec::from_json(&text.to_string())
    }

    #[test]
    fn monte_carlo_axes_are_drawn_together_inside_the_grid() {
        let s = sweep(serde_json::json!([
            {"path": "disturbance.kind", "values": ["sine", "square"]},
            {"path": "plant.mass_kg", "uniform": [0.9, 1.1], "samples": 3, "seed": 42},
            {"path": "rkhs.length_scale", "log_uniform": [0.01, 1.0], "samples": 3, "seed": 42}
        ]))
        .unwrap();
        assert_eq!(s.n_points(), 6);
        let mass = Distribution::Uniform { lo: 0.9, hi: 1.1 }.sample(42, 3);
        let ell = Distribution::LogUniform { lo: 0.01, hi: 1.0 }.sample(42, 3);
        for p in s.points().unwrap() {
            let k = p.index % 3;
            assert_eq!(p.scenario.plant.mass_kg, mass[k]);
            assert_eq!(p.scenario.rkhs.length_scale, ell[k]);
            assert_eq!(s.stats_group(&p), ["kind=sine", "kind=square"][p.index / 3]);
            assert_eq!(p.label, format!("{},draw={k}", s.stats_group(&p)));
        }
        // The file written back keeps the distributions, not the drawn values.
        let again = super::super::SweepSpec::from_json(&s.to_json_pretty()).unwrap();
        assert_eq!(again.points().unwrap(), s.points().unwrap());
        assert!(!s.to_json_pretty().contains("\"values\": [\n        1.04"));
    }

    #[test]
    fn malformed_monte_carlo_axes_name_the_field() {
        let err = |axes: serde_json::Value| sweep(axes).unwrap_err().to_string();
        let mass = |extra: serde_json::Value| {
            let mut axis = serde_json::json!({"path": "plant.mass_kg"});
            if let (Some(a), Some(e)) = (axis.as_object_mut(), extra.as_object()) {
                a.extend(e.clone());
            }
            serde_json::json!([axis])
        };
        let cases = [
            (
                serde_json::json!({"uniform": [1.1, 0.9], "samples": 3, "seed": 1}),
                "axes[0].uniform: needs lo < hi",
            ),
            (
                serde_json::json!({"log_uniform": [0.0, 1.0], "samples": 3, "seed": 1}),
                "axes[0].log_uniform: needs 0 < lo < hi",
            ),
            (
                serde_json::json!({"normal": [1.0, -0.1], "samples": 3, "seed": 1}),
                "axes[0].normal: needs sd ≥ 0",
            ),
            (
                serde_json::json!({"uniform": [0.9, 1.1], "seed": 1}),
                "axes[0].samples: is required",
            ),
            (
                serde_json::json!({"uniform": [0.9, 1.1], "samples": 3}),
                "axes[0].seed: is required",
            ),
            (
                serde_json::json!({"uniform": [0.9, 1.1], "samples": 0, "seed": 1}),
                "axes[0].samples: must be ≥ 1",
            ),
            (
                serde_json::json!({"uniform": [0.9, 1.1], "samples": 100_001, "seed": 1}),
                "axes[0].samples: must be ≤ 100000",
            ),
            (
                serde_json::json!({"uniform": [0.9, 1.1], "normal": [1.0, 0.1], "samples": 3, "seed": 1}),
                "axes[0].normal: an axis has one distribution",
            ),
            (
                serde_json::json!({"uniform": [0.9, 1.1], "values": [1.0], "samples": 3, "seed": 1}),
                "axes[0].values: an axis lists values or draws them",
            ),
            (
                serde_json::json!({"values": [1.0], "seed": 1}),
                "axes[0].seed: only allowed with",
            ),
            (
                serde_json::json!({"normal": [0.0, 1.0], "samples": 50, "seed": 1}),
                "axes[0].normal (draw ",
            ),
        ];
        for (extra, start) in cases {
            let e = err(mass(extra.clone()));
            assert!(e.starts_with(start), "{extra}: {e}");
        }
        let e = err(serde_json::json!([
            {"path": "plant.mass_kg", "uniform": [0.9, 1.1], "samples": 3, "seed": 1},
            {"path": "rkhs.length_scale", "uniform": [0.5, 1.0], "samples": 4, "seed": 2}
        ]));
        assert!(
            e.starts_with("axes[1].samples: must equal axes[0].samples (3)"),
            "{e}"
        );
    }
}
