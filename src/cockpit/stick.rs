//! The centre stick: two rotational DOF with inertia, the cable pulls of the paper's
//! eqs. (14a–d), travel limits as stiff end stops, and its kinematics.
//!
//! # Coordinates and signs
//! `φ*_ail` (lateral) and `φ*_ele` (fore-aft) are the stick angles, in radians, measured from
//! the trimmed stick position. The shaft frame is `R_mount_from_shaft = Rx(φ*_ail) · Ry(φ*_ele)`
//! in the stick-mount frame (at the pivot, parallel to the seat frame: x forward, y left,
//! z up, shaft along +z at neutral): the lateral axis is fixed to the airframe (a fore-aft
//! torque tube) and the fore-aft axis rides on it. Hence, per 14 CFR 23.779 and the `aircraft`
//! crate's signs:
//! * `φ*_ail > 0`: stick top to the right (a positive turn about x moves +z towards −y),
//!   positive aileron `δa` = right wing down;
//! * `φ*_ele > 0`: stick top forward, positive elevator `δe` = trailing edge down = nose down;
//!   stick aft (`φ*_ele < 0`) = nose up.
//!
//! # Cable pulls, eqs. (14a–d)
//! `φ* = n_G · φ` (14a, b) with `φ` the surface angle relative to trim, so the surface angle is
//! `δ = δ_trim + φ*/n_G`; the hinge moment `τ` of the surface reaches the stick as
//! `τ* = τ / n_G` (14c, d: `τ = τ* n_G`), which keeps the power `τ φ̇ = τ* φ̇*`. Friction and
//! cable stretch are neglected (paper).
//!
//! # Trim: a trim tab, not a trim spring
//! The aircraft is trimmed with a **trim tab** on each surface (Airplane A, a Cessna 172/182
//! class aircraft, has an elevator trim tab; the ailerons a ground-adjustable one). A tab set
//! at a fixed angle adds a hinge moment `η q̄ S c Ch_δt δ_t`, proportional to the surface's
//! dynamic pressure like the rest of `H`, set at trim so that it cancels `H_trim` there:
//! `H_tab(q̄) = −H_trim q̄ / q̄_trim` ([`StickTrim::dynamic_pressure_pa`]; the tail's `η` is a
//! constant ratio and cancels). The stick sees `(H + H_tab)/n_G`, so at the trimmed surface
//! angles and angle of attack the stick force is zero at any q̄: the stick's zero-force point
//! stays at the trim deflection as q̄ changes in a gust. A trim *spring* (bungee) instead adds a
//! constant moment `−H_trim`, independent of q̄ (a trim spring); it is kept as the
//! cockpit file's `stick.trim_device = "spring"` ([`TrimDevice`]).
//!
//! # Dynamics
//! Per axis `I φ̈* = τ_grip + τ_hinge + τ_mass − c φ̇* + τ_stop`, with
//! * `τ_grip = a · ((p_grip − p_pivot) × f + m)`, the grip wrench (force `f` at the grip point,
//!   torque `m`) projected on the axis `a` (`a_ail = x`, `a_ele = Rx(φ*_ail) y`);
//! * `τ_mass = a · (r_cg × (−m_stick f_sp))`, the specific force `f_sp` of the aircraft at the
//!   pivot acting on the stick's mass (an inverted pendulum at 1 g); the aircraft's angular
//!   acceleration and the gyroscopic coupling of the two axes are neglected (rates are small);
//! * `c` a viscous damping standing in for cable friction; `I` the stick's inertia plus the
//!   surfaces' reflected through the gearing (`I_surface / n_G²`), constant and diagonal;
//! * `τ_stop = −k (φ* − φ*_lim) − c_stop φ̇*` beyond a travel limit (a stiff spring-damper end
//!   stop, not a hard constraint, so a fixed-step integrator needs no event handling). The
//!   limits are the airframe's surface limits through the gearing:
//!   `φ*_lim = n_G (δ_lim − δ_trim)`.

use super::CockpitError;
use crate::coupling::FrameMotion;
use aircraft::{ControlLimits, Controls, HingeMoments};
use dhm_core::math::{first_out_of_range, Bound};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// What holds the surfaces at their trimmed angles with no stick force (module doc, "Trim").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrimDevice {
    /// A trim tab on each surface: its moment `−H_trim q̄ / q̄_trim` scales with dynamic pressure.
    #[default]
    Tab,
    /// A trim spring (bungee) on each stick axis: a constant moment `−H_trim`.
    Spring,
}

