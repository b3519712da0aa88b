//! The pilot in the loop: the human, the stick, the grip, the roll controller and the aircraft
//! advanced together with one fixed step (paper III-B, `DESIGN.md` "The pilot in the loop").
//!
//! # One step `[t, t + dt]` (the seven points of the design)
//! 1. gust: [`aircraft::Wind::advance`] (freezes the body-frame gust direction at its onset);
//! 2. cognitive level: the roll PID ([`RollController`]) sets `φ*_ail,ref` from φ and p;
//!    `φ*_ele,ref = 0`;
//! 3. stick kinematics: the grip frame of the stick at the reference angles, in the pelvis
//!    frame, is the right hand's IK target ([`CockpitLayout::pelvis_from_stick_grip`]); left hand
//!    and feet hold their rest targets (the cockpit's rest poses);
//! 4. the human: [`Human::step`] with the seat's motion, the grip wrench on `r_grip` and
//!    the seat back's or harness's force on the thorax ([`Restraint`], from the state at the
//!    start of the step); the arm's feed-forward senses the whole grip wrench or, with
//!    [`FeedForwardWrench::StickLoad`], only its load part ([`crate::cockpit::Stick::load_force`]);
//! 5. grip: the spring-damper wrench ([`Grip`]) between the hand's `r_grip` frame and the stick
//!    grip, from the states at the start of the step, acts on the hand (4) and, equal and
//!    opposite, on the stick (6); it is held over the step (an explicit, Jacobi-type coupling;
//!    with `|λ| dt ≈ 0.2` of the default grip at 1 ms it is stable, see [`crate::cockpit::grip`]);
//! 6. stick: RK4 with the grip wrench, the hinge moments through `n_G` (eqs. 14c, d) and the
//!    specific force at the pivot held; the surface angles follow the new stick angles
//!    (eqs. 14a, b), clamped to the airframe's surface limits;
//! 7. aircraft: RK4 with those controls ([`aircraft::Aircraft::step`]).
//!
//! # Frames
//! * The human's base frame is the **pelvis** (x fwd, y left, z up; rigidly attached to the
//!   seat: [`CockpitLayout::seat_from_pelvis`]). Targets, wrenches and the base motion are given
//!   to the human in pelvis axes.
//! * The seat's motion is the aircraft's at the pelvis origin ([`aircraft::Aircraft::seat_motion`],
//!   FRD) re-expressed in pelvis axes ([`CockpitLayout::seat_motion_in_pelvis`]). The base twist
//!   is passed with a zero linear velocity: the human is described in a frame that translates
//!   with the pelvis origin, in which only the origin's proper acceleration (the specific force),
//!   ω and ω̇ enter the dynamics; the 67 m/s of flight would only add a large `ω × v` term that
//!   the human's PT1 filters would then split inconsistently.
//! * The grip wrench is formed in the pelvis frame (both frames' poses and velocities relative to
//!   the aircraft) and rotated to seat axes for the stick.
//!
//! # Start
//! [`CoupledSim::new`] trims the aircraft (straight and level), sets the stick's zero at the
//! trimmed surface angles with the trim-tab hinge moments, and settles the pilot at trim with
//! the aircraft frozen ([`SettleSpec`]): first the IK brings the hand onto the grip with no grip
//! wrench, then the grip wrench is ramped in with the stick held at its reference, then the stick
//! is released. After that, with zero gust, the aircraft stays trimmed and the stick on its
//! reference (tests/pilot_gust.rs).

use crate::cockpit::{CockpitError, CockpitLayout, FrameMotion, Grip, GripWrench, Restraint, Stick, StickInputs, StickState, StickTrim};
use crate::frames;
use crate::pilot::{RollController, StickReference};
use crate::record::{FrameDef, Primitive, RecordError, Recorder, Shape};
use crate::scenario::{Condition, FeedForwardWrench, Integrator as ScenarioIntegrator, Scenario, ScenarioError};
use aircraft::{AirData, Aircraft, AircraftError, AircraftState, Controls, HingeMoments, Trim, Wind};
use dhm_core::algo;
use dhm_core::anthropometry::{BodyData, HumanModel, Limb, Subject};
use dhm_core::ik::IkStatus;
use dhm_core::math::{first_out_of_range, Bound};
use dhm_core::spatial::{Force, SpatialTransform};
use dhm_core::{BaseMotion, ControlParams, ExternalWrench, FrameId, Human, HumanError, IkSettings, ModelError, SeatMotion, StepInputs};
use nalgebra::{Isometry3, Translation3, Vector3};

