//! A uniform grid over the centres, so the centres within one length scale of a velocity are found
//! without checking all `N` of them (the kernel's compact support, SPEC §7.1).
//!
//! Cells are half a length scale wide (wider when that would make more than 8 cells per centre),
//! so a query visits at most 5 cells per axis, and of those only the columns of cells the sphere
//! of radius `ℓ` reaches, each over the z-cells it reaches: about 2.5× fewer candidates than a
//! 3×3×3 block of cells `ℓ` wide. The grid is stored compressed (one offset per cell) with the
//! centres' coordinates in cell order ([`Coords`]), so each column of cells is one contiguous run
//! that [`Coords::scan`] tests four at a time. Cells are in x-major, z-fastest order, as the cube
//! layout's indices (7.4), so for a cube the runs come in ascending centre index and
//! [`super::RkhsTerm::kernel_vector_sparse`] need not sort them; it checks, and sorts otherwise.
//!
//! The reach of a query is padded by `1e-9` cells: the rounding of the binning and of the query's
//! cell coordinates is below `1e-11` cells (at most `8 N ≤ 16000` cells per axis), so every centre
//! within `ℓ` is visited; the extra ones fail the support test.

use super::scan::Coords;
use nalgebra::Vector3;
use std::ops::Range;

/// Below this many centres a linear scan is as fast as the grid.
pub const MIN_CENTERS_FOR_GRID: usize = 64;

/// Cells per centre at most (the cell width doubles until it fits).
const MAX_CELLS_PER_CENTER: usize = 8;

/// Cells per length scale (before doubling).
const CELLS_PER_LENGTH_SCALE: f64 = 2.0;

/// Slack of a query's reach, in cells (see the module doc).
const PAD_CELLS: f64 = 1e-9;

/// `max(x, 0)` as a compare-and-select (NaN → 0, as `f64::max`), no `fmax` call on wasm.
#[inline]
fn positive_part(x: f64) -> f64 {
    if x > 0.0 { x } else { 0.0 }
}

/// The centres binned into cells.
#[derive(Debug, Clone)]
pub struct CenterGrid {
    origin: Vector3<f64>,
    cell: f64,
    dims: [usize; 3],
    /// `starts[c]..starts[c + 1]` indexes `coords` for cell `c`.
    starts: Vec<u32>,
    /// The centres in cell order (by index within a cell).
    coords: Coords,
}

