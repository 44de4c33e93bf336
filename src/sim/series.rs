//! The time series of a run: its columns, defined once — name (SI unit suffix), unit, meaning and
//! how the value is read from a [`Sample`] — and the one writer of the series CSV, which the CLI's
//! `--series` file and the app's CSV export both use ([`SeriesWriter`], [`write_joined`]).
//!
//! `e_norm` is `‖e‖` of the 6-state error (m and m/s mixed, as in SPEC §6.5); `adapt`, `adapt_rot`
//! are 1 when the outer/inner adaptation ran at some step since the previous row; `norm_*` are
//! Frobenius norms of the gains. The SPEC v2 columns follow: the learned disturbance `fhat_n_*`
//! and `fhat_rot_*` of SPEC §23 (with the unit suffix of this table: `fhat_n_x_n`,
//! `fhat_rot_x_nm`) beside the injected one, the delivered thrust and torque and the clamp flags
//! of §21, and `n_centers` (§22).
//!
//! # File layout
//!
//! ```text
//! # rkhs-mrac series: scenario="sine__rkhs_cube", dt_s=0.001, stride=1, controller=rkhs_cube
//! t_s,e_norm,e_rot_norm_radps,r_x_m,…
//! 0,0,0,0,…
//! ```
//!
//! * one comment line: the scenario name (a JSON string), the step `dt_s`, the stride (steps
//!   between rows; per run, `stride=mrac:2 rkhs_cube:4`, when the runs differ) and the controller(s);
//! * the header: `t_s`, then [`RUN_COLUMNS`] per run — bare for a table of one run, prefixed
//!   `<controller>__` (`mrac__e_norm`) when the table holds several;
//! * one row per sample; numbers as [`Number`] (exact round trip, no `-0`); an empty cell where a
//!   run has no sample at that time.
//!
//! Readers: pandas `pd.read_csv(path, comment="#")`; MATLAB `readtable(path, "CommentStyle", "#")`;
//! numpy `np.genfromtxt(path, delimiter=",", names=True, skip_header=1)`.
//!
//! Rows are written one at a time to any [`Write`]r (a `BufWriter` of a file or of stdout): a table
//! is never held in memory.

use super::csv_text::Number;
use super::sample::Sample;
use std::fmt::Write as _;
use std::io::{self, Write};

/// The unit of a column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// Seconds.
    Second,
    /// Metres.
    Meter,
    /// Metres per second.
    MeterPerSecond,
    /// Radians.
    Radian,
    /// Radians per second.
    RadianPerSecond,
    /// Newtons.
    Newton,
    /// Newton metres.
    NewtonMeter,
    /// `‖e‖`, which mixes metres and metres per second (SPEC §6.5).
    MixedError,
    /// 0 or 1.
    Flag,
    /// The Frobenius norm of an adaptive gain (its entries carry different units).
    GainNorm,
    /// A number of things.
    Count,
}

impl Unit {
    /// The unit's symbol (empty for flags and gain norms).
    pub fn symbol(self) -> &'static str {
        match self {
            Self::Second => "s",
            Self::Meter => "m",
            Self::MeterPerSecond => "m/s",
            Self::Radian => "rad",
            Self::RadianPerSecond => "rad/s",
            Self::Newton => "N",
            Self::NewtonMeter => "N·m",
            Self::MixedError => "m, m/s",
            Self::Flag | Self::GainNorm | Self::Count => "",
        }
    }
}

/// One column of the series.
#[derive(Debug, Clone, Copy)]
pub struct Column {
    /// Header name, with the SI unit as a suffix where it has one (`r_x_m`).
    pub name: &'static str,
    /// Unit of the values.
    pub unit: Unit,
    /// What the value is, in words.
    pub meaning: &'static str,
    /// The value of a sample (flags as 0/1).
    pub value: fn(&Sample) -> f64,
}

/// The time column `t_s`, first in every table.
pub const TIME: Column = Column {
    name: "t_s",
    unit: Unit::Second,
    meaning: "time t_k",
    value: |s| s.t_s,
};

const fn col(
    name: &'static str,
    unit: Unit,
    meaning: &'static str,
    value: fn(&Sample) -> f64,
) -> Column {
    Column {
        name,
        unit,
        meaning,
        value,
    }
}

use Unit::*;