/// Geometry and dynamic parameters of the stick (from the cockpit file's `[stick]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickParams {
    /// Pivot position in the seat frame (m).
    pub pivot_in_seat: Vector3<f64>,
    /// Pivot-to-grip-point length along the shaft (m). Default 0.55.
    pub length_m: f64,
    /// Orientation of the grip frame relative to the shaft frame (`shaft_from_grip`).
    pub shaft_from_grip_rotation: UnitQuaternion<f64>,
    /// Cable gearing `n_G` (stick angle / surface angle, eqs. (14)). Default 1.0; > 0.
    pub cable_gearing: f64,
    /// Inertia about the pivot axes `[aileron, elevator]` (kg m²), surfaces included.
    /// Default [0.45, 0.65].
    pub inertia_kg_m2: [f64; 2],
    /// Viscous damping `[aileron, elevator]` (N m s/rad). Default [0.5, 0.5].
    pub damping_nms_per_rad: [f64; 2],
    /// Stick mass (kg). Default 1.0.
    pub mass_kg: f64,
    /// Distance of the stick's mass centre above the pivot along the shaft (m). Default 0.30.
    pub cg_from_pivot_m: f64,
    /// End-stop stiffness (N m/rad). Default 5000.
    pub end_stop_stiffness_nm_per_rad: f64,
    /// End-stop damping, active beyond a limit (N m s/rad). Default 40.
    pub end_stop_damping_nms_per_rad: f64,
    /// What cancels the trimmed hinge moments. Default [`TrimDevice::Tab`].
    pub trim_device: TrimDevice,
}

impl StickParams {
    /// Checks the ranges (finite; length, gearing, inertias > 0; the rest ≥ 0).
    pub fn validate(&self) -> Result<(), CockpitError> {
        let bad = |key: &str, why: String| Err(CockpitError::Invalid { key: format!("stick.{key}"), why });
        if !self.pivot_in_seat.iter().all(|x| x.is_finite()) {
            return bad("pivot_in_seat_m", format!("must be finite, got {:?}", self.pivot_in_seat));
        }
        let pos = [
            ("length_m", self.length_m),
            ("cable_gearing", self.cable_gearing),
            ("inertia_aileron_kg_m2", self.inertia_kg_m2[0]),
            ("inertia_elevator_kg_m2", self.inertia_kg_m2[1]),
        ];
        if let Some((k, why)) = first_out_of_range(&pos, Bound::Positive) {
            return bad(k, why);
        }
        let nonneg = [
            ("damping_aileron_nms_per_rad", self.damping_nms_per_rad[0]),
            ("damping_elevator_nms_per_rad", self.damping_nms_per_rad[1]),
            ("mass_kg", self.mass_kg),
            ("cg_from_pivot_m", self.cg_from_pivot_m),
            ("end_stop_stiffness_nm_per_rad", self.end_stop_stiffness_nm_per_rad),
            ("end_stop_damping_nms_per_rad", self.end_stop_damping_nms_per_rad),
        ];
        if let Some((k, why)) = first_out_of_range(&nonneg, Bound::NonNegative) {
            return bad(k, why);
        }
        Ok(())
    }
}

/// The trimmed surface deflections and their hinge moments, the stick's zero.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StickTrim {
    /// Aileron angle at zero stick (rad, aircraft sign).
    pub aileron_rad: f64,
    /// Elevator angle at zero stick (rad, aircraft sign).
    pub elevator_rad: f64,
    /// Hinge moments at the trimmed state, cancelled there by the trim tabs (N m).
    pub hinge: HingeMoments,
    /// Free-stream dynamic pressure `q̄_trim` at the trimmed state (Pa), the scale of the tabs'
    /// moment `−H_trim q̄ / q̄_trim`; > 0 whenever `hinge` is not zero.
    pub dynamic_pressure_pa: f64,
}

