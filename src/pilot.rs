//! The pilot's cognitive level (paper Fig. 5): a slow roll PID that sets the lateral stick
//! reference `φ*_ail,ref` to hold the roll angle `φ_ref = 0`; the fore-aft reference is
//! `φ*_ele,ref = 0` (the aircraft is stable in pitch).
//!
//! # Law
//! `e = φ_ref − φ`, `u = k_p e + k_i ∫e dt − k_d φ̇`, `φ*_ail,ref = clamp(u, u_min, u_max)`,
//! the derivative taken on the measured roll rate (no derivative kick on a change of `φ_ref`).
//! A positive roll (right wing down) gives a negative error and a negative (left) stick: the
//! stick sense of [`crate::cockpit::stick`]. Anti-windup by conditional integration: the
//! integral is frozen while the output is saturated and the error drives it further into the
//! limit, and it is clamped so that `k_i ∫e` alone never exceeds the output range.
//!
//! # Gains
//! Airplane A's roll: steady roll rate per aileron `−(C_lδa/C_lp)(2V/b) ≈ (0.229/0.484)·12.2
//! ≈ 5.8 (rad/s)/rad` at 67 m/s, roll time constant `T_R ≈ 0.1–0.3 s`. With `k_p = 0.2` the
//! roll loop crosses over at `≈ 5.8 · 0.2 ≈ 1.2 rad/s`, several times below the arm's PD loop
//! (≥ 10 rad/s) and its reaction time (`1/T_r` = 5–10 rad/s), so the two do not interfere —
//! the paper's "slow" cognitive controller. `k_i = 0.05 /s` removes a steady bank over some
//! ten seconds; `k_d = 0.05 s` adds roll-rate damping. Output limited to the stick travel.

use dhm_core::math::{first_out_of_range, Bound};
use serde::{Deserialize, Serialize};

/// Gains and limits of the roll PID.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RollPidParams {
    /// `k_p`: stick angle per roll error (rad/rad). Default 0.2.
    #[serde(default = "default_kp")]
    pub kp: f64,
    /// `k_i`: (rad/rad)/s. Default 0.05.
    #[serde(default = "default_ki")]
    pub ki_per_s: f64,
    /// `k_d`: stick angle per roll rate (rad per rad/s). Default 0.05.
    #[serde(default = "default_kd")]
    pub kd_s: f64,
    /// Output limits `[min, max]` (stick rad); set from the stick travel. Default ±17.5°.
    #[serde(default = "default_limits")]
    pub output_limits_rad: [f64; 2],
}

fn default_kp() -> f64 {
    0.2
}
fn default_ki() -> f64 {
    0.05
}
fn default_kd() -> f64 {
    0.05
}
fn default_limits() -> [f64; 2] {
    [-17.5f64.to_radians(), 17.5f64.to_radians()]
}

impl Default for RollPidParams {
    fn default() -> Self {
        Self { kp: default_kp(), ki_per_s: default_ki(), kd_s: default_kd(), output_limits_rad: default_limits() }
    }
}

impl RollPidParams {
    /// Checks: finite gains ≥ 0, finite output limits with `min < max`.
    pub fn validate(&self) -> Result<(), String> {
        if let Some((k, why)) = first_out_of_range(&[("kp", self.kp), ("ki_per_s", self.ki_per_s), ("kd_s", self.kd_s)], Bound::NonNegative) {
            return Err(format!("{k}: {why}"));
        }
        let [lo, hi] = self.output_limits_rad;
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(format!("output_limits_rad: need finite min < max, got [{lo}, {hi}]"));
        }
        Ok(())
    }
}

/// The roll PID with its state (the integral of the error).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollController {
    /// Gains and limits.
    pub params: RollPidParams,
    /// Target roll angle `φ_ref` (rad). Default 0.
    pub roll_ref_rad: f64,
    /// `∫e dt` (rad s), the integrated state.
    pub integral_rad_s: f64,
}

/// The two stick references the cognitive level sets.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StickReference {
    /// `φ*_ail,ref` (rad).
    pub aileron_rad: f64,
    /// `φ*_ele,ref` (rad), 0 in the paper.
    pub elevator_rad: f64,
}

impl RollController {
    /// A controller holding `φ_ref = 0`.
    pub fn new(params: RollPidParams) -> Result<Self, String> {
        params.validate()?;
        Ok(Self { params, roll_ref_rad: 0.0, integral_rad_s: 0.0 })
    }

    fn raw(&self, roll_rad: f64, roll_rate_rad_s: f64, integral: f64) -> f64 {
        let e = self.roll_ref_rad - roll_rad;
        self.params.kp * e + self.params.ki_per_s * integral - self.params.kd_s * roll_rate_rad_s
    }

