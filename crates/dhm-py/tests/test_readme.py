"""The README's Python quick start runs as written: every ```python block of the top-level
README.md, in order, each in a fresh namespace."""

import pathlib
import re

import pytest

README = pathlib.Path(__file__).resolve().parents[3] / "README.md"


def python_blocks(text: str) -> list[str]:
    return re.findall(r"^```python\n(.*?)^```$", text, flags=re.S | re.M)


def test_the_readme_has_python_blocks() -> None:
    # The extraction finds the quick start (a renamed fence would skip it silently otherwise).
    blocks = python_blocks(README.read_text(encoding="utf-8"))
    assert blocks and all("dhm" in b for b in blocks)


@pytest.mark.parametrize("index", range(len(python_blocks(README.read_text(encoding="utf-8")))))
def test_a_readme_python_block_runs(index: int) -> None:
    block = python_blocks(README.read_text(encoding="utf-8"))[index]
    exec(compile(block, f"README.md python block {index + 1}", "exec"), {"__name__": "readme"})
