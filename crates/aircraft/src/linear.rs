//! Numerical linearisation about a trim point and modal analysis.
//!
//! # Linear model
//! `ẋ = A x + B u` with the state
//! `x = [u, v, w, p, q, r, φ, θ, ψ, x_n, y_n, z_n]` (m/s, rad/s, rad, m; see [`STATE_NAMES`])
//! and input `u = [δa, δe, δr, T]` (rad, N; [`INPUT_NAMES`]). The nonlinear function is the
//! full model ([`crate::Aircraft::derivatives`], still air) with the attitude built from the
//! Euler angles and the Euler-angle rates
//! `φ̇ = p + (q sin φ + r cos φ) tan θ`, `θ̇ = q cos φ − r sin φ`,
//! `ψ̇ = (q sin φ + r cos φ)/cos θ`. Columns by central differences with steps
//! `h = 1e-6 max(1, |x_k|)`.
//!
//! # Modes
//! [`modes`] takes the eigenvalues of the longitudinal block `(u, w, q, θ)` and of the
//! lateral-directional block `(v, p, r, φ)` of A (the coupling between them vanishes at a
//! wings-level trim up to the tiny sideslip that balances the propeller torque; ψ and the
//! position states only add zero eigenvalues, and the altitude's slow density coupling is
//! left out). Classification: longitudinal — the two roots of largest |λ| are the short
//! period, the other two the phugoid; lateral — the complex pair is the Dutch roll, the real
//! root of largest |λ| the roll subsidence, the smallest the spiral. For each mode:
//! `ω_n = |λ|`, `ζ = −Re λ/|λ|`, time constant `τ = −1/Re λ` (negative when unstable), period
//! `2π/Im λ` if oscillatory.

use crate::aero::Controls;
use crate::eom::{Aircraft, AircraftState};
use crate::error::AircraftError;
use crate::trim::Trim;
use crate::wind::Wind;
use nalgebra::{Complex, SMatrix, SVector, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Number of linear states.
pub const NX: usize = 12;
/// Number of inputs.
pub const NU: usize = 4;
/// State matrix type.
pub type StateMatrix = SMatrix<f64, NX, NX>;
/// Input matrix type.
pub type InputMatrix = SMatrix<f64, NX, NU>;
/// Names of the linear states (with units).
pub const STATE_NAMES: [&str; NX] =
    ["u (m/s)", "v (m/s)", "w (m/s)", "p (rad/s)", "q (rad/s)", "r (rad/s)", "phi (rad)", "theta (rad)", "psi (rad)", "north (m)", "east (m)", "down (m)"];
/// Names of the inputs (with units).
pub const INPUT_NAMES: [&str; NU] = ["aileron (rad)", "elevator (rad)", "rudder (rad)", "thrust setting (N)"];

/// Build an [`AircraftState`] from the linear state vector.
pub fn state_from_vector(x: &SVector<f64, NX>) -> AircraftState {
    AircraftState {
        time_s: 0.0,
        position_ned: Vector3::new(x[9], x[10], x[11]),
        attitude: UnitQuaternion::from_euler_angles(x[6], x[7], x[8]),
        velocity_body: Vector3::new(x[0], x[1], x[2]),
        omega_body: Vector3::new(x[3], x[4], x[5]),
    }
}

/// The linear state vector of an [`AircraftState`].
pub fn vector_from_state(s: &AircraftState) -> SVector<f64, NX> {
    let e = s.euler();
    let v = &s.velocity_body;
    let w = &s.omega_body;
    let r = &s.position_ned;
    SVector::<f64, NX>::from([v.x, v.y, v.z, w.x, w.y, w.z, e[0], e[1], e[2], r.x, r.y, r.z])
}

impl Aircraft {
    /// `ẋ = f(x, u)` in the linear model's coordinates (module doc), still air.
    pub fn euler_state_derivative(&self, x: &SVector<f64, NX>, u: &[f64; NU]) -> Result<SVector<f64, NX>, AircraftError> {
        let s = state_from_vector(x);
        let d = self.derivatives_unchecked(0.0, &s, &Controls::from_array(*u), &Wind::None)?;
        let (phi, theta) = (x[6], x[7]);
        let (p, q, r) = (x[3], x[4], x[5]);
        let a = q * phi.sin() + r * phi.cos();
        let vd = d.velocity_dot_body;
        let wd = d.omega_dot_body;
        let rd = d.position_dot_ned;
        Ok(SVector::<f64, NX>::from([
            vd.x,
            vd.y,
            vd.z,
            wd.x,
            wd.y,
            wd.z,
            p + a * theta.tan(),
            q * phi.cos() - r * phi.sin(),
            a / theta.cos(),
            rd.x,
            rd.y,
            rd.z,
        ]))
    }

    /// A and B by central differences about `trim` (module doc).
    pub fn linearize(&self, trim: &Trim) -> Result<(StateMatrix, InputMatrix), AircraftError> {
        let x0 = vector_from_state(&trim.state);
        let u0 = trim.controls.to_array();
        let mut a = StateMatrix::zeros();
        let mut b = InputMatrix::zeros();
        for k in 0..NX {
            let h = 1e-6 * x0[k].abs().max(1.0);
            let (mut xp, mut xm) = (x0, x0);
            xp[k] += h;
            xm[k] -= h;
            let col = (self.euler_state_derivative(&xp, &u0)? - self.euler_state_derivative(&xm, &u0)?) / (2.0 * h);
            a.set_column(k, &col);
        }
        for k in 0..NU {
            let h = 1e-6 * u0[k].abs().max(1.0);
            let (mut up, mut um) = (u0, u0);
            up[k] += h;
            um[k] -= h;
            let col = (self.euler_state_derivative(&x0, &up)? - self.euler_state_derivative(&x0, &um)?) / (2.0 * h);
            b.set_column(k, &col);
        }
        Ok((a, b))
    }
}

/// The classical rigid-body modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ModeKind {
    /// Longitudinal, fast: α and q.
    ShortPeriod,
    /// Longitudinal, slow: speed and height exchange.
    Phugoid,
    /// Lateral-directional oscillation: β, r, φ.
    DutchRoll,
    /// Lateral, fast real root: roll rate.
    RollSubsidence,
    /// Lateral, slow real root: heading/bank divergence or convergence.
    Spiral,
}

