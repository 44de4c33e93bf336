//! The scenario blocks of SPEC Part II (`rkhs.kernel`, `rkhs.growth`, `inner_loop.rkhs`,
//! `actuators`): every field optional with its default, unknown fields refused, `null` meaning
//! unbounded, and each validation rule of §19–§22 refused with a message that starts with the
//! field path — the user's only way to find the typo in a hand-edited file.

mod common;

use rkhs_mrac::sim::Scenario;
use rkhs_mrac::sim::rkhs::kernel::Kernel;

fn error_of(json: &str) -> String {
    match Scenario::from_json(json) {
        Ok(_) => panic!("accepted an invalid scenario: {json}"),
        Err(e) => e.to_string(),
    }
}

fn assert_refused(json: &str, prefix: &str) {
    let e = error_of(json);
    assert!(
        e.starts_with(prefix),
        "{json}\n  gave: {e}\n  want: {prefix}…"
    );
}

#[test]
fn the_v2_blocks_default_to_off() {
    let s = Scenario::default();
    assert_eq!(s.rkhs.kernel, Kernel::Wendland31);
    let g = &s.rkhs.growth;
    assert_eq!(
        (
            g.enabled,
            g.power_threshold,
            g.max_centers,
            g.min_interval_s
        ),
        (false, 0.5, 200, 0.05)
    );
    let r = &s.inner_loop.rkhs;
    assert_eq!(
        (r.enabled, r.gamma, r.length_scale, r.kernel),
        (false, 1e3, 0.5, Kernel::Wendland31)
    );
    assert_eq!(
        (r.cube.n_per_axis, r.cube.spacing, r.cube.center),
        (3, 0.25, [0.0; 3])
    );
    let a = &s.actuators;
    assert!(a.is_unbounded() && !a.hedging);
    assert_eq!(s.n_centers_rot(), 0);
}

