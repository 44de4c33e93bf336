//! Static diagnostics of a centre set over the velocity domain (SPEC §7.5): fill distance, power
//! function, the dead-zone bound `d0` and the Gram spectrum. They do not affect the simulation.
//!
//! They are computed by [`RkhsDiagnosticsBuild`] in bounded items of work — the spectrum by
//! [`SpectrumBuild`]'s columns, then the points of the domain in chunks (power function and fill
//! distance of each chunk), then the centre separation — so a caller without threads can spread
//! them over frames; [`RkhsTerm::diagnostics`] runs the same build to the end.

use super::RkhsTerm;
use super::gram::min_separation;
use super::spectrum::SpectrumBuild;
use crate::limits;
use crate::scenario::DiagnosticsConfig;
use crate::trajectory::Trajectory;
use nalgebra::{DMatrix, Vector3};

/// Fewest centres for which the dense block product of [`RkhsTerm::power_sup`] is considered.
const DENSE_MIN_CENTERS: usize = 64;

/// Points per dense block (`N × 512` doubles: 4 MB at N = 1000).
const DENSE_BLOCK: usize = 512;
use serde::{Deserialize, Serialize};

/// The sampled velocity domain `X` of (7.8).
#[derive(Debug, Clone, PartialEq)]
pub struct VelocityDomain {
    /// Samples `v_u(m T_p / M)`, `m = 0…M−1` [m/s].
    pub curve: Vec<Vector3<f64>>,
    /// `G³` grid points of the box `Ω0` (x index slowest) [m/s].
    pub grid: Vec<Vector3<f64>>,
    /// Component-wise minimum of the curve samples [m/s].
    pub box_lo: Vector3<f64>,
    /// Component-wise maximum of the curve samples [m/s].
    pub box_hi: Vector3<f64>,
}

impl VelocityDomain {
    /// Samples the user velocity curve and the grid of its bounding box (SPEC eq. 7.8).
    pub fn sample(trajectory: &Trajectory, config: &DiagnosticsConfig) -> Self {
        // A validated scenario is within the limits; a configuration built in code is clamped to
        // them rather than allowed to allocate without bound.
        let m = (config.curve_samples.max(1) as usize).min(limits::CURVE_SAMPLES.max_usize());
        let curve: Vec<Vector3<f64>> = trajectory
            .over_one_period(m)
            .take(m)
            .map(|p| p.velocity_mps)
            .collect();
        let first = curve.first().copied().unwrap_or_else(Vector3::zeros);
        let (mut box_lo, mut box_hi) = (first, first);
        for v in &curve {
            box_lo = box_lo.inf(v);
            box_hi = box_hi.sup(v);
        }
        let g = (config.grid_per_axis.max(1) as usize).min(limits::GRID_PER_AXIS.max_usize());
        let axis = |lo: f64, hi: f64, i: usize| {
            if g == 1 {
                lo
            } else {
                lo + i as f64 * (hi - lo) / (g as f64 - 1.0)
            }
        };
        let mut grid = Vec::with_capacity(g * g * g);
        for i in 0..g {
            for j in 0..g {
                for k in 0..g {
                    grid.push(Vector3::new(
                        axis(box_lo.x, box_hi.x, i),
                        axis(box_lo.y, box_hi.y, j),
                        axis(box_lo.z, box_hi.z, k),
                    ));
                }
            }
        }
        Self {
            curve,
            grid,
            box_lo,
            box_hi,
        }
    }
}

/// The RKHS part of the §13 `static` object (field names as in SPEC §13).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RkhsDiagnostics {
    /// `N`.
    pub n_centers: usize,
    /// `cond₂(K) = λ_max/λ_min`.
    pub gram_condition_number: f64,
    /// `λ_min(K)`.
    pub gram_lambda_min: f64,
    /// `λ_max(K)`.
    pub gram_lambda_max: f64,
    /// `min_{i≠j} ‖ξ_i − ξ_j‖` [m/s]; `null` when `N = 1`.
    pub min_center_separation: Option<f64>,
    /// `h_X = max_{x∈X} min_i ‖x − ξ_i‖` (7.9) [m/s].
    pub fill_distance: f64,
    /// The same over the curve samples only [m/s].
    pub fill_distance_curve: f64,
    /// `sup_{x∈X} P_N(x)` (7.10).
    pub power_sup: f64,
    /// The same over the curve samples only.
    pub power_sup_curve: f64,
    /// `d0 = 2 ‖PB‖₂ power_sup / λ_min(Q)` (7.11).
    pub dead_zone_bound_d0: f64,
    /// `Ω0` lower corner [m/s].
    pub domain_box_lo: [f64; 3],
    /// `Ω0` upper corner [m/s].
    pub domain_box_hi: [f64; 3],
}

