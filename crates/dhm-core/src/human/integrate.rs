//! The fixed-step integrators of [`super::Human::step`] and their preallocated stages.

use crate::math::{DVec, Real};
use crate::spatial::Force;
use serde::{Deserialize, Serialize};

/// Time integrator of [`super::Human::step`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Classical fixed-step Runge–Kutta of order 4 (default).
    #[default]
    Rk4,
    /// Semi-implicit (symplectic) Euler: v += dt·q̈, then q += dt·v; other states explicit Euler.
    SemiImplicitEuler,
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
    /// `f(x, ẋ, first_stage)`, which also returns a wrench of the stage (the seat reaction).
    /// Returns that wrench averaged over the step with the method's weights, which is what the
    /// step's momentum change integrates. On an error `x` is left as it was; `stages.x0` holds
    /// the start of the step either way.
    pub(super) fn advance<E>(
        self,
        dt: Real,
        nv: usize,
        x: &mut DVec,
        stages: &mut Stages,
        mut f: impl FnMut(&DVec, &mut DVec, bool) -> Result<Force, E>,
    ) -> Result<Force, E> {
        let Stages { k, xtmp, x0 } = stages;
        x0.copy_from(x);
        let [k1, k2, k3, k4] = k;
        let w1 = f(x0, k1, true)?;
        match self {
            Integrator::Rk4 => {
                xtmp.copy_from(x0);
                xtmp.axpy(dt / 2.0, k1, 1.0);
                let w2 = f(xtmp, k2, false)?;
                xtmp.copy_from(x0);
                xtmp.axpy(dt / 2.0, k2, 1.0);
                let w3 = f(xtmp, k3, false)?;
                xtmp.copy_from(x0);
                xtmp.axpy(dt, k3, 1.0);
                let w4 = f(xtmp, k4, false)?;
                x.axpy(dt / 6.0, k1, 1.0);
                x.axpy(dt / 3.0, k2, 1.0);
                x.axpy(dt / 3.0, k3, 1.0);
                x.axpy(dt / 6.0, k4, 1.0);
                Ok((w1 + w4) * (1.0 / 6.0) + (w2 + w3) * (1.0 / 3.0))
            }
            Integrator::SemiImplicitEuler => {
                // v first, then q with the new v; the rest explicit Euler.
                for i in nv..x.len() {
                    x[i] += dt * k1[i];
                }
                for i in 0..nv {
                    x[i] += dt * x[nv + i];
                }
                Ok(w1)
            }
        }
    }
}
