//! The fixed-step integrators of [`super::Human::step`] and their preallocated stages.

use crate::math::{DVec, Real};
use crate::spatial::Force;
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// Time integrator of [`super::Human::step`]. The default, [`Self::HeunHeldBody`], is the one
/// the accuracy study validated against a reference run (RK4 at a quarter of the step) at the
/// cost of one ABA per step; every entry point (Rust, Python, a scenario without an
/// `integrator` key) uses it unless told otherwise.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Classical fixed-step Runge–Kutta of order 4: four evaluations (four ABAs) per step.
    Rk4,
    /// Semi-implicit (symplectic) Euler: v += dt·q̈, then q += dt·v; other states explicit Euler.
    SemiImplicitEuler,
    /// Heun's method (the explicit trapezoidal rule, Runge–Kutta of order 2): two evaluations
    /// per step, the second with each limb's inverse-dynamics feed-forward held from the first
    /// (`Stage::LaterHeldFeedForward` in `human/integrate.rs`: the feed-forward moves with the
    /// reaction-time and reference filters only).
    Heun,
    /// One evaluation of ẋ per step, each part by the method its dynamics call for: the
    /// skeleton by semi-implicit Euler (as [`Self::SemiImplicitEuler`]); the linear filters
    /// (every PT1 filter and the critically damped reference filters) *exactly* for their inputs
    /// held over the step (an exponential integrator: no error from the filters' own time
    /// constants, however short); K_a and D_a, which change slowly, by explicit Euler.
    Split,
    /// Heun's method for the controller, explicit Euler for the rigid body: the second
    /// evaluation (`Stage::LaterHeldBody`) evaluates every torque (PD, adaptive, posture,
    /// passive limits, torque limits) and every controller state's rate anew, and holds from
    /// the first the skeleton's kinematics, its inertia and bias forces (`q̈₂ = q̈₁ + M⁻¹ (τ₂ −
    /// τ₁)`, M at the first stage's q), the external wrenches and the limbs' measured inputs. What is held changes with
    /// the posture and its rates (the body's own time scales); what is stiff at 1 kHz (the
    /// joints' damping, the passive limits) is in the torques. The default.
    #[default]
    HeunHeldBody,
}

impl Integrator {
    /// Every integrator, in the order of the type.
    pub const ALL: [Integrator; 5] = [Self::Rk4, Self::SemiImplicitEuler, Self::Heun, Self::Split, Self::HeunHeldBody];

    /// The name of a data file's `integrator` key (`"rk4"`, `"heun_held_body"`, …).
    pub fn name(self) -> &'static str {
        match self {
            Self::Rk4 => "rk4",
            Self::SemiImplicitEuler => "semi_implicit_euler",
            Self::Heun => "heun",
            Self::Split => "split",
            Self::HeunHeldBody => "heun_held_body",
        }
    }

    /// The integrator of a name ([`Self::name`]); `None` for an unknown one.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|i| i.name() == name)
    }
}

/// Which evaluation of a step [`Integrator::advance`] asks the derivative for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Stage {
    /// The first, at the start of the step: the outputs are captured here.
    First,
    /// A later one, everything evaluated anew.
    Later,
    /// A later one with each limb's inverse-dynamics feed-forward held from the first. The
    /// feed-forward is an RNEA of the limb at its reference state in its filtered base motion
    /// and tip wrench: it moves with the reaction-time and reference filters only (time
    /// constants of tens of milliseconds and more), so a 1 kHz step holds it with an error far
    /// below the coupling's own hold (docs/integrators.md); the PD and adaptive terms,
    /// which act on the limb's own state, are evaluated anew.
    LaterHeldFeedForward,
    /// A later one with the feed-forward and the rigid body held from the last evaluation: its
    /// kinematics, the limbs' measured base motions and tip wrenches, the external wrenches in
    /// body frames, and its forward dynamics but for the torques, `q̈ = q̈_last + M⁻¹ (τ −
    /// τ_last)` with the last ABA's factors (M, the bias forces at its q and q̇). Every joint
    /// torque and every controller state's rate is evaluated anew at the stage's x.
    LaterHeldBody,
}

/// The linear filters of the state, which [`Integrator::Split`] integrates exactly.
pub(super) struct LinearFilters<'a> {
    /// Entries that are PT1 filters `ẏ = (u − y) / T` with this `T` \[s\].
    pub pt1: &'a [Range<usize>],
    /// T of the PT1 filters \[s\] (≤ 0: no filter, the state holds).
    pub t: Real,
    /// Offsets of the reference filters' r and ṙ (seven entries each):
    /// `r̈ = ω² (c − r) − 2 ω ṙ`.
    pub reference: &'a [(usize, usize)],
    /// ω of the reference filters \[rad/s\].
    pub omega: Real,
}

