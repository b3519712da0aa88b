//! Every shipped data file loads and flies; bad files and bad states give typed errors with
//! messages that say what and where.

use aircraft::{Aircraft, AircraftError, AircraftState, Airframe, Controls, Wind};
use nalgebra::Vector3;

const BUILT_IN: &str = aircraft::airframe::AIRPLANE_A_TOML;

#[test]
fn every_shipped_data_file_loads_trims_and_steps() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("data dir") {
        let path = entry.expect("entry").path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let af = Airframe::from_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let ac = Aircraft::new(af.clone()).expect("valid airframe");
        let trim = ac.trim_level(af.reference.altitude_m, af.reference.airspeed_mps).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let s = ac.step(0.01, &trim.state, &trim.controls, &Wind::None).expect("step");
        assert!(s.velocity_body.norm() > 0.0);
        n += 1;
    }
    assert!(n >= 1);
    assert_eq!(Airframe::from_toml_str(BUILT_IN).expect("built-in"), Airframe::airplane_a());
}

fn replace(from: &str, to: &str) -> String {
    assert!(BUILT_IN.contains(from), "fixture: `{from}` not in the built-in file");
    BUILT_IN.replacen(from, to, 1)
}

fn load_err(text: &str) -> (AircraftError, String) {
    let e = Airframe::from_toml_str(text).expect_err("must fail");
    let m = e.to_string();
    (e, m)
}

#[test]
fn malformed_toml_is_a_parse_error_with_position() {
    let (e, m) = load_err("name = \"x\"\n[geometry\nspan = 3");
    assert!(matches!(e, AircraftError::Parse { .. }), "{e:?}");
    assert!(m.contains("malformed airframe data") && m.contains("line"), "{m}");
    let (_, m) = load_err(&replace("[mass]", "[mass_properties]"));
    assert!(m.contains("mass_properties") || m.contains("missing field `mass`"), "{m}");
}

#[test]
fn unknown_keys_are_rejected_and_named() {
    let (e, m) = load_err(&replace("cd0 = 0.027", "cd0 = 0.027\ncd00 = 0.1"));
    assert!(matches!(e, AircraftError::Parse { .. }));
    assert!(m.contains("unknown field `cd00`"), "{m}");
    let (_, m) = load_err(&replace("span = { value = 36.0, unit = \"ft\" }", "span = { value = 36.0, unit = \"ft\", tolerance = 1 }"));
    assert!(m.contains("unknown field `tolerance`") && m.contains("geometry.span"), "{m}");
    let (_, m) = load_err(&format!("{BUILT_IN}\n[extra]\nx = 1\n"));
    assert!(m.contains("unknown field `extra`"), "{m}");
}

#[test]
fn missing_units_are_typed_errors_naming_the_field() {
    let (e, m) = load_err(&replace("span = { value = 36.0, unit = \"ft\" }", "span = 36.0"));
    assert!(matches!(e, AircraftError::MissingUnit { .. }), "{e:?}");
    assert!(m.contains("missing unit") && m.contains("geometry.span") && m.contains("ft"), "{m}");
    let (e, m) = load_err(&replace("ixx = { value = 948.0, unit = \"slug*ft2\" }", "ixx = { value = 948.0 }"));
    assert!(matches!(e, AircraftError::MissingUnit { .. }) && m.contains("mass.ixx"), "{m}");
    let (_, m) = load_err(&replace("elevator = { min = -28.0, max = 23.0, unit = \"deg\" }", "elevator = { min = -28.0, max = 23.0 }"));
    assert!(m.contains("missing unit") && m.contains("limits.elevator"), "{m}");
    let (_, m) = load_err(&replace("derivative_unit = \"1/rad\"\n# Drag", "# Drag"));
    assert!(m.contains("missing unit") && m.contains("aero.derivative_unit"), "{m}");
}

