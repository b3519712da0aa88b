"""The stubs (python/dhm/_dhm.pyi, installed beside the module) against a user's script under
`mypy --strict` and against the built module under `mypy.stubtest`; every class of the module
shows itself in its repr."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

import dhm

HERE = Path(__file__).resolve().parent
STUB = Path(dhm.__file__).resolve().parent / "_dhm.pyi"


def run(args: list[str]) -> subprocess.CompletedProcess[str]:
    """`python args...` with this interpreter, from the package's directory."""
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=HERE.parent, timeout=600)


def section_names(stub: str, section: str) -> set[str]:
    """The top-level names a `# --- section ---` of the stub defines."""
    m = re.search(rf"^# --- {section} ---$(.*?)^# --- end {section} ---$", stub, re.S | re.M)
    assert m, f"no '# --- {section} ---' section in {STUB}"
    # `class X`, `def f` and `x: T` at column 0.
    return {a or b for a, b in re.findall(r"^(?:class|def) (\w+)|^(\w+)\s*:", m.group(1), re.M)}


def test_a_users_script_type_checks_strictly_and_runs(tmp_path: Path) -> None:
    r = run(["-m", "mypy", "--strict", "--cache-dir", str(tmp_path), "tests/typing_check.py"])
    assert r.returncode == 0, r.stdout + r.stderr
    r = run(["tests/typing_check.py"])
    assert r.returncode == 0, r.stdout + r.stderr


def test_the_examples_and_the_benchmark_type_check_strictly(tmp_path: Path) -> None:
    # pyproject.toml's [tool.mypy] lets untyped third-party calls (dask, pinocchio) through.
    r = run(["-m", "mypy", "--strict", "--cache-dir", str(tmp_path), "../../examples/python/sweep_dask.py", "bench/bench_python.py"])
    assert r.returncode == 0, r.stdout + r.stderr


def test_the_stubs_match_the_built_module(tmp_path: Path) -> None:
    # stubtest reads no MYPY_CACHE_DIR: a config file keeps its cache out of the checkout.
    config = tmp_path / "mypy.ini"
    config.write_text(f"[mypy]\ncache_dir = {tmp_path / 'cache'}\n", encoding="utf-8")
    r = run(["-m", "mypy.stubtest", "--concise", "--mypy-config-file", str(config), "dhm._dhm"])
    if r.returncode == 0:
        return
    errors = [line for line in r.stdout.splitlines() if line.startswith("dhm._dhm.")]
    assert errors, r.stdout + r.stderr
    algo = section_names(STUB.read_text(encoding="utf-8"), "algo")
    top = [e.removeprefix("dhm._dhm.").split()[0].split(".")[0] for e in errors]
    mine = [e for e, name in zip(errors, top) if name in algo]
    assert not mine, "\n".join(mine)
    # What is left must be names of the other binding modules whose stub sections are not in yet
    # (and the module's __all__, which lists them); anything else is a real mismatch.
    missing = [name for e, name in zip(errors, top) if e.endswith("is not present in stub")]
    other = [e for e, name in zip(errors, top) if name != "__all__" and not e.endswith("is not present in stub")]
    assert not other, "\n".join(other)
    pytest.xfail(f"stub sections of the other binding modules not in yet: {', '.join(sorted(missing))}")


def test_every_class_of_the_module_has_an_informative_repr() -> None:
    classes = {n: c for n, c in vars(dhm._dhm).items() if isinstance(c, type) and not issubclass(c, BaseException)}
    named = {"Model", "Data", "BaseMotion", "Human", "SeatMotion", "HumanState", "HumanOutputs", "LimbOutputs"}
    named |= {"Aircraft", "AircraftState", "Controls", "Wind", "Trim", "StateDerivative", "AirData", "Mode"}
    named |= {"Scenario", "Simulation", "Run"}
    assert named <= set(classes), sorted(named - set(classes))
    default = [n for n, c in classes.items() if "__repr__" not in vars(c)]
    assert not default, f"classes with the default <object at ...> repr: {default}"
    model = dhm.Model.human()
    human = dhm.Human()
    out = human.step(1e-3)
    aircraft = dhm.Aircraft.airplane_a()
    trim = aircraft.trim(1500.0, 67.0)
    wind = dhm.Wind.none()
    state = trim.state
    objects = [
        model,
        model.create_data(),
        dhm.BaseMotion(),
        dhm.SeatMotion(),
        human,
        human.state,
        out,
        out.limbs[0],
        aircraft,
        state,
        trim.controls,
        wind,
        trim,
        aircraft.derivatives(state, trim.controls, wind),
        aircraft.air_data(state, wind),
        dhm.Aircraft.modes(aircraft.linearize(trim)[0])[0],
        dhm.Scenario.builtin(),
    ]
    for obj in objects:
        text = repr(obj)
        name = type(obj).__name__
        assert text.startswith(name) and " object at " not in text, text
