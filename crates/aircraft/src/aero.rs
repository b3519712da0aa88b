//! Aerodynamic forces and moments, air data and control-surface hinge moments.
//!
//! # Air data
//! From the air-relative velocity in body axes `v_a = v_b − C_bn W_n = (u_a, v_a, w_a)`
//! (`W_n` = velocity of the air mass in NED; reference §4.2, as JSBSim's FGAuxiliary):
//! `V = |v_a|`, `α = atan2(w_a, u_a)`, `β = asin(v_a/V)`, `q̄ = ½ ρ V²`.
//!
//! # Coefficients (Roskam, stability axes, per rad)
//! Stability axes are body axes turned by α about y: `p_s = p cos α + r sin α`,
//! `r_s = −p sin α + r cos α`; rates are scaled `p̂ = p_s b/(2V)`, `q̂ = q c̄/(2V)`,
//! `r̂ = r_s b/(2V)`, `α̇̂ = α̇ c̄/(2V)`.
//!
//! ```text
//! CL = CL0 + CLα α + CLα̇ α̇̂ + CLq q̂ + CLδe δe
//! CD = CD0 + k CL_s²  (+ CDδe |δe|)      CL_s = CL0 + CLα α + CLδe δe   (polar; or linear CDα α)
//! CY = CYβ β + CYp p̂ + CYr r̂ + CYδa δa + CYδr δr
//! Cl = Clβ β + Clp p̂ + Clr r̂ + Clδa δa + Clδr δr
//! Cm = Cm0 + Cmα α + Cmα̇ α̇̂ + Cmq q̂ + Cmδe δe
//! Cn = Cnβ β + Cnp p̂ + Cnr r̂ + Cnδa δa + Cnδr δr
//! ```
//!
//! Forces: lift and drag act in the stability x–z plane, side force along body y:
//! `X = q̄S(−CD cos α + CL sin α)`, `Y = q̄S CY`, `Z = q̄S(−CD sin α − CL cos α)`.
//! Moments: `(L, M, N)_s = q̄S(b Cl, c̄ Cm, b Cn)` in stability axes, turned back to body axes:
//! `L = L_s cos α − N_s sin α`, `N = L_s sin α + N_s cos α`. The model is linear in α and β
//! (no stall); trim accepts only α inside the airframe's `alpha_trim_range`.
//!
//! Because `CL` and `Cm` depend on α̇, which depends on the accelerations, [`aero_forces`]
//! returns the forces without the α̇ terms plus their coefficients per unit α̇; the equations
//! of motion solve the resulting linear equation for α̇ exactly (see [`crate::eom`]).
//!
//! # Hinge moments
//! `H = η q̄ S_cs c_cs (Ch0 + Chα α_local + Chδ δ)` (reference §1.5). Sign: `H` is the moment
//! *conjugate to the surface angle* — a positive `H` drives the angle positive (elevator TE
//! down; aileron toward right-wing-down), and the power the air puts into the surface is
//! `H δ̇`. Elevator: `α_local = (1 − dε/dα) α + q l_t/V`. Aileron: the left aileron is at `+δa`,
//! the right at `−δa`; by virtual work the moment conjugate to `δa` is `H_left − H_right`,
//! in which the symmetric α part cancels and the roll rate enters through the local angle of
//! attack `∓ p y_a/V`: `H_a = 2 η q̄ S_a c_a (Chδ δa − Chα p y_a/V)` (plus nothing from Ch0).

use crate::airframe::{Airframe, ControlLimits, DragModel};
use crate::error::{check_finite, AircraftError};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

pub use crate::airframe::MIN_AIRSPEED_MPS;

/// Pilot (or autopilot) inputs.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Controls {
    /// Aileron angle δa (rad); + = right wing down (left aileron TE down, right TE up).
    pub aileron: f64,
    /// Elevator angle δe (rad); + = trailing edge down (nose-down pitching moment).
    pub elevator: f64,
    /// Rudder angle δr (rad); + = trailing edge left (nose-left yawing moment).
    pub rudder: f64,
    /// Thrust setting T_set (N): the thrust at the propulsion's reference airspeed; the thrust
    /// along body +x follows from it and the airspeed by the airframe's
    /// [`PropulsionModel`](crate::PropulsionModel) ([`Propulsion::thrust`](crate::Propulsion::thrust)).
    pub thrust: f64,
}

