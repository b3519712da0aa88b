"""examples/python/sweep_dask.py on a 2-worker Dask LocalCluster (processes): a 2 × 2 grid (gust
amplitude × condition, 2 s each) gives the serial run's numbers bit for bit."""

import importlib
import math
import os
from pathlib import Path
from types import ModuleType

import pytest

import dhm

distributed = pytest.importorskip("dask.distributed", reason="the Dask example needs dask[distributed]")

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "python" / "sweep_dask.py"
# Wall-clock figures differ between runs; everything else must not.
TIMING = {"wall_s", "real_time_factor"}


def load_example(monkeypatch: pytest.MonkeyPatch) -> ModuleType:
    """The example as the module `sweep_dask`, importable by the workers too: they are spawned
    processes that start from this process's `sys.path` and import the task function by name."""
    if not EXAMPLE.is_file():
        pytest.skip(f"{EXAMPLE} is not there")
    monkeypatch.syspath_prepend(str(EXAMPLE.parent))
    return importlib.import_module("sweep_dask")


def same(a: object, b: object) -> bool:
    """Equal, floats bit for bit."""
    if isinstance(a, float) and isinstance(b, float):
        return math.copysign(1.0, a) == math.copysign(1.0, b) and (a == b or (math.isnan(a) and math.isnan(b)))
    return a == b


def test_the_grid_on_two_worker_processes_equals_the_serial_run(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    ex = load_example(monkeypatch)
    scenario = dhm.Scenario.builtin()
    amplitudes, conditions, duration = [20.0, 36.0], ["FS_Tr0.1", "RS_Tr0.1"], 2.0
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, worker_dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        rows = ex.sweep(client, scenario, amplitudes, conditions, duration, show_progress=False)
        pids = set(client.run(os.getpid).values())
    assert len(pids) == 2 and os.getpid() not in pids
    want = ex.serial(scenario, amplitudes, conditions, duration)
    assert [(r["gust_amplitude_mps"], r["condition"]) for r in rows] == [(a, c) for a in amplitudes for c in conditions]
    for got, ref in zip(rows, want):
        assert got.keys() == ref.keys()
        differ = {k: (got[k], ref[k]) for k in got if k not in TIMING and not same(got[k], ref[k])}
        assert not differ, f"{got['condition']} at A = {got['gust_amplitude_mps']}: {differ}"
    # The stronger gust loads the shoulder more, in both conditions.
    for c in conditions:
        weak, strong = (r["shoulder_util_peak_1"] for r in rows if r["condition"] == c)
        assert strong > weak
    ex.write_csv(rows, tmp_path / "sweep.csv")
    lines = (tmp_path / "sweep.csv").read_text().splitlines()
    assert len(lines) == 1 + 4 and lines[0].startswith("gust_amplitude_mps,duration_s,condition,")
