"""A parameter study of the pilot-in-the-loop gust on Dask: gust amplitude × pilot condition.

    python examples/python/sweep_dask.py                         # a LocalCluster, A = 14 ... 40 m/s
    python examples/python/sweep_dask.py --amplitudes 20,28,36 --duration 3 --scheduler tcp://host:8786

Every grid point is one task: the built-in paper scenario (or ``--scenario FILE``) with the gust
amplitude A of eq. (15) changed in its TOML text, parsed with ``dhm.Scenario.from_toml``, and one
condition run for ``--duration`` seconds (a scenario is at least 5 s long; a shorter run stops
early through ``Simulation.run(duration_s)``). Tasks ship the TOML text, not objects, so any
worker with ``dhm`` installed runs them, and a run is deterministic: the same grid gives the same
numbers bit for bit on any number of workers.

Writes under ``--out`` (default ``out/sweep_dask``): ``sweep.csv`` (one row per amplitude and
condition: the summary figures of ``Run.summary()`` and the peak utilisation of the right
shoulder's three DOFs) and, if matplotlib is installed, ``shoulder_utilisation.png`` (the peak
shoulder utilisation against the gust amplitude, one line per condition).
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import re
import sys
from pathlib import Path
from typing import Any, Optional, Sequence

import dhm

SHOULDER = ("r_shoulder_flex_util_1", "r_shoulder_abd_util_1", "r_shoulder_rot_util_1")
DEFAULT_AMPLITUDES = (14.0, 20.0, 24.0, 28.0, 32.0, 36.0, 40.0)


def scenario_toml(base_toml: str, amplitude_mps: float, duration_s: float) -> str:
    """The scenario's TOML with gust amplitude `amplitude_mps` and duration `duration_s` (at least
    the 5 s a scenario allows)."""
    text, n_amp = re.subn(r"(?m)^amplitude_mps = .*$", f"amplitude_mps = {float(amplitude_mps)!r}", base_toml)
    # The study's duration is the first top-level `duration_s` (the gust's comes under [gust]).
    text, n_dur = re.subn(r"(?m)^duration_s = .*$", f"duration_s = {max(float(duration_s), 5.0)!r}", text, count=1)
    if (n_amp, n_dur) != (1, 1):
        raise ValueError("the scenario TOML must have one `amplitude_mps` and a top-level `duration_s` key")
    return text


def run_point(toml: str, condition: str, amplitude_mps: float, duration_s: float, base_dir: Optional[str] = None) -> dict[str, Any]:
    """One grid point (a task): the summary of `condition` run for `duration_s` s, the peak
    utilisation of the right shoulder with its DOF and time, and a digest of the data (bit-for-bit
    comparisons between runs). Relative file paths in the TOML resolve against `base_dir`."""
    run = dhm.Simulation(dhm.Scenario.from_toml(toml, base_dir), condition).run(duration_s=duration_s)
    data = run.data
    names = run.channel_names
    peak, dof, at = 0.0, "", 0.0
    for name in SHOULDER:
        column = abs(data[:, names.index(name)])
        i = int(column.argmax())
        if column[i] > peak:
            peak, dof, at = float(column[i]), name[: -len("_util_1")], float(data[i, 0])
    row: dict[str, Any] = {"gust_amplitude_mps": float(amplitude_mps), "duration_s": float(duration_s)}
    row.update(run.summary())
    row.update({"shoulder_util_peak_1": peak, "shoulder_util_peak_dof": dof, "shoulder_util_peak_time_s": at})
    row["data_sha256"] = hashlib.sha256(data.tobytes()).hexdigest()
    return row


Point = tuple[str, str, float, float, Optional[str]]


def grid(scenario: dhm.Scenario, amplitudes: Sequence[float], conditions: Sequence[str], duration_s: float) -> list[Point]:
    """The tasks' arguments, amplitude-major."""
    base_toml = scenario.to_toml()
    base_dir = None if scenario.base_dir is None else str(scenario.base_dir)
    return [(scenario_toml(base_toml, a, duration_s), c, a, duration_s, base_dir) for a in amplitudes for c in conditions]


