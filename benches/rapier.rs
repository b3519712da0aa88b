//! `rapier/*`: the seated human on the sprung rapier platform of
//! `cargo run --release --example rapier_platform` (the same world, human, lever and targets, dt =
//! 1 ms), stepped over 0.9–2 s (the last of the settled lever push, the bump at 1–1.2 s and the
//! suspension's response), restarting there when a run reaches 2 s (the restart is not timed):
//! * `human_step`: [`Human::step`] alone, replaying the inputs the human got in the coupled run
//!   (the seat's motion, the targets, the grip wrench on `r_grip`);
//! * `world_step`: one rapier pipeline step of the same world without the human (ground,
//!   platform, lever), the ground's kinematic target included;
//! * `coupled_step`: [`RapierCoupling::step`] and the pipeline step.
//!
//! The coupling's own cost per step is `coupled_step − human_step − world_step`.

use criterion::{criterion_group, criterion_main, Criterion};
use dhm::cockpit::Grip;
use dhm::core::spatial::{Force, SpatialTransform};
use dhm::core::{ExternalWrench, Human, HumanState, SeatMotion, StepInputs};
use dhm::rapier::RapierCoupling;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::{
    BroadPhaseBvh, CCDSolver, ColliderBuilder, ColliderSet, ImpulseJointSet, IntegrationParameters, IslandManager, MotorModel, MultibodyJointSet, NarrowPhase,
    PhysicsPipeline, PrismaticJointBuilder, RevoluteJointBuilder, RigidBodyBuilder, RigidBodyHandle, RigidBodySet, SoftBodySet, Vector,
};
use std::f64::consts::PI;
use std::hint::black_box;
use std::time::{Duration, Instant};

const DT: f64 = 1e-3;
const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];
const WINDOW_S: (f64, f64) = (0.9, 2.0);
const PLATFORM_KG: f64 = 150.0;
const LEVER_M: f64 = 0.4;
const LEVER_KG: f64 = 1.0;

/// The example's ground bump (5 cm over 0.2 s at t = 1 s), m.
fn bump(t: f64) -> f64 {
    let s = (t - 1.0) / 0.2;
    if (0.0..=1.0).contains(&s) {
        0.025 * (1.0 - (2.0 * PI * s).cos())
    } else {
        0.0
    }
}

/// The example's lever target angle: 0 → 10° forward over 0.5 s (smoothstep), rad.
fn lever_target(t: f64) -> f64 {
    let s = (t / 0.5).clamp(0.0, 1.0);
    10f64.to_radians() * s * s * (3.0 - 2.0 * s)
}

/// The example's rapier world: ground, platform on its suspension, lever on its hinge.
struct World {
    params: IntegrationParameters,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    ground: RigidBodyHandle,
    platform: RigidBodyHandle,
    lever: RigidBodyHandle,
}

impl World {
    /// Suspension sized for `design_kg` (1.5 Hz, ζ = 0.3), platform placed at the sag of `sprung_kg`.
    fn new(design_kg: f64, sprung_kg: f64, pivot_in_platform: Vector3<f64>) -> World {
        let params = IntegrationParameters { dt: DT, num_internal_pgs_iterations: 4, ..Default::default() };
        let (mut bodies, mut colliders, mut impulse_joints) = (RigidBodySet::new(), ColliderSet::new(), ImpulseJointSet::new());
        let w = 2.0 * PI * 1.5;
        let k = design_kg * w * w;
        let c = 2.0 * 0.3 * (k * design_kg).sqrt();
        let (ground_z0, unloaded) = (-0.05, 0.45);
        let z0 = unloaded + sprung_kg * GRAVITY[2] / k;
        let ground = bodies.insert(RigidBodyBuilder::kinematic_position_based().translation(Vector::new(0.0, 0.0, ground_z0)));
        colliders.insert_with_parent(ColliderBuilder::cuboid(1.0, 0.7, 0.05), ground, &mut bodies);
        let platform = bodies.insert(RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, z0)).can_sleep(false));
        colliders.insert_with_parent(ColliderBuilder::cuboid(0.6, 0.4, 0.05).mass(PLATFORM_KG), platform, &mut bodies);
        let spring = PrismaticJointBuilder::new(Vector::Z)
            .local_anchor1(Vector::new(0.0, 0.0, unloaded - ground_z0))
            .motor_model(MotorModel::ForceBased)
            .motor_position(0.0, k, c)
            .build();
        impulse_joints.insert(ground, platform, spring, true);
        let pivot = Vector3::new(0.0, 0.0, z0) + pivot_in_platform;
        let lever = bodies.insert(RigidBodyBuilder::dynamic().translation(pivot.into()).can_sleep(false));
        colliders.insert_with_parent(
            ColliderBuilder::capsule_from_endpoints(Vector::ZERO, Vector::new(0.0, 0.0, LEVER_M), 0.015).mass(LEVER_KG),
            lever,
            &mut bodies,
        );
        let hinge = RevoluteJointBuilder::new(Vector::Y)
            .local_anchor1(pivot_in_platform.into())
            .motor_model(MotorModel::ForceBased)
            .motor_position(0.0, 50.0, 1.0)
            .build();
        impulse_joints.insert(platform, lever, hinge, true);
        World {
            params,
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders,
            impulse_joints,
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            ground,
            platform,
            lever,
        }
    }

    fn step(&mut self, t_end: f64) {
        self.bodies[self.ground].set_next_kinematic_translation(Vector::new(0.0, 0.0, -0.05 + bump(t_end)));
        self.pipeline.step(
            Vector3::from(GRAVITY).into(),
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
    }
}

