//! The scenario file format (SPEC §12): every field optional with its §14 default, unknown fields
//! refused, and every invalid file rejected with a message that starts with the field path — never
//! a panic. Users edit these files by hand; the message is how they find their typo.

mod common;

use rkhs_mrac::sim::{ControllerKind, DisturbanceKind, Scenario, Simulation};

fn error_of(json: &str) -> String {
    match Scenario::from_json(json) {
        Ok(_) => panic!("accepted an invalid scenario: {json}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn empty_object_is_the_default_scenario() {
    let s = Scenario::from_json("{}").expect("defaults");
    assert_eq!(s, Scenario::default());
    assert_eq!(s.controller.kind, ControllerKind::RkhsCube);
    assert_eq!(s.disturbance.kind, DisturbanceKind::Sine);
    assert_eq!(s.n_steps(), 40_000);
}

#[test]
fn shipped_scenarios_spell_out_the_defaults() {
    // Every default file differs from the built-in default only in name, disturbance and controller.
    for (name, s) in common::default_scenarios() {
        let mut normalised = s.clone();
        normalised.name = Scenario::default().name;
        normalised.disturbance.kind = DisturbanceKind::Sine;
        normalised.controller.kind = ControllerKind::RkhsCube;
        assert_eq!(normalised, Scenario::default(), "{name}");
    }
}

#[test]
fn scenario_round_trips_through_json() {
    let s = common::scenario("triangle__rkhs_torus.json");
    let again = Scenario::from_json(&s.to_json_pretty()).expect("re-parses");
    assert_eq!(s, again);
}

#[test]
fn bad_type_names_the_field() {
    let e = error_of(r#"{"rkhs": {"length_scale": "wide"}}"#);
    assert!(
        e.starts_with("rkhs.length_scale: invalid type: string \"wide\""),
        "{e}"
    );
}

#[test]
fn unknown_field_names_the_field() {
    let e = error_of(r#"{"outer_loop": {"dead_zon": 0.1}}"#);
    assert!(
        e.starts_with("outer_loop.dead_zon: unknown field `dead_zon`"),
        "{e}"
    );
    let e = error_of(r#"{"colour": "red"}"#);
    assert!(e.starts_with("colour: unknown field `colour`"), "{e}");
}

#[test]
fn negative_length_scale_is_refused() {
    let e = error_of(r#"{"rkhs": {"length_scale": -1}}"#);
    assert_eq!(e, "rkhs.length_scale: must be > 0, got -1");
}

#[test]
fn empty_custom_centres_are_refused() {
    let e = error_of(r#"{"controller": {"kind": "rkhs_custom"}}"#);
    assert!(e.starts_with("rkhs.custom.centers: "), "{e}");
    assert!(e.contains("at least one"), "{e}");
}

#[test]
fn centre_with_two_components_is_refused() {
    let e = error_of(r#"{"rkhs": {"custom": {"centers": [[0,0,0],[1,2]]}}}"#);
    assert!(
        e.starts_with("rkhs.custom.centers[1]: invalid length 2"),
        "{e}"
    );
}

#[test]
fn coincident_centres_are_refused_with_a_clear_message() {
    let s = Scenario::from_json(
        r#"{"controller": {"kind": "rkhs_custom"},
            "rkhs": {"custom": {"centers": [[0,0,0],[0.3,0,0],[0.3,0,0]]}}}"#,
    )
    .expect("the file itself is well formed");
    let e = Simulation::new(s)
        .expect_err("singular Gram matrix")
        .to_string();
    assert!(
        e.starts_with("rkhs.custom.centers: centres 1 and 2 coincide"),
        "{e}"
    );
}

#[test]
fn torus_on_hover_has_coincident_centres() {
    let s = Scenario::from_json(
        r#"{"controller": {"kind": "rkhs_torus"}, "trajectory": {"kind": "hover"},
            "rkhs": {"torus": {"radius": 0}}}"#,
    )
    .expect("well formed");
    let e = Simulation::new(s).expect_err("singular").to_string();
    assert!(e.starts_with("rkhs.torus: centres 0 and 1 coincide"), "{e}");
}

#[test]
fn other_validation_rules_name_their_field() {
    let cases = [
        (r#"{"schema_version": 2}"#, "schema_version: must be 1"),
        (r#"{"dt_s": 0}"#, "dt_s: must be > 0"),
        (
            r#"{"horizon_s": 1.0005}"#,
            "horizon_s: must be an integer multiple",
        ),
        (
            r#"{"rkhs": {"cube": {"spacing": 0}}}"#,
            "rkhs.cube.spacing: must be > 0",
        ),
        (
            r#"{"rkhs": {"cube": {"n_per_axis": 0}}}"#,
            "rkhs.cube.n_per_axis: must be ≥ 1",
        ),
        (
            r#"{"rkhs": {"cube": {"n_per_axis": -3}}}"#,
            "rkhs.cube.n_per_axis: invalid value",
        ),
        (
            r#"{"rkhs": {"torus": {"radius": -0.1}}}"#,
            "rkhs.torus.radius: must be ≥ 0",
        ),
        (
            r#"{"rkhs": {"torus": {"n_rings": 0}}}"#,
            "rkhs.torus.n_rings: must be ≥ 1",
        ),
        (
            r#"{"outer_loop": {"q_diag": [1,1,1]}}"#,
            "outer_loop.q_diag: invalid length 3",
        ),
        (
            r#"{"inner_loop": {"q_diag": [1,1,1,1,1,1]}}"#,
            "inner_loop.q_diag: invalid length: too many elements",
        ),
        (
            r#"{"plant": {"drag_coefficients": [1,1]}}"#,
            "plant.drag_coefficients: invalid length 2",
        ),
        (
            r#"{"outer_loop": {"dead_zone": -0.1}}"#,
            "outer_loop.dead_zone: must be ≥ 0",
        ),
        (r#"{"plant": {"mass_kg": 0}}"#, "plant.mass_kg: must be > 0"),
        (
            r#"{"controller": {"kind": "pid"}}"#,
            "controller.kind: unknown variant `pid`",
        ),
        (
            r#"{"outer_loop": {"ki": 100}}"#,
            "outer_loop.ki: the reference model",
        ),
        (
            r#"{"rkhs": {"cube": {"n_per_axis": 13}}}"#,
            "rkhs.cube: 2197 centres requested",
        ),
        (r#"{"horizon_s": 1.0"#, ".: EOF while parsing"),
        (r#"{} {}"#, ".: trailing characters"),
    ];
    for (json, prefix) in cases {
        let e = error_of(json);
        assert!(
            e.starts_with(prefix),
            "{json}: expected `{prefix}…`, got `{e}`"
        );
    }
}