#[test]
fn wrong_units_and_values_are_typed_errors() {
    let (e, m) = load_err(&replace("unit = \"ft2\" }\nspan", "unit = \"ft\" }\nspan"));
    assert!(matches!(e, AircraftError::BadUnit { .. }), "{e:?}");
    assert!(m.contains("`ft`") && m.contains("geometry.wing_area") && m.contains("ft2"), "{m}");
    let (_, m) = load_err(&replace("unit = \"lb\"", "unit = \"stone\""));
    assert!(m.contains("stone") && m.contains("mass.mass"), "{m}");
    let (e, m) = load_err(&replace("mass = { value = 2650.0", "mass = { value = -2650.0"));
    assert!(matches!(e, AircraftError::InvalidValue { .. }) && m.contains("mass.mass") && m.contains("> 0"), "{m}");
    let (_, m) = load_err(&replace("elevator = { min = -28.0, max = 23.0", "elevator = { min = 28.0, max = -23.0"));
    assert!(m.contains("limits.elevator") && m.contains("min <= max"), "{m}");
    let (_, m) = load_err(&replace("torque_sign = -1.0", "torque_sign = 0.5"));
    assert!(m.contains("propulsion.torque_sign"), "{m}");
    // Degrees are converted.
    let af = Airframe::from_toml_str(&replace("derivative_unit = \"1/rad\"\n# Drag", "derivative_unit = \"1/deg\"\n# Drag")).expect("valid");
    assert!((af.aero.cl_alpha - 4.41 * 180.0 / std::f64::consts::PI).abs() < 1e-9);
    let e = Airframe::from_file("/nonexistent/airframe.toml").expect_err("no file");
    assert!(matches!(e, AircraftError::Io { .. }) && e.to_string().contains("/nonexistent/airframe.toml"));
}

#[test]
fn nan_states_and_bad_controls_are_typed_errors() {
    let ac = Aircraft::airplane_a();
    let trim = ac.trim_level(1500.0, 67.0).expect("trim");
    let mut s = trim.state;
    s.velocity_body[2] = f64::NAN;
    let e = ac.derivatives(0.0, &s, &trim.controls, &Wind::None).expect_err("nan");
    assert!(matches!(e, AircraftError::NonFinite { what: "velocity_body", index: 2, .. }), "{e:?}");
    assert!(e.to_string().contains("non-finite velocity_body[2]"), "{e}");
    let mut s = trim.state;
    s.omega_body[1] = f64::INFINITY;
    let m = ac.step(0.01, &s, &trim.controls, &Wind::None).expect_err("inf").to_string();
    assert!(m.contains("omega_body[1]"), "{m}");
    let m = ac.step(-0.01, &trim.state, &trim.controls, &Wind::None).expect_err("dt").to_string();
    assert!(m.contains("`dt`") && m.contains("positive"), "{m}");
    let mut s = trim.state;
    s.position_ned[2] = f64::NAN;
    assert!(ac.hinge_moments(&s, &trim.controls, &Wind::None).expect_err("nan").to_string().contains("position_ned[2]"));
    let c = Controls { thrust: f64::NAN, ..trim.controls };
    let m = ac.derivatives(0.0, &trim.state, &c, &Wind::None).expect_err("nan").to_string();
    assert!(m.contains("controls[3]"), "{m}");
    let c = Controls { elevator: 0.6, ..trim.controls };
    let e = ac.derivatives(0.0, &trim.state, &c, &Wind::None).expect_err("limit");
    assert!(matches!(e, AircraftError::ControlOutOfRange { what: "elevator", .. }) && e.to_string().contains("elevator"), "{e}");
    let c = Controls { thrust: 3000.0, ..trim.controls };
    assert!(ac.derivatives(0.0, &trim.state, &c, &Wind::None).expect_err("limit").to_string().contains("thrust"));
    // Clamping gives a valid input.
    assert!(ac.derivatives(0.0, &trim.state, &c.clamped(&ac.airframe.limits), &Wind::None).is_ok());
    // No airspeed.
    let s = AircraftState::from_euler(0.0, Vector3::new(0.0, 0.0, -1500.0), [0.0; 3], Vector3::zeros(), Vector3::zeros());
    let m = ac.derivatives(0.0, &s, &trim.controls, &Wind::None).expect_err("v=0").to_string();
    assert!(m.contains("airspeed"), "{m}");
    // Out of the atmosphere.
    let mut s = trim.state;
    s.position_ned.z = -50_000.0;
    assert!(ac.derivatives(0.0, &s, &trim.controls, &Wind::None).expect_err("high").to_string().contains("altitude"));
    // Bad wind.
    let m = ac.derivatives(0.0, &trim.state, &trim.controls, &Wind::Constant(Vector3::new(f64::NAN, 0.0, 0.0))).expect_err("wind").to_string();
    assert!(m.contains("wind"), "{m}");
}

