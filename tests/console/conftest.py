"""Headless Chromium driven by Selenium for the console's browser tests.

The browser is Debian's `chromium` with `chromium-driver` (`make browser` installs them when missing). Without
them the browser tests skip, except under CI=true, where they fail: CI must run them.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

# Flags for a closed network: without the background-networking ones Chromium keeps trying to reach
# Google's services and the page stalls.
CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--disable-dev-shm-usage", "--window-size=1100,900")
URL_LINE = re.compile(r"sitrobot console: open (\S+) in a browser")


def _find(name: str) -> str | None:
    path = shutil.which(name) or f"/usr/bin/{name}"
    return path if os.access(path, os.X_OK) else None


@pytest.fixture
def chromium(tmp_path):
    """A fresh headless Chromium (its own profile folder); quit after the test."""
    browser, driver_path = _find("chromium"), _find("chromedriver")
    if browser is None or driver_path is None:
        found = (("chromium", browser), ("chromedriver", driver_path))
        missing = " and ".join(name for name, path in found if path is None)
        message = f"{missing} not found: apt-get install chromium chromium-driver (or `make browser`)"
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"the console's browser tests must run in CI: {message}")
        pytest.skip(message)
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = browser
    for flag in CHROMIUM_FLAGS:
        options.add_argument(flag)
    options.add_argument(f"--user-data-dir={tmp_path / 'chromium-profile'}")
    driver = webdriver.Chrome(service=Service(driver_path), options=options)
    driver.set_page_load_timeout(30)
    try:
        yield driver
    finally:
        driver.quit()


class ConsoleProcess:
    """`sitrobot ARGS` in a child process, with the console's address read from its standard error."""

    def __init__(self, args: list[str]):
        self.process = subprocess.Popen([sys.executable, "-m", "sitrobot", *args], stdout=subprocess.PIPE,
                                        stderr=subprocess.PIPE, text=True, cwd=Path(__file__).parents[2])
        self.stderr: list[str] = []
        self.url = ""
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            line = self.process.stderr.readline()
            if not line:
                break
            self.stderr.append(line)
            match = URL_LINE.search(line)
            if match:
                self.url = match.group(1)
                return
        self.process.kill()
        raise AssertionError(f"the console did not start: {''.join(self.stderr)}")

    def result(self, timeout_s: float = 120) -> dict:
        import json

        out, err = self.process.communicate(timeout=timeout_s)
        assert self.process.returncode == 0, err
        return json.loads(out)

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()


@pytest.fixture
def console_process():
    """Start `sitrobot ...` with a console: call with its arguments; killed after the test if running."""
    started: list[ConsoleProcess] = []

    def start(*args: str) -> ConsoleProcess:
        process = ConsoleProcess(list(args))
        started.append(process)
        return process

    yield start
    for process in started:
        process.stop()
