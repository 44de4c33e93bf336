//! The support test and kernel values of a run of candidate centres (SPEC eqs. 7.2, 7.3, §19),
//! over the centres' coordinates stored as a structure of arrays ([`Coords`]).
//!
//! Every number is computed exactly as the scalar recipe of
//! [`super::RkhsTerm::kernel_vector_sparse`] writes it — `d² = (dx·dx + dy·dy) + dz·dz`
//! (nalgebra's `norm_squared` of `v − ξ`), the centre kept iff `d² < ℓ²` and
//! `W(sqrt(d²)/ℓ) > 0` — so the values are the same doubles on every target. Natively the loop is
//! that recipe (the compiler does not vectorise it, and a branch-free version that evaluates the
//! kernel for every candidate measured slower). In wasm (`simd128`, which every wasm build here
//! has, see `.cargo/config.toml`) two candidates go through each `f64x2` operation — V8 does not
//! vectorise either, and its scalar code is where wasm lost most against native — and the SIMD
//! lanes round as the scalar operations do (IEEE `+ − × / sqrt` per lane; no fused multiply-add).

use super::ActiveCenter;
use super::kernel::Kernel;
use nalgebra::Vector3;
use std::ops::Range;

/// Centre coordinates as a structure of arrays, in some order, with each entry's centre index.
#[derive(Debug, Clone)]
pub struct Coords {
    index: Vec<u32>,
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
}

/// One query: the point `v`, the length scale and the kernel.
#[derive(Debug, Clone, Copy)]
pub struct Query {
    /// The kernel input `v` (or `ω`).
    pub v: Vector3<f64>,
    /// `ℓ`.
    pub length_scale: f64,
    /// `W`; compactly supported.
    pub kernel: Kernel,
}

impl Coords {
    /// The centres `order[0], order[1], …` (indices into `centers`, each `< 2³²`:
    /// [`super::MAX_CENTERS`] is far below).
    pub fn new(centers: &[Vector3<f64>], order: impl IntoIterator<Item = u32>) -> Self {
        let index: Vec<u32> = order.into_iter().collect();
        let coord = |k: usize| index.iter().map(|&i| centers[i as usize][k]).collect();
        Self {
            x: coord(0),
            y: coord(1),
            z: coord(2),
            index,
        }
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.index.len()
    }

    /// The centre index of each entry.
    pub fn indices(&self) -> &[u32] {
        &self.index
    }

    /// Whether there are no entries.
    pub fn is_empty(&self) -> bool {
        self.index.is_empty()
    }

    /// Appends to `out`, in the order of this structure, the entries of `range` whose centre is
    /// inside the support: `d² < ℓ²` and `W(σ) > 0`, `σ = sqrt(d²)/ℓ`.
    #[inline]
    pub fn scan(&self, range: Range<usize>, q: &Query, out: &mut Vec<ActiveCenter>) {
        // One monomorphised loop per kernel: a constant kernel folds `value` to its formula.
        match q.kernel {
            Kernel::Wendland31 => self.scan_with(range, q, out, Kernel::Wendland31),
            Kernel::Wendland32 => self.scan_with(range, q, out, Kernel::Wendland32),
            Kernel::Wendland33 => self.scan_with(range, q, out, Kernel::Wendland33),
            k => self.scan_with(range, q, out, k),
        }
    }

    /// [`Coords::scan`] with the kernel `w` (which must be `q.kernel`) passed as a value the
    /// caller makes a constant: inlined into a caller that dispatches on the kernel once per
    /// query, not once per run.
    #[inline(always)]
    pub fn scan_with(
        &self,
        range: Range<usize>,
        q: &Query,
        out: &mut Vec<ActiveCenter>,
        w: Kernel,
    ) {
        debug_assert_eq!(w, q.kernel);
        let index = &self.index[range.clone()];
        let (xs, ys, zs) = (
            &self.x[range.clone()],
            &self.y[range.clone()],
            &self.z[range],
        );
        #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
        let done = simd::scan_pairs(index, xs, ys, zs, q, w, out);
        #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
        let done = 0;
        let (v, ell) = (q.v, q.length_scale);
        let l2 = ell * ell;
        let rest = index[done..].iter().zip(&xs[done..]).zip(&ys[done..]);
        for (((&i, &x), &y), &z) in rest.zip(&zs[done..]) {
            let (dx, dy, dz) = (v.x - x, v.y - y, v.z - z);
            let d2 = dx * dx + dy * dy + dz * dz;
            if d2 < l2 {
                let value = w.value(d2.sqrt() / ell);
                if value > 0.0 {
                    out.push(ActiveCenter {
                        index: i as usize,
                        value,
                    });
                }
            }
        }
    }
}

