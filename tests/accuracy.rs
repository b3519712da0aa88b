//! The default run (Heun with the body held, at 1 ms) against a reference run: RK4 at a quarter of the
//! step, the IK at the run's rate ([`dhm::accuracy`], `examples/accuracy.rs`). The summary's
//! peaks within 1 %, the same most loaded joint, the summary's series within 2 % of their
//! peaks; over 5 s (the gust and the recovery) for the two conditions closest to the bar. And the
//! run is well posed: a change of the gust at the level of round-off moves it by as little.
#![allow(clippy::unwrap_used)] // tests unwrap: a failure is the test failing

use dhm::accuracy::{reference_scenario, Agreement, PEAK_TOLERANCE, SERIES_TOLERANCE};
use dhm::core::Integrator;
use dhm::scenario::Scenario;
use dhm::study::run_condition;

fn agreement(run: &Scenario, condition: &str) -> Agreement {
    let reference = reference_scenario(run, false);
    let cond = run.conditions.iter().find(|c| c.name == condition).unwrap();
    std::thread::scope(|sc| {
        let r = sc.spawn(|| run_condition(&reference, cond, 0, &mut |_, _| {}).unwrap());
        let s = run_condition(run, cond, 0, &mut |_, _| {}).unwrap();
        Agreement::between(&r.join().unwrap(), &s).unwrap()
    })
}

#[test]
fn the_default_run_agrees_with_the_reference_run() {
    let mut s = Scenario::builtin();
    s.duration_s = 5.0;
    // The two closest to the bar (docs/integrators.md, the accuracy table).
    for condition in ["RS_Tr0.1", "FS_Tr0.2"] {
        let a = agreement(&s, condition);
        assert!(a.within(PEAK_TOLERANCE, SERIES_TOLERANCE), "{condition}: {a}");
        // The comparison sees the gust: the peaks are the study's, not noise.
        assert!(a.peaks[2].reference > 0.3 && a.peaks[3].reference > 0.2, "{condition}: {a}");
    }
}

#[test]
fn a_round_off_change_of_the_gust_moves_the_run_by_as_little() {
    // The run against itself with the gust amplitude changed by a relative 1e-12: a well-posed
    // run moves by about as much. With the left hand's rest pose out of the arm's reach (its IK
    // stalled off the target at every call) it moved by 1.9 % of the shoulder-rotation
    // utilisation's peak near t = 1.09 s.
    let mut s = Scenario::builtin();
    s.duration_s = 5.0;
    let mut twin = s.clone();
    twin.gust.amplitude_mps *= 1.0 + 1e-12;
    let cond = s.conditions.iter().find(|c| c.name == "FS_Tr0.2").unwrap();
    let (a, b) = (run_condition(&s, cond, 0, &mut |_, _| {}).unwrap(), run_condition(&twin, cond, 0, &mut |_, _| {}).unwrap());
    let floor = Agreement::between(&a, &b).unwrap();
    for series in floor.series.iter().chain(&floor.figure_series) {
        assert!(series.relative_error() < 1e-6, "{}: {floor}", series.name);
    }
}

#[test]
fn a_reference_with_a_different_condition_does_not_agree() {
    // The bar discriminates: the same comparison between two conditions fails it.
    let mut s = Scenario::builtin();
    s.duration_s = 5.0;
    let (fs, rs) = (s.conditions[0].clone(), s.conditions[2].clone());
    let runs: Vec<_> = [fs, rs].iter().map(|c| run_condition(&s, c, 0, &mut |_, _| {}).unwrap()).collect();
    let a = Agreement::between(&runs[0], &runs[1]).unwrap();
    assert!(!a.within(PEAK_TOLERANCE, SERIES_TOLERANCE), "{a}");
    assert!(a.worst_peak().unwrap().relative_error() > 0.05, "{a}");
}

#[test]
fn heun_and_the_split_integrator_agree_where_they_meet_the_bar() {
    // Heun with both stages' rigid body, where it is closest to the bar (FS_Tr0.2); the split
    // integrator, one evaluation per step, for the full-strength pilot only (the reduced-strength
    // run misses it: docs/integrators.md, the accuracy table).
    for (integrator, condition) in [(Integrator::Heun, "FS_Tr0.2"), (Integrator::Split, "FS_Tr0.1")] {
        let mut s = Scenario::builtin();
        s.duration_s = 5.0;
        s.integrator = integrator;
        let a = agreement(&s, condition);
        assert!(a.within(PEAK_TOLERANCE, SERIES_TOLERANCE), "{integrator:?}, {condition}: {a}");
    }
}
