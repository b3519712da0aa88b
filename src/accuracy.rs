//! How far a run of a condition is from a reference run of the same condition: the bar a
//! faster integration scheme or step must meet before it becomes a default. The
//! reference is the same scenario with a smaller step ([`reference_scenario`]: RK4 at dt/4, the
//! IK at the run's rate); the two are compared on what the study reports:
//!
//! - the **peaks** of [`ConditionRun::summary`] over the whole run: the stick's deflections off
//!   its reference, the peak utilisation (and that it is the same joint), |φ| and |Δψ|;
//! - the **time series** of those five quantities (the utilisation of the reference's most
//!   loaded joint), each one's largest difference over the run relative to its reference peak;
//! - for information, the same for every series of the paper's figures (Figs. 6–9): the right
//!   arm's seven utilisations, deflections `q_ref − q` and torques as well.
//!
//! Rows are matched by step index (the reference step must divide the run's step).

use crate::coupled::CoupledError;
use crate::record::ARM_DOFS;
use crate::scenario::Scenario;
use crate::study::ConditionRun;
use dhm_core::Integrator;
use std::fmt;

/// The bar a run must meet: every summary peak within 1 % of the reference's, every summary
/// series within 2 % of its peak.
pub const PEAK_TOLERANCE: f64 = 0.01;
/// See [`PEAK_TOLERANCE`].
pub const SERIES_TOLERANCE: f64 = 0.02;

/// The reference of `run`: RK4 at a quarter of its step, the IK at the run's rate (every fourth
/// reference step) or, with `ik_every_step`, at every reference step. The IK is a discrete
/// process whose iterates start from the last call's solution, so its call rate is part of the
/// model, as a controller's sample rate is (docs/integrators.md, "The IK's rate is part of the model").
pub fn reference_scenario(run: &Scenario, ik_every_step: bool) -> Scenario {
    let mut reference = run.clone();
    reference.step_s = run.step_s / 4.0;
    reference.integrator = Integrator::Rk4;
    reference.ik_every_n_steps = if ik_every_step { 1 } else { 4 * run.ik_every_n_steps };
    reference
}

/// A summary peak in both runs.
#[derive(Debug, Clone, PartialEq)]
pub struct PeakAgreement {
    /// What the peak is of.
    pub name: &'static str,
    /// The reference run's peak.
    pub reference: f64,
    /// The compared run's peak.
    pub run: f64,
}

impl PeakAgreement {
    /// |run − reference| / |reference| (0 when both are 0).
    pub fn relative_error(&self) -> f64 {
        let d = (self.run - self.reference).abs();
        if d == 0.0 {
            0.0
        } else {
            d / self.reference.abs()
        }
    }
}

/// One figure series in both runs.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesAgreement {
    /// The series (a channel, or `<joint>_deflection_rad` for `q_ref − q`, or `dpsi_rad`).
    pub name: String,
    /// The reference series' peak |x| over the run.
    pub reference_peak: f64,
    /// The largest |x_run − x_ref| over the run at common times.
    pub max_difference: f64,
    /// When it occurs (s).
    pub at_s: f64,
}

impl SeriesAgreement {
    /// The largest difference relative to the reference's peak (0 when both vanish).
    pub fn relative_error(&self) -> f64 {
        if self.max_difference == 0.0 {
            0.0
        } else {
            self.max_difference / self.reference_peak
        }
    }
}

/// How a run agrees with a reference run of the same condition (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct Agreement {
    /// The summary peaks, in the summary table's order.
    pub peaks: Vec<PeakAgreement>,
    /// The joint of the peak utilisation in the reference and in the run.
    pub utilisation_joint: (String, String),
    /// The time series of the summary's quantities.
    pub series: Vec<SeriesAgreement>,
    /// Every series of the paper's figures (information; not part of [`Self::within`]).
    pub figure_series: Vec<SeriesAgreement>,
}

type Series = Vec<(String, Vec<f64>)>;

/// The summary's series (module doc) and the figures' series of a run at every recorded row.
fn series_of(run: &ConditionRun, joint: &str) -> Result<(Series, Series), CoupledError> {
    let rec = &run.recorder;
    let col = |name: &str| -> Result<Vec<f64>, CoupledError> { Ok(rec.column(name)?) };
    let diff = |a: &str, b: &str| -> Result<Vec<f64>, CoupledError> { Ok(col(a)?.iter().zip(col(b)?).map(|(x, y)| x - y).collect()) };
    let psi = col("psi_rad")?;
    let psi0 = psi.first().copied().unwrap_or(0.0);
    let dpsi: Vec<f64> = psi.iter().map(|p| p - psi0).collect();
    let summary = vec![
        ("stick_aileron_deflection_rad".to_string(), diff("stick_aileron_rad", "stick_aileron_ref_rad")?),
        ("stick_elevator_deflection_rad".to_string(), diff("stick_elevator_rad", "stick_elevator_ref_rad")?),
        (format!("{joint}_util_1"), col(&format!("{joint}_util_1"))?),
        ("phi_rad".to_string(), col("phi_rad")?),
        ("dpsi_rad".to_string(), dpsi.clone()),
    ];
    let mut out = Vec::new();
    for name in ["stick_aileron_rad", "stick_elevator_rad", "phi_rad"] {
        out.push((name.to_string(), col(name)?));
    }
    out.push(("dpsi_rad".to_string(), dpsi));
    for dof in ARM_DOFS {
        out.push((format!("r_{dof}_util_1"), col(&format!("r_{dof}_util_1"))?));
        let (q_ref, q) = (col(&format!("r_{dof}_q_ref_rad"))?, col(&format!("r_{dof}_q_rad"))?);
        out.push((format!("r_{dof}_deflection_rad"), q_ref.iter().zip(&q).map(|(a, b)| a - b).collect()));
        out.push((format!("r_{dof}_tau_Nm"), col(&format!("r_{dof}_tau_Nm"))?));
    }
    Ok((summary, out))
}

