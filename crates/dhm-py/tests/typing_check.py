"""The algorithm API of dhm used as a user would, for `mypy --strict` against the stubs (run, and
type-checked, by tests/test_typing.py).

`_misuse` is never called: each of its lines must be a type error, marked `# type: ignore[code]`.
Under --strict an ignore that is not needed is itself an error, so the stubs cannot loosen to Any
without the check noticing.
"""

import numpy as np
from numpy.typing import NDArray

import dhm

G = np.array([0.0, 0.0, -9.81])


def joint_torques(model: dhm.Model, data: dhm.Data, q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Torques that hold the human still at q in gravity with a 20 N push on every body."""
    zero = np.zeros(model.nv)
    fext = np.zeros((model.num_bodies, 6))
    fext[:, 3] = 20.0
    return dhm.rnea(model, data, q, zero, zero, base=dhm.BaseMotion.fixed(G), fext=fext)


def main() -> None:
    model = dhm.Model.human(stature_m=1.70, mass_kg=65.0, sex="male")
    data: dhm.Data = model.create_data()
    q_rest = model.q_rest
    assert q_rest is not None
    q_min, q_max = model.position_limits()
    q: NDArray[np.float64] = np.clip(q_rest, q_min, q_max)

    dhm.forward_kinematics(model, data, q)
    grip: NDArray[np.float64] = dhm.frame_pose(model, data, "r_grip")
    pelvis: NDArray[np.float64] = data.body_pose(model.body_id("pelvis"))
    jac = dhm.frame_jacobian(model, data, q, model.frame_id("r_grip"), reference="local")
    assert grip.shape == pelvis.shape == (4, 4) and jac.shape == (6, model.nv)

    tau = joint_torques(model, data, q)
    mass_matrix = dhm.crba(model, data, q)
    seat = dhm.BaseMotion(world_from_base=np.eye(4), velocity=np.zeros(6), acceleration=np.r_[0.0, 0.0, 0.0, -G])
    ddq = dhm.aba(model, data, q, np.zeros(model.nv), tau, base=seat)
    b = dhm.nonlinear_effects(model, data, q, np.zeros(model.nv), base=seat)
    residual = float(np.max(np.abs(mass_matrix @ ddq + b - tau)))

    com, mass = dhm.center_of_mass(model, data, q)
    energy: float = dhm.kinetic_energy(model, data, q, np.ones(model.nv)) + dhm.potential_energy(model, data, q, G)
    tau_min, tau_max = model.torque_limits()
    names: list[str] = model.joint_names + model.body_names + model.frame_names
    postures: dict[str, NDArray[np.float64]] = dict(model.postures)
    copy = dhm.Model.from_urdf(model.to_urdf())
    version: str = dhm.__version__
    print(f"dhm {version} {model.name}: {model.nq} q, {len(names)} names, {sorted(postures)}")
    print(f"mass {mass:.1f} kg = {model.total_mass:.1f}, com {com}, energy {energy:.1f} J, residual {residual:.1e}")
    print(f"{copy!r}: tau within limits {bool(np.all((tau_min <= data.tau) & (data.tau <= tau_max)))}")
    print(f"seat {seat.world_from_base.shape} {seat.velocity} {seat.acceleration}, ddq {data.ddq.shape}")


def _misuse(model: dhm.Model, data: dhm.Data, q: NDArray[np.float64]) -> None:
    dhm.frame_jacobian(model, data, q, "r_grip", reference="global")  # type: ignore[arg-type]
    dhm.Model.human(sex="x")  # type: ignore[arg-type]
    dhm.rnea(model, data, q, q)  # type: ignore[call-arg]
    dhm.frame_pose(model, data, 1.5)  # type: ignore[arg-type]
    model.nv = 3  # type: ignore[misc]
    mass: str = dhm.center_of_mass(model, data, q)[1]  # type: ignore[assignment]
    ddq: float = dhm.aba(model, data, q, q, q)  # type: ignore[assignment]
    data.tau.nonexistent  # type: ignore[attr-defined]
    print(mass, ddq)


if __name__ == "__main__":
    main()