#[test]
fn meaningless_airframe_values_are_rejected_naming_the_key() {
    // NaN anywhere numeric (TOML `nan`), also where the old check said only "coefficient #k".
    let (e, m) = load_err(&replace("cd0 = 0.027", "cd0 = nan"));
    assert!(matches!(e, AircraftError::InvalidValue { .. }) && m.contains("aero.cd0"), "{m}");
    let (_, m) = load_err(&replace("k_induced = 0.053", "k_induced = -0.053"));
    assert!(m.contains("aero.k_induced") && m.contains(">= 0"), "{m}");
    let (_, m) = load_err(&replace("torque_coefficient = { value = 0.1", "torque_coefficient = { value = nan"));
    assert!(m.contains("propulsion.torque_coefficient") && m.contains("finite"), "{m}");
    // An inertia no rigid body has: Izz > Ixx + Iyy (positive definite, but not physical).
    let (_, m) = load_err(&replace("ixx = { value = 948.0", "ixx = { value = 100.0"));
    assert!(m.contains("mass.ixx") && m.contains("triangle inequality"), "{m}");
    let (_, m) = load_err(&replace("ixx = { value = 948.0", "ixx = { value = -948.0"));
    assert!(m.contains("mass.ixx") && m.contains("positive definite"), "{m}");
}

#[test]
fn an_unknown_propulsion_model_is_refused_naming_the_key_and_the_accepted_values() {
    let (e, m) = load_err(&replace("model = \"constant_power\"", "model = \"turbojet\""));
    assert!(matches!(e, AircraftError::UnknownChoice { .. }), "{e:?}");
    assert!(m.contains("propulsion.model") && m.contains("turbojet") && m.contains("constant_power") && m.contains("constant_thrust"), "{m}");
    let (_, m) = load_err(&replace("reference_airspeed = { value = 220.1", "reference_airspeed = { value = -220.1"));
    assert!(m.contains("propulsion.reference_airspeed"), "{m}");
    // Both keys may be left out: constant power, at the [reference] airspeed.
    let text = replace("model = \"constant_power\"\n", "").replacen("reference_airspeed = { value = 220.1, unit = \"ft/s\" }\n", "", 1);
    assert_eq!(Airframe::from_toml_str(&text).expect("defaults"), Airframe::airplane_a());
    let text = replace("model = \"constant_power\"", "model = \"constant_thrust\"");
    assert_eq!(Airframe::from_toml_str(&text).expect("constant thrust").propulsion.model, aircraft::PropulsionModel::ConstantThrust);
}

#[test]
fn a_path_that_is_not_a_regular_file_is_refused_before_it_is_read() {
    // `/dev/zero` never ends and a directory has no text: both are refused at once, naming the
    // path, as dhm_core::files::read_text refuses them for the other data files.
    let dir = std::env::temp_dir();
    let mut paths = vec![dir.clone()];
    if cfg!(unix) {
        paths.push("/dev/zero".into());
    }
    for p in paths {
        match Airframe::from_file(&p) {
            Err(AircraftError::Io { path, message }) => {
                assert_eq!(path, p.display().to_string());
                assert!(message.contains("not a regular file") || message.to_lowercase().contains("directory"), "{message}");
            }
            other => panic!("{}: {other:?}", p.display()),
        }
    }
}
