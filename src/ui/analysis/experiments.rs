//! The experiments of the Analysis tab — the thesis's chapter-5 figures, each a shipped sweep file
//! under `sweeps/` — what the tab shows of a point's result ([`Metric`], [`Outcome`]), and the
//! one function that turns points and outcomes into curves ([`curves`]), whether the outcomes come
//! from a live sweep or from the shipped results (`assets/analysis/`, [`super::shipped`]).

use crate::egui::Color32;
use crate::sim::scenario::DisturbanceKind;
use crate::sim::sweep::{SweepPoint, SweepSpec};
use crate::sim::{RunResult, ScenarioError};
use crate::ui::{labels, theme};
use serde_json::Value;

/// Horizon of a quick sweep [s] (a full one uses the files' 40 s, as the CLI does).
pub const QUICK_HORIZON_S: f64 = 10.0;

/// The experiments offered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Experiment {
    /// `sweeps/cube_size.json`: SSE against the fill distance of the cube (Fig. 5.52).
    FillDistance,
    /// `sweeps/run_time_vs_centers.json`: normalized run time against `N` (Figs. 5.49–5.50).
    RunTime,
    /// `sweeps/dead_zone.json`: SSE against the dead-zone width, MRAC vs RKHS.
    DeadZone,
    /// `sweeps/v2_growth_threshold.json`: SSE against the growth threshold P̄ (SPEC §22), growing
    /// from the cube or from one centre.
    GrowthThreshold,
    /// `sweeps/v2_inner_rkhs.json`: the rotational SSE against the inner dead zone, per inner
    /// RKHS rate γ_N,rot (SPEC §20; γ_N,rot = 0 is plain MRAC).
    InnerRkhs,
}

/// The shipped sweep file of an experiment and its shipped results, built in (the web app has no
/// file system): `(sweep file name, its text, shipped results file name, their text)`.
type Files = (&'static str, &'static str, &'static str, &'static str);

/// `sweeps/<stem>.json` and `assets/analysis/<stem>.csv`, built in.
macro_rules! files {
    ($stem:literal) => {
        (
            concat!($stem, ".json"),
            include_str!(concat!("../../../sweeps/", $stem, ".json")),
            concat!($stem, ".csv"),
            include_str!(concat!("../../../assets/analysis/", $stem, ".csv")),
        )
    };
}

impl Experiment {
    /// All, in menu order.
    pub const ALL: [Self; 5] = [
        Self::FillDistance,
        Self::RunTime,
        Self::DeadZone,
        Self::GrowthThreshold,
        Self::InnerRkhs,
    ];

    /// Menu label.
    pub fn label(self) -> &'static str {
        match self {
            Self::FillDistance => "Steady-state error vs fill distance (cube size)",
            Self::RunTime => "Run time vs number of centres",
            Self::DeadZone => "Steady-state error vs dead-zone width",
            Self::GrowthThreshold => "Steady-state error vs growth threshold (§22)",
            Self::InnerRkhs => "Rotational error vs inner dead zone, inner RKHS (§20)",
        }
    }

    fn files(self) -> Files {
        match self {
            Self::FillDistance => files!("cube_size"),
            Self::RunTime => files!("run_time_vs_centers"),
            Self::DeadZone => files!("dead_zone"),
            Self::GrowthThreshold => files!("v2_growth_threshold"),
            Self::InnerRkhs => files!("v2_inner_rkhs"),
        }
    }

    /// The shipped sweep file's name in `sweeps/` (e.g. `cube_size.json`).
    pub fn sweep_file(self) -> &'static str {
        self.files().0
    }

    /// The shipped results' file name in `assets/analysis/` (e.g. `cube_size.csv`).
    pub fn shipped_file(self) -> &'static str {
        self.files().2
    }

    /// The shipped results, as built in.
    pub fn shipped_text(self) -> &'static str {
        self.files().3
    }

    /// The metrics the tab plots and tabulates for this experiment, besides `finite` and
    /// `nonfinite_at_s` — also the columns of its shipped results ([`Metric::column`]).
    pub fn metrics(self) -> &'static [Metric] {
        use Metric::*;
        match self {
            Self::FillDistance => &[SteadyStateError, FillDistance, NCenters],
            Self::RunTime => &[NCenters, FillDistance, SteadyStateError, NormalizedRunTime],
            Self::DeadZone => &[SteadyStateError],
            Self::GrowthThreshold => &[SteadyStateError, NCentersFinal],
            Self::InnerRkhs => &[SteadyStateErrorRot],
        }
    }

    /// The sweep, with the horizon shortened when `quick`.
    pub fn spec(self, quick: bool) -> Result<SweepSpec, ScenarioError> {
        let spec = SweepSpec::from_json_with(self.files().1, embedded_scenario)?;
        if !quick {
            return Ok(spec);
        }
        let mut overrides = spec.overrides().to_vec();
        overrides.retain(|(p, _)| p != "horizon_s");
        overrides.push(("horizon_s".to_owned(), Value::from(QUICK_HORIZON_S)));
        SweepSpec::from_parts(
            spec.name(),
            spec.description(),
            spec.base().clone(),
            overrides,
            spec.axes().to_vec(),
        )
    }

    /// The axis labels of the plot: `(x, y)`.
    pub fn axis_labels(self) -> (&'static str, &'static str) {
        match self {
            Self::FillDistance => ("fill distance h_X [m/s]", "steady-state ‖e‖"),
            Self::RunTime => (
                "number of centres N",
                "normalized run time (wall / simulated)",
            ),
            Self::DeadZone => ("dead-zone width d", "steady-state ‖e‖"),
            Self::GrowthThreshold => ("growth threshold P̄ (power function)", "steady-state ‖e‖"),
            Self::InnerRkhs => ("inner dead zone d_rot", "steady-state ‖e_ω‖ [rad/s]"),
        }
    }
}