#[test]
fn partial_blocks_take_their_own_defaults() {
    // The inner cube's defaults are the body-rate ones (0.25 rad/s), not the outer cube's.
    let s = Scenario::from_json(
        r#"{"inner_loop": {"rkhs": {"enabled": true, "cube": {"n_per_axis": 4}}}}"#,
    )
    .expect("valid");
    assert_eq!(s.inner_loop.rkhs.cube.spacing, 0.25);
    assert_eq!(s.n_centers_rot(), 64);
    let s = Scenario::from_json(r#"{"rkhs": {"growth": {"enabled": true}}}"#).expect("valid");
    assert_eq!(s.rkhs.growth.max_centers, 200);
}

#[test]
fn null_bounds_are_unbounded_and_mixed_lists_parse() {
    let s = Scenario::from_json(r#"{"actuators": {"torque_max_nm": [null, 0.05, null]}}"#)
        .expect("valid");
    assert_eq!(s.actuators.torque_max_nm, [None, Some(0.05), None]);
    assert!(!s.actuators.is_unbounded());
    let s = Scenario::from_json(r#"{"actuators": {"thrust_max_n": null, "hedging": true}}"#)
        .expect("valid");
    assert!(s.actuators.is_unbounded() && s.actuators.hedging);
    let back = Scenario::from_json(&s.to_json_pretty()).expect("round trip");
    assert_eq!(back, s);
    assert!(s.to_json_pretty().contains("\"thrust_min_n\": null"));
}

#[test]
fn every_kernel_name_parses_and_others_are_refused() {
    for k in Kernel::ALL {
        let s = Scenario::from_json(&format!(
            r#"{{"rkhs": {{"kernel": "{0}"}}, "inner_loop": {{"rkhs": {{"kernel": "{0}"}}}}}}"#,
            k.as_str()
        ))
        .expect("valid");
        assert_eq!((s.rkhs.kernel, s.inner_loop.rkhs.kernel), (k, k));
    }
    assert_refused(
        r#"{"rkhs": {"kernel": "wendland"}}"#,
        "rkhs.kernel: unknown variant `wendland`, expected one of `wendland_3_1`",
    );
    assert_refused(
        r#"{"inner_loop": {"rkhs": {"kernel": "Gaussian"}}}"#,
        "inner_loop.rkhs.kernel: unknown variant `Gaussian`",
    );
}

#[test]
fn unknown_fields_in_the_v2_blocks_are_refused() {
    assert_refused(
        r#"{"actuators": {"thrust_max": 10}}"#,
        "actuators.thrust_max: unknown field",
    );
    assert_refused(
        r#"{"rkhs": {"growth": {"threshold": 0.5}}}"#,
        "rkhs.growth.threshold: unknown field",
    );
    assert_refused(
        r#"{"inner_loop": {"rkhs": {"cube": {"radius": 1}}}}"#,
        "inner_loop.rkhs.cube.radius: unknown field",
    );
}

#[test]
fn inner_rkhs_rules() {
    assert_refused(
        r#"{"controller": {"kind": "baseline"}, "inner_loop": {"rkhs": {"enabled": true}}}"#,
        "inner_loop.rkhs.enabled: the inner RKHS term needs an adaptive controller",
    );
    // Disabled, the block may sit in a baseline file; enabled, it works with mrac and RKHS kinds.
    for kind in ["mrac", "rkhs_cube", "rkhs_torus"] {
        Scenario::from_json(&format!(
            r#"{{"controller": {{"kind": "{kind}"}}, "inner_loop": {{"rkhs": {{"enabled": true}}}}}}"#
        ))
        .expect("valid");
    }
    Scenario::from_json(
        r#"{"controller": {"kind": "baseline"}, "inner_loop": {"rkhs": {"gamma": 5}}}"#,
    )
    .expect("valid while disabled");
    for (json, prefix) in [
        (
            r#"{"inner_loop": {"rkhs": {"gamma": -1}}}"#,
            "inner_loop.rkhs.gamma: must be ≥ 0, got -1",
        ),
        (
            r#"{"inner_loop": {"rkhs": {"length_scale": 0}}}"#,
            "inner_loop.rkhs.length_scale: must be > 0, got 0",
        ),
        (
            r#"{"inner_loop": {"rkhs": {"cube": {"spacing": 0}}}}"#,
            "inner_loop.rkhs.cube.spacing: must be > 0, got 0",
        ),
        (
            r#"{"inner_loop": {"rkhs": {"cube": {"n_per_axis": 0}}}}"#,
            "inner_loop.rkhs.cube.n_per_axis: must be ≥ 1, got 0",
        ),
        (
            r#"{"inner_loop": {"rkhs": {"cube": {"n_per_axis": 13}}}}"#,
            "inner_loop.rkhs.cube.n_per_axis: 13 per axis is 2197 centres; at most 2000",
        ),
        (
            r#"{"inner_loop": {"rkhs": {"cube": {"n_per_axis": 2.5}}}}"#,
            "inner_loop.rkhs.cube.n_per_axis: invalid type: floating point `2.5`",
        ),
        (
            r#"{"inner_loop": {"rkhs": {"cube": {"center": [0, 0]}}}}"#,
            "inner_loop.rkhs.cube.center: invalid length 2",
        ),
        (
            r#"{"inner_loop": {"rkhs": {"enabled": "yes"}}}"#,
            "inner_loop.rkhs.enabled: invalid type: string \"yes\", expected a boolean",
        ),
    ] {
        assert_refused(json, prefix);
    }
    // 12³ = 1728 is allowed.
    Scenario::from_json(r#"{"inner_loop": {"rkhs": {"cube": {"n_per_axis": 12}}}}"#)
        .expect("valid");
}

#[test]
fn actuator_rules() {
    for (json, prefix) in [
        (
            r#"{"actuators": {"thrust_min_n": 10.4, "thrust_max_n": 9.7}}"#,
            "actuators.thrust_min_n: must be < thrust_max_n = 9.7, got 10.4",
        ),
        (
            r#"{"actuators": {"thrust_min_n": 9.7, "thrust_max_n": 9.7}}"#,
            "actuators.thrust_min_n: must be < thrust_max_n = 9.7, got 9.7",
        ),
        (
            r#"{"actuators": {"thrust_min_n": -0.1}}"#,
            "actuators.thrust_min_n: must be ≥ 0, got -0.1",
        ),
        (
            r#"{"actuators": {"thrust_max_n": 0}}"#,
            "actuators.thrust_max_n: must be > 0, got 0",
        ),
        (
            r#"{"actuators": {"torque_max_nm": [null, -1, null]}}"#,
            "actuators.torque_max_nm[1]: must be > 0, got -1",
        ),
        (
            r#"{"actuators": {"torque_max_nm": [0.1, 0.1]}}"#,
            "actuators.torque_max_nm: invalid length 2",
        ),
        (
            r#"{"actuators": {"torque_max_nm": [0.1, "big", 0.1]}}"#,
            "actuators.torque_max_nm[1]: invalid type: string \"big\"",
        ),
        (
            r#"{"actuators": {"hedging": 1}}"#,
            "actuators.hedging: invalid type: integer `1`, expected a boolean",
        ),
    ] {
        assert_refused(json, prefix);
    }
    // A minimum of 0 is a bound (rotors cannot push down); only thrust_min alone is fine too.
    Scenario::from_json(r#"{"actuators": {"thrust_min_n": 0}}"#).expect("valid");
}

#[test]
fn growth_rules() {
    for (json, prefix) in [
        (
            r#"{"rkhs": {"growth": {"power_threshold": 0}}}"#,
            "rkhs.growth.power_threshold: must be in (0, 1)",
        ),
        (
            r#"{"rkhs": {"growth": {"power_threshold": 1}}}"#,
            "rkhs.growth.power_threshold: must be in (0, 1)",
        ),
        (
            r#"{"rkhs": {"growth": {"power_threshold": -0.5}}}"#,
            "rkhs.growth.power_threshold: must be in (0, 1)",
        ),
        (
            r#"{"rkhs": {"growth": {"max_centers": 0}}}"#,
            "rkhs.growth.max_centers: must be an integer in [1, 2000]",
        ),
        (
            r#"{"rkhs": {"growth": {"max_centers": 2001}}}"#,
            "rkhs.growth.max_centers: must be an integer in [1, 2000]",
        ),
        (
            r#"{"rkhs": {"growth": {"max_centers": 50.5}}}"#,
            "rkhs.growth.max_centers: invalid type: floating point `50.5`",
        ),
        (
            r#"{"rkhs": {"growth": {"min_interval_s": -0.01}}}"#,
            "rkhs.growth.min_interval_s: must be ≥ 0, got -0.01",
        ),
        (
            r#"{"rkhs": {"growth": {"enabled": true, "max_centers": 20}}}"#,
            "rkhs.growth.max_centers: must be at least the 27 centres of the initial layout, got 20",
        ),
        (
            r#"{"controller": {"kind": "mrac"}, "rkhs": {"growth": {"enabled": true}}}"#,
            "rkhs.growth.enabled: growth needs an RKHS controller",
        ),
        (
            r#"{"controller": {"kind": "baseline"}, "rkhs": {"growth": {"enabled": true}}}"#,
            "rkhs.growth.enabled: growth needs an RKHS controller",
        ),
        (
            r#"{"rkhs": {"growth": {"enabled": "on"}}}"#,
            "rkhs.growth.enabled: invalid type: string \"on\", expected a boolean",
        ),
    ] {
        assert_refused(json, prefix);
    }
    // Disabled, max_centers may sit below N; enabled, equal is fine; a custom layout with one
    // centre is a valid start (SPEC §22).
    Scenario::from_json(r#"{"rkhs": {"growth": {"max_centers": 20}}}"#).expect("valid");
    Scenario::from_json(r#"{"rkhs": {"growth": {"enabled": true, "max_centers": 27}}}"#)
        .expect("valid");
    Scenario::from_json(
        r#"{"controller": {"kind": "rkhs_custom"}, "rkhs": {"custom": {"centers": [[0, 0, 0]]},
            "growth": {"enabled": true, "max_centers": 1}}}"#,
    )
    .expect("valid");
    // A torus grows too.
    Scenario::from_json(
        r#"{"controller": {"kind": "rkhs_torus"}, "rkhs": {"growth": {"enabled": true}}}"#,
    )
    .expect("valid");
}

#[test]
fn the_v2_examples_are_valid_and_spell_out_every_field() {
    for (name, s) in common::v2_example_scenarios() {
        let text =
            std::fs::read_to_string(common::root().join("scenarios").join(&name)).expect("file");
        let file: serde_json::Value = serde_json::from_str(&text).expect("json");
        let written: serde_json::Value = serde_json::from_str(&s.to_json_pretty()).expect("json");
        assert_eq!(file, written, "{name}: the file is the complete scenario");
    }
}