/// The columns of one run after the time, in order.
pub const RUN_COLUMNS: &[Column] = &[
    col("e_norm", MixedError, "tracking error ‖e‖", |s| s.e_norm),
    col(
        "e_rot_norm_radps",
        RadianPerSecond,
        "rate error ‖e_ω‖",
        |s| s.e_rot_norm,
    ),
    col("r_x_m", Meter, "position r, x", |s| s.position_m.x),
    col("r_y_m", Meter, "position r, y", |s| s.position_m.y),
    col("r_z_m", Meter, "position r, z", |s| s.position_m.z),
    col("r_ref_x_m", Meter, "reference position r_ref, x", |s| {
        s.reference_position_m.x
    }),
    col("r_ref_y_m", Meter, "reference position r_ref, y", |s| {
        s.reference_position_m.y
    }),
    col("r_ref_z_m", Meter, "reference position r_ref, z", |s| {
        s.reference_position_m.z
    }),
    col("r_user_x_m", Meter, "user position r_u, x", |s| {
        s.user_position_m.x
    }),
    col("r_user_y_m", Meter, "user position r_u, y", |s| {
        s.user_position_m.y
    }),
    col("r_user_z_m", Meter, "user position r_u, z", |s| {
        s.user_position_m.z
    }),
    col("v_x_mps", MeterPerSecond, "velocity v, x", |s| {
        s.velocity_mps.x
    }),
    col("v_y_mps", MeterPerSecond, "velocity v, y", |s| {
        s.velocity_mps.y
    }),
    col("v_z_mps", MeterPerSecond, "velocity v, z", |s| {
        s.velocity_mps.z
    }),
    col(
        "v_ref_x_mps",
        MeterPerSecond,
        "reference velocity v_ref, x",
        |s| s.reference_velocity_mps.x,
    ),
    col(
        "v_ref_y_mps",
        MeterPerSecond,
        "reference velocity v_ref, y",
        |s| s.reference_velocity_mps.y,
    ),
    col(
        "v_ref_z_mps",
        MeterPerSecond,
        "reference velocity v_ref, z",
        |s| s.reference_velocity_mps.z,
    ),
    col(
        "v_user_x_mps",
        MeterPerSecond,
        "user velocity v_u, x",
        |s| s.user_velocity_mps.x,
    ),
    col(
        "v_user_y_mps",
        MeterPerSecond,
        "user velocity v_u, y",
        |s| s.user_velocity_mps.y,
    ),
    col(
        "v_user_z_mps",
        MeterPerSecond,
        "user velocity v_u, z",
        |s| s.user_velocity_mps.z,
    ),
    col("roll_rad", Radian, "roll angle φ", |s| s.euler_rad.x),
    col("pitch_rad", Radian, "pitch angle θ", |s| s.euler_rad.y),
    col("yaw_rad", Radian, "yaw angle ψ", |s| s.euler_rad.z),
    col("omega_x_radps", RadianPerSecond, "body rate ω, x", |s| {
        s.body_rates_radps.x
    }),
    col("omega_y_radps", RadianPerSecond, "body rate ω, y", |s| {
        s.body_rates_radps.y
    }),
    col("omega_z_radps", RadianPerSecond, "body rate ω, z", |s| {
        s.body_rates_radps.z
    }),
    col("thrust_n", Newton, "thrust u1", |s| s.thrust_n),
    col("mu_x_n", Newton, "virtual control μ, x", |s| {
        s.virtual_control_n.x
    }),
    col("mu_y_n", Newton, "virtual control μ, y", |s| {
        s.virtual_control_n.y
    }),
    col("mu_z_n", Newton, "virtual control μ, z", |s| {
        s.virtual_control_n.z
    }),
    col("tau_x_nm", NewtonMeter, "torque τ, x", |s| s.torque_nm.x),
    col("tau_y_nm", NewtonMeter, "torque τ, y", |s| s.torque_nm.y),
    col("tau_z_nm", NewtonMeter, "torque τ, z", |s| s.torque_nm.z),
    col("disturbance_n", Newton, "disturbance waveform f(t)", |s| {
        s.disturbance_n
    }),
    col("adapt", Flag, "outer adaptation on", |s| {
        f64::from(u8::from(s.outer_adapting))
    }),
    col("adapt_rot", Flag, "inner adaptation on", |s| {
        f64::from(u8::from(s.inner_adapting))
    }),
    col("norm_kx", GainNorm, "‖K̂_x‖_F", |s| s.gains.kx),
    col("norm_kr", GainNorm, "‖K̂_r‖_F", |s| s.gains.kr),
    col("norm_theta", GainNorm, "‖Θ̂‖_F", |s| s.gains.theta),
    col("norm_theta_n", GainNorm, "‖Θ̂_N‖_F", |s| {
        s.gains.theta_n
    }),
    col("norm_kx_rot", GainNorm, "‖K̂_x,rot‖_F", |s| {
        s.gains.kx_rot
    }),
    col("norm_kr_rot", GainNorm, "‖K̂_r,rot‖_F", |s| {
        s.gains.kr_rot
    }),
    col("norm_theta_rot", GainNorm, "‖Θ̂_rot‖_F", |s| {
        s.gains.theta_rot
    }),
    col("fhat_n_x_n", Newton, "learned force f̂_N, x", |s| {
        s.learned_force_n.x
    }),
    col("fhat_n_y_n", Newton, "learned force f̂_N, y", |s| {
        s.learned_force_n.y
    }),
    col("fhat_n_z_n", Newton, "learned force f̂_N, z", |s| {
        s.learned_force_n.z
    }),
    col(
        "fhat_rot_x_nm",
        NewtonMeter,
        "learned torque f̂_N,rot, x",
        |s| s.learned_torque_nm.x,
    ),
    col(
        "fhat_rot_y_nm",
        NewtonMeter,
        "learned torque f̂_N,rot, y",
        |s| s.learned_torque_nm.y,
    ),
    col(
        "fhat_rot_z_nm",
        NewtonMeter,
        "learned torque f̂_N,rot, z",
        |s| s.learned_torque_nm.z,
    ),
    col("f_dist_x_n", Newton, "disturbance force F_dist, x", |s| {
        s.disturbance_force_n.x
    }),
    col("f_dist_y_n", Newton, "disturbance force F_dist, y", |s| {
        s.disturbance_force_n.y
    }),
    col("f_dist_z_n", Newton, "disturbance force F_dist, z", |s| {
        s.disturbance_force_n.z
    }),
    col(
        "tau_dist_x_nm",
        NewtonMeter,
        "disturbance torque τ_dist, x",
        |s| s.disturbance_torque_nm.x,
    ),
    col(
        "tau_dist_y_nm",
        NewtonMeter,
        "disturbance torque τ_dist, y",
        |s| s.disturbance_torque_nm.y,
    ),
    col(
        "tau_dist_z_nm",
        NewtonMeter,
        "disturbance torque τ_dist, z",
        |s| s.disturbance_torque_nm.z,
    ),
    col("thrust_applied_n", Newton, "delivered thrust u1_sat", |s| {
        s.thrust_applied_n
    }),
    col(
        "tau_applied_x_nm",
        NewtonMeter,
        "delivered torque τ_sat, x",
        |s| s.torque_applied_nm.x,
    ),
    col(
        "tau_applied_y_nm",
        NewtonMeter,
        "delivered torque τ_sat, y",
        |s| s.torque_applied_nm.y,
    ),
    col(
        "tau_applied_z_nm",
        NewtonMeter,
        "delivered torque τ_sat, z",
        |s| s.torque_applied_nm.z,
    ),
    col("thrust_saturated", Flag, "thrust clamp active", |s| {
        f64::from(u8::from(s.thrust_saturated))
    }),
    col("torque_saturated", Flag, "torque clamp active", |s| {
        f64::from(u8::from(s.torque_saturated))
    }),
    col("n_centers", Count, "kernel centres N", |s| {
        s.n_centers as f64
    }),
    col("norm_theta_n_rot", GainNorm, "‖Θ̂_N,rot‖_F", |s| {
        s.gains.theta_n_rot
    }),
];

