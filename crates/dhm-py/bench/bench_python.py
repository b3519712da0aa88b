"""The Python module's cost per call against the Rust criterion numbers, and dhm.rnea against
Pinocchio's, in one run:

    python crates/dhm-py/bench/bench_python.py               # read the criterion results under target/criterion
    python crates/dhm-py/bench/bench_python.py --cargo-bench # run the three criterion benches first

| row | Python | Rust (criterion) |
| --- | --- | --- |
| `Simulation.step(1000)` per step (the gust, t = 0.7-2.7 s) | this script | `pilot_gust/step` (`cargo bench --bench pilot_gust`) |
| the Rust loop inside `step(1000)` (step + record, `Run.wall_s`) | this script | `pilot_gust/step` |
| `Simulation.step(1)` per call | this script | `pilot_gust/step` |
| `Human.step` (IK every step, moving right-hand target) | this script | `human/step_ik_every_step` (`cargo bench -p dhm-core --bench human`) |
| `dhm.rnea` (built-in human, gravity) | this script | `dynamics/human/rnea` (`cargo bench -p dhm-core --bench dynamics`) |
| `pinocchio.rnea` on `Model.human().to_urdf()` | this script | — |

The overhead column is Python minus Rust: converting the arguments and results and crossing the
boundary. Timings are the median of `--repeat` rounds (perf_counter).
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Callable, Optional

import numpy as np

import dhm

REPO = Path(__file__).resolve().parents[3]
CRITERION = REPO / "target" / "criterion"
# (criterion directory, cargo bench command) of each Rust number.
RUST = {
    "pilot_gust/step": ("pilot_gust/step", ["cargo", "bench", "--bench", "pilot_gust"]),
    "human/step_ik_every_step": ("human/step_ik_every_step", ["cargo", "bench", "-p", "dhm-core", "--bench", "human", "--", "step_ik_every_step$"]),
    "dynamics/human/rnea": ("dynamics_human/rnea", ["cargo", "bench", "-p", "dhm-core", "--bench", "dynamics", "--", "dynamics/human/rnea"]),
}
G = np.array([0.0, 0.0, -9.81])


def rust_us(name: str) -> Optional[float]:
    """The mean of the last criterion run of a benchmark [µs], None if it was never run."""
    path = CRITERION / RUST[name][0] / "new" / "estimates.json"
    if not path.is_file():
        return None
    return float(json.loads(path.read_text())["mean"]["point_estimate"]) / 1e3


def median_us(f: Callable[[], Any], calls: int, repeat: int) -> float:
    """Median over `repeat` rounds of the time per call of `calls` calls of f [µs]."""
    rounds = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(calls):
            f()
        rounds.append((time.perf_counter() - t0) / calls * 1e6)
    return statistics.median(rounds)


def bench_simulation(repeat: int) -> tuple[float, float, float]:
    """µs per step of `step(1000)`, of the Rust loop inside it (step and record, from the runs'
    `wall_s`) and of `step(1)`, from t = 0.7 s (the gust) as the Rust bench."""
    scenario = dhm.Scenario.builtin()
    per_step, inside, per_call = [], [], []
    for _ in range(repeat):
        sim = dhm.Simulation(scenario, 0)
        sim.step(700)
        w0 = sim.run(duration_s=0.7).wall_s
        t0 = time.perf_counter()
        sim.step(1000)
        sim.step(1000)
        per_step.append((time.perf_counter() - t0) / 2000 * 1e6)
        inside.append((sim.run(duration_s=2.7).wall_s - w0) / 2000 * 1e6)
        sim = dhm.Simulation(scenario, 0)
        sim.step(700)
        t0 = time.perf_counter()
        for _ in range(2000):
            sim.step(1)
        per_call.append((time.perf_counter() - t0) / 2000 * 1e6)
    return statistics.median(per_step), statistics.median(inside), statistics.median(per_call)


def bench_human(repeat: int) -> Optional[float]:
    """µs per `Human.step` as the Rust `human/step_ik_every_step`: RK4, IK every step, the right
    hand on a 2 cm circle at 0.5 Hz, the other limbs on their rest targets."""
    if not hasattr(dhm, "Human"):
        return None
    h: Any = getattr(dhm, "Human")(integrator="rk4", ik_every=1)
    seat = getattr(dhm, "SeatMotion").at_rest(G)
    out = h.step(1e-3, seat)
    targets = [limb.tip_pose for limb in out.limbs]
    centre = targets[0].copy()
    k = 0

    def step() -> None:
        nonlocal k
        k += 1
        phase = k * 1e-3 * np.pi
        t = centre.copy()
        t[1, 3] += 0.02 * np.sin(phase)
        t[2, 3] += 0.02 * (np.cos(phase) - 1.0)
        targets[0] = t
        h.step(1e-3, seat, targets=targets)

    return median_us(step, 2000, repeat)


def bench_rnea(repeat: int) -> tuple[float, Optional[float], Optional[float]]:
    """µs per `dhm.rnea` and per `pinocchio.rnea` on the same model and state, and the largest
    difference of their torques [N·m] (None without Pinocchio)."""
    model = dhm.Model.human()
    data = model.create_data()
    rng = np.random.default_rng(42)
    q, v, a = (rng.uniform(-1.0, 1.0, model.nv) for _ in range(3))
    base = dhm.BaseMotion.fixed(G)
    t_dhm = median_us(lambda: dhm.rnea(model, data, q, v, a, base=base), 20000, repeat)
    try:
        import pinocchio as pin
    except ImportError:
        print("pinocchio is not installed (pip install pin): no Pinocchio row", file=sys.stderr)
        return t_dhm, None, None
    pm = pin.buildModelFromXML(model.to_urdf())
    pd = pm.createData()
    pm.gravity.linear = G
    # Pinocchio orders the joints its own way: permute by joint name.
    idx = np.array([pm.joints[pm.getJointId(n)].idx_q for n in model.joint_names])
    qp, vp, ap = (np.zeros(pm.nq) for _ in range(3))
    qp[idx], vp[idx], ap[idx] = q, v, a
    t_pin = median_us(lambda: pin.rnea(pm, pd, qp, vp, ap), 20000, repeat)
    diff = float(np.abs(pin.rnea(pm, pd, qp, vp, ap)[idx] - dhm.rnea(model, data, q, v, a, base=base)).max())
    return t_dhm, t_pin, diff


def main(argv: Optional[list[str]] = None) -> int:
    p = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    p.add_argument("--cargo-bench", action="store_true", help="run the criterion benches first (cargo bench, in the repository)")
    p.add_argument("--repeat", type=int, default=5, help="rounds per measurement (median)")
    args = p.parse_args(argv)
    if args.cargo_bench:
        for _, cmd in RUST.values():
            print("$", " ".join(cmd), flush=True)
            subprocess.run(cmd, cwd=REPO, check=True, stdout=subprocess.DEVNULL)
    sim_step, sim_inside, sim_call = bench_simulation(args.repeat)
    human = bench_human(args.repeat)
    t_dhm, t_pin, diff = bench_rnea(args.repeat)
    rows: list[tuple[str, Optional[float], Optional[float]]] = [
        ("Simulation.step(1000), per step", sim_step, rust_us("pilot_gust/step")),
        ("  its Rust loop (step + record)", sim_inside, rust_us("pilot_gust/step")),
        ("Simulation.step(1), per call", sim_call, rust_us("pilot_gust/step")),
        ("Human.step (IK every step)", human, rust_us("human/step_ik_every_step")),
        ("dhm.rnea (34 DOF, gravity)", t_dhm, rust_us("dynamics/human/rnea")),
        ("pinocchio.rnea (same URDF)", t_pin, None),
    ]
    fmt = "{:<34} {:>14} {:>16} {:>16}"

    def num(x: Optional[float]) -> str:
        return "n/a" if x is None else f"{x:.2f}"

    print()
    print(fmt.format("benchmark", "Python [µs]", "Rust [µs]", "Python − Rust"))
    print(fmt.format("-" * 34, "-" * 14, "-" * 16, "-" * 16))
    for name, py, rust in rows:
        print(fmt.format(name, num(py), num(rust), num(None if py is None or rust is None else py - rust)))
    print(f"\nSimulation.step(1000): real-time factor {1e3 / sim_step:.1f} (1 ms per step)")
    if diff is not None:
        print(f"dhm.rnea vs pinocchio.rnea: largest torque difference {diff:.2e} N·m")
    missing = [k for k in RUST if rust_us(k) is None]
    if missing:
        print(f"no criterion results for {', '.join(missing)}: run with --cargo-bench (or cargo bench ...)")
    if not hasattr(dhm, "Human"):
        print("dhm.Human is not in this build: no Human.step row")
    return 0


if __name__ == "__main__":
    sys.exit(main())