/// Errors of the coupled simulation.
#[derive(Debug, thiserror::Error)]
pub enum CoupledError {
    /// The scenario (or a file it names) is malformed.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The aircraft failed (trim, a non-finite state, controls).
    #[error("aircraft: {0}")]
    Aircraft(#[from] AircraftError),
    /// The cockpit (stick, grip) rejected a parameter.
    #[error("cockpit: {0}")]
    Cockpit(#[from] CockpitError),
    /// The human failed (model, IK, a non-finite state).
    #[error("human: {0}")]
    Human(#[from] HumanError),
    /// Building the human model failed.
    #[error("human model: {0}")]
    Model(#[from] ModelError),
    /// Recording failed.
    #[error("record: {0}")]
    Record(#[from] RecordError),
    /// A parameter is out of range.
    #[error("{key}: {why}")]
    Invalid {
        /// The key.
        key: String,
        /// What is wrong.
        why: String,
    },
}

/// How the pilot is settled onto the stick at trim before `t = 0` (the aircraft is frozen).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SettleSpec {
    /// Every tip's target moves smoothly from its seated pose to the cockpit pose (the right
    /// hand to the stick grip), no grip wrench (s). Default 1.5.
    pub reach_s: f64,
    /// Targets held, no grip wrench (s). Default 0.5.
    pub hold_s: f64,
    /// Grip wrench ramped in linearly, stick held at its reference (s). Default 0.5.
    pub engage_s: f64,
    /// Stick released, aircraft still frozen (s). Default 1.0.
    pub release_s: f64,
}

impl Default for SettleSpec {
    fn default() -> Self {
        Self { reach_s: 1.5, hold_s: 0.5, engage_s: 0.5, release_s: 1.0 }
    }
}

/// What is coupled in a settle or flight step.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Mode {
    /// Factor on the grip wrench (0 = hand free, 1 = coupled).
    grip_factor: f64,
    /// The stick is integrated (else held at its reference, at rest).
    stick_free: bool,
    /// The aircraft, the wind and the roll controller advance (else frozen at trim).
    flying: bool,
}

/// One recorded sample: everything at the start of the last step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time (s), 0 at the end of the settling.
    pub t: f64,
    /// Stick state.
    pub stick: StickState,
    /// Stick reference from the roll PID.
    pub reference: StickReference,
    /// Aileron and elevator angles (rad, aircraft signs).
    pub surfaces: (f64, f64),
    /// Hinge moments (N m).
    pub hinge: HingeMoments,
    /// The grip wrench, seat axes.
    pub grip: GripWrench,
    /// The seat back's (> 0) or the harness's (< 0) force on the thorax along the seat back's
    /// forward normal (N).
    pub restraint_n: f64,
    /// Aircraft state.
    pub aircraft: AircraftState,
    /// Air data.
    pub air: AirData,
    /// Load factor `n_z = −f_z / g` at the cg (body axes, g units; 1 in level flight).
    pub load_factor: f64,
    /// Gust speed along its direction (m/s).
    pub gust_mps: f64,
}

/// The coupled pilot–stick–aircraft system of one condition.
pub struct CoupledSim {
    /// The aircraft model.
    pub aircraft: Aircraft,
    /// The trim it starts from.
    pub trim: Trim,
    /// The wind (the gust).
    pub wind: Wind,
    /// The aircraft's state.
    pub state: AircraftState,
    /// The cockpit layout.
    pub layout: CockpitLayout,
    /// The stick (zero at the trimmed surfaces).
    pub stick: Stick,
    /// The stick's state.
    pub stick_state: StickState,
    /// The hand–stick grip.
    pub grip: Grip,
    /// The pilot.
    pub human: Human,
    /// The cognitive roll controller.
    pub roll: RollController,
    dt: f64,
    t: f64,
    reference: StickReference,
    hand_frame: FrameId,
    /// `hand_from_grasp`: where the stick grip sits in the hand's `r_grip` frame (module doc).
    grasp: Isometry3<f64>,
    rest_targets: [SpatialTransform; 3],
    sample: Option<Sample>,
    ik_failures: usize,
    ik_stats: IkStats,
    feedforward_wrench: FeedForwardWrench,
    thorax_frame: FrameId,
    /// The seat back and harness on the thorax (module doc), built from the layout's
    /// `restraint` at construction: change this one, not the layout's, to change a running sim.
    pub restraint: Restraint,
}

/// `a`-interpolation of two poses: linear in position, slerp in orientation.
fn interpolate(from: &SpatialTransform, to: &SpatialTransform, a: f64) -> SpatialTransform {
    let (f, t) = (from.to_isometry(), to.to_isometry());
    SpatialTransform::from_isometry(&f.lerp_slerp(&t, a))
}

fn dim_err(e: dhm_core::DimError) -> CoupledError {
    CoupledError::Human(HumanError::Dim { what: e.what, expected: e.expected, got: e.got })
}

fn iso_to_st(iso: &Isometry3<f64>) -> SpatialTransform {
    SpatialTransform::from_isometry(iso)
}

/// Builds the pilot of a scenario for a condition (`T_r`, strength); the scenario's
/// `pilot.overrides` are applied to the `[control]` parameters of the body data file.
pub fn build_human(scenario: &Scenario, condition: &Condition) -> Result<Human, CoupledError> {
    let data = match scenario.body_file_path() {
        Some(p) => BodyData::from_file(p)?,
        None => BodyData::builtin_male()?,
    };
    let sex = match scenario.pilot.sex {
        crate::scenario::Sex::Male => dhm_core::Sex::Male,
        crate::scenario::Sex::Female => dhm_core::Sex::Female,
    };
    let subject = Subject { stature_m: scenario.pilot.stature_m, mass_kg: scenario.pilot.mass_kg, sex };
    let hm = HumanModel::build(&data, &subject)?;
    let mut table = data.control.clone();
    for (k, v) in &scenario.pilot.overrides {
        table.insert(k.clone(), toml::Value::Float(*v));
    }
    table.insert("reaction_time_s".into(), toml::Value::Float(condition.reaction_time_s));
    table.insert("strength".into(), toml::Value::Float(condition.strength_factor));
    let params = ControlParams::from_table(&table).map_err(|e| CoupledError::Invalid { key: "pilot.overrides".into(), why: e.to_string() })?;
    let ik = if data.ik.is_empty() {
        IkSettings::default()
    } else {
        let text = toml::to_string(&data.ik).map_err(|e| CoupledError::Invalid { key: "body file [ik]".into(), why: e.to_string() })?;
        IkSettings::from_toml_str(&text).map_err(|e| CoupledError::Invalid { key: "body file [ik]".into(), why: e.to_string() })?
    };
    let mut human = Human::new(hm, params, ik)?;
    human.set_ik_every(u64::from(scenario.ik_every_n_steps));
    human.set_integrator(match scenario.integrator {
        ScenarioIntegrator::Rk4 => dhm_core::Integrator::Rk4,
        ScenarioIntegrator::SemiImplicitEuler => dhm_core::Integrator::SemiImplicitEuler,
    });
    Ok(human)
}

impl CoupledSim {
    /// Builds the coupled system of `scenario` for `condition`, trims, and settles the pilot
    /// ([`SettleSpec::default`]).
    pub fn new(scenario: &Scenario, condition: &Condition) -> Result<CoupledSim, CoupledError> {
        Self::with_settle(scenario, condition, SettleSpec::default())
    }

    /// As [`CoupledSim::new`] with a given settling.
    pub fn with_settle(scenario: &Scenario, condition: &Condition, settle: SettleSpec) -> Result<CoupledSim, CoupledError> {
        scenario.validate()?;
        let airframe = scenario.load_airframe()?;
        let layout = scenario.load_cockpit()?;
        let aircraft = Aircraft::new(airframe)?;
        let trim = aircraft.trim_level(scenario.trim.altitude_m, scenario.trim.airspeed_mps)?;
        let hinge0 = aircraft.hinge_moments(&trim.state, &trim.controls, &Wind::None)?;
        let stick_trim = StickTrim { aileron_rad: trim.controls.aileron, elevator_rad: trim.controls.elevator, hinge: hinge0 };
        let stick = Stick::new(layout.stick, &aircraft.airframe.limits, stick_trim)?;
        let grip = Grip::new(layout.grip)?;
        let mut roll_params = scenario.roll_controller;
        // The cognitive level never asks for more than the stick's travel.
        roll_params.output_limits_rad[0] = roll_params.output_limits_rad[0].max(stick.limits.aileron_rad[0]);
        roll_params.output_limits_rad[1] = roll_params.output_limits_rad[1].min(stick.limits.aileron_rad[1]);
        let roll = RollController::new(roll_params).map_err(|why| CoupledError::Invalid { key: "roll_controller".into(), why })?;
        let human = build_human(scenario, condition)?;
        let model = human.model();
        let hand_frame = model.frame_id(&Limb::RightArm.tip_frame_name())?;
        let thorax_frame = model.frame_id("thorax_centre")?;
        let mut fk = model.make_data();
        // The seat back and harness meet the thorax where it sits in the seated posture.
        let (anchor, normal) = {
            let q = &human.human_model().q_rest;
            algo::forward_kinematics(model, &mut fk, &BaseMotion::fixed(Vector3::zeros()), q).map_err(dim_err)?;
            let f = model.frame(thorax_frame);
            let x = fk.world_from_body[f.body.0] * f.body_from_frame;
            (x.translation, x.rotation.column(0).into_owned())
        };
        let restraint = Restraint::new(layout.restraint, anchor, normal)?;
        let rest_targets = [
            iso_to_st(&layout.in_pelvis(&layout.seat_from_left_hand_rest)),
            iso_to_st(&layout.in_pelvis(&layout.seat_from_right_foot_rest)),
            iso_to_st(&layout.in_pelvis(&layout.seat_from_left_foot_rest)),
        ];
        let mut sim = CoupledSim {
            aircraft,
            trim,
            wind: scenario.wind()?,
            state: trim.state,
            layout,
            stick,
            stick_state: StickState::default(),
            grip,
            human,
            roll,
            dt: scenario.step_s,
            t: 0.0,
            reference: StickReference::default(),
            hand_frame,
            grasp: Isometry3::identity(),
            rest_targets,
            sample: None,
            ik_failures: 0,
            ik_stats: IkStats::default(),
            feedforward_wrench: scenario.pilot.feedforward_wrench,
            thorax_frame,
            restraint,
        };
        sim.settle(&settle)?;
        Ok(sim)
    }

    /// Runs the settling phases (aircraft frozen at trim, time not advanced).
    fn settle(&mut self, s: &SettleSpec) -> Result<(), CoupledError> {
        let times = [("settle.reach_s", s.reach_s), ("settle.hold_s", s.hold_s), ("settle.engage_s", s.engage_s), ("settle.release_s", s.release_s)];
        if let Some((name, why)) = first_out_of_range(&times, Bound::NonNegative) {
            return Err(CoupledError::Invalid { key: name.into(), why });
        }
        // Seat motion of the trimmed flight for the reset of the filters.
        let base = self.seat_base_motion()?.0;
        self.human.reset(&base);
        let dt = self.dt;
        let n = move |d: f64| (d / dt).round() as usize;
        // The tips' poses in the seated posture: the start of the reach.
        let start: Vec<SpatialTransform> = self.human.step(dt, &StepInputs::new(base))?.limbs.iter().map(|l| l.tip_pose).collect();
        let goal = [self.hand_target(&StickReference::default()), self.rest_targets[0], self.rest_targets[1], self.rest_targets[2]];
        let nr = n(s.reach_s).max(1);
        for i in 0..nr {
            // Smooth-step interpolation of every tip from its seated pose to its target.
            let x = ((i + 1) as f64 / nr as f64).clamp(0.0, 1.0);
            let a = x * x * (3.0 - 2.0 * x);
            let targets: [Option<SpatialTransform>; 4] = std::array::from_fn(|k| Some(interpolate(&start[k], &goal[k], a)));
            self.advance_with(Mode { grip_factor: 0.0, stick_free: false, flying: false }, Some(&targets))?;
        }
        for _ in 0..n(s.hold_s) {
            self.advance(Mode { grip_factor: 0.0, stick_free: false, flying: false })?;
        }
        // The hand closes on the grip where it is: the grasp.
        let hand = self.frame_motion(self.hand_frame)?.pose;
        let grip0 = self.layout.pelvis_from_stick_grip(&self.stick, 0.0, 0.0);
        self.grasp = hand.inverse() * grip0;
        let ne = n(s.engage_s).max(1);
        for i in 0..ne {
            self.advance(Mode { grip_factor: (i + 1) as f64 / ne as f64, stick_free: false, flying: false })?;
        }
        for _ in 0..n(s.release_s) {
            self.advance(Mode { grip_factor: 1.0, stick_free: true, flying: false })?;
        }
        self.t = 0.0;
        self.ik_failures = 0;
        self.ik_stats = IkStats::default();
        self.state = AircraftState { time_s: 0.0, ..self.trim.state };
        self.sample = None;
        Ok(())
    }

    /// Steps in which a limb's IK did not finish and its last solution was held.
    pub fn ik_failures(&self) -> usize {
        self.ik_failures
    }

    /// How the right arm's IK did since the end of the settling.
    pub fn ik_stats(&self) -> IkStats {
        self.ik_stats
    }

    /// The fixed step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Simulated time (s) since the end of the settling.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The stick reference of the last step.
    pub fn reference(&self) -> StickReference {
        self.reference
    }

    /// The sample at the start of the last step (`None` before the first).
    pub fn sample(&self) -> Option<&Sample> {
        self.sample.as_ref()
    }

    /// The controls the stick currently commands (clamped to the surface limits).
    pub fn controls(&self) -> Controls {
        self.stick.controls(&self.stick_state, &self.trim.controls).clamped(&self.aircraft.airframe.limits)
    }

    /// Seat motion for the human (pelvis axes) and the specific force at the stick pivot (seat
    /// axes), with the aircraft's derivative and air data at the current state.
    fn seat_base_motion(&self) -> Result<(SeatMotion, Vector3<f64>, f64, AirData), CoupledError> {
        let controls = self.controls();
        let d = self.aircraft.derivatives(self.state.time_s, &self.state, &controls, &self.wind)?;
        let at_pelvis = self.aircraft.seat_motion(&self.state, &d, &self.layout.pelvis_origin_in_body());
        let pm = self.layout.seat_motion_in_pelvis(&at_pelvis);
        let base = SeatMotion { angular_velocity: pm.omega, angular_acceleration: pm.omega_dot, specific_force: pm.specific_force };
        let pivot_body = (self.layout.body_from_seat() * nalgebra::Point3::from(self.stick.params.pivot_in_seat)).coords;
        let at_pivot = self.aircraft.seat_motion(&self.state, &d, &pivot_body);
        let at_cg = self.aircraft.seat_motion(&self.state, &d, &Vector3::zeros());
        let n_z = -at_cg.specific_force_body.z / self.aircraft.gravity_mps2;
        let air = match d.air {
            Some(a) => a,
            None => self.aircraft.air_data(self.state.time_s, &self.state, &self.wind)?,
        };
        Ok((base, frames::body_to_human(&at_pivot.specific_force_body), n_z, air))
    }

    /// A frame of the human in the pelvis frame with its velocity relative to the pelvis, at the
    /// human's current state.
    fn frame_motion(&self, frame: FrameId) -> Result<FrameMotion, CoupledError> {
        let pose = self.human.frame_pose(frame)?;
        let tw = self.human.frame_velocity(frame)?;
        Ok(FrameMotion { pose: pose.to_isometry(), linear_velocity: tw.linear, angular_velocity: tw.angular })
    }

    /// Advances the whole system by one step `dt` (module doc).
    pub fn step(&mut self) -> Result<&Sample, CoupledError> {
        self.advance(Mode { grip_factor: 1.0, stick_free: true, flying: true })?;
        match &self.sample {
            Some(s) => Ok(s),
            None => Err(CoupledError::Invalid { key: "step".into(), why: "no sample recorded".into() }),
        }
    }

    /// The right hand's reference pose (pelvis frame) for stick reference angles.
    fn hand_target(&self, r: &StickReference) -> SpatialTransform {
        iso_to_st(&(self.layout.pelvis_from_stick_grip(&self.stick, r.aileron_rad, r.elevator_rad) * self.grasp.inverse()))
    }

    /// `hand_from_grasp`: the pose of the stick's grip frame in the hand's `r_grip` frame when
    /// the two are coupled without load (set when the hand closes on the grip, at trim).
    pub fn grasp(&self) -> Isometry3<f64> {
        self.grasp
    }

    fn advance(&mut self, mode: Mode) -> Result<(), CoupledError> {
        self.advance_with(mode, None)
    }

    fn advance_with(&mut self, mode: Mode, override_targets: Option<&[Option<SpatialTransform>; 4]>) -> Result<(), CoupledError> {
        let dt = self.dt;
        let t = self.t;
        // 1. gust.
        if mode.flying {
            self.wind.advance(t, dt, &self.state);
        }
        // 2. cognitive level.
        let [phi, _, _] = self.state.euler();
        self.reference = if mode.flying { self.roll.update(dt, phi, self.state.omega_body.x) } else { StickReference::default() };
        let reference = self.reference;
        // 3. stick reference angles → right hand's reference pose (pelvis frame).
        let targets = match override_targets {
            Some(t) => *t,
            None => [Some(self.hand_target(&reference)), Some(self.rest_targets[0]), Some(self.rest_targets[1]), Some(self.rest_targets[2])],
        };
        if !mode.stick_free {
            self.stick_state = StickState { aileron_rad: reference.aileron_rad, elevator_rad: reference.elevator_rad, ..StickState::default() };
        }
        // Seat motion from the aircraft at the start of the step.
        let (base, sf_pivot_seat, load_factor, air) = self.seat_base_motion()?;
        let controls = self.controls();
        let hinge = self.aircraft.hinge_moments(&self.state, &controls, &self.wind)?;
        // 5. grip wrench from the start-of-step states (pelvis frame).
        let hand = self.frame_motion(self.hand_frame)?;
        let thorax = self.frame_motion(self.thorax_frame)?;
        let restraint_n = self.restraint.normal_force(&thorax.pose.translation.vector, &thorax.linear_velocity);
        let pelvis_from_seat = self.layout.pelvis_from_seat();
        let gs = self.stick.grip_motion_in_seat(&self.stick_state);
        let stick_in_pelvis = FrameMotion {
            pose: pelvis_from_seat * gs.pose,
            linear_velocity: pelvis_from_seat.rotation * gs.linear_velocity,
            angular_velocity: pelvis_from_seat.rotation * gs.angular_velocity,
        };
        // The hand's grasp frame (rigid on the hand) is what the grip spring holds to the stick.
        let r_grasp = hand.pose.rotation * self.grasp.translation.vector;
        let grasp = FrameMotion {
            pose: hand.pose * self.grasp,
            linear_velocity: hand.linear_velocity + hand.angular_velocity.cross(&r_grasp),
            angular_velocity: hand.angular_velocity,
        };
        let mut w = self.grip.wrench(&grasp, &stick_in_pelvis, "pelvis");
        // On the hand about its r_grip origin.
        w.torque_on_hand += r_grasp.cross(&w.force_on_hand);
        if mode.grip_factor != 1.0 {
            w.force_on_hand *= mode.grip_factor;
            w.torque_on_hand *= mode.grip_factor;
            w.force_on_stick *= mode.grip_factor;
            w.torque_on_stick *= mode.grip_factor;
        }
        let w_seat = w.rotated(&self.layout.seat_from_pelvis.rotation, "seat");
        // 4. the human.
        let ext = [
            ExternalWrench { frame: self.hand_frame, wrench: Force::new(w.torque_on_hand, w.force_on_hand) },
            ExternalWrench { frame: self.thorax_frame, wrench: Force::new(Vector3::zeros(), self.restraint.normal * restraint_n) },
        ];
        // What the pilot's feed-forward senses of the grip wrench (module doc).
        let sensed = match self.feedforward_wrench {
            FeedForwardWrench::Measured => [None; 4],
            FeedForwardWrench::StickLoad => {
                let tau = self.stick.grip_torques(&self.stick_state, &w_seat.force_on_stick, &w_seat.torque_on_stick);
                let f = pelvis_from_seat.rotation * -self.stick.load_force(&self.stick_state, tau);
                [Some(Force::new(r_grasp.cross(&f), f)), None, None, None]
            }
        };
        let out = self.human.step(dt, &StepInputs { seat: base, targets, wrenches: &ext, sensed })?;
        self.ik_failures += out.limbs.iter().filter(|l| l.ik_held).count();
        if let (true, Some(ik)) = (mode.flying, &out.limbs[0].ik) {
            let st = &mut self.ik_stats;
            st.calls += 1;
            st.not_converged += usize::from(ik.status != IkStatus::Converged);
            st.worst_position_error_m = st.worst_position_error_m.max(ik.position_error);
            st.worst_orientation_error_rad = st.worst_orientation_error_rad.max(ik.orientation_error);
        }
        if mode.flying {
            let gust_mps = match &self.wind {
                Wind::Gust(g) => g.profile(t),
                _ => 0.0,
            };
            self.sample = Some(Sample {
                t,
                stick: self.stick_state,
                reference,
                surfaces: (controls.aileron, controls.elevator),
                hinge,
                grip: w_seat,
                restraint_n,
                aircraft: self.state,
                air,
                load_factor,
                gust_mps,
            });
        }
        // 6. the stick.
        if mode.stick_free {
            let u = StickInputs {
                grip_force_in_seat: w_seat.force_on_stick,
                grip_torque_in_seat: w_seat.torque_on_stick,
                hinge,
                specific_force_in_seat: sf_pivot_seat,
            };
            let next = self.stick.step_rk4(dt, &self.stick_state, &u);
            if !next.to_array().iter().all(|v| v.is_finite()) {
                return Err(CoupledError::Invalid { key: "stick state".into(), why: format!("non-finite at t = {t} s: {next:?}") });
            }
            self.stick_state = next;
        }
        // 7. the aircraft with the new surface angles.
        if mode.flying {
            let controls = self.controls();
            self.state = self.aircraft.step(dt, &self.state, &controls, &self.wind)?;
            self.t += dt;
        }
        Ok(())
    }

    /// The names of the recorded channels (JSBSim-like, unit suffixes), in the order of
    /// [`CoupledSim::record_values`].
    pub fn channel_names(&self) -> Vec<String> {
        let mut n: Vec<String> = [
            "stick_aileron_rad",
            "stick_aileron_ref_rad",
            "stick_elevator_rad",
            "stick_elevator_ref_rad",
            "stick_aileron_rate_rad_s",
            "stick_elevator_rate_rad_s",
            "surface_aileron_rad",
            "surface_elevator_rad",
            "hinge_aileron_Nm",
            "hinge_elevator_Nm",
            "grip_force_x_N",
            "grip_force_y_N",
            "grip_force_z_N",
            "grip_torque_x_Nm",
            "grip_torque_y_Nm",
            "grip_torque_z_Nm",
            "restraint_force_N",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        for dof in Limb::RightArm.dof_names() {
            for part in ["q_rad", "q_ref_rad", "tau_Nm", "tau_ff_Nm", "tau_pd_Nm", "tau_apd_Nm", "util_1"] {
                n.push(format!("{dof}_{part}"));
            }
        }
        for s in [
            "phi_rad",
            "theta_rad",
            "psi_rad",
            "p_rad_s",
            "q_rad_s",
            "r_rad_s",
            "alpha_rad",
            "beta_rad",
            "airspeed_mps",
            "load_factor_g",
            "altitude_m",
            "gust_mps",
        ] {
            n.push(s.into());
        }
        n
    }

    /// The values of [`CoupledSim::channel_names`] for the last sample (the grip wrench is the
    /// force and torque on the hand, seat axes).
    pub fn record_values(&self, out: &mut Vec<f64>) -> Result<(), CoupledError> {
        let s = self.sample.as_ref().ok_or_else(|| CoupledError::Invalid { key: "record".into(), why: "no step taken yet".into() })?;
        out.clear();
        out.extend_from_slice(&[
            s.stick.aileron_rad,
            s.reference.aileron_rad,
            s.stick.elevator_rad,
            s.reference.elevator_rad,
            s.stick.aileron_rate_rad_s,
            s.stick.elevator_rate_rad_s,
            s.surfaces.0,
            s.surfaces.1,
            s.hinge.aileron,
            s.hinge.elevator,
            s.grip.force_on_hand.x,
            s.grip.force_on_hand.y,
            s.grip.force_on_hand.z,
            s.grip.torque_on_hand.x,
            s.grip.torque_on_hand.y,
            s.grip.torque_on_hand.z,
            s.restraint_n,
        ]);
        let o = self.human.outputs();
        for &d in &self.human.human_model().limb(Limb::RightArm).dofs {
            out.extend_from_slice(&[o.q[d], o.q_ref[d], o.tau[d], o.tau_ff[d], o.tau_pd[d], o.tau_apd[d], o.utilisation[d]]);
        }
        let [phi, theta, psi] = s.aircraft.euler();
        let w = s.aircraft.omega_body;
        out.extend_from_slice(&[
            phi,
            theta,
            psi,
            w.x,
            w.y,
            w.z,
            s.air.alpha_rad,
            s.air.beta_rad,
            s.air.airspeed_mps,
            s.load_factor,
            s.aircraft.altitude_m(),
            s.gust_mps,
        ]);
        Ok(())
    }

    /// The 3D scene: frames `aircraft` (in `world_ned`), `seat`, `human_base` (the pilot's base
    /// frame at the pelvis attachment), every body segment
    /// of the pilot, `stick_shaft`; capsules for the pilot's segments and the stick, boxes for
    /// a simple aircraft and the seat (cushion, and the back where the restraint holds the thorax).
    pub fn scene(&self) -> (Vec<FrameDef>, Vec<Primitive>) {
        let model = self.human.model();
        let fd = |n: &str, p: &str| FrameDef { name: n.into(), parent: p.into() };
        let mut frames = vec![fd("aircraft", "world_ned"), fd("seat", "aircraft"), fd("human_base", "seat"), fd("stick_shaft", "seat")];
        for b in model.bodies() {
            let parent = b.parent.map_or("human_base".to_string(), |p| model.bodies()[p.0].name.clone());
            frames.push(fd(&b.name, &parent));
        }
        let skin = [0.85, 0.65, 0.5, 1.0];
        let mut prims = vec![
            Primitive {
                frame: "aircraft".into(),
                id: "fuselage".into(),
                shape: Shape::Box { pose: Isometry3::translation(-1.5, 0.0, 0.0), size: Vector3::new(8.0, 1.3, 1.4) },
                color: [0.8, 0.8, 0.85, 0.3],
            },
            Primitive {
                frame: "aircraft".into(),
                id: "wing".into(),
                shape: Shape::Box { pose: Isometry3::translation(0.0, 0.0, 0.7), size: Vector3::new(1.6, 11.0, 0.15) },
                color: [0.8, 0.8, 0.85, 0.3],
            },
            Primitive {
                frame: "aircraft".into(),
                id: "tail".into(),
                shape: Shape::Box { pose: Isometry3::translation(-5.2, 0.0, -0.6), size: Vector3::new(1.0, 3.5, 0.1) },
                color: [0.8, 0.8, 0.85, 0.3],
            },
            Primitive {
                frame: "stick_shaft".into(),
                id: "stick".into(),
                shape: Shape::Capsule { a: Vector3::zeros(), b: Vector3::new(0.0, 0.0, self.stick.params.length_m), radius: 0.015 },
                color: [0.2, 0.2, 0.2, 1.0],
            },
            // The seat back where the restraint holds the thorax: a 0.08 m board whose front face
            // is 0.117 m behind the thorax point (the hip joints are 0.12 m in front of the seat
            // back, measured horizontally; the trunk reclines 13 deg), across the normal.
            Primitive {
                frame: "human_base".into(),
                id: "seat_back".into(),
                shape: Shape::Box {
                    pose: Isometry3::from_parts(
                        (self.restraint.anchor - self.restraint.normal * 0.157).into(),
                        nalgebra::UnitQuaternion::rotation_between(&Vector3::x(), &self.restraint.normal).unwrap_or_else(nalgebra::UnitQuaternion::identity),
                    ),
                    size: Vector3::new(0.08, 0.45, 0.6),
                },
                color: [0.35, 0.3, 0.25, 0.6],
            },
            Primitive {
                frame: "seat".into(),
                id: "seat_cushion".into(),
                shape: Shape::Box { pose: Isometry3::translation(0.22, 0.0, -0.04), size: Vector3::new(0.45, 0.45, 0.08) },
                color: [0.35, 0.3, 0.25, 0.6],
            },
        ];
        for (i, b) in model.bodies().iter().enumerate() {
            let children: Vec<Vector3<f64>> =
                model.bodies().iter().filter(|c| c.parent.map(|p| p.0) == Some(i)).map(|c| c.joint.parent_from_joint.translation).collect();
            let mut k = 0;
            for c in &children {
                if c.norm() > 1e-3 {
                    prims.push(Primitive {
                        frame: b.name.clone(),
                        id: format!("{}_{k}", b.name),
                        shape: Shape::Capsule { a: Vector3::zeros(), b: *c, radius: 0.035 },
                        color: skin,
                    });
                    k += 1;
                }
            }
            if k == 0 && b.inertia.mass > 0.0 {
                let r = (b.inertia.com.norm() * 0.8).clamp(0.03, 0.1);
                prims.push(Primitive {
                    frame: b.name.clone(),
                    id: format!("{}_0", b.name),
                    shape: Shape::Capsule { a: Vector3::zeros(), b: b.inertia.com * 2.0, radius: r.min(0.06) },
                    color: skin,
                });
            }
        }
        (frames, prims)
    }

    /// The poses `parent_from_frame` of [`CoupledSim::scene`]'s frames now (the body poses from
    /// the last forward kinematics, i.e. at the start of the last step).
    pub fn scene_poses(&self, out: &mut Vec<Isometry3<f64>>) {
        out.clear();
        let s = self.sample.as_ref().map_or(self.state, |s| s.aircraft);
        let st = self.sample.as_ref().map_or(self.stick_state, |s| s.stick);
        out.push(Isometry3::from_parts(Translation3::from(s.position_ned), s.attitude));
        out.push(self.layout.body_from_seat());
        out.push(self.layout.seat_from_pelvis);
        out.push(self.stick.seat_from_shaft(st.aileron_rad, st.elevator_rad));
        for p in &self.human.kinematics().parent_from_body {
            out.push(p.to_isometry());
        }
    }
}

/// How the right arm's IK did over a run: its solution is the reference the arm tracks.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct IkStats {
    /// IK calls.
    pub calls: usize,
    /// Calls that did not end `Converged` (target within the IK's tolerances).
    pub not_converged: usize,
    /// The largest position error of a call's result (m).
    pub worst_position_error_m: f64,
    /// The largest orientation error of a call's result (rad).
    pub worst_orientation_error_rad: f64,
}

/// The result of one condition.
pub struct ConditionRun {
    /// The condition.
    pub condition: Condition,
    /// Every channel per step (and the 3D scene if asked for).
    pub recorder: Recorder,
    /// Wall-clock time of the stepping (s), settling excluded.
    pub wall_s: f64,
    /// Wall-clock time of building and settling (s).
    pub setup_wall_s: f64,
    /// Simulated time (s).
    pub sim_s: f64,
    /// The pilot's URDF (for the MCAP attachment).
    pub urdf: String,
    /// Steps in which a limb's IK did not finish (its last solution was held).
    pub ik_failures: usize,
    /// The right arm's IK over the run.
    pub ik: IkStats,
}

/// A peak over a time window: its value, when, and of which channel or joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Peak {
    /// The peak |value|.
    pub value: f64,
    /// When (s).
    pub time_s: f64,
    /// The joint (for utilisation) or the empty string.
    pub joint: String,
}

impl ConditionRun {
    /// Real-time factor: simulated time over wall time of the stepping.
    pub fn real_time_factor(&self) -> f64 {
        self.sim_s / self.wall_s.max(1e-12)
    }

