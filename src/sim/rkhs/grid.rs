//! A uniform grid over the centres, so the centres within one length scale of a velocity are found
//! without checking all `N` of them (the kernel's compact support, SPEC §7.1).
//!
//! Cells are at least `ℓ` wide, so every centre within `ℓ` of `v` lies in the 3×3×3 block of cells
//! around `v`'s cell. The grid is stored compressed (centre indices sorted by cell, one offset per
//! cell). Callers sort the candidates by index so that sums over the active centres run in the
//! same order as a linear scan: results are bit-identical with or without the grid.

use nalgebra::Vector3;

/// Below this many centres a linear scan is as fast as the grid.
pub const MIN_CENTERS_FOR_GRID: usize = 64;

/// Cells per centre at most (the cell width doubles until it fits).
const MAX_CELLS_PER_CENTER: usize = 8;

/// The centres binned into cells.
#[derive(Debug, Clone)]
pub struct CenterGrid {
    origin: Vector3<f64>,
    cell: f64,
    dims: [usize; 3],
    /// `starts[c]..starts[c + 1]` indexes `indices` for cell `c`.
    starts: Vec<u32>,
    indices: Vec<u32>,
}

impl CenterGrid {
    /// Bins the centres into cells at least `length_scale` wide; `None` if a grid would not pay
    /// off: too few centres, or a kernel so wide that the 3×3×3 block always covers every cell.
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
        let mut cell = length_scale;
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
        if dims.iter().all(|&d| d <= 3) {
            // Every query would visit every cell: the grid cannot prune anything.
            return None;
        }
        let mut grid = Self {
            origin: lo,
            cell,
            dims,
            starts: Vec::new(),
            indices: Vec::new(),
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
        grid.indices = indices;
        Some(grid)
    }

    /// Cell coordinates of a point, clamped to the grid.
    fn coords(&self, p: &Vector3<f64>) -> [i64; 3] {
        [0, 1, 2].map(|k| {
            let x = ((p[k] - self.origin[k]) / self.cell).floor();
            // `x.max(0.0)` as a select (NaN → 0 either way), no `fmax` call on wasm.
            let x = if x > 0.0 { x } else { 0.0 };
            (x as i64).min(self.dims[k] as i64 - 1)
        })
    }

    fn flat(&self, c: [usize; 3]) -> usize {
        (c[0] * self.dims[1] + c[1]) * self.dims[2] + c[2]
    }

    /// Calls `f` with the index of every centre that may lie within one length scale of `v`
    /// (each once, in no particular order).
    pub fn for_each_candidate(&self, v: &Vector3<f64>, mut f: impl FnMut(usize)) {
        // Outside the grid by more than a cell: nothing can be within ℓ ≤ cell.
        for k in 0..3 {
            let rel = (v[k] - self.origin[k]) / self.cell;
            if !(rel >= -1.0 && rel < self.dims[k] as f64 + 1.0) {
                return;
            }
        }
        let c = self.coords(v);
        let range = |k: usize| {
            let lo = (c[k] - 1).max(0) as usize;
            let hi = ((c[k] + 1) as usize).min(self.dims[k] - 1);
            lo..=hi
        };
        for i in range(0) {
            for j in range(1) {
                // Cells along z are contiguous: one slice per (i, j).
                let zr = range(2);
                let a = self.starts[self.flat([i, j, *zr.start()])] as usize;
                let b = self.starts[self.flat([i, j, *zr.end()]) + 1] as usize;
                for &i in &self.indices[a..b] {
                    f(i as usize);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn candidates_cover_every_centre_within_one_length_scale() {
        let mut seed = 3u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let centers: Vec<Vector3<f64>> = (0..500)
            .map(|_| Vector3::new(rnd(), rnd(), 0.5 * rnd()))
            .collect();
        let ell = 0.15;
        let grid = CenterGrid::new(&centers, ell).expect("enough centres");
        for _ in 0..2000 {
            let v = Vector3::new(1.3 * rnd(), 1.3 * rnd(), 0.8 * rnd());
            let mut out = Vec::new();
            grid.for_each_candidate(&v, |i| out.push(i));
            out.sort_unstable();
            assert!(out.windows(2).all(|w| w[0] < w[1]), "no duplicates");
            for (i, c) in centers.iter().enumerate() {
                if (v - c).norm() < ell {
                    assert!(out.contains(&i), "centre {i} missed at {v:?}");
                }
            }
        }
    }
}
