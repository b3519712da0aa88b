// Fuzz body `body_toml`: the body (anthropometry and segment) data loader,
// `dhm_core::BodyData::from_toml_str`, and the human built from it.
// Included by fuzz/fuzz_targets/body_toml.rs and by the replay test
// crates/dhm-core/tests/fuzz_replay.rs.
//
// Oracle: no panic; if the data file is accepted and the human builds from it, the model's
// masses and inertias are finite, and three steps at rest either run with finite torques or stop
// with a typed error other than a non-finite state ("never a NaN later").

use dhm_core::math::Vec3;
use dhm_core::{BodyData, Human, HumanError, HumanModel, SeatMotion, StepInputs, Subject};

/// Runs one input: as a file, and as a patch on the built-in body data (`crate::patch`).
pub fn run(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    check(text);
    if let Some(m) = crate::patch::merged(dhm_core::anthropometry::BUILTIN_MALE_TOML, text) {
        check(&m);
    }
}

fn check(text: &str) {
    let Ok(body) = BodyData::from_toml_str(text) else { return };
    let Ok(hm) = HumanModel::build(&body, &Subject::default_for(&body)) else { return };
    for b in hm.model.bodies() {
        assert!(b.inertia.check().is_ok(), "accepted body data gave body '{}' a bad inertia {:?}", b.name, b.inertia);
    }
    let Ok(mut human) = Human::builder().body_data(body).build() else { return };
    let seat = SeatMotion::at_rest(Vec3::new(0.0, 0.0, -9.81));
    for _ in 0..3 {
        match human.step(1e-3, &StepInputs::new(seat)) {
            Ok(out) => assert!(out.tau.iter().all(|x| x.is_finite()), "non-finite torque from accepted body data"),
            Err(e @ HumanError::NonFinite { .. }) => panic!("accepted body data gave a non-finite step: {e}"),
            Err(_) => break,
        }
    }
}