impl CenterGrid {
    /// Bins the centres into cells of `ℓ/2` (or wider, see [`MAX_CELLS_PER_CENTER`]); `None` if
    /// a grid would not pay off: too few centres, or a kernel so wide that every query would
    /// visit every cell.
    pub fn new(centers: &[Vector3<f64>], length_scale: f64) -> Option<Self> {
        if centers.len() < MIN_CENTERS_FOR_GRID || length_scale.is_nan() || length_scale <= 0.0 {
            return None;
        }
        let mut lo = centers[0];
        let mut hi = centers[0];
        for c in centers {
            lo = lo.inf(c);
            hi = hi.sup(c);
        }
        let extent = hi - lo;
        // Finite corners can still be an infinite extent apart (±1e300).
        if !(lo
            .iter()
            .chain(hi.iter())
            .chain(extent.iter())
            .all(|x| x.is_finite()))
        {
            return None;
        }
        let mut cell = length_scale / CELLS_PER_LENGTH_SCALE;
        // Counted in f64 until they fit: an extent of 1e300 cells of ℓ = 1e-300 must not wrap
        // a usize. The loop ends: `cell` doubles until the cells number at most 8 N (at worst
        // after some 2000 doublings, when each dimension is one cell).
        let max_cells = (MAX_CELLS_PER_CENTER * centers.len()) as f64;
        let dims = loop {
            let dims = [0, 1, 2].map(|k| (extent[k] / cell).floor() + 1.0);
            if dims.iter().product::<f64>() <= max_cells {
                break dims.map(|d| d as usize);
            }
            cell *= 2.0;
        };
        // A query spans up to `2 ℓ/cell + 1` cells per axis.
        let span = 2.0 * (length_scale / cell) + 1.0;
        if dims.iter().all(|&d| d as f64 <= span) {
            // Every query would visit every cell: the grid cannot prune anything.
            return None;
        }
        let mut grid = Self {
            origin: lo,
            cell,
            dims,
            starts: Vec::new(),
            coords: Coords::new(centers, []),
        };
        let n_cells = dims.iter().product::<usize>();
        let cell_of: Vec<usize> = centers
            .iter()
            .map(|c| grid.flat(grid.coords(c).map(|x| x as usize)))
            .collect();
        let mut counts = vec![0u32; n_cells + 1];
        for &c in &cell_of {
            counts[c + 1] += 1;
        }
        for i in 0..n_cells {
            counts[i + 1] += counts[i];
        }
        let mut fill = counts.clone();
        let mut indices = vec![0u32; centers.len()];
        // Centres are visited in index order, so each cell's list is sorted.
        for (i, &c) in cell_of.iter().enumerate() {
            indices[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        grid.starts = counts;
        grid.coords = Coords::new(centers, indices);
        Some(grid)
    }

    /// Cell coordinates of a point, clamped to the grid.
    fn coords(&self, p: &Vector3<f64>) -> [i64; 3] {
        [0, 1, 2].map(|k| {
            let x = positive_part(((p[k] - self.origin[k]) / self.cell).floor());
            (x as i64).min(self.dims[k] as i64 - 1)
        })
    }

    fn flat(&self, c: [usize; 3]) -> usize {
        (c[0] * self.dims[1] + c[1]) * self.dims[2] + c[2]
    }

    /// The centres' coordinates in cell order (what [`CenterGrid::for_each_run`] indexes).
    pub fn centers(&self) -> &Coords {
        &self.coords
    }

    /// The cells `floor(rel − r) ..= floor(rel + r)` along axis `k` that exist, for the cell
    /// coordinate `rel` of a query and a reach `r` in cells (`None` if none does). Truncation
    /// instead of `floor` (no libm call natively, where `floor` needs SSE4.1): the low end is
    /// clamped at 0, where truncation is `floor`, and a truncated high end is `≥ floor`, so the
    /// span holds every cell the exact one holds (at most one more, which the support test
    /// then rejects).
    #[inline]
    fn span(&self, k: usize, rel: f64, r: f64) -> Option<Range<usize>> {
        let hi = rel + r;
        if hi.is_nan() || hi < 0.0 {
            return None;
        }
        let lo = positive_part(rel - r) as usize;
        // `as usize` saturates; the cast of a value in [0, 2⁶⁴) truncates.
        let hi = (hi as usize).min(self.dims[k] - 1);
        (lo <= hi).then(|| lo..hi + 1)
    }

    /// Calls `f` with runs (ranges into [`CenterGrid::centers`]) that together hold every centre
    /// within `length_scale` of `v` (each centre at most once): one run per column of cells
    /// `(x, y)` the ball reaches, over the z-cells it reaches there. Nothing for a NaN `v`.
    #[inline]
    pub fn for_each_run(
        &self,
        v: &Vector3<f64>,
        length_scale: f64,
        mut f: impl FnMut(Range<usize>),
    ) {
        let reach = length_scale / self.cell + PAD_CELLS;
        let rel = [0, 1, 2].map(|k| (v[k] - self.origin[k]) / self.cell);
        // Outside the grid by more than the reach (or NaN): nothing can be within ℓ.
        for (&r, &d) in rel.iter().zip(&self.dims) {
            if !(r >= -reach && r < d as f64 + reach) {
                return;
            }
        }
        // Distance (in cells) from the query to cell `c` along axis `k`.
        let gap = |k: usize, c: usize| {
            let below = c as f64 - rel[k];
            let above = rel[k] - (c + 1) as f64;
            positive_part(if below > above { below } else { above })
        };
        let (Some(xs), Some(ys)) = (self.span(0, rel[0], reach), self.span(1, rel[1], reach))
        else {
            return;
        };
        let reach2 = reach * reach;
        for i in xs {
            let gx = gap(0, i);
            let gx2 = gx * gx;
            for j in ys.clone() {
                let gy = gap(1, j);
                let left = reach2 - (gx2 + gy * gy);
                if left.is_nan() || left <= 0.0 {
                    continue;
                }
                let Some(zs) = self.span(2, rel[2], left.sqrt() + PAD_CELLS) else {
                    continue;
                };
                // Cells along z are contiguous: one run per (i, j).
                let a = self.starts[self.flat([i, j, zs.start])] as usize;
                let b = self.starts[self.flat([i, j, zs.end - 1]) + 1] as usize;
                if a < b {
                    f(a..b);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rnd(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// The centre indices of every run for `v`, in run order.
    fn candidates(grid: &CenterGrid, v: &Vector3<f64>, ell: f64) -> Vec<usize> {
        let mut out = Vec::new();
        grid.for_each_run(v, ell, |run| {
            assert!(!run.is_empty());
            out.extend(grid.centers().indices()[run].iter().map(|&i| i as usize));
        });
        out
    }

    fn assert_covers(centers: &[Vector3<f64>], grid: &CenterGrid, v: &Vector3<f64>, ell: f64) {
        let out = candidates(grid, v, ell);
        let mut sorted = out.clone();
        sorted.sort_unstable();
        assert!(sorted.windows(2).all(|w| w[0] < w[1]), "no duplicates");
        for (i, c) in centers.iter().enumerate() {
            if (v - c).norm_squared() < ell * ell {
                assert!(
                    sorted.binary_search(&i).is_ok(),
                    "centre {i} missed at {v:?}"
                );
            }
        }
    }

    #[test]
    fn candidates_cover_every_centre_within_one_length_scale() {
        let mut seed = 3u64;
        let centers: Vec<Vector3<f64>> = (0..500)
            .map(|_| {
                let (x, y, z) = (rnd(&mut seed), rnd(&mut seed), rnd(&mut seed));
                Vector3::new(x, y, 0.5 * z)
            })
            .collect();
        for ell in [0.15, 0.4, 0.6] {
            let grid = CenterGrid::new(&centers, ell).expect("enough centres");
            for _ in 0..2000 {
                let (x, y, z) = (rnd(&mut seed), rnd(&mut seed), rnd(&mut seed));
                let v = Vector3::new(1.3 * x, 1.3 * y, 0.8 * z);
                assert_covers(&centers, &grid, &v, ell);
            }
            // A NaN query, and one far outside: nothing.
            assert!(candidates(&grid, &Vector3::new(f64::NAN, 0.0, 0.0), ell).is_empty());
            assert!(candidates(&grid, &Vector3::new(0.0, 9.0, 0.0), ell).is_empty());
        }
    }

    #[test]
    fn half_length_scale_cells_visit_fewer_candidates_than_a_three_cell_block() {
        // Cube N = 1000 with ℓ = 2 × spacing: one centre per cell of ℓ/2.
        let s = 0.8 / 9.0;
        let centers: Vec<Vector3<f64>> = (0..1000)
            .map(|i| Vector3::new((i / 100) as f64, (i / 10 % 10) as f64, (i % 10) as f64) * s)
            .collect();
        let ell = 2.0 * s;
        let grid = CenterGrid::new(&centers, ell).expect("a grid");
        assert_eq!(grid.dims, [10, 10, 10]);
        let v = Vector3::new(0.41, 0.37, 0.44);
        let n = candidates(&grid, &v, ell).len();
        // 3×3×3 cells of width ℓ hold 6³ = 216 lattice points here; the ball holds ≈ 33.
        let inside = centers.iter().filter(|c| (v - *c).norm() < ell).count();
        assert!(
            n < 216 / 2 && n >= inside,
            "{n} candidates, {inside} inside"
        );
    }

    #[test]
    fn lattice_centres_on_cell_boundaries_and_queries_on_them_are_covered() {
        // Spacing = ℓ/2 = the cell width: every centre sits on a cell boundary (up to the
        // rounding of its binning), and queries at centres, midpoints and one ulp off them.
        let s = 0.1;
        let n = 8;
        let centers: Vec<Vector3<f64>> = (0..n * n * n)
            .map(|i| Vector3::new((i / (n * n)) as f64, (i / n % n) as f64, (i % n) as f64) * s)
            .collect();
        let ell = 2.0 * s;
        let grid = CenterGrid::new(&centers, ell).expect("a grid");
        let offsets = [0.0, 0.5 * s, 2.0 * s, -f64::EPSILON, f64::EPSILON, 1e-17];
        for c in centers.iter().step_by(7) {
            for &dx in &offsets {
                for &dz in &offsets {
                    assert_covers(&centers, &grid, &(c + Vector3::new(dx, 0.0, dz)), ell);
                    assert_covers(&centers, &grid, &(c + Vector3::new(dz, dx, 2.0 * s)), ell);
                }
            }
        }
    }

    #[test]
    fn cube_runs_come_in_ascending_index() {
        let s = 0.8 / 6.0;
        let centers: Vec<Vector3<f64>> = (0..343)
            .map(|i| Vector3::new((i / 49) as f64, (i / 7 % 7) as f64, (i % 7) as f64) * s)
            .collect();
        let grid = CenterGrid::new(&centers, 2.0 * s).expect("a grid");
        let mut seed = 5u64;
        for _ in 0..500 {
            let v = Vector3::new(rnd(&mut seed), rnd(&mut seed), rnd(&mut seed)) * 0.5
                + Vector3::repeat(0.4);
            let out = candidates(&grid, &v, 2.0 * s);
            assert!(out.windows(2).all(|w| w[0] < w[1]), "{out:?}");
        }
    }

    #[test]
    fn no_grid_when_every_query_would_visit_every_cell() {
        let centers: Vec<Vector3<f64>> = (0..100)
            .map(|i| Vector3::new(i as f64 * 0.01, 0.0, 0.0))
            .collect();
        assert!(CenterGrid::new(&centers, 1.0).is_none());
        assert!(CenterGrid::new(&centers[..63], 0.01).is_none());
        assert!(CenterGrid::new(&centers, 0.01).is_some());
    }
}