/// The base scenario the shipped sweeps name (`../scenarios/sine__rkhs_cube.json`), built in so
/// the web app needs no file system.
fn embedded_scenario(path: &str) -> Result<String, String> {
    if path.ends_with("scenarios/sine__rkhs_cube.json") {
        Ok(include_str!("../../../scenarios/sine__rkhs_cube.json").to_owned())
    } else {
        Err(format!("{path} is not the scenario built into the app"))
    }
}

/// A number of a point's result that an experiment shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Metric {
    /// `steady_state_error` (SPEC §13): mean ‖e‖ over the last 10 s.
    SteadyStateError,
    /// `steady_state_error_rot` (SPEC §13, §20): mean ‖e_ω‖ over the last 10 s [rad/s].
    SteadyStateErrorRot,
    /// `fill_distance` of the centres (SPEC §7.5) [m/s]; RKHS controllers only.
    FillDistance,
    /// `n_centers` at the start (SPEC §7.5); RKHS controllers only.
    NCenters,
    /// `n_centers_final` (SPEC §22): the centres at the end, after online growth.
    NCentersFinal,
    /// `normalized_run_time` (SPEC §13): wall time of the integration per simulated second.
    NormalizedRunTime,
}

impl Metric {
    /// All, in the order of [`Outcome::values`].
    pub const ALL: [Self; 6] = [
        Self::SteadyStateError,
        Self::SteadyStateErrorRot,
        Self::FillDistance,
        Self::NCenters,
        Self::NCentersFinal,
        Self::NormalizedRunTime,
    ];

    /// Its column in `summary.csv` (docs/sweeps.md), and in the shipped results.
    pub fn column(self) -> &'static str {
        match self {
            Self::SteadyStateError => "steady_state_error_si",
            Self::SteadyStateErrorRot => "steady_state_error_rot_radps",
            Self::FillDistance => "fill_distance_mps",
            Self::NCenters => "n_centers_1",
            Self::NCentersFinal => "n_centers_final_1",
            Self::NormalizedRunTime => "normalized_run_time_1",
        }
    }

    /// Its heading in the results table.
    pub fn heading(self) -> &'static str {
        match self {
            Self::SteadyStateError => "steady-state ‖e‖",
            Self::SteadyStateErrorRot => "steady-state ‖e_ω‖",
            Self::FillDistance => "fill distance",
            Self::NCenters => "N",
            Self::NCentersFinal => "N at the end",
            Self::NormalizedRunTime => "normalized run time",
        }
    }

    /// Whether it measures the machine, not the code (the run time): the tab says where a shipped
    /// one was measured, and the shipped-results test does not compare it.
    pub fn is_machine_dependent(self) -> bool {
        self == Self::NormalizedRunTime
    }

    /// Its value in the results table.
    pub fn text(self, value: f64) -> String {
        match self {
            Self::SteadyStateError | Self::SteadyStateErrorRot => format!("{value:.5}"),
            Self::FillDistance => format!("{value:.4}"),
            Self::NCenters | Self::NCentersFinal => format!("{value}"),
            Self::NormalizedRunTime => format!("{value:.2e}"),
        }
    }

    /// Its value in a run's result: `None` exactly where `summary.csv` leaves the cell empty (a
    /// diverged run's error metrics, the RKHS diagnostics of MRAC; docs/sweeps.md).
    fn of(self, r: &RunResult) -> Option<f64> {
        let finite = r.metrics.finite();
        let rkhs = r.static_diagnostics.rkhs.as_ref();
        match self {
            Self::SteadyStateError => finite.map(|m| m.steady_state_error),
            Self::SteadyStateErrorRot => finite.map(|m| m.steady_state_error_rot),
            Self::FillDistance => rkhs.map(|d| d.fill_distance),
            Self::NCenters => rkhs.map(|d| d.n_centers as f64),
            Self::NCentersFinal => finite
                .and_then(|m| m.kernel.as_ref())
                .map(|k| k.n_centers_final as f64),
            Self::NormalizedRunTime => match &r.metrics {
                crate::sim::Metrics::Finite(m) => m.normalized_run_time,
                crate::sim::Metrics::Diverged(m) => m.normalized_run_time,
            },
        }
    }
}