/// The recipe two candidates at a time in `f64x2` (wasm `simd128`).
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod simd {
    use super::{ActiveCenter, Kernel, Query};
    use core::arch::wasm32::*;

    /// `W` of both lanes, each lane as [`Kernel::value`] computes it for `σ < 1` (the products
    /// in its order, `t = max(1 − σ, 0)` as `pmax(0, 1 − σ)`, which is 0 for a NaN as the select
    /// is); `σ ≥ 1` gives 0 (or NaN where the polynomial overflows) — the caller keeps a lane
    /// only if `d² < ℓ²` and `W > 0`. A global kernel goes lane by lane through `value`.
    #[inline(always)]
    fn value2(w: Kernel, s: v128) -> v128 {
        let c = f64x2_splat;
        let t = f64x2_pmax(c(0.0), f64x2_sub(c(1.0), s));
        let mul = f64x2_mul;
        let add = f64x2_add;
        match w {
            Kernel::Wendland31 => {
                let t4 = mul(mul(mul(t, t), t), t);
                mul(t4, add(mul(c(4.0), s), c(1.0)))
            }
            Kernel::Wendland32 => {
                let t6 = mul(mul(mul(mul(mul(t, t), t), t), t), t);
                let p = add(mul(add(mul(c(35.0), s), c(18.0)), s), c(3.0));
                mul(t6, f64x2_div(p, c(3.0)))
            }
            Kernel::Wendland33 => {
                let t8 = mul(mul(mul(mul(mul(mul(mul(t, t), t), t), t), t), t), t);
                let p = add(
                    mul(add(mul(add(mul(c(32.0), s), c(25.0)), s), c(8.0)), s),
                    c(1.0),
                );
                mul(t8, p)
            }
            Kernel::Gaussian | Kernel::InverseMultiquadric => f64x2(
                w.value(f64x2_extract_lane::<0>(s)),
                w.value(f64x2_extract_lane::<1>(s)),
            ),
        }
    }

    /// Scans the leading pairs of the run into `out`; returns how many entries it covered.
    #[inline(always)]
    pub(super) fn scan_pairs(
        index: &[u32],
        xs: &[f64],
        ys: &[f64],
        zs: &[f64],
        q: &Query,
        w: Kernel,
        out: &mut Vec<ActiveCenter>,
    ) -> usize {
        let (vx, vy, vz) = (f64x2_splat(q.v.x), f64x2_splat(q.v.y), f64x2_splat(q.v.z));
        let ell = f64x2_splat(q.length_scale);
        let l2 = f64x2_splat(q.length_scale * q.length_scale);
        let pairs = index.chunks_exact(2).zip(xs.chunks_exact(2));
        let pairs = pairs.zip(ys.chunks_exact(2)).zip(zs.chunks_exact(2));
        for (((i, x), y), z) in pairs {
            let dx = f64x2_sub(vx, f64x2(x[0], x[1]));
            let dy = f64x2_sub(vy, f64x2(y[0], y[1]));
            let dz = f64x2_sub(vz, f64x2(z[0], z[1]));
            let d2 = f64x2_add(
                f64x2_add(f64x2_mul(dx, dx), f64x2_mul(dy, dy)),
                f64x2_mul(dz, dz),
            );
            let value = value2(w, f64x2_div(f64x2_sqrt(d2), ell));
            let inside = v128_and(f64x2_lt(d2, l2), f64x2_gt(value, f64x2_splat(0.0)));
            let mask = i64x2_bitmask(inside);
            if mask & 1 != 0 {
                out.push(ActiveCenter {
                    index: i[0] as usize,
                    value: f64x2_extract_lane::<0>(value),
                });
            }
            if mask & 2 != 0 {
                out.push(ActiveCenter {
                    index: i[1] as usize,
                    value: f64x2_extract_lane::<1>(value),
                });
            }
        }
        index.len() / 2 * 2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scalar recipe as `kernel_vector_sparse` wrote it before this module.
    fn reference(centers: &[Vector3<f64>], q: &Query) -> Vec<ActiveCenter> {
        let l2 = q.length_scale * q.length_scale;
        let mut out = Vec::new();
        for (index, c) in centers.iter().enumerate() {
            let d2 = (q.v - c).norm_squared();
            let value = if d2 < l2 {
                q.kernel.value(d2.sqrt() / q.length_scale)
            } else {
                0.0
            };
            if value > 0.0 {
                out.push(ActiveCenter { index, value });
            }
        }
        out
    }

    fn bits(a: &[ActiveCenter]) -> Vec<(usize, u64)> {
        a.iter().map(|a| (a.index, a.value.to_bits())).collect()
    }

    #[test]
    fn every_run_length_and_kernel_gives_the_scalar_recipe_bit_for_bit() {
        let mut seed = 11u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for n in 0..40 {
            let centers: Vec<Vector3<f64>> =
                (0..n).map(|_| Vector3::new(rnd(), rnd(), rnd())).collect();
            let coords = Coords::new(&centers, 0..n as u32);
            assert_eq!(coords.len(), n);
            for kernel in Kernel::ALL {
                for _ in 0..20 {
                    let q = Query {
                        v: Vector3::new(rnd(), rnd(), rnd()),
                        length_scale: 0.2 + rnd().abs(),
                        kernel,
                    };
                    // A partly filled output is appended to, not replaced.
                    let mut out = vec![ActiveCenter {
                        index: 99,
                        value: 1.0,
                    }];
                    coords.scan(0..n, &q, &mut out);
                    let mut expected = vec![out[0]];
                    expected.extend(reference(&centers, &q));
                    assert_eq!(bits(&out), bits(&expected), "n = {n}, {kernel:?}");
                }
            }
        }
    }

    #[test]
    fn a_sub_range_in_a_permuted_order_keeps_that_order() {
        let centers: Vec<Vector3<f64>> = (0..12)
            .map(|i| Vector3::new(0.01 * i as f64, 0.0, 0.0))
            .collect();
        let order = [7u32, 3, 11, 0, 5, 9, 1, 2, 4, 6, 8, 10];
        let coords = Coords::new(&centers, order);
        let q = Query {
            v: Vector3::zeros(),
            length_scale: 1.0,
            kernel: Kernel::Wendland31,
        };
        let mut out = Vec::new();
        coords.scan(2..9, &q, &mut out);
        let got: Vec<usize> = out.iter().map(|a| a.index).collect();
        assert_eq!(got, [11, 0, 5, 9, 1, 2, 4]);
    }

    #[test]
    fn centres_on_the_support_boundary_and_nan_queries_are_left_out() {
        // d² = ℓ² exactly (centre 1): outside; NaN: nothing.
        let centers = vec![
            Vector3::new(0.3, 0.4, 0.0),
            Vector3::new(0.0, 0.0, 0.5),
            Vector3::new(0.1, 0.0, 0.0),
        ];
        let coords = Coords::new(&centers, 0..3);
        let mut out = Vec::new();
        let q = Query {
            v: Vector3::zeros(),
            length_scale: 0.5,
            kernel: Kernel::Wendland32,
        };
        coords.scan(0..3, &q, &mut out);
        assert_eq!(bits(&out), bits(&reference(&centers, &q)));
        let kept: Vec<usize> = out.iter().map(|a| a.index).collect();
        assert!(!kept.contains(&1) && kept.contains(&2), "{kept:?}");
        out.clear();
        let nan = Query {
            v: Vector3::new(f64::NAN, 0.0, 0.0),
            ..q
        };
        coords.scan(0..3, &nan, &mut out);
        assert!(out.is_empty());
    }
}
