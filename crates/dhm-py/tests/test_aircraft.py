"""Airplane A from Python: trim, linearisation and modes (the checks of crates/aircraft/tests/trim.rs
and linear.rs, through the binding), the gust, and bad input."""

from pathlib import Path

import numpy as np
import pytest

import dhm
from dhm.errors import DataError, NonFiniteError, ShapeError, SimulationError

AIRFRAME_TOML = Path(__file__).resolve().parents[2] / "aircraft" / "data" / "airplane_a.toml"


@pytest.fixture(scope="module")
def aircraft() -> dhm.Aircraft:
    return dhm.Aircraft.airplane_a()


@pytest.fixture(scope="module")
def trim(aircraft: dhm.Aircraft) -> dhm.Trim:
    return aircraft.trim(1500.0, 67.0)


def test_trim_at_1500_m_and_67_mps_is_straight_and_level(aircraft: dhm.Aircraft, trim: dhm.Trim) -> None:
    assert trim.max_residual < 1e-9, trim.residuals
    # The same residuals from the public derivatives.
    d = aircraft.derivatives(trim.state, trim.controls, dhm.Wind.none())
    assert np.abs(d.velocity_dot_body).max() < 1e-9 and np.abs(d.omega_dot_body).max() < 1e-9
    # Table B1 cruise: alpha ~ 0, elevator TE down, T ~ 1230 N, aileron right-wing-down against the
    # propeller torque.
    assert abs(trim.alpha_rad) < np.radians(1.0)
    assert 0.0 < trim.elevator_rad < np.radians(5.0)
    assert trim.thrust_n == pytest.approx(1230.0, abs=30.0)
    assert trim.aileron_rad > 0.0
    s = trim.state
    assert s.euler[1] == pytest.approx(trim.alpha_rad, abs=1e-12) and abs(s.euler[0]) < 1e-12
    assert abs(s.velocity_ned[2]) < 1e-10 and s.altitude_m == 1500.0
    assert np.linalg.norm(s.velocity_body) == pytest.approx(67.0, rel=1e-12)
    air = d.air
    assert air is not None and air.airspeed_mps == pytest.approx(67.0, rel=1e-12)
    assert air.alpha_rad == pytest.approx(trim.alpha_rad, abs=1e-12)
    # 10 s of level flight (the Rust test holds 60 s to 1e-3 m).
    wind = dhm.Wind.none()
    for _ in range(1000):
        s = aircraft.step(0.01, s, trim.controls, wind)
    assert s.time_s == pytest.approx(10.0, abs=1e-9)
    assert abs(s.altitude_m - 1500.0) < 1e-3 and np.abs(s.omega_body).max() < 1e-6
    assert s.position_ned[0] == pytest.approx(670.0, abs=0.05)


def test_the_linear_model_matches_forward_differences(aircraft: dhm.Aircraft, trim: dhm.Trim) -> None:
    a, b = aircraft.linearize(trim)
    assert a.shape == (12, 12) and b.shape == (12, 4)
    assert len(dhm.Aircraft.state_names) == 12 and dhm.Aircraft.input_names[3] == "thrust setting (N)"
    x0 = trim.state.to_vector()
    u0 = trim.controls.to_array()
    still = dhm.Wind.none()

    def f(x: np.ndarray, u: np.ndarray) -> np.ndarray:
        d = aircraft.derivatives(dhm.AircraftState.from_vector(x), dhm.Controls.from_array(u), still)
        return np.concatenate([d.velocity_dot_body, d.omega_dot_body])

    f0 = f(x0, u0)
    for col in range(6):
        h = 1e-4
        fd = (f(x0 + h * np.eye(12)[col], u0) - f0) / h
        assert np.allclose(fd, a[:6, col], rtol=1e-3, atol=1e-3), (col, fd, a[:6, col])
    for col in range(4):
        h = 1.0 if col == 3 else 1e-4
        fd = (f(x0, u0 + h * np.eye(4)[col]) - f0) / h
        assert np.allclose(fd, b[:6, col], rtol=1e-3, atol=1e-3), (col, fd, b[:6, col])
    assert b[4, 1] < 0.0 and b[3, 0] > 0.0