    /// The stick reference for the current roll angle and rate, without advancing the state.
    pub fn output(&self, roll_rad: f64, roll_rate_rad_s: f64) -> StickReference {
        let [lo, hi] = self.params.output_limits_rad;
        StickReference { aileron_rad: self.raw(roll_rad, roll_rate_rad_s, self.integral_rad_s).clamp(lo, hi), elevator_rad: 0.0 }
    }

    /// Advances the integral over `dt` (explicit Euler with the anti-windup rule) and returns
    /// the output at the start of the step. Call once per step.
    pub fn update(&mut self, dt: f64, roll_rad: f64, roll_rate_rad_s: f64) -> StickReference {
        let out = self.output(roll_rad, roll_rate_rad_s);
        let [lo, hi] = self.params.output_limits_rad;
        let e = self.roll_ref_rad - roll_rad;
        let u = self.raw(roll_rad, roll_rate_rad_s, self.integral_rad_s);
        let winding_up = (u >= hi && e > 0.0) || (u <= lo && e < 0.0);
        if !winding_up && self.params.ki_per_s > 0.0 {
            let i_max = hi.abs().max(lo.abs()) / self.params.ki_per_s;
            self.integral_rad_s = (self.integral_rad_s + e * dt).clamp(-i_max, i_max);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Roll plant: `ṗ = (−p + K δ)/T_R + d`, `φ̇ = p`, with `δ = u / n_G`, n_G = 1.
    fn simulate(ctrl: &mut RollController, phi0: f64, disturbance: impl Fn(f64) -> f64, t_end: f64) -> (Vec<f64>, Vec<f64>) {
        let (k, t_r, dt) = (5.8, 0.2, 0.001);
        let (mut phi, mut p) = (phi0, 0.0);
        let (mut phis, mut us) = (vec![], vec![]);
        let n = (t_end / dt) as usize;
        for i in 0..n {
            let t = i as f64 * dt;
            let u = ctrl.update(dt, phi, p).aileron_rad;
            let pd = (-p + k * u) / t_r + disturbance(t);
            p += dt * pd;
            phi += dt * p;
            phis.push(phi);
            us.push(u);
        }
        (phis, us)
    }

    #[test]
    fn returns_a_bank_to_level_without_leaving_the_travel() {
        let mut c = RollController::new(RollPidParams::default()).expect("valid");
        let (phis, us) = simulate(&mut c, 0.2, |_| 0.0, 15.0);
        let lim = 17.5f64.to_radians();
        assert!(us.iter().all(|u| u.abs() <= lim + 1e-12));
        assert!(us[0] < 0.0, "a right bank asks for left stick");
        let end = phis[phis.len() - 1];
        assert!(end.abs() < 0.01, "bank after 15 s: {end}");
        // Slow: it is not level after 0.5 s.
        assert!(phis[500] > 0.05, "the cognitive loop is slow, φ(0.5 s) = {}", phis[500]);
    }

    #[test]
    fn rejects_a_constant_rolling_moment_with_the_integral() {
        let mut c = RollController::new(RollPidParams::default()).expect("valid");
        // A constant roll acceleration disturbance (like an asymmetric trim).
        let (phis, _) = simulate(&mut c, 0.0, |_| 0.5, 60.0);
        let end = phis[phis.len() - 1];
        assert!(end.abs() < 5e-3, "steady bank with integral: {end}");
    }

    #[test]
    fn anti_windup_bounds_the_integral_and_recovers() {
        let mut c = RollController::new(RollPidParams::default()).expect("valid");
        // A huge disturbance for 3 s saturates the stick, then stops.
        let (phis, us) = simulate(&mut c, 0.0, |t| if t < 2.0 { 12.0 } else { 0.0 }, 40.0);
        let lim = 17.5f64.to_radians();
        assert!(us.iter().any(|u| (u + lim).abs() < 1e-12), "saturated");
        assert!(c.integral_rad_s.abs() * c.params.ki_per_s <= lim + 1e-12);
        let end = phis[phis.len() - 1];
        assert!(end.abs() < 0.02, "recovered: {end}");
    }

    #[test]
    fn bad_gains_are_named() {
        let p = RollPidParams { kp: f64::NAN, ..Default::default() };
        let e = RollController::new(p).expect_err("NaN gain");
        assert!(e.contains("kp"), "{e}");
        let p = RollPidParams { output_limits_rad: [0.1, -0.1], ..Default::default() };
        assert!(RollController::new(p).expect_err("bad limits").contains("output_limits_rad"));
    }
}
