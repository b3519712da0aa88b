//! `rapier/*`: the seated human on the sprung rapier platform of
//! `cargo run --release --example rapier_platform` (the same world, human, lever and targets, dt =
//! 1 ms), stepped over 0.9–2 s (the last of the settled lever push, the bump at 1–1.2 s and the
//! suspension's response), restarting there when a run reaches 2 s (the restart is not timed):
//! * `human_step`: [`Human::step`] alone, replaying the inputs the human got in the coupled run
//!   (the seat's motion, the targets, the grip wrench on `r_grip`);
//! * `world_step`: one rapier pipeline step of the same world without the human (ground,
//!   platform, lever), the ground's kinematic target included;
//! * `coupled_step`: [`RapierCoupling::step`](dhm::rapier::RapierCoupling::step) and the pipeline
//!   step.
//!
//! The coupling's own cost per step is `coupled_step − human_step − world_step`. The world, the
//! human's set-up and the targets are the example's own, from `examples/rapier_platform/world.rs`.

use criterion::{criterion_group, criterion_main, Criterion};
use dhm::core::spatial::{Force, SpatialTransform};
use dhm::core::{ExternalWrench, Human, HumanState, SeatMotion, StepInputs};
use nalgebra::Vector3;
use std::hint::black_box;
use std::time::{Duration, Instant};
use world::{Rig, World, DT, GRAVITY, LEVER_KG, PLATFORM_KG};

#[path = "../examples/rapier_platform/world.rs"]
mod world;

const WINDOW_S: (f64, f64) = (0.9, 2.0);

/// The example's coupled system and its time.
struct Coupled {
    rig: Rig,
    t: f64,
}

impl Coupled {
    /// One coupled step: the coupling, then the rapier step.
    fn step(&mut self) {
        self.rig.step(self.t).expect("coupled step");
        black_box(self.rig.human.outputs().seat_reaction);
        self.t += DT;
    }

    /// Stepped to the window's start.
    fn at_window() -> Coupled {
        let mut c = Coupled { rig: Rig::new().expect("rig"), t: 0.0 };
        while c.t < WINDOW_S.0 - 0.5 * DT {
            c.step();
        }
        c
    }
}

/// What the human got in each step of the window in the coupled run, and its state at the start.
struct Replay {
    start: HumanState,
    inputs: Vec<(SeatMotion, [Option<SpatialTransform>; 4], ExternalWrench)>,
}

fn record_replay() -> Replay {
    let g = Vector3::from(GRAVITY);
    let v_platform = |c: &Coupled| -> Vector3<f64> { c.rig.world.physics.bodies[c.rig.world.platform].linvel().into() };
    // The seat's motion as the coupling forms it: the platform does not turn (prismatic joint),
    // so the seat's acceleration is the platform's over the last step.
    let mut c = Coupled { rig: Rig::new().expect("rig"), t: 0.0 };
    let mut v_last = v_platform(&c);
    while c.t < WINDOW_S.0 - 0.5 * DT {
        v_last = v_platform(&c);
        c.step();
    }
    let start = c.rig.human.state().clone();
    let r_grip = c.rig.human.model().frame_id("r_grip").expect("r_grip");
    let mut inputs = Vec::new();
    while c.t < WINDOW_S.1 - 0.5 * DT {
        let v = v_platform(&c);
        let seat = SeatMotion::from_acceleration(Vector3::zeros(), Vector3::zeros(), (v - v_last) / DT, g);
        v_last = v;
        let targets = c.rig.targets(c.t).expect("targets");
        c.step();
        let w = c.rig.coupling.grip_wrenches()[0];
        inputs.push((seat, targets, ExternalWrench { frame: r_grip, wrench: Force::new(w.torque_on_hand, w.force_on_hand) }));
    }
    Replay { start, inputs }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("rapier");

    let replay = record_replay();
    let mut human = Human::builtin().expect("human");
    human.set_state(replay.start.clone()).expect("state");
    let mut k = 0;
    g.bench_function("human_step", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                if k == replay.inputs.len() {
                    human.set_state(replay.start.clone()).expect("state"); // not timed
                    k = 0;
                }
                let (seat, targets, wrench) = &replay.inputs[k];
                let inputs = StepInputs { seat: *seat, targets: *targets, wrenches: std::slice::from_ref(wrench), sensed: [None; 4] };
                let t0 = Instant::now();
                black_box(human.step(DT, &inputs).expect("human step").seat_reaction);
                total += t0.elapsed();
                k += 1;
            }
            total
        })
    });

    // The world without the human: the platform sits at its own sag.
    let rig = Rig::new().expect("rig");
    let fresh_world = || {
        let mut w = World::new(rig.sprung_kg, PLATFORM_KG + LEVER_KG, rig.pivot_in_platform);
        let mut t = 0.0;
        while t < WINDOW_S.0 - 0.5 * DT {
            t += DT;
            w.step(t);
        }
        (w, t)
    };
    let (mut world, mut t) = fresh_world();
    g.bench_function("world_step", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                if t > WINDOW_S.1 - 0.5 * DT {
                    (world, t) = fresh_world(); // not timed
                }
                t += DT;
                let t0 = Instant::now();
                world.step(t);
                total += t0.elapsed();
                black_box(world.physics.bodies[world.lever].position());
            }
            total
        })
    });

    let mut coupled = Coupled::at_window();
    g.bench_function("coupled_step", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                if coupled.t > WINDOW_S.1 - 0.5 * DT {
                    coupled = Coupled::at_window(); // not timed
                }
                let t0 = Instant::now();
                coupled.step();
                total += t0.elapsed();
            }
            total
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