/// `max_x min_i ‖x − ξ_i‖` over the points (7.9).
pub fn fill_distance<'a>(
    points: impl IntoIterator<Item = &'a Vector3<f64>>,
    centers: &[Vector3<f64>],
) -> f64 {
    points
        .into_iter()
        .map(|x| {
            centers
                .iter()
                .map(|c| (x - c).norm_squared())
                .fold(f64::INFINITY, f64::min)
                .sqrt()
        })
        .fold(0.0, f64::max)
}

/// A plane slice of velocity space for maps of the power function: axes `u`, `w` (0 = v_x,
/// 1 = v_y, 2 = v_z) span it, the remaining axis is fixed at `offset_mps`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneSlice {
    /// Horizontal axis of the map.
    pub u: usize,
    /// Vertical axis of the map.
    pub w: usize,
    /// Value of the third axis on the plane [m/s].
    pub offset_mps: f64,
    /// Lower corner `(u, w)` [m/s].
    pub lo: [f64; 2],
    /// Upper corner `(u, w)` [m/s].
    pub hi: [f64; 2],
    /// Cells along `u` and `w`.
    pub cells: [usize; 2],
}

impl PlaneSlice {
    /// The axis normal to the plane.
    pub fn normal(&self) -> usize {
        3 - self.u - self.w
    }

    /// The velocity at the centre of cell `(i, j)` (i along `u`, j along `w`).
    pub fn cell_center(&self, i: usize, j: usize) -> Vector3<f64> {
        let mut v = Vector3::zeros();
        let at = |k: usize, n: usize| {
            self.lo[k] + (n as f64 + 0.5) * (self.hi[k] - self.lo[k]) / self.cells[k].max(1) as f64
        };
        v[self.u] = at(0, i);
        v[self.w] = at(1, j);
        v[self.normal()] = self.offset_mps;
        v
    }
}

impl RkhsTerm {
    /// `P_N` (7.10) at the cell centres of a plane slice, row by row (row `j` = `w` index, from
    /// `lo` upwards; `i` = `u` index within a row).
    pub fn power_function_slice(&self, slice: &PlaneSlice) -> Vec<f64> {
        let mut active = Vec::new();
        let [nu, nw] = slice.cells;
        let mut out = Vec::with_capacity(nu * nw);
        for j in 0..nw {
            for i in 0..nu {
                let v = slice.cell_center(i, j);
                out.push(self.power_function_squared(&v, &mut active).sqrt());
            }
        }
        out
    }

    /// `sup P_N` over the points (7.10).
    ///
    /// Each point costs `n_active²` through the sparse `k(x)`; when most centres are active at
    /// once (a large cube under a wide kernel) the points are instead taken in blocks and
    /// `K⁻¹ [k(x_1) … k(x_B)]` is one dense matrix product, which is many times faster per
    /// multiply-add (for N = 1000 with every centre active: seconds instead of tens of seconds).
    pub fn power_sup<'a>(&self, points: impl IntoIterator<Item = &'a Vector3<f64>>) -> f64 {
        let points: Vec<&Vector3<f64>> = points.into_iter().collect();
        let mut active = Vec::new();
        let n = self.len();
        let step = (points.len() / 256).max(1);
        let sampled: Vec<usize> = points
            .iter()
            .step_by(step)
            .map(|x| {
                self.kernel_vector_sparse(x, &mut active);
                active.len()
            })
            .collect();
        let mean_active = sampled.iter().sum::<usize>() as f64 / sampled.len().max(1) as f64;
        let p2 = if n >= DENSE_MIN_CENTERS && mean_active > 0.5 * n as f64 {
            self.power_squared_dense(&points)
        } else {
            points
                .iter()
                .map(|x| self.power_function_squared(x, &mut active))
                .fold(0.0, f64::max)
        };
        p2.sqrt()
    }

    /// `max_x P_N(x)²` with `K⁻¹ k(x)` formed for blocks of points by one matrix product.
    fn power_squared_dense(&self, points: &[&Vector3<f64>]) -> f64 {
        let n = self.len();
        let mut active = Vec::new();
        let mut sup = 0.0_f64;
        for block in points.chunks(DENSE_BLOCK) {
            let mut k = DMatrix::<f64>::zeros(n, block.len());
            for (b, x) in block.iter().enumerate() {
                self.kernel_vector_sparse(x, &mut active);
                for a in &active {
                    k[(a.index, b)] = a.value;
                }
            }
            let w = &self.gram().inverse * &k;
            for b in 0..block.len() {
                let quad = k.column(b).dot(&w.column(b));
                sup = sup.max((1.0 - quad).max(0.0));
            }
        }
        sup
    }

    /// All §7.5 diagnostics; `norm_pb = ‖PB‖₂` and `lambda_min_q = λ_min(Q)` come from the outer loop.
    pub fn diagnostics(
        &self,
        domain: &VelocityDomain,
        norm_pb: f64,
        lambda_min_q: f64,
    ) -> RkhsDiagnostics {
        RkhsDiagnosticsBuild::new(self.clone(), domain.clone(), norm_pb, lambda_min_q).run()
    }
}

