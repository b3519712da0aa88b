//! No heap allocation in a step: a counting global allocator around the pilot study's coupled
//! step (human, IK, grip, stick, aircraft) and the recorded step the study's runner takes, for
//! each integrator. Its own test binary, so that the allocator (stats_alloc) counts only these
//! tests, and they run one at a time.
#![allow(clippy::unwrap_used)] // tests unwrap: a failure is the test failing

use dhm::core::Integrator;
use dhm::coupled::CoupledSim;
use dhm::record::Recorder;
use dhm::scenario::Scenario;
use dhm::study::step_recorded;
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};
use std::alloc::System;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// The allocator counts every thread's allocations, and the test harness runs this binary's
/// tests in parallel: each test holds this lock, so that no other test allocates while it counts.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Allocations (and reallocations) made by `f`.
fn allocations(f: impl FnOnce()) -> usize {
    let region = Region::new(GLOBAL);
    f();
    let c = region.change();
    c.allocations + c.reallocations
}

#[test]
fn the_coupled_step_does_not_allocate() {
    let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    for integrator in [Integrator::HeunHeldBody, Integrator::Heun, Integrator::Rk4, Integrator::Split, Integrator::SemiImplicitEuler] {
        let mut s = Scenario::builtin();
        s.integrator = integrator;
        let mut sim = CoupledSim::new(&s, &s.conditions[0]).unwrap();
        let mut rec = Recorder::new(&sim.channel_names()).unwrap();
        rec.reserve(1000);
        let mut row = Vec::new();
        // Warm-up: the first steps size the reused buffers; then into the gust (onset 0.5 s).
        for _ in 0..500 {
            step_recorded(&mut sim, &mut rec, &mut row).unwrap();
        }
        let n = allocations(|| {
            for _ in 0..300 {
                step_recorded(&mut sim, &mut rec, &mut row).unwrap();
            }
        });
        assert_eq!(n, 0, "{integrator:?}: {n} allocations in 300 recorded coupled steps");
        assert!(sim.time() > 0.79, "the steps ran into the gust");
        // The counter counts: a recorder that must grow allocates.
        let mut small = Recorder::new(&sim.channel_names()).unwrap();
        assert!(allocations(|| step_recorded(&mut sim, &mut small, &mut row).unwrap()) > 0);
    }
}

#[test]
fn a_wind_set_between_steps_does_not_allocate_in_the_next_step() {
    let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    use aircraft::{DrydenParams, DrydenTurbulence, TurbulenceSeverity, Wind};
    let s = Scenario::builtin();
    let dryden = || {
        let p = DrydenParams::with_severity(1500.0, TurbulenceSeverity::Moderate, 1).unwrap();
        Wind::Dryden { turbulence: Box::new(DrydenTurbulence::new(p).unwrap()), mean_ned: nalgebra::Vector3::zeros() }
    };
    let step = |sim: &mut CoupledSim| allocations(|| assert!(sim.step().is_ok()));
    let mut sim = CoupledSim::new(&s, &s.conditions[0]).unwrap();
    sim.set_wind(dryden());
    assert_eq!((step(&mut sim), step(&mut sim)), (0, 0), "the steps after set_wind");
    // Assigned directly, the failed-step snapshot takes its copy of the new wind in the next
    // step (once; the counter sees it).
    let mut sim = CoupledSim::new(&s, &s.conditions[0]).unwrap();
    sim.cockpit.wind = dryden();
    assert_eq!((step(&mut sim), step(&mut sim)), (1, 0), "the steps after an assignment");
}
