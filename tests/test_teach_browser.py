"""The teach page in a real browser: headless Chromium (WebGL on SwiftShader) through chromedriver.

Sliders are set by script and announced with ``input`` events, as a user's drag would; the page
must then show, within a second, ``#ee-position`` equal to ``robot.fk(q)`` of the slider values
(to 1e-4, the contract) and draw the end effector where Pinocchio puts it: the ``matrixWorld`` of
its three.js objects (the frame triad and the link) equals ``robot.fk(q)`` turned into three.js's
y-up axes by meshcat's scene rotation Rx(−π/2). IK must reach a typed target, typed nonsense must
be answered on the page, the server must listen on 127.0.0.1 only, and nothing may outlive a test.

Latency is measured in the page (``performance.now()``) over 100 slider events on the Panda and
the UR5: event → read-out shown (``readout``), → the next frame rendered with the new poses
(``scene``: meshcat's render call has returned), → its pixels drawn (``drawn``: a one-pixel
``readPixels`` waits for the renderer; with SwiftShader's software rasterizer this is most of the
time), and two baselines measured between the events: the bare round trip of a ping (``ping``) and
one frame of the unchanged scene rendered and drawn (``frame``, every tenth event). The figures go to
tests/artifacts/teach_latency.json and are printed (``pytest -s``); they are reported, not
asserted — the machine is shared. Screenshots go to tests/artifacts/ as well.
"""

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import test_browser
from scipy.spatial.transform import Rotation
from test_browser import ARTIFACTS, CHROMEDRIVER, CHROMIUM, LOAD_TIMEOUT, wait
from test_teach import children, listening

import kinematics as kin
from kinematics.viewer import Viewer

pytestmark = pytest.mark.skipif(
    CHROMIUM is None or CHROMEDRIVER is None,
    reason="needs Debian's chromium and chromium-driver "
    "(apt-get install chromium chromium-driver; .ci/run installs them)",
)

browser = test_browser.browser  # the fixture: headless Chromium, which must not outlive the test
ROOT = Path(__file__).resolve().parent.parent
UPDATE_TIMEOUT = 1000.0  # [ms] the contract: the read-out within a second
Z_UP = np.array([[1.0, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]])  # Rx(−π/2): meshcat's world in three.js
READY = """
let meshes = 0;
viewer.scene_tree.find(["meshcat", "robot"]).object.traverse(o => { if (o.isMesh) meshes++; });
return [document.body.dataset.ready === "true", meshes];
"""
MOVE = """
// For each [i, value] of moves: set slider i to value and announce it with an input event; wait until the page
// shows a new state (readout), then for the next animation frame, in which meshcat renders the new poses first
// (scene), and read a pixel, which waits until the renderer has drawn them (drawn); then time two baselines: a
// ping (the bare round trip of a message) and, every tenth event, one frame rendered and drawn with nothing
// changed (frame).
const [moves, timeout, link] = arguments;
const done = arguments[arguments.length - 1];
const sliders = Array.from(document.querySelectorAll("input[type=range][data-joint]"));
const readout = document.getElementById("ee-position");
const robot = viewer.scene_tree.find(["meshcat", "robot"]);
const ee = viewer.scene_tree.find(["meshcat", "frames", "ee"]).object;
const linkObject = link && robot.children[link] ? robot.children[link].object : null;
const gl = viewer.renderer.getContext();
const pixel = new Uint8Array(4);
const results = [];
function step(k) {
  if (k === moves.length) { done(results); return; }
  const [i, value] = moves[k];
  const before = document.body.dataset.states;
  let finished = false;
  const observer = new MutationObserver(() => {
    if (finished || document.body.dataset.states === before) return;
    finished = true;
    observer.disconnect();
    const shown = performance.now();
    requestAnimationFrame(() => {
      const rendered = performance.now();
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
      const drawn = performance.now();
      const result = {q: sliders.map(s => Number(s.value)), text: readout.textContent, readout: shown - t0,
                      scene: rendered - t0, drawn: drawn - t0, ee: Array.from(ee.matrixWorld.elements),
                      link: linkObject ? Array.from(linkObject.matrixWorld.elements) : null};
      teach.ping().then((ping) => {
        result.ping = ping;
        if (k % 10 === 0) {  // every tenth event: what one frame of this scene costs the renderer, nothing changed
          const start = performance.now();
          viewer.render();
          gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
          result.frame = performance.now() - start;
        }
        results.push(result);
        step(k + 1);
      });
    });
  });
  observer.observe(document.body, {attributes: true, attributeFilter: ["data-states"]});
  setTimeout(() => {
    if (finished) return;
    finished = true;
    observer.disconnect();
    results.push({timeout: true, q: sliders.map(s => Number(s.value))});
    step(k + 1);
  }, timeout);
  const t0 = performance.now();
  sliders[i].value = String(value);
  sliders[i].dispatchEvent(new Event("input", {bubbles: true}));
}
step(0);
"""