/// Work units aimed at per chunk of domain points (a chunk is one item).
const CHUNK_UNITS: u64 = 500_000;

/// Where a [`RkhsDiagnosticsBuild`] stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stage {
    /// The Gram spectrum.
    Spectrum,
    /// Points `from..` of the grid, then (index ≥ grid length) of the curve.
    Points(usize),
    /// `min_{i≠j} ‖ξ_i − ξ_j‖`.
    Separation,
    /// Done.
    Done,
}

/// The §7.5 diagnostics of a term over a domain, under construction (see the module doc). It owns
/// a copy of the term, so it can run anywhere while the run it describes flies on.
#[derive(Debug, Clone)]
pub struct RkhsDiagnosticsBuild {
    term: RkhsTerm,
    domain: VelocityDomain,
    norm_pb: f64,
    lambda_min_q: f64,
    /// Made by the first item (its copy of `K` then costs that item, not the constructor).
    spectrum: Option<SpectrumBuild>,
    stage: Stage,
    /// Points per chunk and units per point (from the mean number of active centres).
    chunk: usize,
    point_units: u64,
    power_grid: f64,
    power_curve: f64,
    fill_grid: f64,
    fill_curve: f64,
    separation: Option<f64>,
    done: u64,
}

impl RkhsDiagnosticsBuild {
    /// Starts the diagnostics of `term` over `domain`.
    pub fn new(term: RkhsTerm, domain: VelocityDomain, norm_pb: f64, lambda_min_q: f64) -> Self {
        let n = term.len() as u64;
        // A point costs its k(x) (the active centres, squared through K⁻¹; every centre on the
        // dense path) and its distance to every centre for the fill distance.
        let mut active = Vec::new();
        let points = domain.grid.iter().chain(domain.curve.iter());
        let step = ((domain.grid.len() + domain.curve.len()) / 64).max(1);
        let sampled: Vec<u64> = points
            .step_by(step)
            .map(|x| {
                term.kernel_vector_sparse(x, &mut active);
                active.len() as u64
            })
            .collect();
        let mean = sampled.iter().sum::<u64>() / (sampled.len() as u64).max(1);
        let point_units = (mean * mean).max(1) + n * super::staged::KERNEL_UNITS;
        // At least a few points per chunk, so the dense path keeps a matrix product (a dense
        // chunk at N = 1000 is then ≈ 8·10⁶ units).
        let chunk = ((CHUNK_UNITS / point_units) as usize).clamp(8, DENSE_BLOCK);
        Self {
            spectrum: None,
            term,
            domain,
            norm_pb,
            lambda_min_q,
            stage: Stage::Spectrum,
            chunk,
            point_units,
            power_grid: 0.0,
            power_curve: 0.0,
            fill_grid: 0.0,
            fill_curve: 0.0,
            separation: None,
            done: 0,
        }
    }

    fn n_points(&self) -> usize {
        self.domain.grid.len() + self.domain.curve.len()
    }

    fn separation_units(&self) -> u64 {
        let n = self.term.len() as u64;
        n * n / 2 + 1
    }

    /// Total work (units of about one multiply-add; the points' share is an estimate fixed at
    /// the start, so the count still reaches the total exactly).
    pub fn total_work(&self) -> u64 {
        SpectrumBuild::work_for(self.term.len())
            + self.n_points() as u64 * self.point_units
            + self.separation_units()
    }

    /// Work done so far.
    pub fn work_done(&self) -> u64 {
        self.done
    }

    /// Whether the diagnostics are complete.
    pub fn is_done(&self) -> bool {
        self.stage == Stage::Done
    }

    /// Does whole items until at least `budget` units are spent (at least one, unless done);
    /// returns the units spent. An item is at most one spectrum column (`≈ 2N²` units) or one
    /// chunk of points (`≈` [`CHUNK_UNITS`], or one point where a point costs more).
    pub fn advance(&mut self, budget: u64) -> u64 {
        let start = self.done;
        while !self.is_done() && (self.done == start || self.done - start < budget) {
            self.done += self.item();
        }
        self.done - start
    }

    /// Runs to the end.
    pub fn run(mut self) -> RkhsDiagnostics {
        self.advance(u64::MAX);
        self.finish()
    }