impl StickTrim {
    /// The trim device's moments at free-stream dynamic pressure `q̄` (Pa): a tab's
    /// `−H_trim q̄ / q̄_trim`, a spring's `−H_trim` (module doc); zero without a trim dynamic
    /// pressure (then `H_trim` is zero, [`Stick::new`]).
    pub fn device_hinge(&self, device: TrimDevice, dynamic_pressure_pa: f64) -> HingeMoments {
        let r = match device {
            TrimDevice::Tab if self.dynamic_pressure_pa > 0.0 => dynamic_pressure_pa / self.dynamic_pressure_pa,
            TrimDevice::Tab => 0.0,
            TrimDevice::Spring => 1.0,
        };
        HingeMoments { aileron: -self.hinge.aileron * r, elevator: -self.hinge.elevator * r }
    }
}

/// Travel limits in stick angles (rad): `n_G (δ_lim − δ_trim)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickLimits {
    /// `[min, max]` of `φ*_ail`.
    pub aileron_rad: [f64; 2],
    /// `[min, max]` of `φ*_ele`.
    pub elevator_rad: [f64; 2],
}

/// The integrated state of the stick.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct StickState {
    /// `φ*_ail`, lateral stick angle from trim (rad, + = right).
    pub aileron_rad: f64,
    /// `φ*_ele`, fore-aft stick angle from trim (rad, + = forward).
    pub elevator_rad: f64,
    /// `φ̇*_ail` (rad/s).
    pub aileron_rate_rad_s: f64,
    /// `φ̇*_ele` (rad/s).
    pub elevator_rate_rad_s: f64,
}

impl StickState {
    /// `[φ*_ail, φ*_ele, φ̇*_ail, φ̇*_ele]`.
    pub fn to_array(&self) -> [f64; 4] {
        [self.aileron_rad, self.elevator_rad, self.aileron_rate_rad_s, self.elevator_rate_rad_s]
    }
    /// From `[φ*_ail, φ*_ele, φ̇*_ail, φ̇*_ele]`.
    pub fn from_array(x: [f64; 4]) -> Self {
        Self { aileron_rad: x[0], elevator_rad: x[1], aileron_rate_rad_s: x[2], elevator_rate_rad_s: x[3] }
    }
    /// `self + h · rates` (one explicit stage of an integrator).
    pub fn advanced(&self, h: f64, d: &StickRates) -> Self {
        Self {
            aileron_rad: self.aileron_rad + h * d.aileron_rad_s,
            elevator_rad: self.elevator_rad + h * d.elevator_rad_s,
            aileron_rate_rad_s: self.aileron_rate_rad_s + h * d.aileron_rad_s2,
            elevator_rate_rad_s: self.elevator_rate_rad_s + h * d.elevator_rad_s2,
        }
    }
}

/// The time derivative of a [`StickState`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StickRates {
    /// `φ̇*_ail` (rad/s).
    pub aileron_rad_s: f64,
    /// `φ̇*_ele` (rad/s).
    pub elevator_rad_s: f64,
    /// `φ̈*_ail` (rad/s²).
    pub aileron_rad_s2: f64,
    /// `φ̈*_ele` (rad/s²).
    pub elevator_rad_s2: f64,
}

/// What drives the stick during a step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StickInputs {
    /// Force of the hand on the stick at the grip point, seat axes (N) (the grip's
    /// `force_on_handle`).
    pub grip_force_in_seat: Vector3<f64>,
    /// Torque of the hand on the stick about the grip point, seat axes (N m).
    pub grip_torque_in_seat: Vector3<f64>,
    /// The surfaces' hinge moments from the aircraft (N m, aircraft signs).
    pub hinge: HingeMoments,
    /// The aircraft's specific force at the pivot, seat axes (m/s²); (0, 0, g) in level flight.
    pub specific_force_in_seat: Vector3<f64>,
    /// Free-stream dynamic pressure q̄ (Pa), which scales the trim tabs' moment.
    pub dynamic_pressure_pa: f64,
}

/// The stick with its cable pulls and limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stick {
    /// Geometry and dynamics.
    pub params: StickParams,
    /// The trimmed deflections (the stick's zero).
    pub trim: StickTrim,
    /// Travel limits (stick angles).
    pub limits: StickLimits,
}

