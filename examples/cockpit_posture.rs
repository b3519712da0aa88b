//! Where the pilot's right hand is for a chosen arm posture, and how well the built-in cockpit's
//! stick grip fits the pilot.
//!
//! ```text
//! cargo run --release --example cockpit_posture [-- FLEX ABD ROT ELBOW PRO WFLEX WDEV]
//! ```
//!
//! The seven right-arm angles are in degrees (default: the centre-stick posture the cockpit file
//! is laid out for, `10 20 50 70 -30 0 0`); the rest of the body keeps its seated posture. Prints
//! the right shoulder, elbow, wrist and `r_grip` frames in the seat frame (position in m,
//! fixed-axis roll, pitch, yaw in degrees, the convention of the cockpit file), which is how
//! `data/cockpit_centre_stick.toml` places its stick grip. Then it seats the pilot in the
//! built-in scenario and reports how far the hand's grasp is from the stick grip and the arm's
//! reference posture at trim.

use dhm::cockpit::CockpitLayout;
use dhm::core::anthropometry::Limb;
use dhm::core::{algo, BaseMotion, Human};
use dhm::coupled::CoupledSim;
use dhm::scenario::Scenario;
use nalgebra::Vector3;
use std::process::ExitCode;

const DEFAULT_POSTURE_DEG: [f64; 7] = [10.0, 20.0, 50.0, 70.0, -30.0, 0.0, 0.0];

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
    let args: Vec<String> = std::env::args().skip(1).collect();
    let posture_deg: [f64; 7] = match args.len() {
        0 => DEFAULT_POSTURE_DEG,
        7 => {
            let mut p = [0.0; 7];
            for (x, a) in p.iter_mut().zip(&args) {
                *x = a.parse().map_err(|e| format!("'{a}' is not an angle in degrees: {e}"))?;
            }
            p
        }
        n => return Err(format!("expected 0 or 7 angles (flex abd rot elbow pro wflex wdev, degrees), got {n}").into()),
    };
    let human = Human::builtin()?;
    let model = human.model();
    let layout = CockpitLayout::builtin();
    let dofs = human.human_model().limb(Limb::RightArm).dofs;
    let mut q = human.human_model().q_rest.clone();
    let (lo, hi) = model.position_limits();
    for (k, (&d, a)) in dofs.iter().zip(posture_deg).enumerate() {
        let v = a.to_radians();
        if !(lo[d]..=hi[d]).contains(&v) {
            return Err(format!("angle {k} ({a} deg) is outside the joint's range [{:.1}, {:.1}] deg", lo[d].to_degrees(), hi[d].to_degrees()).into());
        }
        q[d] = v;
    }
    let mut data = model.make_data();
    algo::forward_kinematics(model, &mut data, &BaseMotion::fixed(Vector3::zeros()), &q)?;
    println!("right-arm posture [deg]: {posture_deg:?}");
    println!("{:<10} {:>24}   {:>24}", "frame", "position in seat [m]", "roll pitch yaw [deg]");
    let at = |name: &str| -> Result<Vector3<f64>, Box<dyn std::error::Error>> {
        let f = model.frame(model.frame_id(name)?);
        let x = layout.seat_from_pelvis * (data.world_from_body[f.body.0] * f.body_from_frame).to_isometry();
        let (r, p, y) = x.rotation.euler_angles();
        let t = x.translation.vector;
        println!("{name:<10} {:>8.3}{:>8.3}{:>8.3}   {:>8.1}{:>8.1}{:>8.1}", t.x, t.y, t.z, r.to_degrees(), p.to_degrees(), y.to_degrees());
        Ok(t)
    };
    let shoulder = at("r_shoulder")?;
    at("r_elbow")?;
    at("r_wrist")?;
    let grip = at("r_grip")?;
    println!("shoulder to grip: {:.3} m", (grip - shoulder).norm());

    // The built-in cockpit with the pilot seated and settled on the stick at trim.
    let scenario = Scenario::builtin();
    let sim = CoupledSim::new(&scenario, &scenario.conditions[0])?;
    let g = sim.grasp();
    println!(
        "\nbuilt-in cockpit: the hand's grasp is {:.1} mm and {:.2} deg from the stick grip",
        g.translation.vector.norm() * 1e3,
        g.rotation.angle().to_degrees()
    );
    let o = sim.human.outputs();
    let qr: Vec<String> = dofs.iter().map(|&d| format!("{:.1}", o.q_ref[d].to_degrees())).collect();
    println!("arm reference posture at trim [deg]: [{}]", qr.join(", "));
    if let Some(ik) = &o.limbs[0].ik {
        let d = ik.collision_distance.map_or("-".to_string(), |d| format!("{:.1} mm", d * 1e3));
        println!("right-arm IK at trim: {:?} in {} iteration(s), forearm to torso prism {d}", ik.status, ik.iterations);
    }
    Ok(())
}
