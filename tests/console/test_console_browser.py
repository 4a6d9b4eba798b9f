"""The operator's console in a real browser: headless Chromium driven by Selenium (see conftest.py)."""

from __future__ import annotations

import os
import shutil
import urllib.error
import urllib.request
from pathlib import Path

from console_pages import page_stats, wait_page

# Set to a path (docs/console.png) to keep the screenshot the test takes; ..._DRIVE: the driving one.
SCREENSHOT_ENV = "SITROBOT_CONSOLE_SCREENSHOT"
SCENE = ["--victims", "2", "--hazards", "2", "--seed", "3"]


def save_screenshot(driver, tmp_path: Path, copy_to: str | None = None) -> Path:
    """The console's screenshot (a real PNG of the whole window); also copied to `copy_to` if given."""
    path = tmp_path / "console.png"
    assert driver.save_screenshot(str(path))
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000
    if copy_to:
        shutil.copyfile(path, copy_to)
    return path


def test_the_page_shows_the_live_scene_and_clicking_rescue_is_recorded(chromium, console_process, tmp_path):
    trial = console_process("trial", "--operator", "web", "--port", "0", "--operator-timeout", "60",
                            "--time-limit", "4", "--json", *SCENE)
    chromium.get(trial.url)
    stats = wait_page(chromium, lambda s: s["role"] == "control" and s["phase"] == "decide"
                      and s["frames"] >= 1)
    state = stats["state"]
    assert state["situation"] == {"condition": "independent", "victims": 2, "hazards": 2}
    shown = [[float(chromium.find_element("id", f"m-{i}-{j}").text) for j in range(2)] for i in range(2)]
    assert shown == state["matrix"]["human"]  # the operator sees their own outcome matrix
    assert chromium.find_element("id", "victims").text == "2"
    chromium.find_element("tag name", "body").send_keys("2")  # the follow camera
    wait_page(chromium, lambda s: s["state"].get("camera") == "follow" and s["distinct"] >= 2)
    chromium.find_element("tag name", "body").send_keys("1")
    wait_page(chromium, lambda s: s["state"].get("camera") == "overhead")
    before = page_stats(chromium)["distinct"]
    chromium.find_element("id", "rescue").click()
    running = wait_page(chromium, lambda s: s["phase"] == "run" and s["distinct"] >= before + 5
                        and float(s["state"]["hud"]["t"].split()[0]) >= 2.5)
    assert running["frames"] > stats["frames"] and running["state"]["operator_action"] == "rescue"
    row = ["cleanup", "rescue"].index(running["state"]["robot_action"])
    assert "played" in chromium.find_element("id", f"m-{row}-1").get_attribute("class")  # the cell played
    save_screenshot(chromium, tmp_path, os.environ.get(SCREENSHOT_ENV))
    result = trial.result()
    assert result["operator_action"] == "rescue" and result["status"] == "ok"
    decisions = [e for e in result["operator_inputs"] if e["type"] == "decide"]
    assert len(decisions) == 1 and decisions[0]["action"] == "rescue" and decisions[0]["latency_s"] > 0
    cameras = [e["camera"] for e in result["operator_inputs"] if e["type"] == "camera"]
    assert cameras == ["follow", "overhead"]


def test_a_request_without_the_token_is_refused(chromium, console_process):
    trial = console_process("trial", "--operator", "web", "--host", "0.0.0.0", "--port", "0",
                            "--operator-timeout", "20", "--time-limit", "0.5", "--speed", "0", "--json",
                            *SCENE)
    assert "?token=" in trial.url
    port = trial.url.split(":")[2].split("/")[0]
    local = f"http://127.0.0.1:{port}/"
    try:
        urllib.request.urlopen(local, timeout=10)  # noqa: S310 - the test's own console
        raise AssertionError("the console answered without its token")
    except urllib.error.HTTPError as error:
        assert error.code == 403
    chromium.get(local)
    assert "403" in chromium.find_element("tag name", "body").text
    chromium.get(local + "?" + trial.url.split("?")[1])
    wait_page(chromium, lambda s: s["role"] == "control" and s["phase"] == "decide")
    chromium.find_element("tag name", "body").send_keys("c")
    result = trial.result()
    assert result["operator_action"] == "cleanup"
    assert [e["type"] for e in result["operator_inputs"]] == ["connect", "decide"]


def test_driving_with_the_keys_moves_the_teleoperated_robot(chromium, console_process, tmp_path):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys

    trial = console_process("trial", "--operator", "web-drive", "--port", "0", "--operator-timeout", "60",
                            "--time-limit", "8", "--speed", "2", "--json", *SCENE)
    chromium.get(trial.url)
    wait_page(chromium, lambda s: s["role"] == "control" and s["phase"] == "decide")
    body = chromium.find_element("tag name", "body")
    body.send_keys("r")
    wait_page(chromium, lambda s: s["phase"] == "drive")
    assert chromium.find_element("id", "drive").is_displayed()
    body.send_keys("2")  # follow my robot
    # Hold the key for 3 s of SIMULATED time: on a loaded machine the simulation runs slower than asked.
    started = wait_page(chromium, lambda s: "t_sim" in (s["state"] or {}))["state"]["t_sim"]
    ActionChains(chromium).key_down(Keys.ARROW_UP).perform()
    wait_page(chromium, lambda s: s["state"].get("t_sim", 0.0) >= started + 3.0, timeout_s=60.0)
    ActionChains(chromium).key_up(Keys.ARROW_UP).perform()
    save_screenshot(chromium, tmp_path, os.environ.get(SCREENSHOT_ENV + "_DRIVE"))
    body.send_keys("f")
    result = trial.result()
    teleop = result["operator_console"]["teleop"]
    assert teleop["distance_m"] > 0.5, teleop
    start, end = teleop["start"], teleop["end"]
    assert end[0] - start[0] > 0.5  # forward, +x from the staging area
    drives = [(e["linear"], e["angular"]) for e in result["operator_inputs"] if e["type"] == "drive"]
    assert drives == [(1.0, 0.0), (0.0, 0.0)]
    assert [s["skill"] for s in teleop["skills"]] == ["finish"]
    assert result["operator_action"] == "rescue" and result["behaviours"]["operator"]["driven_by"] == "person"
