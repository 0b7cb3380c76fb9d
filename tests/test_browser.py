"""A real browser draws the robot: headless Chromium (WebGL on SwiftShader) through chromedriver.

The page that ``kinematics view panda`` serves, and the static HTML export, are screenshotted
next to an empty scene seen from the same camera; the robot's pixels — grey, where the blue
background and the grid were — must differ. The screenshots are kept in tests/artifacts/.
No browser, driver or server process may outlive a test.
"""

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import kinematics as kin
from kinematics.viewer import Viewer
from kinematics.viewer.scene import unpack

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
CHROMEDRIVER = shutil.which("chromedriver")
pytestmark = pytest.mark.skipif(
    CHROMIUM is None or CHROMEDRIVER is None,
    reason="needs Debian's chromium and chromium-driver "
    "(apt-get install chromium chromium-driver; .ci/run installs them)",
)

ROOT = Path(__file__).resolve().parent.parent
ARTIFACTS = ROOT / "tests" / "artifacts"
WIDTH, HEIGHT = 800, 600
LOAD_TIMEOUT = 120.0  # [s] SwiftShader parses the Panda's 11 MB of meshes in software
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--use-angle=swiftshader", "--enable-unsafe-swiftshader", f"--window-size={WIDTH},{HEIGHT}"]
SCENE_STATE = """
let meshes = 0;
viewer.scene_tree.find(["meshcat", "robot"]).object.traverse(o => { if (o.isMesh) meshes++; });
return [meshes, viewer.camera.position.toArray()];
"""


def processes_mentioning(text: str) -> list[int]:
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                cmdline = Path(f"/proc/{entry}/cmdline").read_bytes().decode(errors="replace")
                state = Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()[0]
            except OSError:
                continue
            if text in cmdline and state != "Z":
                found.append(int(entry))
    return found


@pytest.fixture
def browser(tmp_path):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    profile = tmp_path / "chromium-profile"
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in [*FLAGS, f"--user-data-dir={profile}"]:
        options.add_argument(flag)
    driver = webdriver.Chrome(options=options, service=Service(CHROMEDRIVER))
    metrics = {"width": WIDTH, "height": HEIGHT, "deviceScaleFactor": 1, "mobile": False}
    driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride", metrics)
    try:
        yield driver
    finally:
        driver.quit()
        assert wait(lambda: processes_mentioning(str(profile)) == []), "chromium outlived the test"


def wait(condition, timeout: float = 10.0) -> bool:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.2)
    return True


def camera_of(viewer) -> list[float]:
    """The camera position the viewer set (meshcat's turned camera axes), as the browser reports it."""
    node = viewer.window.node("/Cameras/default/rotated/<object>")
    return [unpack(p)["value"] for p in node.properties if unpack(p)["property"] == "position"][-1]


def screenshot(driver, url: str, meshes: int, camera, name: str) -> np.ndarray:
    """Load ``url``, wait until ``meshes`` robot meshes and the camera are in place and the picture is still;
    save and return it."""
    from io import BytesIO

    from PIL import Image

    driver.get(url)
    deadline = time.monotonic() + LOAD_TIMEOUT
    while True:
        count, position = driver.execute_script(SCENE_STATE)
        if count == meshes and np.allclose(position, camera, atol=1e-6):
            break
        assert time.monotonic() < deadline, (
            f"{name}: {count} of {meshes} meshes, camera at {position} after {LOAD_TIMEOUT} s"
        )
        time.sleep(0.25)
    previous = None
    while True:  # let the renderer catch up: two identical frames in a row
        png = driver.get_screenshot_as_png()
        if png == previous or time.monotonic() > deadline:
            break
        previous = png
        time.sleep(0.5)
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    (ARTIFACTS / f"{name}.png").write_bytes(png)
    return np.asarray(Image.open(BytesIO(png)).convert("RGB")).astype(int)