/// The columns of a single-run table: [`TIME`], then [`RUN_COLUMNS`].
pub fn columns() -> impl Iterator<Item = &'static Column> {
    std::iter::once(&TIME).chain(RUN_COLUMNS)
}

/// The header names of a single-run table, in order.
pub fn column_names() -> Vec<&'static str> {
    columns().map(|c| c.name).collect()
}

/// One run's part of a series table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunColumns<'a> {
    /// The controller (`rkhs_cube`): the run's column prefix when the table holds several runs.
    pub label: &'a str,
    /// Steps between the run's rows.
    pub stride: u64,
}

/// The header names: `t_s`, then every [`RUN_COLUMNS`] name of every run, prefixed
/// `<label>__` when there is more than one run.
pub fn header_names(runs: &[RunColumns<'_>]) -> Vec<String> {
    let mut names = vec![TIME.name.to_owned()];
    for run in runs {
        names.extend(RUN_COLUMNS.iter().map(|c| match runs.len() {
            1 => c.name.to_owned(),
            _ => format!("{}__{}", run.label, c.name),
        }));
    }
    names
}

/// The comment line, without its line break:
/// `# rkhs-mrac series: scenario="…", dt_s=0.001, stride=1, controller=rkhs_cube`.
pub fn comment_line(scenario_name: &str, dt_s: f64, runs: &[RunColumns<'_>]) -> String {
    // A JSON string: quotes, line breaks and control characters of the name are escaped, so the
    // comment stays one line.
    let name = serde_json::Value::String(scenario_name.to_owned()).to_string();
    let same_stride = runs.windows(2).all(|w| w[0].stride == w[1].stride);
    let stride = match runs {
        [first, ..] if same_stride => first.stride.to_string(),
        _ => runs
            .iter()
            .map(|r| format!("{}:{}", r.label, r.stride))
            .collect::<Vec<_>>()
            .join(" "),
    };
    let labels: Vec<&str> = runs.iter().map(|r| r.label).collect();
    let key = if runs.len() == 1 {
        "controller"
    } else {
        "controllers"
    };
    format!(
        "# rkhs-mrac series: scenario={name}, dt_s={}, stride={stride}, {key}={}",
        Number(dt_s),
        labels.join(" ")
    )
}

/// Writes a series table row by row (see the module documentation for the layout).
#[derive(Debug)]
pub struct SeriesWriter<W: Write> {
    out: W,
    n_runs: usize,
    line: String,
}

impl<W: Write> SeriesWriter<W> {
    /// Writes the comment line and the header of a table of `runs` of the scenario named
    /// `scenario_name`, integrated at `dt_s`.
    pub fn new(
        mut out: W,
        scenario_name: &str,
        dt_s: f64,
        runs: &[RunColumns<'_>],
    ) -> io::Result<Self> {
        let mut head = comment_line(scenario_name, dt_s, runs);
        head.push('\n');
        head.push_str(&header_names(runs).join(","));
        head.push('\n');
        out.write_all(head.as_bytes())?;
        Ok(Self {
            out,
            n_runs: runs.len(),
            line: String::new(),
        })
    }

    /// Writes the row of time `t_s`: for run `i` the cells of `samples[i]`, empty cells where it is
    /// `None` (or missing).
    pub fn row(&mut self, t_s: f64, samples: &[Option<&Sample>]) -> io::Result<()> {
        self.line.clear();
        // Writing to a String cannot fail.
        let _ = write!(self.line, "{}", Number(t_s));
        for i in 0..self.n_runs {
            match samples.get(i).copied().flatten() {
                Some(s) => {
                    for c in RUN_COLUMNS {
                        let _ = write!(self.line, ",{}", Number((c.value)(s)));
                    }
                }
                None => self
                    .line
                    .extend(std::iter::repeat_n(',', RUN_COLUMNS.len())),
            }
        }
        self.line.push('\n');
        self.out.write_all(self.line.as_bytes())
    }

    /// The row of one run's sample (a table of one run).
    pub fn sample(&mut self, sample: &Sample) -> io::Result<()> {
        self.row(sample.t_s, &[Some(sample)])
    }

    /// The destination (e.g. to classify a write error).
    pub fn get_ref(&self) -> &W {
        &self.out
    }

    /// Flushes and returns the destination.
    pub fn finish(mut self) -> io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

/// Writes the recorded samples of several runs as one table, joined on the exact sample time.
///
/// Design: every run of a workbench integrates the same `dt_s` grid from its own `t = 0` and its
/// history keeps the same steps, so in the usual case every row is complete and there is one row
/// per sample. When the histories do not align — a run diverged earlier, or was restarted and has
/// a finer stride than the others — the table has a row for every time any run sampled, and a
/// run without a sample at that time leaves its cells empty (a plain reader sees empty fields, a
/// dataframe reader missing values). One shape for every case keeps the columns the same.
pub fn write_joined<W: Write>(
    out: W,
    scenario_name: &str,
    dt_s: f64,
    runs: &[(RunColumns<'_>, &[Sample])],
) -> io::Result<W> {
    let columns: Vec<RunColumns<'_>> = runs.iter().map(|(c, _)| *c).collect();
    let mut writer = SeriesWriter::new(out, scenario_name, dt_s, &columns)?;
    let mut next = vec![0usize; runs.len()];
    let mut cells: Vec<Option<&Sample>> = Vec::with_capacity(runs.len());
    loop {
        let t = runs
            .iter()
            .zip(&next)
            .filter_map(|((_, h), &i)| h.get(i).map(|s| s.t_s))
            .min_by(f64::total_cmp);
        let Some(t) = t else { break };
        cells.clear();
        for ((_, h), i) in runs.iter().zip(next.iter_mut()) {
            match h.get(*i) {
                Some(s) if s.t_s.total_cmp(&t).is_eq() => {
                    cells.push(Some(s));
                    *i += 1;
                }
                _ => cells.push(None),
            }
        }
        writer.row(t, &cells)?;
    }
    writer.finish()
}
