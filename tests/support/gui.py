"""The app driver of ``scripts/appdriver.py`` (shared with ``scripts/screenshots.py``), for the GUI tests."""

from __future__ import annotations

from .scripts import load_script

__all__ = ["driver", "ROOT", "HarnessError", "RunningApp", "VirtualDisplay", "wait_for"]

driver = load_script("appdriver")
ROOT = driver.ROOT
HarnessError, RunningApp, VirtualDisplay, wait_for = (
    driver.HarnessError, driver.RunningApp, driver.VirtualDisplay, driver.wait_for)
