//! The default run (Heun at 1 ms) against a reference run (issue 13): RK4 at a quarter of the
//! step, the IK at the run's rate ([`dhm::accuracy`], `examples/accuracy.rs`). The summary's
//! peaks within 1 %, the same most loaded joint, the summary's series within 2 % of their
//! peaks; over 5 s (the gust and the recovery) for the reduced-strength condition, the most
//! sensitive one. One series misses the 2 % at one instant (README "Speed and accuracy"): see
//! [`IK_EVENT_SERIES_TOLERANCE`].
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

/// What the shoulder-rotation utilisation series may miss the 2 % bar by (issue 13, open): near
/// t = 1.09 s the right arm's trajectory amplifies any difference by about 1000 in 20 ms, so
/// that the run against itself with the gust amplitude changed by 1e-12 already differs by up to
/// 1.9 % of that series' peak there (README "Speed and accuracy", `examples/accuracy.rs`'s
/// round-off floor). Measured against the reference: RS_Tr0.1 1.57 %, FS_Tr0.2 2.13 % (2.33 %
/// and 1.78 % before the round-off-level changes of the composite-inertia feed-forward). Every
/// other series, and the peaks, hold the bar.
const IK_EVENT_SERIES_TOLERANCE: f64 = 0.025;

#[test]
fn the_default_run_agrees_with_the_reference_run() {
    let mut s = Scenario::builtin();
    s.duration_s = 5.0;
    let a = agreement(&s, "RS_Tr0.1");
    assert!(a.within(PEAK_TOLERANCE, IK_EVENT_SERIES_TOLERANCE), "{a}");
    for series in a.series.iter().filter(|x| x.name != "r_shoulder_rot_util_1") {
        assert!(series.relative_error() <= SERIES_TOLERANCE, "{}: {a}", series.name);
    }
    // The comparison sees the gust: the peaks are the study's, not noise.
    assert!(a.peaks[2].reference > 0.3 && a.peaks[3].reference > 0.2, "{a}");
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
fn the_split_integrator_agrees_for_full_strength() {
    // One evaluation per step instead of four; within the bar for the full-strength pilot (the
    // reduced-strength run is not: README, "Speed and accuracy").
    let mut s = Scenario::builtin();
    s.duration_s = 5.0;
    s.integrator = Integrator::Split;
    let a = agreement(&s, "FS_Tr0.1");
    assert!(a.within(PEAK_TOLERANCE, SERIES_TOLERANCE), "{a}");
}