def three_matrix(elements) -> np.ndarray:
    return np.array(elements).reshape(4, 4).T  # three.js stores column by column


def meshes_of(robot) -> int:
    recorded = Viewer(robot, serve=False)
    return sum(name.startswith("visual") for link in recorded.window.node("/meshcat/robot").values() for name in link)


def open_page(driver, url: str, robot) -> None:
    driver.set_script_timeout(600)
    driver.get(url)
    meshes = meshes_of(robot)
    deadline = time.monotonic() + LOAD_TIMEOUT
    while (state := driver.execute_script(READY)) != [True, meshes]:
        assert time.monotonic() < deadline, f"{robot.name}: page state {state} after {LOAD_TIMEOUT} s"
        time.sleep(0.25)


MOVES_PER_CALL = 20
"""Slider moves per script call: each call must answer within the WebDriver client's read timeout (120 s), also on
a slow machine where software rendering takes a second a move."""


def run_moves(driver, moves: list[list], link: str | None) -> list[dict]:
    """The MOVE script over ``moves``, in calls of MOVES_PER_CALL, its results concatenated."""
    return [result for start in range(0, len(moves), MOVES_PER_CALL)
            for result in driver.execute_async_script(MOVE, moves[start:start + MOVES_PER_CALL], UPDATE_TIMEOUT, link)]


def slider_moves(driver, rng: np.random.Generator, count: int) -> list[list]:
    ranges = driver.execute_script(
        "return Array.from(document.querySelectorAll('input[type=range][data-joint]'))"
        ".map(s => [Number(s.min), Number(s.max)])")
    return [[k % len(ranges), float(rng.uniform(*ranges[k % len(ranges)]))] for k in range(count)]


def check_moves(robot, results: list[dict], link: str | None) -> None:
    """Every event answered in time, with the read-out and the drawn poses of robot.fk(slider values)."""
    assert not [r for r in results if r.get("timeout")], "events not shown within the timeout"
    for r in results:
        H = robot.fk(np.array(r["q"]))
        np.testing.assert_allclose([float(x) for x in r["text"].split()], H[:3, 3], atol=1e-4)
        assert len(r["text"].split()) == 3 and all(len(x.split(".")[1]) >= 4 for x in r["text"].split())
        np.testing.assert_allclose(three_matrix(r["ee"]), Z_UP @ H, atol=1e-9)
        if link is not None:
            np.testing.assert_allclose(three_matrix(r["link"]), Z_UP @ robot.fk(np.array(r["q"]), link), atol=1e-9)


def check_scene_axes(driver) -> None:
    """meshcat's scene turns its z-up world into three.js's y-up axes: Rx(−π/2)."""
    np.testing.assert_allclose(three_matrix(driver.execute_script("return viewer.scene.matrixWorld.elements")),
                               Z_UP, atol=1e-15)


def sliders_of(driver) -> list[tuple[str, float, float]]:
    return [tuple(s) for s in driver.execute_script(
        "return Array.from(document.querySelectorAll('input[type=range][data-joint]'))"
        ".map(s => [s.dataset.joint, Number(s.min), Number(s.max)])")]


