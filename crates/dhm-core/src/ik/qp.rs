//! The bounded least-squares problem of one IK iteration as a small dense QP, behind the
//! [`BoxQp`] trait:
//!
//! ```text
//! min ½ xᵀ H x + fᵀ x   s.t.   lo ≤ x ≤ hi,   aₖᵀ x ≤ bₖ (k < MAX_ROWS)
//! ```
//!
//! with x = Δq ∈ ℝ⁷, H = RᵀR, f = −Rᵀs (paper eqs. 1–3). Two backends: [`ClarabelQp`] (the
//! reference; interior point, built once and updated in place with presolve and dropped zeros
//! off, so the sparsity never changes) and [`ActiveSetQp`] (a dense primal active-set method,
//! allocation-free on fixed-size matrices). Both need `lo ≤ 0 ≤ hi` and `bₖ ≥ 0` only for the
//! active-set method's feasible start, which the IK guarantees.

use crate::math::{cholesky_inverse, Real};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus};
use nalgebra::{SMatrix, SVector};
use thiserror::Error;

/// Number of variables (joints of a limb).
pub const N: usize = 7;
/// Number of extra linear inequality rows (collision constraints) a backend supports.
pub const MAX_ROWS: usize = 2;

pub use crate::math::{Mat7, Vec7};

/// One linear inequality `aᵀ x ≤ b`. A row with `a = 0`, `b ≥ 0` is inactive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearRow {
    /// Row coefficients.
    pub a: Vec7,
    /// Right-hand side.
    pub b: Real,
}

impl LinearRow {
    /// The inactive row `0ᵀx ≤ 1`.
    pub const INACTIVE: Self = Self { a: Vec7::from_array_storage(nalgebra::ArrayStorage([[0.0; N]; 1])), b: 1.0 };
}

/// A QP backend failed (a numerical outcome the IK reports as an error, since a strictly
/// convex, feasible QP should never fail).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum QpError {
    /// The solver stopped without a solution.
    #[error("QP solver '{solver}' failed: {status}")]
    Failed {
        /// Backend name.
        solver: &'static str,
        /// Its status.
        status: String,
    },
}

/// A solver of the box- and row-constrained strictly convex QP above.
pub trait BoxQp {
    /// Solves `min ½xᵀHx + fᵀx` s.t. `lo ≤ x ≤ hi`, `rows[k].a ᵀ x ≤ rows[k].b`. `h` must be
    /// symmetric positive definite; only its upper triangle may be read.
    fn solve(&mut self, h: &Mat7, f: &Vec7, lo: &Vec7, hi: &Vec7, rows: &[LinearRow; MAX_ROWS]) -> Result<Vec7, QpError>;
    /// Number of inner iterations of the last solve (interior-point or active-set steps).
    fn last_iterations(&self) -> u32;
}

/// Clarabel (interior point), built once for the fixed sparsity: P dense upper triangle
/// (28 entries), A = [I; −I; rows] (16×7, 4 entries per column), one nonnegative cone of 16.
pub struct ClarabelQp {
    solver: DefaultSolver<Real>,
    p_values: Vec<Real>,
    a_values: Vec<Real>,
    q_values: Vec<Real>,
    b_values: Vec<Real>,
    rows: [LinearRow; MAX_ROWS],
    iterations: u32,
}

impl ClarabelQp {
    /// Builds the solver (allocates; call once per limb).
    pub fn new() -> Result<Self, QpError> {
        let err = |e: String| QpError::Failed { solver: "clarabel", status: e };
        let mut colptr = Vec::with_capacity(N + 1);
        let mut rowval = Vec::new();
        let mut nzval = Vec::new();
        colptr.push(0);
        for j in 0..N {
            for i in 0..=j {
                rowval.push(i);
                nzval.push(if i == j { 1.0 } else { 0.0 });
            }
            colptr.push(rowval.len());
        }
        let p = CscMatrix::new(N, N, colptr, rowval, nzval);
        let m = 2 * N + MAX_ROWS;
        let mut colptr = vec![0];
        let mut rowval = Vec::new();
        let mut nzval = Vec::new();
        for j in 0..N {
            rowval.extend_from_slice(&[j, N + j, 2 * N, 2 * N + 1]);
            nzval.extend_from_slice(&[1.0, -1.0, 0.0, 0.0]);
            colptr.push(rowval.len());
        }
        let a = CscMatrix::new(m, N, colptr, rowval, nzval);
        let b = vec![1.0; m];
        let q = vec![0.0; N];
        let settings = DefaultSettings::<Real> {
            verbose: false,
            presolve_enable: false,
            input_sparse_dropzeros: false,
            equilibrate_enable: false,
            max_iter: 100,
            // Tight tolerances: near convergence the step is tiny and the posture direction
            // nearly flat, and Clarabel's default gap tolerances (1e-8) left errors of 3 mrad in
            // it, which kept half the cold IK solves from converging.
            tol_gap_abs: 1e-14,
            tol_gap_rel: 1e-14,
            tol_feas: 1e-12,
            tol_ktratio: 1e-10,
            ..DefaultSettings::default()
        };
        let cones = [NonnegativeConeT(m)];
        let solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).map_err(|e| err(e.to_string()))?;
        if !solver.is_data_update_allowed() {
            return Err(err("in-place data updates not allowed".into()));
        }
        Ok(Self {
            solver,
            p_values: vec![0.0; 28],
            a_values: vec![0.0; 4 * N],
            q_values: vec![0.0; N],
            b_values: vec![0.0; 2 * N + MAX_ROWS],
            rows: [LinearRow::INACTIVE; MAX_ROWS],
            iterations: 0,
        })
    }
}

