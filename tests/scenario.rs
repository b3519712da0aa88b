//! The scenario schema: the built-in paper study, round trips, and errors that name the key.

use dhm::scenario::{GustFrameSpec, Integrator, Scenario};

#[test]
fn builtin_is_the_papers_study() {
    let s = Scenario::builtin();
    assert_eq!(s.conditions.len(), 3);
    let c: Vec<(f64, f64)> = s.conditions.iter().map(|c| (c.reaction_time_s, c.strength_factor)).collect();
    assert_eq!(c, vec![(0.1, 1.0), (0.2, 1.0), (0.1, 0.8)]);
    assert_eq!((s.gust.amplitude_mps, s.gust.onset_s, s.gust.duration_s), (28.0, 0.5, 0.5));
    assert_eq!(s.gust.direction, [0.0, 1.0, 1.0]);
    assert_eq!(s.gust.frame, GustFrameSpec::BodyFrozenAtOnset);
    assert_eq!(s.trim.altitude_m, 1500.0);
    assert!((s.trim.airspeed_mps - 220.1 * 0.3048).abs() < 0.01, "Airplane A cruise");
    assert!(s.duration_s >= 5.0 && s.duration_s == 10.0);
    assert_eq!(s.step_s, 0.001);
    assert_eq!(s.n_steps(), 10_000);
    assert_eq!(s.integrator, Integrator::HeunHeldBody);
    assert_eq!((s.pilot.stature_m, s.pilot.mass_kg), (1.75, 80.0));
    assert!(s.airframe.is_builtin() && s.cockpit.is_builtin());
    s.load_airframe().expect("builtin airframe");
    s.load_cockpit().expect("builtin cockpit");
    assert!(matches!(s.wind().expect("gust"), aircraft::Wind::Gust(_)));
    // The roll controller's travel equals the built-in stick's (n_G = 1, ±17.5°).
    assert!((s.roll_controller.output_limits_rad[1] - 17.5f64.to_radians()).abs() < 1e-12);
}

#[test]
fn round_trips_through_toml() {
    let s = Scenario::builtin();
    let text = s.to_toml_string().expect("serialise");
    let back = Scenario::from_toml_str(&text).expect("parse back");
    assert_eq!(back, s);
}

