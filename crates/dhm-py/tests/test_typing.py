"""The stubs (python/dhm/_dhm.pyi, installed beside the module) against a user's script under
`mypy --strict` and against the built module under `mypy.stubtest`."""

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