    fn item(&mut self) -> u64 {
        match self.stage {
            Stage::Spectrum => {
                let Some(spectrum) = self.spectrum.as_mut() else {
                    self.spectrum = Some(SpectrumBuild::new(&self.term.gram().matrix));
                    return 0;
                };
                let before = spectrum.work_done();
                spectrum.advance(1);
                if spectrum.is_done() {
                    self.stage = Stage::Points(0);
                }
                spectrum.work_done() - before
            }
            Stage::Points(from) => {
                let (g, total) = (self.domain.grid.len(), self.n_points());
                // A chunk never straddles the grid and the curve: each keeps its own sup.
                let to = if from < g {
                    (from + self.chunk).min(g)
                } else {
                    (from + self.chunk).min(total)
                };
                let centers = self.term.centers();
                if from < g {
                    let pts = &self.domain.grid[from..to];
                    self.power_grid = self.power_grid.max(self.term.power_sup(pts));
                    self.fill_grid = self.fill_grid.max(fill_distance(pts, centers));
                } else {
                    let pts = &self.domain.curve[from - g..to - g];
                    self.power_curve = self.power_curve.max(self.term.power_sup(pts));
                    self.fill_curve = self.fill_curve.max(fill_distance(pts, centers));
                }
                self.stage = if to < total {
                    Stage::Points(to)
                } else {
                    Stage::Separation
                };
                (to - from) as u64 * self.point_units
            }
            Stage::Separation => {
                self.separation = min_separation(self.term.centers());
                self.stage = Stage::Done;
                self.separation_units()
            }
            Stage::Done => 0,
        }
    }

    /// The diagnostics. Panics unless [`RkhsDiagnosticsBuild::is_done`] (a caller's bug).
    pub fn finish(self) -> RkhsDiagnostics {
        assert!(
            self.is_done(),
            "RkhsDiagnosticsBuild::finish before it is done"
        );
        let (lo, hi) = self
            .spectrum
            .as_ref()
            .map_or((f64::NAN, f64::NAN), SpectrumBuild::result);
        let power_sup = self.power_grid.max(self.power_curve);
        RkhsDiagnostics {
            n_centers: self.term.len(),
            gram_condition_number: hi / lo,
            gram_lambda_min: lo,
            gram_lambda_max: hi,
            min_center_separation: self.separation,
            fill_distance: self.fill_grid.max(self.fill_curve),
            fill_distance_curve: self.fill_curve,
            power_sup,
            power_sup_curve: self.power_curve,
            dead_zone_bound_d0: 2.0 * self.norm_pb * power_sup / self.lambda_min_q,
            domain_box_lo: self.domain.box_lo.into(),
            domain_box_hi: self.domain.box_hi.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_loop::ClosedLoop;
    use crate::rkhs::kernel::Kernel;
    use crate::scenario::{ControllerKind, Scenario};

    fn model(n: u32, l: f64, kernel: Kernel) -> ClosedLoop {
        let mut s = Scenario::default();
        s.controller.kind = ControllerKind::RkhsCube;
        s.rkhs.cube.n_per_axis = n;
        s.rkhs.cube.spacing = 0.8 / f64::from(n - 1);
        s.rkhs.length_scale = l;
        s.rkhs.kernel = kernel;
        ClosedLoop::new(&s).expect("valid")
    }

    #[test]
    fn diagnostics_in_slices_equal_those_in_one_go() {
        for (n, l, kernel) in [
            (3, 0.8, Kernel::Wendland31),
            (6, 0.32, Kernel::Wendland32),
            (5, 0.8, Kernel::Gaussian),
        ] {
            let m = model(n, l, kernel);
            let term = m.rkhs().expect("rkhs");
            let domain = VelocityDomain::sample(m.trajectory(), &Default::default());
            let (pb, q) = (m.outer().norm_pb(), m.outer().lambda_min_q());
            let whole = term.diagnostics(&domain, pb, q);
            let mut b = RkhsDiagnosticsBuild::new(term.clone(), domain.clone(), pb, q);
            let (total, mut items) = (b.total_work(), 0);
            while !b.is_done() {
                let before = b.work_done();
                assert!(b.advance(1) > 0);
                assert!(b.work_done() > before && b.work_done() <= total);
                items += 1;
            }
            assert_eq!(b.work_done(), total);
            assert!(items > n.pow(3) as usize, "{items} items");
            assert_eq!(b.finish(), whole, "{kernel:?}");
            // The fill distance and separation are exact maxima and minima: as computed directly.
            let all = domain.grid.iter().chain(domain.curve.iter());
            assert_eq!(whole.fill_distance, fill_distance(all, term.centers()));
            assert_eq!(whole.min_center_separation, min_separation(term.centers()));
            // sup P_N: the same to rounding as over the whole domain at once.
            let sup = term.power_sup(domain.grid.iter().chain(domain.curve.iter()));
            assert!(
                (whole.power_sup - sup).abs() <= 1e-12,
                "{} vs {sup}",
                whole.power_sup
            );
        }
    }
}
