"""Shared pytest configuration: ``--long`` runs the heavy stability cases marked ``@pytest.mark.long``."""

import os

import beamloco  # noqa: F401  first: picks the off-screen GL backend before anything imports mujoco
import pytest

from beamloco.studies.sand_bed import TEST_BED


@pytest.fixture(autouse=True, scope="session")
def _working_directory_outside_the_repository(tmp_path_factory):
    """Run every test in a temporary folder: what lands in the working directory (MuJoCo's MUJOCO_LOG.TXT from
    the injected-divergence tests, files a study writes by a relative path) never lands in the repository."""
    before = os.getcwd()
    os.chdir(tmp_path_factory.mktemp("cwd"))
    yield
    os.chdir(before)


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--long", action="store_true", default=False, help="also run the heavy cases marked 'long'")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--long"):
        return
    skip = pytest.mark.skip(reason="heavy case: run with --long")
    for item in items:
        if "long" in item.keywords:
            item.add_marker(skip)


# The registry-wide tests (check_env, seeding, stability, ...) run every mode at its registered defaults, except
# SandSwim's DEM bed: its default (2 cm grains, ~0.1x real time) would take minutes per case, so those tests run it on
# the shipped 3 cm test bed (beamloco.studies.sand_bed.TEST_BED, ~0.25x real time).  tests/test_sand.py runs the
# default.
REGISTRY_TEST_OVERRIDES = {"SandSwim": dict(TEST_BED)}
REGISTERED: dict = {}
"""The registered specs that REGISTRY_TEST_OVERRIDES replaced (fixture ``registered``)."""


def pytest_configure(config: pytest.Config) -> None:
    from beamloco.envs.modes import MODES, make_spec

    for name, over in REGISTRY_TEST_OVERRIDES.items():
        REGISTERED[name] = MODES[name]
        MODES[name] = make_spec(name, **over)


@pytest.fixture
def registered():
    """``registered(name)``: the mode's spec as registered, before REGISTRY_TEST_OVERRIDES."""
    from beamloco.envs.modes import MODES

    return lambda name: REGISTERED.get(name, MODES[name])