def test_the_modes_agree_with_the_classical_approximations(aircraft: dhm.Aircraft, trim: dhm.Trim) -> None:
    a, _ = aircraft.linearize(trim)
    modes = {m.name: m for m in dhm.Aircraft.modes(a)}
    assert set(modes) == {"short period", "phugoid", "Dutch roll", "roll subsidence", "spiral"}
    af = aircraft.airframe
    rho = aircraft.atmosphere(1500.0)["density_kg_m3"]
    u = trim.airspeed_mps
    qs = 0.5 * rho * u * u * af["geometry"]["wing_area_m2"]
    c, b, mass = af["geometry"]["chord_m"], af["geometry"]["span_m"], af["mass"]["mass_kg"]
    inertia = np.array(af["mass"]["inertia_kg_m2"])
    ixx, iyy, izz = inertia[0, 0], inertia[1, 1], inertia[2, 2]
    co = af["aero"]
    cd1 = co["cd0"] + co["k_induced"] * (co["cl0"] + co["cl_alpha"] * trim.alpha_rad + co["cl_de"] * trim.elevator_rad) ** 2

    # Two-DOF short period: wn² = Zα Mq/U − Mα, 2ζwn = −(Mq + Mα̇ + Zα/U).
    z_a = -qs * (co["cl_alpha"] + cd1) / mass
    m_a = qs * c * co["cm_alpha"] / iyy
    m_q = qs * c * c * co["cm_q"] / (2 * u * iyy)
    m_ad = qs * c * c * co["cm_alpha_dot"] / (2 * u * iyy)
    wn = np.sqrt(z_a * m_q / u - m_a)
    zeta = -(m_q + m_ad + z_a / u) / (2 * wn)
    sp = modes["short period"]
    assert sp.natural_frequency_rad_s == pytest.approx(wn, rel=0.10)
    assert sp.damping_ratio == pytest.approx(zeta, rel=0.10)
    assert sp.eigenvalue.imag > 0 and sp.period_s == pytest.approx(2 * np.pi / sp.eigenvalue.imag)

    # Roll subsidence: λ = Lp.
    lp = qs * b * b * co["cl_p"] / (2 * u * ixx)
    roll = modes["roll subsidence"]
    assert roll.eigenvalue.real == pytest.approx(lp, rel=0.10) and roll.eigenvalue.imag == 0.0
    assert roll.time_constant_s == pytest.approx(-1 / lp, rel=0.10) and roll.period_s is None

    # Two-DOF Dutch roll (β, r).
    y_b = qs * co["cy_beta"] / mass
    n_b = qs * b * co["cn_beta"] / izz
    n_r = qs * b * b * co["cn_r"] / (2 * u * izz)
    dr = modes["Dutch roll"]
    assert dr.natural_frequency_rad_s == pytest.approx(np.sqrt(n_b + y_b * n_r / u), rel=0.10)
    assert dr.eigenvalue.real == pytest.approx(0.5 * (y_b / u + n_r), rel=0.10)

    # Phugoid (Lanchester): wn ≈ √2 g/U, lightly damped.
    ph = modes["phugoid"]
    assert ph.natural_frequency_rad_s == pytest.approx(np.sqrt(2) * aircraft.gravity_mps2 / u, rel=0.20)
    assert 0.0 < ph.damping_ratio < 0.2
    sp_ = modes["spiral"]
    assert abs(sp_.eigenvalue.real) < 0.1 and sp_.eigenvalue.imag == 0.0


def test_the_paper_gust_peaks_at_twice_its_amplitude(aircraft: dhm.Aircraft, trim: dhm.Trim) -> None:
    gust = dhm.Wind.paper_gust()
    assert gust.kind == "gust"
    s = trim.state
    assert np.linalg.norm(gust.velocity_ned(0.75, s)) == pytest.approx(56.0, rel=1e-12)
    assert np.all(gust.velocity_ned(0.4, s) == 0.0)
    up = dhm.Wind.gust(10.0, 0.0, 1.0, [0, 0, 2], frame="earth")
    assert np.allclose(up.velocity_ned(0.5, s), [0.0, 0.0, 20.0], rtol=0, atol=1e-12)
    # A downdraft lowers α; the stateful wind is advanced by Aircraft.step.
    assert aircraft.air_data(s, up, t=0.5).alpha_rad < trim.alpha_rad - 0.2
    wind = gust.copy()
    for _ in range(100):
        s = aircraft.step(0.01, s, trim.controls, wind)
    assert abs(s.euler[0]) > 0.01, "the lateral gust rolls the aircraft"
    turb = dhm.Wind.dryden(1500.0, 10.0, 1.5, seed=3)
    assert turb.kind == "dryden"
    ha, he = aircraft.hinge_moments(trim.state, trim.controls, dhm.Wind.none())
    assert np.isfinite(ha) and np.isfinite(he)