impl Stick {
    /// A stick with the airframe's surface limits turned into stick travel through the gearing.
    pub fn new(params: StickParams, surface_limits: &ControlLimits, trim: StickTrim) -> Result<Stick, CockpitError> {
        params.validate()?;
        let n = params.cable_gearing;
        let a = surface_limits.aileron;
        let e = surface_limits.elevator;
        if !(a.min <= trim.aileron_rad && trim.aileron_rad <= a.max) {
            return Err(CockpitError::Invalid {
                key: "trim.aileron".into(),
                why: format!("{} rad is outside the aileron limits [{}, {}]", trim.aileron_rad, a.min, a.max),
            });
        }
        let trimmed = trim.hinge.aileron != 0.0 || trim.hinge.elevator != 0.0;
        if !(trim.dynamic_pressure_pa.is_finite() && trim.dynamic_pressure_pa >= 0.0) || (trimmed && trim.dynamic_pressure_pa <= 0.0) {
            return Err(CockpitError::Invalid {
                key: "trim.dynamic_pressure_pa".into(),
                why: format!("must be finite and > 0 with a trim hinge moment {:?}, got {}", trim.hinge, trim.dynamic_pressure_pa),
            });
        }
        if !(e.min <= trim.elevator_rad && trim.elevator_rad <= e.max) {
            return Err(CockpitError::Invalid {
                key: "trim.elevator".into(),
                why: format!("{} rad is outside the elevator limits [{}, {}]", trim.elevator_rad, e.min, e.max),
            });
        }
        let limits = StickLimits {
            aileron_rad: [n * (a.min - trim.aileron_rad), n * (a.max - trim.aileron_rad)],
            elevator_rad: [n * (e.min - trim.elevator_rad), n * (e.max - trim.elevator_rad)],
        };
        Ok(Stick { params, trim, limits })
    }

    /// Surface angles `(δa, δe)` (rad) for a stick state: `δ = δ_trim + φ*/n_G` (eqs. 14a, b).
    pub fn surface_angles(&self, s: &StickState) -> (f64, f64) {
        let n = self.params.cable_gearing;
        (self.trim.aileron_rad + s.aileron_rad / n, self.trim.elevator_rad + s.elevator_rad / n)
    }

    /// Stick angles `(φ*_ail, φ*_ele)` that give the surface angles `(δa, δe)`.
    pub fn stick_angles_for(&self, aileron_rad: f64, elevator_rad: f64) -> (f64, f64) {
        let n = self.params.cable_gearing;
        (n * (aileron_rad - self.trim.aileron_rad), n * (elevator_rad - self.trim.elevator_rad))
    }

    /// The aircraft's controls with aileron and elevator from the stick; rudder and thrust
    /// from `base` (the trim).
    pub fn controls(&self, s: &StickState, base: &Controls) -> Controls {
        let (aileron, elevator) = self.surface_angles(s);
        Controls { aileron, elevator, ..*base }
    }

    /// Torques on the stick `[aileron, elevator]` from the hinge moments `hinge` and the trim
    /// device's at free-stream dynamic pressure `q̄` (Pa): with tabs `(H − H_trim q̄/q̄_trim)/n_G`,
    /// with a spring `(H − H_trim)/n_G` (eqs. 14c, d; module doc).
    pub fn hinge_torques(&self, hinge: &HingeMoments, dynamic_pressure_pa: f64) -> [f64; 2] {
        let n = self.params.cable_gearing;
        let tab = self.trim.device_hinge(self.params.trim_device, dynamic_pressure_pa);
        [(hinge.aileron + tab.aileron) / n, (hinge.elevator + tab.elevator) / n]
    }

