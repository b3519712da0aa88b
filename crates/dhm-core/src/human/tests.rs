//! What only the inside shows: a rejected state leaves every part of the human as it was, the
//! IK's reference postures included.

use super::*;
use crate::math::Vec3;

/// Everything `set_state` may change, bit for bit: the state, each limb's IK reference
/// posture, the read-access kinematics.
fn snapshot(h: &Human) -> Vec<u64> {
    let s = h.state();
    let mut v: Vec<Real> = vec![s.t];
    v.extend(s.x.iter().chain(s.q_ik.iter()));
    for l in &h.limbs {
        v.extend(l.ik.q_ref().iter());
    }
    for x in &h.kin.world_from_body {
        v.extend(x.rotation.iter().chain(x.translation.iter()));
    }
    for m in &h.kin.v {
        v.extend(m.to_vec6().iter());
    }
    v.iter().map(|x| x.to_bits()).chain(std::iter::once(s.steps)).collect()
}

#[test]
fn a_state_bad_in_its_last_checked_part_leaves_the_human_unchanged() {
    let mut h = Human::builtin().unwrap();
    let seat = SeatMotion::at_rest(Vec3::new(0.0, 0.0, -9.81));
    let rest = h.step(1e-3, &StepInputs::new(seat)).unwrap().limbs.iter().map(|l| Some(l.tip_pose)).collect::<Vec<_>>();
    let mut targets = [rest[0], rest[1], rest[2], rest[3]];
    let earlier = h.state().clone();
    // The right hand reaches 6 cm forward: its IK solution moves away from the earlier one.
    let mut reach = rest[0].unwrap();
    reach.translation.x += 0.06;
    targets[0] = Some(reach);
    for _ in 0..100 {
        h.step(1e-3, &StepInputs::new(seat).with_targets(targets)).unwrap();
    }
    let before = snapshot(&h);
    // The last entry checked: the left leg's last joint in the held IK solutions. Restored up to
    // there, the right arm's IK reference would be the earlier one.
    let mut bad = earlier.clone();
    let last = h.limbs[3].chain.dofs[6];
    bad.q_ik[last] = Real::NAN;
    let arm = h.limbs[0].chain.dofs;
    assert!(arm.iter().any(|&d| bad.q_ik[d] != h.state().q_ik[d]), "the earlier state's right arm differs");
    let e = h.set_state(bad).unwrap_err();
    assert!(matches!(&e, HumanError::NonFinite(n) if n.index == last && n.quantity == "state.q_ik"), "{e}");
    assert!(e.to_string().contains("state.q_ik at index") && e.to_string().contains("(l_"), "{e}");
    assert!(snapshot(&h) == before, "a rejected state changed the human");
    // A non-finite time, the check before the first entry of x.
    let mut bad = earlier.clone();
    bad.t = Real::INFINITY;
    assert!(h.set_state(bad).unwrap_err().to_string().contains("state.t"));
    assert!(snapshot(&h) == before, "a rejected state changed the human");
    // The same state, sound, is taken whole.
    h.set_state(earlier.clone()).unwrap();
    assert_eq!(h.state(), &earlier);
    assert!((0..7).all(|j| h.limbs[0].ik.q_ref()[j].to_bits() == earlier.q_ik[arm[j]].to_bits()), "the right arm's IK reference");
}