def sweep(
    client: Any, scenario: dhm.Scenario, amplitudes: Sequence[float], conditions: Sequence[str], duration_s: float, show_progress: bool = True
) -> list[dict[str, Any]]:
    """Runs the grid on a `dask.distributed.Client` (a shared file system for a scenario that names
    files); the rows in grid order."""
    from dask.distributed import progress

    points = grid(scenario, amplitudes, conditions, duration_s)
    # pure=False: a task is one simulation, never deduplicated or cached by its arguments.
    futures = [client.submit(run_point, *p, pure=False) for p in points]
    if show_progress:
        progress(futures)
        print()
    return list(client.gather(futures))


def serial(scenario: dhm.Scenario, amplitudes: Sequence[float], conditions: Sequence[str], duration_s: float) -> list[dict[str, Any]]:
    """The same grid in this process, one point after the other."""
    return [run_point(*p) for p in grid(scenario, amplitudes, conditions, duration_s)]


def write_csv(rows: list[dict[str, Any]], path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            # repr: shortest round-trip floats, as the Rust CSVs.
            w.writerow({k: repr(v) if isinstance(v, float) else v for k, v in r.items()})


def plot(rows: list[dict[str, Any]], path: Path) -> Optional[Path]:
    """Peak shoulder utilisation [%] against the gust amplitude, one line per condition; None
    (with a message) without matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no figure (pip install matplotlib)")
        return None
    fig, ax = plt.subplots(figsize=(8, 5))
    for cond in dict.fromkeys(r["condition"] for r in rows):
        pts = sorted((r["gust_amplitude_mps"], 100.0 * r["shoulder_util_peak_1"]) for r in rows if r["condition"] == cond)
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=cond)
    ax.axhline(100.0, color="grey", linewidth=0.8, linestyle="--")
    ax.set_xlabel("gust amplitude A of eq. (15) / (m/s)")
    ax.set_ylabel("peak right-shoulder utilisation / %")
    ax.set_title(f"Peak shoulder load against the gust ({rows[0]['duration_s']:g} s runs)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv: Optional[Sequence[str]] = None) -> int:
    p = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    p.add_argument("--amplitudes", default=",".join(f"{a:g}" for a in DEFAULT_AMPLITUDES), help="gust amplitudes A [m/s], comma-separated")
    p.add_argument("--conditions", default=None, help="condition names, comma-separated (default: all of the scenario)")
    p.add_argument("--duration", type=float, default=5.0, help="simulated seconds per run (default 5)")
    p.add_argument("--scenario", type=Path, default=None, help="a scenario TOML file (default: the built-in paper study)")
    p.add_argument("--scheduler", default=None, help="a Dask scheduler address (default: a LocalCluster on this machine)")
    p.add_argument("--workers", type=int, default=None, help="LocalCluster workers (default: one per core)")
    p.add_argument("--out", type=Path, default=Path("out/sweep_dask"), help="output directory")
    args = p.parse_args(argv)
    try:
        amplitudes = [float(a) for a in args.amplitudes.split(",") if a.strip()]
    except ValueError as e:
        p.error(f"--amplitudes: {e}")
    scenario = dhm.Scenario.from_file(args.scenario) if args.scenario else dhm.Scenario.builtin()
    conditions = args.conditions.split(",") if args.conditions else scenario.conditions
    from dask.distributed import Client, LocalCluster

    n = len(amplitudes) * len(conditions)
    if args.scheduler:
        client = Client(args.scheduler)
        cluster = None
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True)
        client = Client(cluster)
    print(f"{n} runs ({len(amplitudes)} amplitudes × {len(conditions)} conditions, {args.duration:g} s each) on {client.scheduler_info()['address']}")
    try:
        rows = sweep(client, scenario, amplitudes, conditions, args.duration)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    out = args.out
    write_csv(rows, out / "sweep.csv")
    print(f"{'A [m/s]':>8} {'condition':<10} {'shoulder [%]':>12} {'dof':<15} {'util [%]':>8} {'joint':<15} {'RTF':>5}")
    for r in rows:
        print(
            f"{r['gust_amplitude_mps']:>8.1f} {r['condition']:<10} {100 * r['shoulder_util_peak_1']:>12.1f} {r['shoulder_util_peak_dof']:<15} "
            f"{100 * r['utilisation_peak_1']:>8.1f} {r['utilisation_peak_joint']:<15} {r['real_time_factor']:>5.1f}"
        )
    print(f"wrote {out / 'sweep.csv'}")
    fig = plot(rows, out / "shoulder_utilisation.png")
    if fig is not None:
        print(f"wrote {fig}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
