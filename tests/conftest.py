"""Shared test fixtures.

Seed data (``../shared/seed-data`` beside the repository) and a display for
GUI tests may be missing on a user's machine: those tests skip there. In CI
(``CI`` set in the environment) a missing resource is a failure, not a skip.
"""

from __future__ import annotations

import os

import pytest

from shapeinterp.app.loading import default_files, load_input, loaded_from_arrays
from shapeinterp.app.state import AppState
from tests.support.dopesheet import strip_of, with_four_keys
from tests.support.gui import driver
from tests.support.paths import ASSETS, SEED
from tests.support.states import square


def in_ci():
    """True when running in CI, where nothing may be skipped for lack of a resource."""
    return os.environ.get("CI", "").lower() not in ("", "0", "false", "no")


def skip_or_fail(reason):
    """Skip the test on a user's machine; fail it in CI."""
    if in_ci():
        pytest.fail(f"required in CI: {reason}", pytrace=False)
    pytest.skip(reason)


@pytest.fixture(scope="session")
def seed_dir():
    """Path of the report's seed data; skips (fails in CI) when absent."""
    if not (SEED / "man.obj").is_file():
        skip_or_fail(f"seed data not found at {SEED}")
    return SEED


@pytest.fixture(scope="session")
def assets_dir():
    """Path of the bundled assets."""
    return ASSETS


@pytest.fixture(scope="session")
def man():
    """The bundled gingerbread man (``default_files()``) as a :class:`LoadedInput`; do not modify it."""
    return load_input(*default_files())


@pytest.fixture(scope="module")
def display():
    """A private Xvfb for one test module; skips without Xvfb/xdotool (fails in CI)."""
    missing = driver.missing_tools()
    if missing:
        skip_or_fail(f"GUI tests need Xvfb and xdotool ({missing})")
    with driver.VirtualDisplay() as d:
        yield d


@pytest.fixture
def state(man):
    """An app state on the bundled man (a fresh one per test)."""
    return AppState(man, *default_files())


@pytest.fixture
def small():
    """An app state on a 3 x 3 grid (:func:`tests.support.states.square`)."""
    mesh, Q = square()
    return AppState(loaded_from_arrays(mesh, Q), "grid.obj", "grid.txt")


@pytest.fixture
def four(small):
    """:func:`small` with keys at 0, 1, 2 and 3 s (:func:`tests.support.dopesheet.with_four_keys`)."""
    return with_four_keys(small)


@pytest.fixture
def strip(four):
    """The key strip's gestures on :func:`four` (:func:`tests.support.dopesheet.strip_of`)."""
    return strip_of(four)


def pytest_collection_modifyitems(config, items):
    """Every test that needs a display (the real app under Xvfb) is also ``slow``: ``-m "not slow"`` runs without one."""
    slow = pytest.mark.slow
    for item in items:
        if "display" in getattr(item, "fixturenames", ()) or item.get_closest_marker("gui"):
            item.add_marker(slow)
