"""Shared pytest configuration: ``--long`` runs the heavy stability cases marked ``@pytest.mark.long``; the
``script`` fixture loads a benchmark script of ``scripts/`` as a module (to run it on a tiny setting)."""

import importlib.util
import pathlib

import beamloco  # noqa: F401  first: picks the off-screen GL backend before anything imports mujoco
import pytest

SCRIPTS = pathlib.Path(__file__).resolve().parents[1] / "scripts"


@pytest.fixture
def script():
    """``script(name)``: ``scripts/<name>.py`` imported as a module."""

    def load(name: str):
        spec = importlib.util.spec_from_file_location(name, SCRIPTS / f"{name}.py")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module

    return load


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--long", action="store_true", default=False, help="also run the heavy cases marked 'long'")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--long"):
        return
    skip = pytest.mark.skip(reason="heavy case: run with --long")
    for item in items:
        if "long" in item.keywords:
            item.add_marker(skip)