impl BoxQp for ClarabelQp {
    fn solve(&mut self, h: &Mat7, f: &Vec7, lo: &Vec7, hi: &Vec7, rows: &[LinearRow; MAX_ROWS]) -> Result<Vec7, QpError> {
        let err = |e: String| QpError::Failed { solver: "clarabel", status: e };
        let mut k = 0;
        for j in 0..N {
            for i in 0..=j {
                self.p_values[k] = h[(i, j)];
                k += 1;
            }
        }
        self.solver.update_P(&self.p_values).map_err(|e| err(e.to_string()))?;
        self.q_values.copy_from_slice(f.as_slice());
        self.solver.update_q(&self.q_values).map_err(|e| err(e.to_string()))?;
        if *rows != self.rows {
            for j in 0..N {
                self.a_values[4 * j] = 1.0;
                self.a_values[4 * j + 1] = -1.0;
                self.a_values[4 * j + 2] = rows[0].a[j];
                self.a_values[4 * j + 3] = rows[1].a[j];
            }
            self.solver.update_A(&self.a_values).map_err(|e| err(e.to_string()))?;
            self.rows = *rows;
        }
        for j in 0..N {
            self.b_values[j] = hi[j];
            self.b_values[N + j] = -lo[j];
        }
        for (k, r) in rows.iter().enumerate() {
            self.b_values[2 * N + k] = r.b;
        }
        self.solver.update_b(&self.b_values).map_err(|e| err(e.to_string()))?;
        self.solver.solve();
        let sol = &self.solver.solution;
        self.iterations = sol.iterations;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(Vec7::from_column_slice(&sol.x)),
            s => Err(err(format!("{s:?}"))),
        }
    }
    fn last_iterations(&self) -> u32 {
        self.iterations
    }
}

/// Dense primal active-set method (Nocedal & Wright, Algorithm 16.3) on the 14 bounds and
/// the extra rows, started at the feasible point x = 0 (requires `lo ≤ 0 ≤ hi`, `b ≥ 0`).
/// Each working-set step solves the free variables' part of the KKT system by Cholesky (H is
/// positive definite) and a Schur complement for the working rows; the padded 14×14 KKT system
/// by LU on the stack is the fallback where that fails. The Cholesky factor depends only on
/// which variables are at a working bound, so it is kept while those stay the same (the
/// multipliers after a full step, a row joining the working set); and at a minimiser of an
/// empty working set there are no multipliers to check, so the solve ends there without one.
#[derive(Clone, Debug, Default)]
pub struct ActiveSetQp {
    iterations: u32,
}

const NC: usize = 2 * N + MAX_ROWS;
const NK: usize = N + N; // KKT size: variables + at most N working constraints

impl ActiveSetQp {
    /// A new solver.
    pub fn new() -> Self {
        Self::default()
    }

    /// Constraint `c` as (a, b) of `aᵀx ≤ b`.
    #[inline]
    fn constraint(c: usize, lo: &Vec7, hi: &Vec7, rows: &[LinearRow; MAX_ROWS]) -> (Vec7, Real) {
        if c < N {
            (Vec7::ith(c, 1.0), hi[c])
        } else if c < 2 * N {
            (Vec7::ith(c - N, -1.0), -lo[c - N])
        } else {
            let r = &rows[c - 2 * N];
            (r.a, r.b)
        }
    }
}