    /// `R_mount_from_shaft = Rx(φ*_ail) Ry(φ*_ele)`.
    pub fn shaft_rotation(aileron_rad: f64, elevator_rad: f64) -> UnitQuaternion<f64> {
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), aileron_rad) * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), elevator_rad)
    }

    /// The two joint axes in seat axes: `[x, Rx(φ*_ail) y]`.
    pub fn axes_in_seat(aileron_rad: f64) -> [Vector3<f64>; 2] {
        let (s, c) = aileron_rad.sin_cos();
        [Vector3::x(), Vector3::new(0.0, c, s)]
    }

    /// `seat_from_shaft`: the shaft frame (origin at the pivot) in the seat frame.
    pub fn seat_from_shaft(&self, aileron_rad: f64, elevator_rad: f64) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.params.pivot_in_seat), Self::shaft_rotation(aileron_rad, elevator_rad))
    }

    /// `seat_from_grip`: the grip frame (the pose the hand's `r_grip` frame is held to) in the
    /// seat frame, for stick angles (the forward kinematics of the stick).
    pub fn seat_from_grip(&self, aileron_rad: f64, elevator_rad: f64) -> Isometry3<f64> {
        let shaft_from_grip = Isometry3::from_parts(Translation3::new(0.0, 0.0, self.params.length_m), self.params.shaft_from_grip_rotation);
        self.seat_from_shaft(aileron_rad, elevator_rad) * shaft_from_grip
    }

    /// The grip frame's pose and velocity in the seat frame (which moves with the aircraft).
    pub fn grip_motion_in_seat(&self, s: &StickState) -> FrameMotion {
        let pose = self.seat_from_grip(s.aileron_rad, s.elevator_rad);
        let [a_ail, a_ele] = Self::axes_in_seat(s.aileron_rad);
        let omega = a_ail * s.aileron_rate_rad_s + a_ele * s.elevator_rate_rad_s;
        let r = pose.translation.vector - self.params.pivot_in_seat;
        FrameMotion { pose, linear_velocity: omega.cross(&r), angular_velocity: omega }
    }

    /// Generalised torques `[aileron, elevator]` (N m) of a force `f` at the grip point and a
    /// torque `m`, both in seat axes: `a · ((p_grip − p_pivot) × f + m)`.
    pub fn grip_torques(&self, s: &StickState, force_in_seat: &Vector3<f64>, torque_in_seat: &Vector3<f64>) -> [f64; 2] {
        let r = Self::shaft_rotation(s.aileron_rad, s.elevator_rad) * Vector3::new(0.0, 0.0, self.params.length_m);
        let m = r.cross(force_in_seat) + torque_in_seat;
        let [a_ail, a_ele] = Self::axes_in_seat(s.aileron_rad);
        [a_ail.dot(&m), a_ele.dot(&m)]
    }

    /// The load force: the smallest force at the grip point (seat axes, N) whose generalised
    /// torques are `tau` `[aileron, elevator]` (N m), `f = C (CᵀC)⁻¹ τ` with the columns
    /// `c_i = a_i × (p_grip − p_pivot)`. It is the part of a grip wrench that moves the stick;
    /// the rest is reacted by the pivot.
    pub fn load_force(&self, s: &StickState, tau: [f64; 2]) -> Vector3<f64> {
        self.load_force_at(s, self.params.length_m, tau)
    }

    /// [`Stick::load_force`] at a point `lever_m` from the pivot along the shaft (m, > 0): the
    /// force there, perpendicular to the shaft, whose torques about the two axes are `tau`.
    pub fn load_force_at(&self, s: &StickState, lever_m: f64, tau: [f64; 2]) -> Vector3<f64> {
        let r = Self::shaft_rotation(s.aileron_rad, s.elevator_rad) * Vector3::new(0.0, 0.0, lever_m);
        let [a_ail, a_ele] = Self::axes_in_seat(s.aileron_rad);
        let c = nalgebra::Matrix3x2::from_columns(&[a_ail.cross(&r), a_ele.cross(&r)]);
        // CᵀC = L² [[cos²φ*_ele, 0], [0, 1]] (the two tangents are orthogonal), invertible for
        // |φ*_ele| < 90°, which the end stops keep.
        let g = c.transpose() * c;
        let x = nalgebra::Vector2::new(tau[0] / g[(0, 0)], tau[1] / g[(1, 1)]);
        c * x
    }

    /// The stick's state whose shaft points at `point_in_seat` (seat frame, m), moving with
    /// `velocity_in_seat` (m/s, relative to the seat), and that point's distance from the pivot
    /// (m): the stick kinematics inverted, as the paper's coupling needs it ("the pose of the
    /// right hand is transformed to the flaps angles"). With `r = p − p_pivot` and the shaft
    /// direction `R_mount_from_shaft z = (sin φ*_ele, −sin φ*_ail cos φ*_ele, cos φ*_ail cos φ*_ele)`:
    /// `φ*_ail = atan2(−r_y, r_z)`, `φ*_ele = atan2(r_x, √(r_y² + r_z²))`; the rates from
    /// `v = Σ φ̇*_i (a_i × r)` on the two orthogonal tangents `c_i = a_i × r`,
    /// `φ̇*_i = c_i·v / |c_i|²` (the velocity along the shaft moves no angle).
    pub fn state_from_point(&self, point_in_seat: &Vector3<f64>, velocity_in_seat: &Vector3<f64>) -> (StickState, f64) {
        let r = point_in_seat - self.params.pivot_in_seat;
        let aileron_rad = (-r.y).atan2(r.z);
        let elevator_rad = r.x.atan2(r.y.hypot(r.z));
        let [a_ail, a_ele] = Self::axes_in_seat(aileron_rad);
        let (c0, c1) = (a_ail.cross(&r), a_ele.cross(&r));
        let state = StickState {
            aileron_rad,
            elevator_rad,
            aileron_rate_rad_s: c0.dot(velocity_in_seat) / c0.norm_squared(),
            elevator_rate_rad_s: c1.dot(velocity_in_seat) / c1.norm_squared(),
        };
        (state, r.norm())
    }

    /// The time derivative of the stick state (module doc).
    pub fn rates(&self, s: &StickState, u: &StickInputs) -> StickRates {
        let p = &self.params;
        let grip = self.grip_torques(s, &u.grip_force_in_seat, &u.grip_torque_in_seat);
        let hinge = self.hinge_torques(&u.hinge, u.dynamic_pressure_pa);
        let r_cg = Self::shaft_rotation(s.aileron_rad, s.elevator_rad) * Vector3::new(0.0, 0.0, p.cg_from_pivot_m);
        let m_mass = r_cg.cross(&(-p.mass_kg * u.specific_force_in_seat));
        let [a_ail, a_ele] = Self::axes_in_seat(s.aileron_rad);
        let mass = [a_ail.dot(&m_mass), a_ele.dot(&m_mass)];
        let angles = [s.aileron_rad, s.elevator_rad];
        let rates = [s.aileron_rate_rad_s, s.elevator_rate_rad_s];
        let lims = [self.limits.aileron_rad, self.limits.elevator_rad];
        let mut acc = [0.0; 2];
        for i in 0..2 {
            let stop = self.end_stop_torque(angles[i], rates[i], lims[i]);
            let tau = grip[i] + hinge[i] + mass[i] - p.damping_nms_per_rad[i] * rates[i] + stop;
            acc[i] = tau / p.inertia_kg_m2[i];
        }
        StickRates { aileron_rad_s: rates[0], elevator_rad_s: rates[1], aileron_rad_s2: acc[0], elevator_rad_s2: acc[1] }
    }

    /// The end-stop torque for one axis (zero inside the travel).
    pub fn end_stop_torque(&self, angle: f64, rate: f64, lim: [f64; 2]) -> f64 {
        let k = self.params.end_stop_stiffness_nm_per_rad;
        let c = self.params.end_stop_damping_nms_per_rad;
        if angle > lim[1] {
            -k * (angle - lim[1]) - c * rate
        } else if angle < lim[0] {
            -k * (angle - lim[0]) - c * rate
        } else {
            0.0
        }
    }

    /// One classical RK4 step of the stick alone with the inputs held over the step (for a
    /// stick driven by given forces; the coupled loop integrates [`Stick::rates`] with the
    /// rest of the state).
    pub fn step_rk4(&self, dt: f64, s: &StickState, u: &StickInputs) -> StickState {
        let k1 = self.rates(s, u);
        let k2 = self.rates(&s.advanced(0.5 * dt, &k1), u);
        let k3 = self.rates(&s.advanced(0.5 * dt, &k2), u);
        let k4 = self.rates(&s.advanced(dt, &k3), u);
        let combined = StickRates {
            aileron_rad_s: (k1.aileron_rad_s + 2.0 * k2.aileron_rad_s + 2.0 * k3.aileron_rad_s + k4.aileron_rad_s) / 6.0,
            elevator_rad_s: (k1.elevator_rad_s + 2.0 * k2.elevator_rad_s + 2.0 * k3.elevator_rad_s + k4.elevator_rad_s) / 6.0,
            aileron_rad_s2: (k1.aileron_rad_s2 + 2.0 * k2.aileron_rad_s2 + 2.0 * k3.aileron_rad_s2 + k4.aileron_rad_s2) / 6.0,
            elevator_rad_s2: (k1.elevator_rad_s2 + 2.0 * k2.elevator_rad_s2 + 2.0 * k3.elevator_rad_s2 + k4.elevator_rad_s2) / 6.0,
        };
        s.advanced(dt, &combined)
    }
}