    /// Peak |f(row)| over the rows with time in `[lo, hi]` s (`row[0]` is the time).
    fn peak_of(&self, lo: f64, hi: f64, f: impl Fn(&[f64]) -> f64) -> (f64, f64) {
        let rec = &self.recorder;
        (0..rec.len()).map(|i| rec.row(i)).filter(|r| (lo..=hi).contains(&r[0])).fold((0.0, 0.0), |best, r| {
            let v = f(r).abs();
            if v > best.0 {
                (v, r[0])
            } else {
                best
            }
        })
    }

    /// The most loaded joint over `[lo, hi]` s: the peak |utilisation| among the recorded
    /// `<joint>_util_1` channels.
    pub fn peak_utilisation(&self, lo: f64, hi: f64) -> Result<Peak, CoupledError> {
        let mut best = Peak { value: 0.0, time_s: 0.0, joint: String::new() };
        for name in self.recorder.channels().iter().filter(|n| n.ends_with("_util_1")) {
            let j = self.recorder.index_of(name)? + 1;
            let (value, time_s) = self.peak_of(lo, hi, |r| r[j]);
            if value > best.value {
                best = Peak { value, time_s, joint: name.trim_end_matches("_util_1").to_string() };
            }
        }
        Ok(best)
    }

    /// The stick's peak deflections off its reference over `[lo, hi]` s (rad),
    /// `[lateral, fore-aft]`.
    pub fn peak_stick_deflection(&self, lo: f64, hi: f64) -> Result<[Peak; 2], CoupledError> {
        let axis = |name: &str| -> Result<Peak, CoupledError> {
            let x = self.recorder.index_of(&format!("stick_{name}_rad"))? + 1;
            let r = self.recorder.index_of(&format!("stick_{name}_ref_rad"))? + 1;
            let (value, time_s) = self.peak_of(lo, hi, |row| row[x] - row[r]);
            Ok(Peak { value, time_s, joint: String::new() })
        };
        Ok([axis("aileron")?, axis("elevator")?])
    }
}

/// Runs one condition of a scenario for `scenario.n_steps()` steps, recording every step and,
/// if `scene_every_n_steps > 0`, the 3D scene every that many steps. `progress(i, n)` is called
/// every 1 % of the steps.
pub fn run_condition(
    scenario: &Scenario,
    condition: &Condition,
    scene_every_n_steps: usize,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<ConditionRun, CoupledError> {
    let t0 = std::time::Instant::now();
    let mut sim = CoupledSim::new(scenario, condition)?;
    let setup_wall_s = t0.elapsed().as_secs_f64();
    let mut rec = Recorder::new(&sim.channel_names())?;
    let n = scenario.n_steps();
    rec.reserve(n);
    if scene_every_n_steps > 0 {
        let (f, p) = sim.scene();
        rec.set_scene(f, p)?;
    }
    let mut row = Vec::new();
    let mut poses = Vec::new();
    let every = (n / 100).max(1);
    let t1 = std::time::Instant::now();
    for i in 0..n {
        sim.step()?;
        sim.record_values(&mut row)?;
        rec.push(sim.sample().map_or(0.0, |s| s.t), &row)?;
        if scene_every_n_steps > 0 && i % scene_every_n_steps == 0 {
            sim.scene_poses(&mut poses);
            rec.push_scene(sim.sample().map_or(0.0, |s| s.t), &poses)?;
        }
        if i % every == 0 || i + 1 == n {
            progress(i + 1, n);
        }
    }
    let wall_s = t1.elapsed().as_secs_f64();
    let urdf = dhm_core::urdf::to_urdf(sim.human.model());
    Ok(ConditionRun {
        condition: condition.clone(),
        recorder: rec,
        wall_s,
        setup_wall_s,
        sim_s: n as f64 * scenario.step_s,
        urdf,
        ik_failures: sim.ik_failures(),
        ik: sim.ik_stats(),
    })
}

/// Writes one condition's CSV (`<name>.csv`) and MCAP log (`<name>.mcap`: 3D scene, every
/// signal, the pilot's URDF and the scenario as attachments, scenario and software version as
/// metadata) into `dir`. Returns the two paths.
pub fn write_condition_outputs(
    dir: &std::path::Path,
    scenario: &Scenario,
    run: &ConditionRun,
) -> Result<(std::path::PathBuf, std::path::PathBuf), CoupledError> {
    use crate::record::{McapAttachment, McapOptions};
    use std::collections::BTreeMap;
    std::fs::create_dir_all(dir).map_err(|e| CoupledError::Invalid { key: "output directory".into(), why: format!("creating {}: {e}", dir.display()) })?;
    let name = &run.condition.name;
    let csv = dir.join(format!("{name}.csv"));
    run.recorder.write_csv_file(&csv)?;
    let scenario_toml = scenario.to_toml_string()?;
    let mut metadata = BTreeMap::new();
    metadata.insert("scenario".to_string(), BTreeMap::from([("toml".to_string(), scenario_toml.clone()), ("condition".to_string(), name.clone())]));
    metadata.insert(
        "software".to_string(),
        BTreeMap::from([("name".to_string(), "dhm".to_string()), ("version".to_string(), env!("CARGO_PKG_VERSION").to_string())]),
    );
    let opts = McapOptions {
        metadata,
        attachments: vec![
            McapAttachment { name: "pilot.urdf".into(), media_type: "application/xml".into(), data: run.urdf.clone().into_bytes() },
            McapAttachment { name: "scenario.toml".into(), media_type: "application/toml".into(), data: scenario_toml.into_bytes() },
        ],
        signal_every_n_rows: 1,
        scene_update_period_s: 1.0,
    };
    let mcap = dir.join(format!("{name}.mcap"));
    run.recorder.write_mcap_file(&mcap, &opts)?;
    Ok((csv, mcap))
}