impl ActiveSetQp {
    /// The step p and the working constraints' multipliers μ by Cholesky (`None` if H is not
    /// positive definite on the free variables or the working rows are dependent there): the
    /// variables at a working bound stay; the free ones solve the equality-constrained problem
    /// with the working rows through the Schur complement `A H_FF⁻¹ Aᵀ` (at most
    /// [`MAX_ROWS`]²); then μ of the bound on variable j is `−(H p + g + Aᵀμ_rows)_j / a_j`
    /// (a_j = ±1).
    ///
    /// `factor`: `H⁻¹` with the fixed variables' rows and columns those of the identity, from the
    /// Cholesky factor of the last call, and the variables it fixed, reused if the same ones are
    /// fixed now. Its products need no divisions (the triangular solves of the factor take one per
    /// entry, on chains of dependent operations).
    fn reduced_step(h: &Mat7, g: &Vec7, work: &[usize], rows: &[LinearRow; MAX_ROWS], factor: &mut Option<([bool; N], Mat7)>) -> Option<(Vec7, [Real; N])> {
        let mut rhs = -g;
        let mut fixed = [false; N];
        for &c in work.iter().filter(|&&c| c < 2 * N) {
            let j = c % N;
            fixed[j] = true;
            rhs[j] = 0.0;
        }
        if factor.as_ref().is_none_or(|(f, _)| *f != fixed) {
            let mut hr = *h;
            for j in (0..N).filter(|&j| fixed[j]) {
                hr.row_mut(j).fill(0.0);
                hr.column_mut(j).fill(0.0);
                hr[(j, j)] = 1.0;
            }
            *factor = Some((fixed, cholesky_inverse(hr.cholesky()?.l_dirty())));
        }
        let h_inv = &factor.as_ref()?.1;
        let free = |a: &Vec7| Vec7::from_fn(|j, _| if fixed[j] { 0.0 } else { a[j] });
        // The working rows (their slots in `work`) and their free parts.
        let mut slots = [0usize; MAX_ROWS];
        let mut a_free = [Vec7::zeros(); MAX_ROWS];
        let mut y = [Vec7::zeros(); MAX_ROWS]; // H_FF⁻¹ a_free
        let mut nr = 0;
        for (s, &c) in work.iter().enumerate().filter(|(_, &c)| c >= 2 * N) {
            slots[nr] = s;
            a_free[nr] = free(&rows[c - 2 * N].a);
            y[nr] = h_inv * a_free[nr];
            nr += 1;
        }
        let p0 = h_inv * rhs;
        let mut mu_rows = [0.0; MAX_ROWS];
        if nr > 0 {
            // (A H⁻¹ Aᵀ) μ = A p0, then p = p0 − H⁻¹ Aᵀ μ.
            let mut s_mat = nalgebra::SMatrix::<Real, MAX_ROWS, MAX_ROWS>::identity();
            let mut b = nalgebra::SVector::<Real, MAX_ROWS>::zeros();
            for k in 0..nr {
                for l in 0..nr {
                    s_mat[(k, l)] = a_free[k].dot(&y[l]);
                }
                b[k] = a_free[k].dot(&p0);
            }
            let m = s_mat.cholesky()?.solve(&b);
            mu_rows[..nr].copy_from_slice(&m.as_slice()[..nr]);
        }
        let mut p = p0;
        let mut r = Vec7::zeros();
        for k in 0..nr {
            p -= y[k] * mu_rows[k];
            r += rows[work[slots[k]] - 2 * N].a * mu_rows[k];
        }
        let mut mu = [0.0; N];
        if nr == work.len() {
            // No working bound: the residual below is not needed.
            mu[..nr].copy_from_slice(&mu_rows[..nr]);
            return Some((p, mu));
        }
        let r = h * p + g + r;
        for (s, &c) in work.iter().enumerate() {
            mu[s] = if c < N {
                -r[c]
            } else if c < 2 * N {
                r[c - N]
            } else {
                mu_rows[slots[..nr].iter().position(|&x| x == s).unwrap_or(0)]
            };
        }
        Some((p, mu))
    }

    /// The step and multipliers from the KKT system [H Aᵀ; A 0] [p; μ] = [−g; 0] of the
    /// working set, padded with identity for unused slots, by LU.
    fn kkt_step(h: &Mat7, g: &Vec7, work: &[usize], lo: &Vec7, hi: &Vec7, rows: &[LinearRow; MAX_ROWS]) -> Option<(Vec7, [Real; N])> {
        let mut kkt = SMatrix::<Real, NK, NK>::zeros();
        let mut rhs = SVector::<Real, NK>::zeros();
        kkt.fixed_view_mut::<N, N>(0, 0).copy_from(h);
        rhs.fixed_rows_mut::<N>(0).copy_from(&(-g));
        for s in 0..N {
            if let Some(&c) = work.get(s) {
                let (a, _) = Self::constraint(c, lo, hi, rows);
                for j in 0..N {
                    kkt[(N + s, j)] = a[j];
                    kkt[(j, N + s)] = a[j];
                }
            } else {
                kkt[(N + s, N + s)] = 1.0;
            }
        }
        let sol = kkt.lu().solve(&rhs)?;
        Some((sol.fixed_rows::<N>(0).into_owned(), std::array::from_fn(|s| sol[N + s])))
    }

