//! The built-in pilot: segments, joints, DOF, masses, limits, and the joint torques that hold the
//! seated posture against gravity.
//!
//! ```text
//! cargo run --release --example human [-- --urdf FILE] [--json FILE]
//! ```
//!
//! `--urdf FILE` also writes the pilot as URDF; `--json FILE` writes joint names (as in the
//! URDF), the seated posture q [rad], the holding torques [N·m] and the segment masses [kg].

use dhm::core::algo::rnea;
use dhm::core::anthropometry::HumanModel;
use dhm::core::math::{DVec, Vec3};
use dhm::core::{urdf, BaseMotion};
use std::process::ExitCode;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut urdf_path = None;
    let mut json_path = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--urdf" => urdf_path = Some(args.next().ok_or("--urdf needs a file name")?),
            "--json" => json_path = Some(args.next().ok_or("--json needs a file name")?),
            "-h" | "--help" => {
                println!("usage: human [--urdf FILE] [--json FILE]");
                return Ok(());
            }
            other => return Err(format!("unknown argument '{other}' (usage: human [--urdf FILE] [--json FILE])").into()),
        }
    }

    let h = HumanModel::builtin_male()?;
    let m = &h.model;
    println!("dhm built-in pilot '{}': stature {:.3} m, mass {:.1} kg, {:?}", m.name, h.subject.stature_m, h.subject.mass_kg, h.subject.sex);
    println!(
        "  {} bodies, {} DOF, total mass {:.3} kg, seat plane → hip joint centres {:.1} mm\n",
        m.num_bodies(),
        m.nv(),
        m.total_mass(),
        h.seat_to_hip_m * 1e3
    );

    println!("{:<12} {:>9} {:>10}   {:<28}", "segment", "mass [kg]", "length [m]", "CoM in body frame [m]");
    for s in h.segments() {
        let c = s.com_in_body;
        println!("{:<12} {:>9.3} {:>10.4}   ({:>7.4}, {:>7.4}, {:>7.4})", s.name, s.mass_kg, s.length_m, c.x, c.y, c.z);
    }

    // Holding torques in the seated posture: RNEA with v = a = 0 on a fixed base in gravity.
    let base = BaseMotion::fixed(Vec3::new(0.0, 0.0, -9.81));
    let mut data = m.make_data();
    let z = DVec::zeros(m.nv());
    let tau = rnea(m, &mut data, &base, &h.q_rest, &z, &z, None)?.clone();

    println!("\n{:>3} {:<18} {:>15} {:>19} {:>10} {:>11} {:>7}", "DOF", "joint", "range [deg]", "torque limits [N·m]", "seated [°]", "hold [N·m]", "use [%]");
    for (i, name) in m.dof_names().enumerate() {
        let l = m.dof_limits(i);
        let limit = if tau[i] >= 0.0 { l.tau_max } else { -l.tau_min };
        let util = if limit > 0.0 { 100.0 * tau[i].abs() / limit } else { f64::INFINITY };
        println!(
            "{:>3} {:<18} {:>7.0} {:>7.0} {:>9.1} {:>9.1} {:>10.1} {:>11.2} {:>7.1}",
            i,
            name,
            l.q_min.to_degrees(),
            l.q_max.to_degrees(),
            l.tau_min,
            l.tau_max,
            h.q_rest[i].to_degrees(),
            tau[i],
            util
        );
    }
    println!("\ntotal: {} DOF, {:.3} kg; largest holding torque {:.1} N·m", m.nv(), m.total_mass(), tau.amax());

    if let Some(p) = urdf_path {
        std::fs::write(&p, urdf::to_urdf(m)).map_err(|e| format!("writing '{p}': {e}"))?;
        println!("wrote URDF to {p}");
    }
    if let Some(p) = json_path {
        let segments: serde_json::Map<String, serde_json::Value> = h.segments().iter().map(|s| (s.name.clone(), serde_json::json!(s.mass_kg))).collect();
        let out = serde_json::json!({
            "model": m.name,
            "joint_names": m.dof_names().collect::<Vec<_>>(),
            "q_rest_rad": h.q_rest.as_slice(),
            "holding_torques_nm": tau.as_slice(),
            "segment_masses_kg": segments,
            "total_mass_kg": m.total_mass(),
        });
        std::fs::write(&p, serde_json::to_string_pretty(&out)?).map_err(|e| format!("writing '{p}': {e}"))?;
        println!("wrote JSON to {p}");
    }
    Ok(())
}