impl ModeKind {
    /// A readable name.
    pub fn name(&self) -> &'static str {
        match self {
            ModeKind::ShortPeriod => "short period",
            ModeKind::Phugoid => "phugoid",
            ModeKind::DutchRoll => "Dutch roll",
            ModeKind::RollSubsidence => "roll subsidence",
            ModeKind::Spiral => "spiral",
        }
    }
}

/// One mode of the linear model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Mode {
    /// Which mode.
    pub kind: ModeKind,
    /// Eigenvalue λ (1/s), `[re, im]` in JSON; for a complex pair the one with Im λ > 0.
    pub eigenvalue: Complex<f64>,
    /// Natural frequency ω_n = |λ| (rad/s).
    pub natural_frequency_rad_s: f64,
    /// Damping ratio ζ = −Re λ/|λ|.
    pub damping_ratio: f64,
    /// Time constant τ = −1/Re λ (s); negative for an unstable mode.
    pub time_constant_s: f64,
    /// Period 2π/Im λ (s) for an oscillatory mode.
    pub period_s: Option<f64>,
}

impl Mode {
    fn new(kind: ModeKind, l: Complex<f64>) -> Self {
        let wn = l.norm();
        Self {
            kind,
            eigenvalue: l,
            natural_frequency_rad_s: wn,
            damping_ratio: if wn > 0.0 { -l.re / wn } else { 0.0 },
            time_constant_s: -1.0 / l.re,
            period_s: if l.im.abs() > 0.0 { Some(2.0 * std::f64::consts::PI / l.im.abs()) } else { None },
        }
    }
}

fn block(a: &StateMatrix, idx: [usize; 4]) -> SMatrix<f64, 4, 4> {
    SMatrix::<f64, 4, 4>::from_fn(|i, j| a[(idx[i], idx[j])])
}

/// Relative size below which an eigenvalue's imaginary part counts as zero.
const IMAG_TOL: f64 = 1e-9;

fn sorted_eigenvalues(m: &SMatrix<f64, 4, 4>) -> Vec<Complex<f64>> {
    let mut ev: Vec<Complex<f64>> = m.complex_eigenvalues().iter().copied().collect();
    ev.sort_by(|x, y| x.norm().total_cmp(&y.norm()));
    ev
}

/// Report a group of eigenvalues: a complex pair as one mode (Im > 0), real roots each.
fn push_group(out: &mut Vec<Mode>, kind: ModeKind, group: &[Complex<f64>]) {
    for l in group {
        let is_complex = l.im.abs() > IMAG_TOL * l.norm().max(1e-12);
        if !is_complex {
            out.push(Mode::new(kind, Complex::new(l.re, 0.0)));
        } else if l.im > 0.0 {
            out.push(Mode::new(kind, *l));
        }
    }
}

/// Classify the modes of a linear model from [`crate::Aircraft::linearize`] (module doc).
pub fn modes(a: &StateMatrix) -> Vec<Mode> {
    let mut out = Vec::new();
    let lon = sorted_eigenvalues(&block(a, [0, 2, 4, 7]));
    push_group(&mut out, ModeKind::ShortPeriod, &lon[2..4]);
    push_group(&mut out, ModeKind::Phugoid, &lon[0..2]);

    let lat = sorted_eigenvalues(&block(a, [1, 3, 5, 6]));
    let is_complex = |l: &Complex<f64>| l.im.abs() > IMAG_TOL * l.norm().max(1e-12);
    let complex: Vec<Complex<f64>> = lat.iter().copied().filter(is_complex).collect();
    let real: Vec<Complex<f64>> = lat.iter().copied().filter(|l| !is_complex(l)).collect();
    if complex.len() == 2 && real.len() == 2 {
        push_group(&mut out, ModeKind::DutchRoll, &complex);
        push_group(&mut out, ModeKind::RollSubsidence, &real[1..2]);
        push_group(&mut out, ModeKind::Spiral, &real[0..1]);
    } else {
        // Four real roots (or two pairs): largest = roll, smallest = spiral, the middle two
        // are the (non-oscillatory) Dutch roll.
        push_group(&mut out, ModeKind::RollSubsidence, &lat[3..4]);
        push_group(&mut out, ModeKind::DutchRoll, &lat[1..3]);
        push_group(&mut out, ModeKind::Spiral, &lat[0..1]);
    }
    out
}