def test_a_state_from_euler_angles_or_a_quaternion() -> None:
    e = np.array([0.1, -0.2, 0.3])
    s = dhm.AircraftState(position_ned=[0, 0, -1000], velocity_body=[60, 0, 2], euler=e, omega_body=[0.01, 0, 0], time_s=2.0)
    assert np.allclose(s.euler, e, atol=1e-14) and s.altitude_m == 1000.0 and s.time_s == 2.0
    q = s.attitude
    s2 = dhm.AircraftState(attitude=2.0 * q)
    assert np.allclose(s2.euler, e, atol=1e-14)
    assert np.allclose(dhm.AircraftState.from_vector(s.to_vector()).to_vector(), s.to_vector(), atol=1e-12)


def test_the_propeller_runs_at_constant_power_unless_the_file_says_constant_thrust(aircraft: dhm.Aircraft) -> None:
    assert aircraft.airframe["propulsion"]["model"] == "constant_power"
    text = AIRFRAME_TOML.read_text()
    constant = dhm.Aircraft.from_toml(text.replace('model = "constant_power"', 'model = "constant_thrust"'))
    assert constant.airframe["propulsion"]["model"] == "constant_thrust"
    # Off the reference speed the setting differs from the thrust by u/V_ref; the flight is the same.
    tp, tc = aircraft.trim(1500.0, 55.0), constant.trim(1500.0, 55.0)
    assert tp.thrust_n == pytest.approx(tc.thrust_n, rel=1e-9)
    v_ref = aircraft.airframe["propulsion"]["reference_airspeed_mps"]
    assert tp.controls.thrust == pytest.approx(tp.thrust_n * tp.state.velocity_body[0] / v_ref, rel=1e-9)
    assert tc.controls.thrust == pytest.approx(tc.thrust_n, rel=1e-12)
    # The phugoid is better damped at constant power (X_u gains -T/(m u)).
    def phugoid(ac: dhm.Aircraft) -> float:
        t = ac.trim(1500.0, 67.09)
        a, _ = ac.linearize(t)
        return next(m.damping_ratio for m in dhm.Aircraft.modes(a) if m.name == "phugoid")
    assert phugoid(aircraft) > 1.3 * phugoid(constant)
    with pytest.raises(DataError, match="constant_thrust"):
        dhm.Aircraft.from_toml(text.replace('model = "constant_power"', 'model = "rocket"'))


def test_bad_input_raises_the_documented_errors(aircraft: dhm.Aircraft, trim: dhm.Trim) -> None:
    with pytest.raises(SimulationError, match="airspeed"):
        aircraft.trim(1500.0, -5.0)
    with pytest.raises(SimulationError, match="thrust"):
        aircraft.trim(1500.0, 125.0)
    text = AIRFRAME_TOML.read_text()
    with pytest.raises(DataError, match="wing_aera"):
        dhm.Aircraft.from_toml(text.replace("wing_area =", "wing_aera ="))
    with pytest.raises(DataError, match="span"):
        dhm.Aircraft.from_toml(text.replace('span = { value = 36.0, unit = "ft" }', "span = 36.0"))
    with pytest.raises(DataError, match="mass.mass"):
        dhm.Aircraft.from_toml(text.replace('mass = { value = 2650.0, unit = "lb" }', 'mass = { value = -1.0, unit = "lb" }'))
    assert dhm.Aircraft.from_toml(text).airframe == aircraft.airframe
    with pytest.raises(DataError, match="cannot read airframe file"):
        dhm.Aircraft.from_file("/nonexistent/airframe.toml")
    c = trim.controls
    wind = dhm.Wind.none()
    with pytest.raises(DataError, match="dt"):
        aircraft.step(-0.01, trim.state, c, wind)
    with pytest.raises(NonFiniteError, match="velocity_body"):
        aircraft.step(0.01, dhm.AircraftState(velocity_body=[np.nan, 0, 0]), c, wind)
    c.aileron = 1.0
    with pytest.raises(DataError, match="aileron"):
        aircraft.step(0.01, trim.state, c, wind)
    with pytest.raises(ShapeError, match=r"a: expected shape \(12, 12\), got \(4, 4\)"):
        dhm.Aircraft.modes(np.eye(4))
    with pytest.raises(ShapeError, match="position_ned"):
        dhm.AircraftState(position_ned=[1.0, 2.0])
    with pytest.raises(DataError, match="not both"):
        dhm.AircraftState(euler=[0, 0, 0], attitude=[0, 0, 0, 1])
    with pytest.raises(DataError, match="frame"):
        dhm.Wind.gust(10.0, 0.5, 0.5, [0, 1, 1], frame="body")  # type: ignore[arg-type]
    with pytest.raises(DataError, match="duration"):
        dhm.Wind.gust(10.0, 0.5, 0.0, [0, 1, 1])
    with pytest.raises(DataError, match="Dryden"):
        dhm.Wind.dryden(-5.0, 10.0, 1.0)
    with pytest.raises(DataError, match="altitude"):
        aircraft.atmosphere(30000.0)
