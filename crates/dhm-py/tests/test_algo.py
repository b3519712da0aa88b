"""The rigid-body algorithms from Python: identities on the built-in human and bad input."""

import numpy as np
import pytest

import dhm
from dhm.errors import DataError, DhmError, NonFiniteError, OutOfRangeError, ShapeError, UnknownNameError

G = np.array([0.0, 0.0, -9.81])


def random_state(model: dhm.Model, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    lo, hi = model.position_limits()
    q = rng.uniform(np.maximum(lo, -2.0), np.minimum(hi, 2.0))
    return q, rng.normal(size=model.nv), rng.normal(size=model.nv)


def test_aba_inverts_rnea_and_crba_is_the_rnea_jacobian(human_model: dhm.Model, rng: np.random.Generator) -> None:
    m = human_model
    d = m.create_data()
    base = dhm.BaseMotion(velocity=rng.normal(size=6), acceleration=np.r_[rng.normal(size=3), -G])
    fext = rng.normal(size=(m.num_bodies, 6))
    for _ in range(10):
        q, v, a = random_state(m, rng)
        tau = dhm.rnea(m, d, q, v, a, base=base, fext=fext)
        assert np.allclose(dhm.aba(m, d, q, v, tau, base=base, fext=fext), a, rtol=1e-9, atol=1e-9)
        # M a + b = τ.
        mm = dhm.crba(m, d, q)
        b = dhm.nonlinear_effects(m, d, q, v, base=base, fext=fext)
        assert np.allclose(mm @ a + b, tau, rtol=1e-9, atol=1e-8)
        assert np.allclose(mm, mm.T) and np.all(np.linalg.eigvalsh(mm) > 0)


def test_the_jacobian_maps_joint_rates_to_the_frame_velocity(human_model: dhm.Model, rng: np.random.Generator) -> None:
    m = human_model
    d = m.create_data()
    q, v, _ = random_state(m, rng)
    j = dhm.frame_jacobian(m, d, q, "r_grip")
    assert j.shape == (6, m.nv)
    h = 1e-6
    dhm.forward_kinematics(m, d, q + h * v)
    p1 = dhm.frame_pose(m, d, "r_grip")[:3, 3]
    dhm.forward_kinematics(m, d, q - h * v)
    p0 = dhm.frame_pose(m, d, "r_grip")[:3, 3]
    assert np.allclose((j @ v)[3:], (p1 - p0) / (2 * h), atol=1e-7)
    assert np.array_equal(dhm.frame_jacobian(m, d, q, m.frame_id("r_grip")), j)


def test_the_seated_human_weighs_its_mass(human_model: dhm.Model) -> None:
    m = human_model
    d = m.create_data()
    c, mass = dhm.center_of_mass(m, d, m.q_rest)
    assert mass == pytest.approx(80.0) and mass == pytest.approx(m.total_mass)
    assert dhm.potential_energy(m, d, m.q_rest, G) == pytest.approx(mass * 9.81 * c[2], rel=1e-12)
    assert dhm.kinetic_energy(m, d, m.q_rest, np.zeros(m.nv)) == 0.0


def test_urdf_round_trip_gives_the_same_dynamics(human_model: dhm.Model, rng: np.random.Generator) -> None:
    m = human_model
    u = dhm.Model.from_urdf(m.to_urdf())
    assert u.nv == m.nv and u.joint_names == m.joint_names
    q, v, a = random_state(m, rng)
    base = dhm.BaseMotion.fixed(G)
    t1 = dhm.rnea(m, m.create_data(), q, v, a, base=base)
    t2 = dhm.rnea(u, u.create_data(), q, v, a, base=base)
    assert np.allclose(t1, t2, rtol=1e-9, atol=1e-9)


def test_a_smaller_subject_is_lighter_and_shorter() -> None:
    small = dhm.Model.human(stature_m=1.55, mass_kg=55.0)
    assert small.total_mass == pytest.approx(55.0)
    d = small.create_data()
    dhm.forward_kinematics(small, d, small.q_rest)
    big = dhm.Model.human(stature_m=1.95, mass_kg=95.0)
    db = big.create_data()
    dhm.forward_kinematics(big, db, big.q_rest)
    assert dhm.frame_pose(small, d, "vertex")[2, 3] < dhm.frame_pose(big, db, "vertex")[2, 3]


def test_a_kinematic_urdf_serves_kinematics_but_aba_raises(human_model: dhm.Model) -> None:
    xml = (
        '<robot name="k"><link name="base"/><link name="a"/>'
        '<joint name="j" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="10" velocity="2"/></joint></robot>'
    )
    m = dhm.Model.from_urdf(xml)
    d = m.create_data()
    z = np.zeros(m.nv)
    assert np.all(np.isfinite(dhm.rnea(m, d, z, z, z)))
    with pytest.raises(DataError, match="'j'.*moves no inertia"):
        m.check_dynamics()
    with pytest.raises(NonFiniteError, match="aba: non-finite joint accelerations.*'j'"):
        dhm.aba(m, d, z, z, z)
    human_model.check_dynamics()


def test_bad_input_raises_the_documented_errors(human_model: dhm.Model) -> None:
    m = human_model
    d = m.create_data()
    z = np.zeros(m.nv)
    with pytest.raises(ShapeError, match=r"q: expected shape \(34,\), got \(3,\)"):
        dhm.rnea(m, d, z[:3], z, z)
    bad = z.copy()
    bad[7] = np.nan
    with pytest.raises(NonFiniteError, match="v: non-finite value NaN at index 7"):
        dhm.rnea(m, d, z, bad, z)
    with pytest.raises(ShapeError, match=r"fext: expected shape \(35, 6\)"):
        dhm.rnea(m, d, z, z, z, fext=np.zeros((3, 6)))
    with pytest.raises(UnknownNameError, match="r_gripp"):
        dhm.frame_jacobian(m, d, z, "r_gripp")
    with pytest.raises(OutOfRangeError):
        dhm.frame_jacobian(m, d, z, 999)
    with pytest.raises(DataError, match="reference"):
        dhm.frame_jacobian(m, d, z, "r_grip", reference="body")
    with pytest.raises(DataError, match="not a proper rotation"):
        dhm.BaseMotion(world_from_base=np.diag([1.0, 1.0, -1.0, 1.0]))
    with pytest.raises(ShapeError, match="data: made for a model"):
        dhm.crba(m, dhm.Model.from_urdf('<robot name="one"><link name="a"/></robot>').create_data(), z)
    with pytest.raises(DataError, match="URDF|urdf|xml|XML"):
        dhm.Model.from_urdf("<robot")
    with pytest.raises(DataError, match="sex"):
        dhm.Model.human(sex="other")
    with pytest.raises(DhmError):
        dhm.Model.human(stature_m=4.0)
    assert issubclass(ShapeError, ValueError) and issubclass(UnknownNameError, LookupError)


def test_array_likes_and_strided_views_are_accepted(human_model: dhm.Model, rng: np.random.Generator) -> None:
    m = human_model
    d = m.create_data()
    states = rng.normal(size=(m.nv, 3))
    q = np.ascontiguousarray(states[:, 0])
    tau = dhm.rnea(m, d, q, np.zeros(m.nv), np.zeros(m.nv))
    # A strided column view, a list and an integer array are converted, not rejected.
    assert np.array_equal(dhm.rnea(m, d, states[:, 0], np.zeros(m.nv), np.zeros(m.nv)), tau)
    assert np.array_equal(dhm.rnea(m, d, list(q), [0.0] * m.nv, np.zeros(m.nv, dtype=int)), tau)
    with pytest.raises(ShapeError, match="q: expected a 1-D array"):
        dhm.rnea(m, d, states, np.zeros(m.nv), np.zeros(m.nv))
    with pytest.raises(DataError, match="q: expected an array of numbers"):
        dhm.rnea(m, d, "q", np.zeros(m.nv), np.zeros(m.nv))
