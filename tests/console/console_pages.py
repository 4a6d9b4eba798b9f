"""Reading the console page's own counters (window.sitrobotConsole) from a Selenium driver."""

from __future__ import annotations

import time


def page_stats(driver) -> dict:
    """What the page counted (window.sitrobotConsole): frames, distinct frames, role, phase, state."""
    return driver.execute_script("return window.sitrobotConsole || {}") or {}


def wait_page(driver, predicate, timeout_s: float = 30.0) -> dict:
    """Poll the page's stats until `predicate(stats)` holds; AssertionError with the stats otherwise."""
    deadline = time.monotonic() + timeout_s
    stats: dict = {}
    while time.monotonic() < deadline:
        stats = page_stats(driver)
        if stats and predicate(stats):
            return stats
        time.sleep(0.1)
    summary = {k: stats.get(k) for k in ("frames", "distinct", "role", "phase", "connected")}
    raise AssertionError(f"the page did not get there in {timeout_s} s: {summary}")