def assert_robot_drawn(robot_image: np.ndarray, empty_image: np.ndarray) -> None:
    assert robot_image.shape == empty_image.shape == (HEIGHT, WIDTH, 3)
    changed = np.abs(robot_image - empty_image).max(axis=2) > 40
    grey = np.ptp(robot_image, axis=2) < 40  # the Panda's visuals are light grey; the background is blue
    robot = changed & grey
    assert robot.mean() > 0.01, f"only {robot.mean():.2%} of the pixels show the robot"
    rows, columns = np.nonzero(robot)
    # the camera looks at the world origin, where the robot stands: its pixels are around the middle
    assert WIDTH / 4 < columns.mean() < 3 * WIDTH / 4 and rows.mean() < 3 * HEIGHT / 4
    assert changed[: HEIGHT // 10, : WIDTH // 10].mean() < 0.01  # the sky in a corner is the same in both


def empty_viewer_like(robot_viewer, serve: bool) -> Viewer:
    empty = Viewer(serve=serve)
    empty.set_camera(np.array(camera_of(robot_viewer))[[0, 2, 1]] * [1, -1, 1])  # back to world axes (x, y, z)
    assert camera_of(empty) == camera_of(robot_viewer)
    return empty


def test_kinematics_view_panda_draws_the_robot(browser):
    recorded = Viewer(kin.load("panda"), serve=False)  # the scene `view panda` serves, to know its meshes and camera
    meshes = sum(name.startswith("visual") for link in recorded.window.node("/meshcat/robot").values() for name in link)
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}  # never open a real browser
    view = subprocess.Popen([sys.executable, "-m", "kinematics.cli", "view", "panda"], stdin=subprocess.DEVNULL,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT, env=env)
    try:
        line = view.stdout.readline()
        assert line.startswith("kinematics viewer: http://127.0.0.1:"), line + view.stderr.read()
        url = line.split(": ", 1)[1].strip()
        with empty_viewer_like(recorded, serve=True) as empty:
            robot_image = screenshot(browser, url, meshes, camera_of(recorded), "served_panda")
            empty_image = screenshot(browser, empty.url, 0, camera_of(recorded), "served_empty")
        assert_robot_drawn(robot_image, empty_image)
        servers = processes_mentioning(f"--parent\0{view.pid}\0")
        assert len(servers) == 1
    finally:
        view.send_signal(signal.SIGTERM)
        returncode = view.wait(30)
    assert returncode == 0
    assert wait(lambda: processes_mentioning(f"--parent\0{view.pid}\0") == []), "the view command's server outlived it"


def test_static_html_export_draws_the_robot(browser, tmp_path):
    robot_viewer = Viewer(kin.load("panda"), serve=False)
    links = robot_viewer.window.node("/meshcat/robot").values()
    meshes = sum(name.startswith("visual") for link in links for name in link)
    robot_viewer.save_html(tmp_path / "panda.html")
    empty_viewer_like(robot_viewer, serve=False).save_html(tmp_path / "empty.html")
    robot_image = screenshot(
        browser, (tmp_path / "panda.html").as_uri(), meshes, camera_of(robot_viewer), "static_panda"
    )
    empty_image = screenshot(browser, (tmp_path / "empty.html").as_uri(), 0, camera_of(robot_viewer), "static_empty")
    assert_robot_drawn(robot_image, empty_image)


def test_colliding_links_are_drawn_red(browser, tmp_path):
    robot = kin.load(str(ROOT / "robots" / "planar_3r.toml"))
    folded = [0.0, 2.8, -np.pi / 2 - 2.8]  # link 3 down through link 1
    images = {}
    for name, paint in (("painted", True), ("plain", False)):
        viewer = Viewer(robot, folded, serve=False)
        if paint:
            assert viewer.show_collisions(folded)
        links = viewer.window.node("/meshcat/robot").values()
        meshes = sum(visual.startswith("visual") for link in links for visual in link)
        viewer.save_html(tmp_path / f"{name}.html")
        images[name] = screenshot(browser, (tmp_path / f"{name}.html").as_uri(), meshes, camera_of(viewer),
                                  f"collision_{name}")

    def red(image):
        return (image[..., 0] > 150) & (image[..., 1] < 90) & (image[..., 2] < 90)

    assert red(images["plain"]).mean() < 1e-4  # nothing red without collisions painted
    assert red(images["painted"]).mean() > 1e-3  # links 1 and 3 in red