fn err_of(text: &str) -> String {
    match Scenario::from_toml_str(text) {
        Ok(_) => panic!("accepted a malformed scenario"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn malformed_scenarios_name_the_key() {
    let good = dhm::scenario::PAPER_TOML;
    let e = err_of(&good.replace("amplitude_mps = 28.0", "amplitude_mps = \"x\""));
    assert!(e.contains("amplitude_mps"), "{e}");
    let e = err_of(&good.replace("amplitude_mps = 28.0", "amplitude_mps = 28.0\namplitude = 3.0"));
    assert!(e.contains("unknown field") && e.contains("amplitude"), "{e}");
    let e = err_of(&good.replace("duration_s = 10.0", "duration_s = 3.0"));
    assert!(e.contains("duration_s") && e.contains("5 s"), "{e}");
    let e = err_of(&good.replace("strength_factor = 0.8", "strength_factor = -0.8"));
    assert!(e.contains("condition[2].strength_factor"), "{e}");
    let e = err_of(&good.replace("direction = [0.0, 1.0, 1.0]", "direction = [0.0, 0.0, 0.0]"));
    assert!(e.contains("gust.direction"), "{e}");
    let e = err_of(&good.replace("integrator = \"heun_held_body\"", "integrator = \"leapfrog\""));
    assert!(e.contains("leapfrog") || e.contains("integrator"), "{e}");
    let e = err_of(&good.replace("kp = 0.2", "kp = -1.0"));
    assert!(e.contains("roll_controller") && e.contains("kp"), "{e}");
    let e = err_of(&good.replace("name = \"FS_Tr0.2\"", "name = \"FS_Tr0.1\""));
    assert!(e.contains("condition[1].name") && e.contains("duplicate"), "{e}");
    let e = err_of("name = \"x\"");
    assert!(e.contains("missing field"), "{e}");
}

#[test]
fn a_scenario_without_an_integrator_takes_the_default() {
    let good = dhm::scenario::PAPER_TOML;
    let line = "integrator = \"heun_held_body\"\n";
    assert!(good.contains(line));
    let s = Scenario::from_toml_str(&good.replace(line, "")).expect("parse");
    assert_eq!(s.integrator, Integrator::default());
    let s = Scenario::from_toml_str(&good.replace(line, "integrator = \"rk4\"\n")).expect("parse");
    assert_eq!(s.integrator, Integrator::Rk4);
}

#[test]
fn files_resolve_relative_to_the_scenario() {
    let dir = std::env::temp_dir().join(format!("dhm-scenario-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp dir");
    std::fs::write(dir.join("my_cockpit.toml"), dhm::cockpit::CENTRE_STICK_TOML).expect("write cockpit");
    let text = dhm::scenario::PAPER_TOML.replace("[cockpit]\nfile = \"builtin\"", "[cockpit]\nfile = \"my_cockpit.toml\"");
    assert!(text.contains("my_cockpit.toml"));
    std::fs::write(dir.join("s.toml"), &text).expect("write scenario");
    let s = Scenario::from_file(dir.join("s.toml")).expect("parse");
    assert_eq!(s.load_cockpit().expect("relative cockpit"), dhm::cockpit::CockpitLayout::builtin());
    let bad = text.replace("my_cockpit.toml", "missing.toml");
    std::fs::write(dir.join("s2.toml"), bad).expect("write");
    let e = Scenario::from_file(dir.join("s2.toml")).expect("parse").load_cockpit().expect_err("missing");
    assert!(e.to_string().contains("cockpit.file") && e.to_string().contains("missing.toml"), "{e}");
    let e = Scenario::from_file(dir.join("nope.toml")).expect_err("no file");
    assert!(e.to_string().contains("nope.toml"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn meaningless_scenarios_are_rejected_naming_the_key() {
    let good = dhm::scenario::PAPER_TOML;
    let with = |from: &str, to: &str| {
        assert!(good.contains(from), "fixture: `{from}` not in the built-in file");
        good.replacen(from, to, 1)
    };
    // A gust that starts after the run ends, or lasts longer than the run.
    let e = err_of(&with("onset_s = 0.5", "onset_s = 10.0"));
    assert!(e.contains("gust.onset_s") && e.contains("after the run ends"), "{e}");
    let e = err_of(&with("duration_s = 0.5", "duration_s = 12.0"));
    assert!(e.contains("gust.duration_s") && e.contains("longer than the run"), "{e}");
    // Non-positive, NaN and vanishing steps (the settling alone would take ~1e300 steps: a hang).
    for bad in ["0.0", "-0.001", "nan", "1e-300"] {
        let e = err_of(&with("step_s = 0.001", &format!("step_s = {bad}")));
        assert!(e.contains("step_s"), "{bad}: {e}");
    }
    // A run of 1e300 s (round(duration / step) saturates the step count).
    let e = err_of(&with("duration_s = 10.0", "duration_s = 1e300"));
    assert!(e.contains("duration_s") && e.contains("at most"), "{e}");
    // NaN anywhere numeric.
    for (from, key) in [("amplitude_mps = 28.0", "gust.amplitude_mps"), ("altitude_m = 1500.0", "trim.altitude_m"), ("mass_kg = 80.0", "pilot.mass_kg")] {
        let name = from.split(" = ").next().unwrap_or_default();
        let e = err_of(&with(from, &format!("{name} = nan")));
        assert!(e.contains(key), "{from}: {e}");
    }
}

#[cfg(unix)]
#[test]
fn a_device_named_as_a_data_file_is_refused_not_read_forever() {
    // /dev/zero never ends and a FIFO blocks: every file a scenario names is read only if it is
    // a regular file (dhm_core::files::read_text), so these return at once with the key.
    let text = dhm::scenario::PAPER_TOML
        .replace("[cockpit]\nfile = \"builtin\"", "[cockpit]\nfile = \"/dev/zero\"")
        .replace("[airframe]\nfile = \"builtin\"", "[airframe]\nfile = \"/dev/zero\"");
    let s = Scenario::from_toml_str(&text).expect("parse");
    let e = s.load_cockpit().expect_err("device").to_string();
    assert!(e.contains("cockpit.file") && e.contains("/dev/zero") && e.contains("not a regular file"), "{e}");
    let e = s.load_airframe().expect_err("device").to_string();
    assert!(e.contains("airframe.file") && e.contains("/dev/zero") && e.contains("not a regular file"), "{e}");
    let e = Scenario::from_file("/dev/zero").expect_err("device").to_string();
    assert!(e.contains("/dev/zero") && e.contains("not a regular file"), "{e}");
    let e = dhm::core::urdf::from_urdf_file("/dev/zero").map(|_| ()).expect_err("device").to_string();
    assert!(e.contains("not a regular file"), "{e}");
}
