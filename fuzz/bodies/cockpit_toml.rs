// Fuzz body `cockpit_toml`: the cockpit layout loader, `dhm::cockpit::CockpitLayout::from_toml_str`.
// Included by fuzz/fuzz_targets/cockpit_toml.rs and by the replay test tests/fuzz_replay.rs.
//
// Oracle: no panic; an accepted layout's poses are finite, and its stick and grip build against
// Airplane A's surface limits (or are rejected with a typed error), with finite grip frames.

use dhm::cockpit::{CockpitLayout, Stick, StickTrim};
use dhm::coupling::Grip;

/// Runs one input: as a file, and as a patch on the built-in layout (`crate::patch`).
pub fn run(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    check(text);
    if let Some(m) = crate::patch::merged(dhm::cockpit::CENTRE_STICK_TOML, text) {
        check(&m);
    }
}

fn check(text: &str) {
    let Ok(layout) = CockpitLayout::from_toml_str(text) else { return };
    let poses = [layout.seat_from_pelvis, layout.seat_from_left_hand_rest, layout.seat_from_right_foot_rest, layout.seat_from_left_foot_rest];
    for p in &poses {
        assert!(p.translation.vector.iter().chain(p.rotation.coords.iter()).all(|x| x.is_finite()), "accepted layout with a non-finite pose {p:?}");
    }
    assert!(layout.body_from_pelvis().translation.vector.iter().all(|x| x.is_finite()));
    let airframe = aircraft::Airframe::airplane_a();
    let trim = StickTrim::default();
    if let Ok(stick) = Stick::new(layout.stick, &airframe.limits, trim) {
        let g = layout.pelvis_from_stick_grip(&stick, 0.0, 0.0);
        assert!(g.translation.vector.iter().chain(g.rotation.coords.iter()).all(|x| x.is_finite()), "non-finite grip pose {g:?}");
    }
    let _ = Grip::new(layout.grip);
}
