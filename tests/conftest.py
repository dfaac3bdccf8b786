"""Shared pytest configuration: ``--long`` runs the heavy stability cases marked ``@pytest.mark.long``."""

import beamloco  # noqa: F401  first: picks the off-screen GL backend before anything imports mujoco
import pytest


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--long", action="store_true", default=False, help="also run the heavy cases marked 'long'")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--long"):
        return
    skip = pytest.mark.skip(reason="heavy case: run with --long")
    for item in items:
        if "long" in item.keywords:
            item.add_marker(skip)