/// The example's coupled system at t = 0.
struct Coupled {
    human: Human,
    world: World,
    coupling: RapierCoupling,
    rest_tips: Vec<SpatialTransform>,
    seat_from_grip: Isometry3<f64>,
    pivot_in_seat: Vector3<f64>,
    t: f64,
}

/// The seat pose and the lever's pivot (platform frame) of the example, for a human at rest.
fn layout(human: &Human) -> (Isometry3<f64>, Vector3<f64>) {
    let sole = human.frame_pose("r_sole").expect("r_sole").translation.z.min(human.frame_pose("l_sole").expect("l_sole").translation.z);
    let platform_from_seat = Isometry3::translation(-0.25, 0.0, 0.05 - sole);
    let grip = (platform_from_seat * human.frame_pose("r_grip").expect("r_grip").to_isometry()).translation.vector;
    (platform_from_seat, grip - Vector3::new(0.0, 0.0, LEVER_M))
}

impl Coupled {
    fn new() -> Coupled {
        let g = Vector3::from(GRAVITY);
        let mut human = Human::builtin().expect("human");
        let rest = SeatMotion::at_rest(g);
        let rest_tips: Vec<SpatialTransform> = human.step(DT, &StepInputs::new(rest)).expect("first step").limbs.iter().map(|l| l.tip_pose).collect();
        human.reset(&rest);
        let (platform_from_seat, pivot) = layout(&human);
        let sprung = PLATFORM_KG + human.model().total_mass() + LEVER_KG;
        let mut world = World::new(sprung, sprung, pivot);
        let mut coupling = RapierCoupling::attach(&human, &mut world.bodies, &mut world.colliders, world.platform, platform_from_seat, g).expect("attach");
        let seat_from_grip = human.frame_pose("r_grip").expect("r_grip").to_isometry();
        let handle = Isometry3::from_parts(Translation3::new(0.0, 0.0, LEVER_M), seat_from_grip.rotation);
        coupling.grip(&human, &world.bodies, "r_grip", world.lever, handle, Grip::default()).expect("grip");
        let pivot_in_seat = platform_from_seat.inverse_transform_point(&pivot.into()).coords;
        Coupled { human, world, coupling, rest_tips, seat_from_grip, pivot_in_seat, t: 0.0 }
    }

    fn targets(&self) -> [Option<SpatialTransform>; 4] {
        let p = self.pivot_in_seat;
        let turn = Isometry3::from_parts(Translation3::from(p), UnitQuaternion::from_axis_angle(&Vector3::y_axis(), lever_target(self.t)))
            * Isometry3::from_parts(Translation3::from(-p), UnitQuaternion::identity());
        let right = SpatialTransform::from_isometry(&(turn * self.seat_from_grip));
        [Some(right), Some(self.rest_tips[1]), Some(self.rest_tips[2]), Some(self.rest_tips[3])]
    }

    /// One coupled step: the coupling, then the rapier step.
    fn step(&mut self) {
        let targets = self.targets();
        black_box(self.coupling.step(&mut self.human, &mut self.world.bodies, DT, targets, &[]).expect("coupled step").seat_reaction);
        self.t += DT;
        self.world.step(self.t);
    }

    /// Stepped to the window's start.
    fn at_window() -> Coupled {
        let mut c = Coupled::new();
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
    let v_platform = |c: &Coupled| -> Vector3<f64> { c.world.bodies[c.world.platform].linvel().into() };
    // The seat's motion as the coupling forms it: the platform does not turn (prismatic joint),
    // so the seat's acceleration is the platform's over the last step.
    let mut c = Coupled::new();
    let mut v_last = v_platform(&c);
    while c.t < WINDOW_S.0 - 0.5 * DT {
        v_last = v_platform(&c);
        c.step();
    }
    let start = c.human.state().clone();
    let r_grip = c.human.model().frame_id("r_grip").expect("r_grip");
    let mut inputs = Vec::new();
    while c.t < WINDOW_S.1 - 0.5 * DT {
        let v = v_platform(&c);
        let seat = SeatMotion::from_acceleration(Vector3::zeros(), Vector3::zeros(), (v - v_last) / DT, g);
        v_last = v;
        let targets = c.targets();
        c.step();
        let w = c.coupling.coupling.grip_wrenches()[0];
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
    let pivot = layout(&Human::builtin().expect("human")).1;
    let sprung_with_human = PLATFORM_KG + Human::builtin().expect("human").model().total_mass() + LEVER_KG;
    let fresh_world = || {
        let mut w = World::new(sprung_with_human, PLATFORM_KG + LEVER_KG, pivot);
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
                black_box(world.bodies[world.lever].position());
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