impl LinearFilters<'_> {
    /// Overwrites the filters' entries of `x` with the exact solution over `dt` from `x0`, for
    /// the inputs the rates `k` at `x0` imply (held over the step).
    fn exact(&self, dt: Real, x0: &DVec, k: &DVec, x: &mut DVec) {
        if self.t > 0.0 {
            // y(dt) = u + (y0 − u) e^{−dt/T} with u = y0 + T ẏ0.
            let gain = self.t * (-(-dt / self.t).exp_m1());
            for i in self.pt1.iter().cloned().flatten() {
                x[i] = x0[i] + gain * k[i];
            }
        }
        let w = self.omega;
        if w > 0.0 {
            let decay = (-w * dt).exp();
            for &(r, rd) in self.reference {
                for j in 0..7 {
                    // e = r − c with c = r + (r̈ + 2ω ṙ)/ω²: e(t) = (e0 + (ė0 + ω e0) t) e^{−ωt}.
                    let (r0, rd0) = (x0[r + j], x0[rd + j]);
                    let e0 = -(k[rd + j] + 2.0 * w * rd0) / (w * w);
                    let a = rd0 + w * e0;
                    x[r + j] = r0 - e0 + (e0 + a * dt) * decay;
                    x[rd + j] = (rd0 - w * a * dt) * decay;
                }
            }
        }
    }
}

/// The stages of one step, allocated once.
#[derive(Clone, Debug)]
pub(super) struct Stages {
    k: [DVec; 4],
    xtmp: DVec,
    /// The state at the start of the last step.
    pub x0: DVec,
}

impl Stages {
    pub fn new(nx: usize) -> Self {
        Self { k: std::array::from_fn(|_| DVec::zeros(nx)), xtmp: DVec::zeros(nx), x0: DVec::zeros(nx) }
    }
}

impl Integrator {
    /// Advances `x` (length nx, its first `2 nv` entries q and q̇) by `dt` with the derivative
    /// `f(x, ẋ, stage)`, which also returns a wrench of the stage (the seat reaction).
    /// Returns that wrench averaged over the step with the method's weights, which is what the
    /// step's momentum change integrates. On an error `x` is left as it was; `stages.x0` holds
    /// the start of the step either way.
    pub(super) fn advance<E>(
        self,
        dt: Real,
        nv: usize,
        filters: &LinearFilters<'_>,
        x: &mut DVec,
        stages: &mut Stages,
        f: impl FnMut(&DVec, &mut DVec, Stage) -> Result<Force, E>,
    ) -> Result<Force, E> {
        let Stages { k, xtmp, x0 } = stages;
        // x0 takes the start (a swap, not a copy); x, the buffer of the last step's start, is
        // written whole from x0 and the stages below, or restored from x0 on an error.
        std::mem::swap(x, x0);
        let r = self.stages(dt, nv, filters, x0, k, xtmp, x, f);
        if r.is_err() {
            x.copy_from(x0);
        }
        r
    }