    /// Steps from `x` along `p` up to the first blocking constraint, which joins the working
    /// set. Returns whether the full step was taken (no constraint blocked).
    #[allow(clippy::too_many_arguments)]
    fn step_to_blocking(
        x: &mut Vec7,
        p: &Vec7,
        lo: &Vec7,
        hi: &Vec7,
        rows: &[LinearRow; MAX_ROWS],
        active: &mut [bool; NC],
        work: &mut [usize; N],
        nw: &mut usize,
    ) -> Result<bool, QpError> {
        let mut alpha = 1.0;
        let mut blocking = None;
        for (c, &is_active) in active.iter().enumerate() {
            if is_active {
                continue;
            }
            // aᵀp and b − aᵀx; for a bound (a = ±e_j) the dot products are the entries (a lower
            // bound's −lo − (−x) rounds as x − lo).
            let (ap, slack) = if c < N {
                (p[c], hi[c] - x[c])
            } else if c < 2 * N {
                (-p[c - N], x[c - N] - lo[c - N])
            } else {
                let r = &rows[c - 2 * N];
                (r.a.dot(p), r.b - r.a.dot(x))
            };
            if ap > 1e-14 {
                let t = (slack / ap).max(0.0);
                if t < alpha {
                    alpha = t;
                    blocking = Some(c);
                }
            }
        }
        *x += p * alpha;
        if let Some(c) = blocking {
            if *nw == N {
                return Err(QpError::Failed { solver: "active_set", status: "working set overflow".into() });
            }
            active[c] = true;
            work[*nw] = c;
            *nw += 1;
        }
        Ok(blocking.is_none())
    }
}

impl BoxQp for ActiveSetQp {
    fn solve(&mut self, h: &Mat7, f: &Vec7, lo: &Vec7, hi: &Vec7, rows: &[LinearRow; MAX_ROWS]) -> Result<Vec7, QpError> {
        let fail = |s: &str| QpError::Failed { solver: "active_set", status: s.to_string() };
        let mut h_full = *h;
        for j in 0..N {
            for i in j + 1..N {
                h_full[(i, j)] = h[(j, i)];
            }
        }
        let h = h_full;
        let mut x = Vec7::zeros();
        // Working set: up to N constraint indices.
        let mut work = [usize::MAX; N];
        let mut nw = 0usize;
        let mut active = [false; NC];
        // Feasibility of x = 0: aᵀx = 0 for every constraint.
        let rhs = |c: usize| {
            if c < N {
                hi[c]
            } else if c < 2 * N {
                -lo[c - N]
            } else {
                rows[c - 2 * N].b
            }
        };
        if (0..NC).any(|c| 0.0 > rhs(c) + 1e-12) {
            return Err(fail("infeasible start (need lo <= 0 <= hi, b >= 0)"));
        }
        let mut factor = None;
        let mut at_min = false;
        for it in 0..200u32 {
            if at_min && nw == 0 {
                // The unconstrained minimiser (a full step from an empty working set): no
                // multipliers to check.
                self.iterations = it + 1;
                return Ok(x);
            }
            let g = h * x + f;
            let (p, mu) = match Self::reduced_step(&h, &g, &work[..nw], rows, &mut factor) {
                Some(pm) => pm,
                None => Self::kkt_step(&h, &g, &work[..nw], lo, hi, rows).ok_or_else(|| fail("singular KKT system"))?,
            };
            let scale = 1.0 + x.amax();
            // At the working set's minimiser: after a full step that no constraint blocked (the
            // KKT step from there is round-off, not zero, when H is ill-conditioned), or a zero step.
            if at_min || p.amax() <= 1e-13 * scale {
                at_min = false;
                // Multipliers of the working constraints (Hx + f + Aᵀμ = 0, μ ≥ 0 at optimum).
                let mut worst = None;
                let mut worst_mu = -1e-12;
                for (s, &m) in mu.iter().take(nw).enumerate() {
                    if m < worst_mu {
                        worst_mu = m;
                        worst = Some(s);
                    }
                }
                match worst {
                    None => {
                        self.iterations = it + 1;
                        return Ok(x);
                    }
                    Some(s) => {
                        active[work[s]] = false;
                        work[s] = work[nw - 1];
                        nw -= 1;
                    }
                }
            } else {
                at_min = Self::step_to_blocking(&mut x, &p, lo, hi, rows, &mut active, &mut work, &mut nw)?;
            }
        }
        Err(fail("iteration limit"))
    }
    fn last_iterations(&self) -> u32 {
        self.iterations
    }
}