def notice(driver) -> tuple[str, str]:
    return tuple(driver.execute_script("const n = document.getElementById('notice'); "
                                       "return [n.dataset.level || '', n.textContent];"))


def type_into(driver, selector: str, text: str) -> None:
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    element = driver.find_element(By.CSS_SELECTOR, selector)
    element.click()
    element.send_keys(Keys.CONTROL, "a")  # select what is there, and type over it
    element.send_keys(text)


def solve_ik(driver, target: np.ndarray) -> dict:
    """Type a pose target into the IK fields, press Solve, and wait for the page's answer."""
    from selenium.webdriver.common.by import By

    rpy = Rotation.from_matrix(target[:3, :3]).as_euler("xyz")  # roll, pitch, yaw about the fixed x, y, z axes
    for axis, value in zip(("x", "y", "z", "roll", "pitch", "yaw"), [*target[:3, 3], *rpy], strict=True):
        type_into(driver, f"#ik-{axis}", f"{value:.9f}")
    if driver.find_element(By.ID, "ik-position-only").is_selected():
        driver.find_element(By.ID, "ik-position-only").click()
    driver.execute_script("document.getElementById('ik-result').dataset.success = ''")
    driver.find_element(By.ID, "ik-solve").click()
    assert wait(lambda: driver.execute_script("return document.getElementById('ik-result').dataset.success") != "",
                timeout=30)
    return driver.execute_script("const r = document.getElementById('ik-result'); "
                                 "return {success: r.dataset.success, text: r.textContent, "
                                 "q: Array.from(document.querySelectorAll('input[type=range][data-joint]'))"
                                 ".map(s => Number(s.value))};")


def screenshot(driver, name: str) -> None:
    time.sleep(0.5)  # a frame or two for the renderer
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    (ARTIFACTS / f"{name}.png").write_bytes(driver.get_screenshot_as_png())


def record_latency(name: str, results: list[dict]) -> dict:
    """Median, 95th percentile and largest time [ms] of each stage over the events, into tests/artifacts."""
    figures = {"events": len(results)}
    for key in ("readout", "scene", "drawn", "ping", "frame"):
        times = np.array([r[key] for r in results if key in r])
        figures[key] = {"median_ms": round(float(np.median(times)), 2),
                        "p95_ms": round(float(np.percentile(times, 95)), 2), "max_ms": round(float(times.max()), 2)}
    figures["readout_over_ping"] = round(figures["readout"]["median_ms"] / figures["ping"]["median_ms"], 2)
    figures["drawn_over_frame"] = round(figures["drawn"]["median_ms"] / figures["frame"]["median_ms"], 2)
    path = ARTIFACTS / "teach_latency.json"
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    recorded = json.loads(path.read_text()) if path.exists() else {}
    recorded[name] = figures
    path.write_text(json.dumps(recorded, indent=2) + "\n")
    print(f"\n{name}: " + ", ".join(f"{key} {figures[key]['median_ms']:.1f} ms (p95 {figures[key]['p95_ms']:.1f})"
                                   for key in ("readout", "scene", "drawn", "ping", "frame")))
    return figures