    /// The stages of [`Self::advance`] from `x0`, and the new state into `x` (every entry).
    /// Each update is one pass over the entries, its terms added in the order of successive
    /// `axpy` calls (so the same roundings).
    #[allow(clippy::too_many_arguments)]
    fn stages<E>(
        self,
        dt: Real,
        nv: usize,
        filters: &LinearFilters<'_>,
        x0: &DVec,
        k: &mut [DVec; 4],
        xtmp: &mut DVec,
        x: &mut DVec,
        mut f: impl FnMut(&DVec, &mut DVec, Stage) -> Result<Force, E>,
    ) -> Result<Force, E> {
        // `out = x0 + h·k`, entry by entry.
        fn euler(out: &mut DVec, x0: &DVec, h: Real, k: &DVec) {
            for ((o, a), b) in out.as_mut_slice().iter_mut().zip(x0.as_slice()).zip(k.as_slice()) {
                *o = a + h * b;
            }
        }
        let [k1, k2, k3, k4] = k;
        let w1 = f(x0, k1, Stage::First)?;
        match self {
            Integrator::Rk4 => {
                euler(xtmp, x0, dt / 2.0, k1);
                let w2 = f(xtmp, k2, Stage::Later)?;
                euler(xtmp, x0, dt / 2.0, k2);
                let w3 = f(xtmp, k3, Stage::Later)?;
                euler(xtmp, x0, dt, k3);
                let w4 = f(xtmp, k4, Stage::Later)?;
                let (a, b) = (dt / 6.0, dt / 3.0);
                let (x0, k1, k2, k3, k4) = (x0.as_slice(), k1.as_slice(), k2.as_slice(), k3.as_slice(), k4.as_slice());
                for (i, xi) in x.as_mut_slice().iter_mut().enumerate() {
                    *xi = x0[i] + a * k1[i] + b * k2[i] + b * k3[i] + a * k4[i];
                }
                Ok((w1 + w4) * (1.0 / 6.0) + (w2 + w3) * (1.0 / 3.0))
            }
            Integrator::Heun | Integrator::HeunHeldBody => {
                euler(xtmp, x0, dt, k1);
                let later = if self == Integrator::Heun { Stage::LaterHeldFeedForward } else { Stage::LaterHeldBody };
                let w2 = f(xtmp, k2, later)?;
                let h = dt / 2.0;
                for (((xi, a), b), c) in x.as_mut_slice().iter_mut().zip(x0.as_slice()).zip(k1.as_slice()).zip(k2.as_slice()) {
                    *xi = a + h * b + h * c;
                }
                Ok((w1 + w2) * 0.5)
            }
            Integrator::SemiImplicitEuler | Integrator::Split => {
                // v first, then q with the new v; the rest explicit Euler.
                euler(x, x0, dt, k1);
                for i in 0..nv {
                    x[i] = x0[i] + dt * x[nv + i];
                }
                if self == Integrator::Split {
                    filters.exact(dt, x0, k1, x);
                }
                Ok(w1)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_integrates_the_linear_filters_exactly_for_held_inputs() {
        let (dt, n) = (1e-3, 250);
        // Two PT1 filters (T = 0.1 s) from 0 toward u = [1, −2].
        let pt1 = [0..1, 1..2];
        let f = LinearFilters { pt1: &pt1, t: 0.1, reference: &[], omega: 40.0 };
        let mut x = DVec::zeros(2);
        let (mut x0, mut k) = (x.clone(), DVec::zeros(2));
        for _ in 0..n {
            x0.copy_from(&x);
            k[0] = (1.0 - x0[0]) / 0.1;
            k[1] = (-2.0 - x0[1]) / 0.1;
            x.axpy(dt, &k, 1.0);
            f.exact(dt, &x0, &k, &mut x);
        }
        let t = dt * n as f64;
        for (i, u) in [1.0, -2.0].into_iter().enumerate() {
            let exact = u * (1.0 - (-t / 0.1f64).exp());
            assert!((x[i] - exact).abs() < 1e-13, "PT1 {i}: {} vs {exact}", x[i]);
        }
        // Explicit Euler of the same filter is off by O(dt/T): the check above can fail.
        let mut y = 0.0;
        for _ in 0..n {
            y += dt * (1.0 - y) / 0.1;
        }
        assert!((y - (1.0 - (-t / 0.1f64).exp())).abs() > 1e-4);
    }

    #[test]
    fn split_integrates_the_reference_filter_exactly_for_a_held_target() {
        // Seven lanes at r = 0..7, ṙ = 7..14, each from its own start toward c = 0.5.
        let (w, c, dt, n) = (40.0, 0.5, 1e-3, 100);
        let refs = [(0usize, 7usize)];
        let f = LinearFilters { pt1: &[], t: 0.1, reference: &refs, omega: w };
        let mut x = DVec::from_fn(14, |i, _| if i < 7 { 0.1 * i as f64 } else { 2.0 - 0.5 * (i - 7) as f64 });
        let start = x.clone();
        let (mut x0, mut k) = (x.clone(), DVec::zeros(14));
        for _ in 0..n {
            x0.copy_from(&x);
            for j in 0..7 {
                k[j] = x0[7 + j];
                k[7 + j] = w * w * (c - x0[j]) - 2.0 * w * x0[7 + j];
            }
            x.axpy(dt, &k, 1.0);
            f.exact(dt, &x0, &k, &mut x);
        }
        let t = dt * n as f64;
        for j in 0..7 {
            // e(t) = (e0 + (ė0 + ω e0) t) e^{−ωt}, ė(t) = (ė0 − ω (ė0 + ω e0) t) e^{−ωt}.
            let (e0, ed0) = (start[j] - c, start[7 + j]);
            let e = (e0 + (ed0 + w * e0) * t) * (-w * t).exp();
            let ed = (ed0 - w * (ed0 + w * e0) * t) * (-w * t).exp();
            assert!((x[j] - c - e).abs() < 1e-12 && (x[7 + j] - ed).abs() < 1e-10, "lane {j}: {} {} vs {} {}", x[j] - c, x[7 + j], e, ed);
        }
    }

    #[test]
    fn names_are_those_of_the_data_files() {
        #[derive(serde::Deserialize, serde::Serialize)]
        struct File {
            integrator: Integrator,
        }
        for i in Integrator::ALL {
            let text = toml::to_string(&File { integrator: i }).unwrap();
            assert_eq!(text.trim(), format!("integrator = \"{}\"", i.name()));
            assert_eq!(Integrator::from_name(i.name()), Some(i));
        }
        assert_eq!(Integrator::from_name("euler"), None);
        assert_eq!(Integrator::default(), Integrator::HeunHeldBody);
    }
}