impl Controls {
    /// The controls as `[aileron, elevator, rudder, thrust]`.
    pub fn to_array(&self) -> [f64; 4] {
        [self.aileron, self.elevator, self.rudder, self.thrust]
    }
    /// Build from `[aileron, elevator, rudder, thrust]`.
    pub fn from_array(u: [f64; 4]) -> Self {
        Self { aileron: u[0], elevator: u[1], rudder: u[2], thrust: u[3] }
    }
    /// The controls saturated at the limits.
    pub fn clamped(&self, limits: &ControlLimits) -> Self {
        Self {
            aileron: limits.aileron.clamp(self.aileron),
            elevator: limits.elevator.clamp(self.elevator),
            rudder: limits.rudder.clamp(self.rudder),
            thrust: limits.thrust.clamp(self.thrust),
        }
    }
    /// Error if a control is non-finite or outside its limits (tolerance 1e-9).
    pub fn check(&self, limits: &ControlLimits) -> Result<(), AircraftError> {
        check_finite("controls", &self.to_array())?;
        let tol = 1e-9;
        for (what, value, l) in [
            ("aileron", self.aileron, limits.aileron),
            ("elevator", self.elevator, limits.elevator),
            ("rudder", self.rudder, limits.rudder),
            ("thrust", self.thrust, limits.thrust),
        ] {
            if !l.contains(value, tol) {
                return Err(AircraftError::ControlOutOfRange { what, value, min: l.min, max: l.max });
            }
        }
        Ok(())
    }
}

/// Air data of the current state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AirData {
    /// Air-relative velocity in body axes (m/s).
    pub v_air_body: Vector3<f64>,
    /// True airspeed V (m/s).
    pub airspeed_mps: f64,
    /// Angle of attack α (rad).
    pub alpha_rad: f64,
    /// Sideslip β (rad).
    pub beta_rad: f64,
    /// Dynamic pressure q̄ (Pa).
    pub dynamic_pressure_pa: f64,
    /// Mach number.
    pub mach: f64,
    /// Air density (kg/m³).
    pub density_kg_m3: f64,
}

impl AirData {
    /// Air data from the air-relative body velocity, density and speed of sound.
    pub fn new(v_air_body: Vector3<f64>, density_kg_m3: f64, speed_of_sound_mps: f64) -> Result<Self, AircraftError> {
        let v = v_air_body.norm();
        if v < MIN_AIRSPEED_MPS || !v.is_finite() {
            return Err(AircraftError::AirspeedTooLow { airspeed_mps: v, min_mps: MIN_AIRSPEED_MPS });
        }
        Ok(Self {
            v_air_body,
            airspeed_mps: v,
            alpha_rad: v_air_body.z.atan2(v_air_body.x),
            beta_rad: (v_air_body.y / v).clamp(-1.0, 1.0).asin(),
            dynamic_pressure_pa: 0.5 * density_kg_m3 * v * v,
            mach: v / speed_of_sound_mps,
            density_kg_m3,
        })
    }
}

/// Aerodynamic loads at the cg in body axes, split into the part without α̇ and the part per
/// unit α̇.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroLoads {
    /// Force without the α̇ term (N), body axes.
    pub force_body: Vector3<f64>,
    /// Moment about the cg without the α̇ term (N·m), body axes.
    pub moment_body: Vector3<f64>,
    /// ∂force/∂α̇ (N·s/rad), body axes.
    pub force_per_alpha_dot: Vector3<f64>,
    /// ∂moment/∂α̇ (N·m·s/rad), body axes.
    pub moment_per_alpha_dot: Vector3<f64>,
}