def test_kinematics_teach_ur5_drives_the_robot_in_the_browser(browser):
    robot = kin.load("ur5")
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}  # never open a browser
    process = subprocess.Popen([sys.executable, "-m", "kinematics.cli", "teach", "ur5"], stdin=subprocess.DEVNULL,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT, env=env)
    try:
        line = process.stdout.readline()
        assert line.startswith("kinematics teach: http://127.0.0.1:"), line + process.stderr.read()
        url = line.split(": ", 1)[1].strip()
        port = int(url.split(":")[2].split("/")[0])
        assert listening(port, process.pid) == {"0100007F"}  # 127.0.0.1 only
        assert children(process.pid) == []  # the server is a thread of the command: nothing to outlive it
        open_page(browser, url, robot)
        check_scene_axes(browser)
        assert sliders_of(browser) == list(zip(robot.joint_names, robot.lower, robot.upper, strict=True))
        moves = slider_moves(browser, np.random.default_rng(15), 100)
        results = run_moves(browser, moves, robot.ee_frame)
        check_moves(robot, results, robot.ee_frame)
        record_latency("ur5", results)

        q = np.array(results[-1]["q"])
        target = robot.fk(np.clip(q + 0.1, robot.lower, robot.upper))
        result = solve_ik(browser, target)
        assert result["success"] == "true" and "target reached" in result["text"], result
        np.testing.assert_allclose(robot.fk(np.array(result["q"])), target, atol=1e-6)
        screenshot(browser, "teach_ur5")

        type_into(browser, "input[data-joint-box='1']", "abc\n")  # typed nonsense: a message, q unchanged
        assert wait(lambda: notice(browser)[0] == "error"), notice(browser)
        assert "must be a number" in notice(browser)[1]
        type_into(browser, "input[data-joint-box='2']", "99\n")  # beyond the limit: clamped, with a note
        assert wait(lambda: notice(browser)[0] == "warning"), notice(browser)
        assert "elbow_joint" in notice(browser)[1] and "clamped" in notice(browser)[1]
        assert float(browser.execute_script("return document.querySelector('#joint-2').value")) == robot.upper[2]
        q = np.array(browser.execute_script(
            "return Array.from(document.querySelectorAll('input[type=range][data-joint]')).map(s => Number(s.value))"))
        np.testing.assert_allclose(q[:2], np.array(result["q"])[:2])  # the nonsense changed nothing
    finally:
        process.send_signal(signal.SIGTERM)
        returncode = process.wait(30)
    assert returncode == 0 and process.stderr.read() == ""
    assert wait(lambda: browser.execute_script("return document.body.dataset.closed") == "true")  # the page knows


@pytest.mark.parametrize("name", ["puma560", "youbot_like"])
def test_teach_drives_a_dh_arm_and_a_mobile_manipulator(browser, name):
    robot = kin.load(str(ROOT / "robots" / f"{name}.toml"))
    with kin.viewer.teach(robot, quiet=True) as page:
        assert listening(page.port) == {"0100007F"}
        open_page(browser, page.url, robot)
        check_scene_axes(browser)
        assert [s[0] for s in sliders_of(browser)] == robot.joint_names
        moves = slider_moves(browser, np.random.default_rng(3), 2 * robot.dof)
        check_moves(robot, run_moves(browser, moves, robot.ee_frame), robot.ee_frame)
        if robot.dh is not None:  # the page's numbers are the DH product's too
            text = browser.execute_script("return document.getElementById('ee-position').textContent")
            np.testing.assert_allclose([float(x) for x in text.split()], robot.dh.fk(page.q)[:3, 3], atol=1e-4)
        target = robot.fk(np.clip(page.q + 0.05, robot.lower, robot.upper))
        result = solve_ik(browser, target)
        assert result["success"] == "true", result
        np.testing.assert_allclose(robot.fk(np.array(result["q"])), target, atol=1e-6)
        screenshot(browser, f"teach_{name}")
        thread, port = page._thread, page.port
    assert not thread.is_alive() and listening(port, os.getpid()) == set()


def test_teach_panda_latency_and_the_readme_screenshot(browser):
    robot = kin.load("panda")
    with kin.viewer.teach(robot, quiet=True) as page:
        open_page(browser, page.url, robot)
        moves = slider_moves(browser, np.random.default_rng(7), 100)
        results = run_moves(browser, moves, robot.ee_frame)
        check_moves(robot, results, robot.ee_frame)
        record_latency("panda", results)

        browser.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",  # the README's picture: a wider window
                                {"width": 1280, "height": 860, "deviceScaleFactor": 1, "mobile": False})
        ready = [0.0, -math.pi / 4, 0.0, -3 * math.pi / 4, 0.0, math.pi / 2, math.pi / 4, 0.02, 0.02]
        page.set_q(ready)
        result = solve_ik(browser, robot.fk(np.array(ready)) @ kin.make_transform(None, [0.1, 0.0, 0.05]))
        assert result["success"] == "true", result
        browser.execute_script("document.getElementById('panel').scrollTop = 0")
        screenshot(browser, "teach_panda")
