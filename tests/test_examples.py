"""The examples a newcomer copies run as written and print what the page says they print.

README's first snippet and the dm_control example of docs/api.md are executed verbatim; each page states the line
it prints (``This prints `...` ``) under the lock's MuJoCo, which must be that line there (elsewhere the same words
and a displacement within 2 %).
"""

from __future__ import annotations

import contextlib
import io
import pathlib
import re

import mujoco
import pytest

from beamloco import versions

ROOT = pathlib.Path(__file__).resolve().parents[1]
LOCKED = mujoco.__version__ == versions.lock_pins(versions.LOCK)["mujoco"]


def _example(page: str, marker: str) -> tuple[str, str]:
    """The first ```python block of ``page`` containing ``marker``, and the line its page says it prints."""
    text = (ROOT / page).read_text()
    for match in re.finditer(r"```python\n(.*?)```\s*\n(.*?)(?:\n\n|$)", text, re.S):
        code, after = match.groups()
        if marker in code:
            said = re.search(r"This prints `([^`]+)`", after)
            assert said, f"{page}: the example with {marker!r} is not followed by 'This prints `...`'"
            return code, said.group(1)
    raise AssertionError(f"{page}: no python example containing {marker!r}")


def _numbers(text: str) -> list[float]:
    return [float(x) for x in re.findall(r"-?\d+\.\d+|-?\d+", text)]


@pytest.mark.parametrize("page, marker", [("README.md", "gymnasium.make"), ("docs/api.md", "dm.load")])
def test_example_runs_as_written_and_prints_what_the_page_says(page, marker):
    code, said = _example(page, marker)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, page, "exec"), {"__name__": "__example__"})
    printed = out.getvalue().strip().splitlines()[-1]
    if LOCKED:
        assert printed == said
    else:
        assert re.sub(r"[-\d.]+", "#", printed) == re.sub(r"[-\d.]+", "#", said)
        assert _numbers(printed)[0] == pytest.approx(_numbers(said)[0], rel=0.02)
    assert _numbers(printed)[0] > 0.1  # the beam moved (m): an example that shows the mode working