/// What the tab shows of one point's result, from a live run or from the shipped results.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Outcome {
    /// `None` for a finite run; the time of the first non-finite sample of a diverged one [s].
    pub diverged_at_s: Option<f64>,
    /// One value per [`Metric::ALL`], `None` where there is none (or it was not shipped).
    pub values: [Option<f64>; Metric::ALL.len()],
}

impl Outcome {
    /// The outcome of a run's result.
    pub fn of_result(r: &RunResult) -> Self {
        Self {
            diverged_at_s: match &r.metrics {
                crate::sim::Metrics::Finite(_) => None,
                crate::sim::Metrics::Diverged(m) => Some(m.nonfinite_at_s),
            },
            values: Metric::ALL.map(|m| m.of(r)),
        }
    }

    /// The value of `metric`.
    pub fn get(&self, metric: Metric) -> Option<f64> {
        Metric::ALL
            .iter()
            .position(|&m| m == metric)
            .and_then(|i| self.values[i])
    }

    /// Sets the value of `metric`.
    pub fn set(&mut self, metric: Metric, value: Option<f64>) {
        if let Some(i) = Metric::ALL.iter().position(|&m| m == metric) {
            self.values[i] = value;
        }
    }
}

/// A plotted series: `(name, colour, points [x, y] sorted by x)`.
pub type Curve = (String, Color32, Vec<[f64; 2]>);

/// The plotted series of an experiment's points and their outcomes (`outcomes[i]` is of
/// `points[i]`; finite runs only — diverged ones are in the table). Live and shipped results are
/// drawn by this one function.
pub fn curves(experiment: Experiment, points: &[SweepPoint], outcomes: &[Outcome]) -> Vec<Curve> {
    let mut out: Vec<Curve> = Vec::new();
    for (point, o) in points.iter().zip(outcomes) {
        if o.diverged_at_s.is_some() {
            continue;
        }
        let s = &point.scenario;
        let sse = o.get(Metric::SteadyStateError);
        let (name, color, x, y) = match experiment {
            Experiment::FillDistance => (
                format!(
                    "{}, d = {}",
                    s.disturbance.kind.as_str(),
                    s.outer_loop.dead_zone
                ),
                theme::disturbance_color(s.disturbance.kind)
                    .gamma_multiply(dead_zone_shade(s.outer_loop.dead_zone)),
                o.get(Metric::FillDistance),
                sse,
            ),
            Experiment::RunTime => (
                s.controller.kind.as_str().to_owned(),
                theme::controller_color(s.controller.kind),
                Some(o.get(Metric::NCenters).unwrap_or(0.0)),
                o.get(Metric::NormalizedRunTime),
            ),
            Experiment::DeadZone => (
                format!(
                    "{}, {}",
                    labels::controller_label(s.controller.kind),
                    s.disturbance.kind.as_str()
                ),
                theme::controller_color(s.controller.kind).gamma_multiply(
                    match s.disturbance.kind {
                        DisturbanceKind::Square => 0.55,
                        DisturbanceKind::Triangle => 0.8,
                        _ => 1.0,
                    },
                ),
                Some(s.outer_loop.dead_zone),
                sse,
            ),
            Experiment::GrowthThreshold => (
                format!(
                    "{}, d = {}",
                    labels::controller_label(s.controller.kind),
                    s.outer_loop.dead_zone
                ),
                theme::controller_color(s.controller.kind)
                    .gamma_multiply(dead_zone_shade(s.outer_loop.dead_zone)),
                Some(s.rkhs.growth.power_threshold),
                sse,
            ),
            Experiment::InnerRkhs => {
                let gamma = s.inner_loop.rkhs.gamma;
                (
                    format!("γ_N,rot = {gamma}, {}", s.disturbance.kind.as_str()),
                    // Brighter for a faster inner rate (0, 1e2, 1e3, 1e4 in the shipped file).
                    theme::disturbance_color(s.disturbance.kind)
                        .gamma_multiply((0.4 + 0.15 * (gamma.max(1.0).log10())).min(1.0) as f32),
                    Some(s.inner_loop.dead_zone),
                    o.get(Metric::SteadyStateErrorRot),
                )
            }
        };
        let (Some(x), Some(y)) = (x, y) else { continue };
        match out.iter_mut().find(|(n, _, _)| *n == name) {
            Some((_, _, pts)) => pts.push([x, y]),
            None => out.push((name, color, vec![[x, y]])),
        }
    }
    for (_, _, pts) in &mut out {
        pts.sort_by(|a, b| a[0].total_cmp(&b[0]));
    }
    out
}

/// How bright a curve of dead-zone width `d` is drawn: the thesis's d = 0.2 full, a narrow one dimmer.
fn dead_zone_shade(d: f64) -> f32 {
    if d >= 0.1 { 1.0 } else { 0.6 }
}