/// Each series' largest difference, the run's row i against the reference's row `ratio · i`.
fn compare(reference: Series, run: Series, ratio: usize, dt: f64) -> Vec<SeriesAgreement> {
    reference
        .into_iter()
        .zip(run)
        .map(|((name, x_ref), (_, x))| {
            let reference_peak = x_ref.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let (max_difference, at_s) = x
                .iter()
                .enumerate()
                .filter_map(|(i, v)| x_ref.get(i * ratio).map(|r| ((v - r).abs(), i as f64 * dt)))
                .fold((0.0, 0.0), |m, d| if d.0 > m.0 { d } else { m });
            SeriesAgreement { name, reference_peak, max_difference, at_s }
        })
        .collect()
}

impl Agreement {
    /// Compares `run` with `reference`, both runs of the same condition over the same duration,
    /// the reference's step dividing the run's.
    pub fn between(reference: &ConditionRun, run: &ConditionRun) -> Result<Agreement, CoupledError> {
        let invalid = |why: String| CoupledError::Invalid { key: "accuracy reference".into(), why };
        let (dt_ref, dt) = (reference.sim_s / reference.recorder.len().max(1) as f64, run.sim_s / run.recorder.len().max(1) as f64);
        let ratio = (dt / dt_ref).round() as usize;
        if ratio == 0 || ((dt / dt_ref) - ratio as f64).abs() > 1e-6 || (reference.sim_s - run.sim_s).abs() > dt {
            return Err(invalid(format!(
                "the reference ({} s at dt = {dt_ref} s) must cover the run ({} s at dt = {dt} s) with a step that divides the run's",
                reference.sim_s, run.sim_s
            )));
        }
        let (r, s) = (reference.summary(f64::NEG_INFINITY, f64::INFINITY)?, run.summary(f64::NEG_INFINITY, f64::INFINITY)?);
        let peaks = vec![
            PeakAgreement { name: "|stick aileron - reference|", reference: r.aileron.value, run: s.aileron.value },
            PeakAgreement { name: "|stick elevator - reference|", reference: r.elevator.value, run: s.elevator.value },
            PeakAgreement { name: "utilisation", reference: r.utilisation.value, run: s.utilisation.value },
            PeakAgreement { name: "|phi|", reference: r.roll_rad, run: s.roll_rad },
            PeakAgreement { name: "|dpsi|", reference: r.yaw_change_rad, run: s.yaw_change_rad },
        ];
        let joint = &r.utilisation.joint;
        let ((ref_summary, ref_figures), (run_summary, run_figures)) = (series_of(reference, joint)?, series_of(run, joint)?);
        let series = compare(ref_summary, run_summary, ratio, dt);
        let figure_series = compare(ref_figures, run_figures, ratio, dt);
        Ok(Agreement { peaks, utilisation_joint: (r.utilisation.joint.clone(), s.utilisation.joint), series, figure_series })
    }

    /// The peak with the largest relative error.
    pub fn worst_peak(&self) -> Option<&PeakAgreement> {
        self.peaks.iter().max_by(|a, b| a.relative_error().total_cmp(&b.relative_error()))
    }

    /// The summary series with the largest relative error.
    pub fn worst_series(&self) -> Option<&SeriesAgreement> {
        self.series.iter().max_by(|a, b| a.relative_error().total_cmp(&b.relative_error()))
    }

    /// The figure series with the largest relative error.
    pub fn worst_figure_series(&self) -> Option<&SeriesAgreement> {
        self.figure_series.iter().max_by(|a, b| a.relative_error().total_cmp(&b.relative_error()))
    }

    /// Every peak within `peak_tolerance` (relative), the same joint most loaded, and every series
    /// within `series_tolerance` of its peak.
    pub fn within(&self, peak_tolerance: f64, series_tolerance: f64) -> bool {
        self.peaks.iter().all(|p| p.relative_error() <= peak_tolerance)
            && self.utilisation_joint.0 == self.utilisation_joint.1
            && self.series.iter().all(|s| s.relative_error() <= series_tolerance)
    }
}

impl fmt::Display for Agreement {
    /// The peaks of both runs and their errors, the most loaded joint, the summary's series,
    /// the worst figure series and whether the bar is met.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "  {:<30} {:>14} {:>14} {:>10}", "peak over the run", "reference", "run", "error [%]")?;
        for p in &self.peaks {
            writeln!(f, "  {:<30} {:>14.6} {:>14.6} {:>10.3}", p.name, p.reference, p.run, 100.0 * p.relative_error())?;
        }
        writeln!(f, "  most loaded joint: {} (reference) / {} (run)", self.utilisation_joint.0, self.utilisation_joint.1)?;
        writeln!(f, "  the summary's series, largest difference over the run / its peak:")?;
        for s in &self.series {
            writeln!(f, "    {:<30} {:>8.3} % of {:.4} at {:.3} s", s.name, 100.0 * s.relative_error(), s.reference_peak, s.at_s)?;
        }
        if let Some(s) = self.worst_figure_series() {
            writeln!(f, "  worst series of the figures: {} {:.3} % of {:.4} at {:.3} s", s.name, 100.0 * s.relative_error(), s.reference_peak, s.at_s)?;
        }
        let ok = self.within(PEAK_TOLERANCE, SERIES_TOLERANCE);
        write!(f, "  within the bar (peaks 1 %, same joint, series 2 %): {}", if ok { "yes" } else { "NO" })
    }
}
