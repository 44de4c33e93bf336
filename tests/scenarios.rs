//! The 12 default scenarios (3 disturbances × baseline/MRAC/RKHS-cube/RKHS-torus) fly their 40 s:
//! every state finite, thrust positive and near m·g, the thrust inversion well posed
//! (m_est g − μ_z > 0) and the attitude small (SPEC §18: |φ|, |θ| below ≈0.35 rad). The five
//! SPEC v2 examples run to the end (finite, or a reported divergence — never a panic) with the
//! metrics of their extensions. The CLI that runs them is tested in `tests/cli.rs`.

mod common;

use rkhs_mrac::sim::{Metrics, run};

#[test]
fn default_scenarios_fly_the_whole_horizon() {
    for (name, s) in common::default_scenarios() {
        let result = run(s, &name, || 0.0, |_| {}).expect("valid scenario");
        let Metrics::Finite(m) = &result.metrics else {
            panic!("{name} diverged: {:?}", result.metrics);
        };
        assert_eq!(m.n_steps, 40_000, "{name}");
        assert!(
            m.min_thrust_n > 0.8 * 9.81 && m.max_thrust_n < 1.2 * 9.81,
            "{name}: thrust {}..{} N",
            m.min_thrust_n,
            m.max_thrust_n
        );
        assert!(
            m.min_mg_minus_mu_z > 0.0,
            "{name}: m g − μ_z = {}",
            m.min_mg_minus_mu_z
        );
        assert!(
            m.max_abs_roll_rad < 0.4 && m.max_abs_pitch_rad < 0.4,
            "{name}: |φ| {} |θ| {}",
            m.max_abs_roll_rad,
            m.max_abs_pitch_rad
        );
        assert!(m.max_error < 1.0, "{name}: max ‖e‖ = {}", m.max_error);
        assert!(
            m.rms_position_error_user_ss < 0.2,
            "{name}: rms position error {}",
            m.rms_position_error_user_ss
        );
    }
}

#[test]
fn v2_examples_run_to_the_end_with_the_metrics_of_their_extensions() {
    for (name, s) in common::v2_example_scenarios() {
        let (rkhs, inner) = (s.controller.kind.is_rkhs(), s.inner_loop.rkhs.enabled);
        let result = run(s, &name, || 0.0, |_| {}).expect("valid scenario");
        let m = match &result.metrics {
            Metrics::Finite(m) => m,
            Metrics::Diverged(d) => {
                assert!(d.nonfinite_at_s > 0.0 && d.nonfinite_at_s <= 40.0, "{name}");
                assert_eq!(d.n_steps, 40_000, "{name}");
                continue;
            }
        };
        assert_eq!(m.n_steps, 40_000, "{name}");
        assert_eq!(m.kernel.is_some(), rkhs, "{name}: kernel-term metrics");
        assert_eq!(
            m.inner_kernel.is_some(),
            inner,
            "{name}: inner kernel-term metrics"
        );
        if let Some(k) = &m.kernel {
            assert!(k.rms_estimate_error_n.is_finite(), "{name}");
        }
    }
}