/// Aerodynamic forces and moments (module doc) for air data `air`, body rates `omega_body`
/// (rad/s) and control angles.
pub fn aero_forces(airframe: &Airframe, air: &AirData, omega_body: &Vector3<f64>, controls: &Controls) -> AeroLoads {
    let a = &airframe.aero;
    let g = &airframe.geometry;
    let (alpha, beta, v) = (air.alpha_rad, air.beta_rad, air.airspeed_mps);
    let (ca, sa) = (alpha.cos(), alpha.sin());
    let (p, q, r) = (omega_body.x, omega_body.y, omega_body.z);
    let p_s = p * ca + r * sa;
    let r_s = -p * sa + r * ca;
    let kb = g.span_m / (2.0 * v);
    let kc = g.chord_m / (2.0 * v);
    let (de, da, dr) = (controls.elevator, controls.aileron, controls.rudder);

    let cl_static = a.cl0 + a.cl_alpha * alpha + a.cl_de * de;
    let cl = cl_static + a.cl_q * q * kc;
    let cd = match a.drag_model {
        DragModel::Polar => a.cd0 + a.k_induced * cl_static * cl_static + a.cd_de * de.abs(),
        DragModel::Linear => a.cd0 + a.cd_alpha * alpha + a.cd_de * de,
    };
    let cy = a.cy_beta * beta + (a.cy_p * p_s + a.cy_r * r_s) * kb + a.cy_da * da + a.cy_dr * dr;
    let c_roll = a.cl_beta * beta + (a.cl_p * p_s + a.cl_r * r_s) * kb + a.cl_da * da + a.cl_dr * dr;
    let cm = a.cm0 + a.cm_alpha * alpha + a.cm_q * q * kc + a.cm_de * de;
    let cn = a.cn_beta * beta + (a.cn_p * p_s + a.cn_r * r_s) * kb + a.cn_da * da + a.cn_dr * dr;

    let qs = air.dynamic_pressure_pa * g.wing_area_m2;
    let force_body = Vector3::new(qs * (-cd * ca + cl * sa), qs * cy, qs * (-cd * sa - cl * ca));
    let l_s = qs * g.span_m * c_roll;
    let n_s = qs * g.span_m * cn;
    let moment_body = Vector3::new(l_s * ca - n_s * sa, qs * g.chord_m * cm, l_s * sa + n_s * ca);
    let dlift = qs * a.cl_alpha_dot * kc;
    AeroLoads {
        force_body,
        moment_body,
        force_per_alpha_dot: Vector3::new(dlift * sa, 0.0, -dlift * ca),
        moment_per_alpha_dot: Vector3::new(0.0, qs * g.chord_m * a.cm_alpha_dot * kc, 0.0),
    }
}

/// Hinge moments of the control surfaces (N·m), conjugate to the surface angles (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct HingeMoments {
    /// Moment conjugate to δa (N·m): `H_left − H_right`; positive drives δa positive.
    pub aileron: f64,
    /// Moment on the elevator (both halves, N·m); positive drives the TE down.
    pub elevator: f64,
}

/// Hinge moments for air data `air`, body rates and control angles (module doc).
pub fn hinge_moments(airframe: &Airframe, air: &AirData, omega_body: &Vector3<f64>, controls: &Controls) -> HingeMoments {
    let v = air.airspeed_mps;
    let e = &airframe.hinge.elevator;
    let alpha_t = (1.0 - e.downwash_gradient) * air.alpha_rad + omega_body.y * e.arm_m / v;
    let ch_e = e.ch0 + e.ch_alpha * alpha_t + e.ch_delta * controls.elevator;
    let h_e = e.dynamic_pressure_ratio * air.dynamic_pressure_pa * e.area_m2 * e.chord_m * ch_e;
    let a = &airframe.hinge.aileron;
    let dalpha = omega_body.x * a.arm_m / v; // right wing: +dalpha, left: −dalpha
    let ch_diff = a.ch_alpha * (-2.0 * dalpha) + a.ch_delta * 2.0 * controls.aileron;
    let h_a = a.dynamic_pressure_ratio * air.dynamic_pressure_pa * a.area_m2 * a.chord_m * ch_diff;
    HingeMoments { aileron: h_a, elevator: h_e }
}
