"""The teach page without a browser: what its session computes and answers, and what its server lets in.

Read-outs are checked against independent references: the PUMA 560's pure-numpy DH product,
scipy's rotations (quaternion, roll–pitch–yaw), a central-difference Jacobian of the DH product
(manipulability, smallest singular value) and a planar base pose written out by hand. The
server is probed with raw sockets — HTTP requests and the websocket handshake and frames written
out by hand after RFC 6455 — and /proc (listening sockets, processes). The browser side is
tests/test_teach_browser.py.
"""

import base64
import contextlib
import hashlib
import json
import math
import os
import signal
import socket
import struct
import subprocess
import sys
import urllib.parse
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import svdvals
from scipy.spatial.transform import Rotation

import kinematics as kin
from kinematics.viewer.security import is_loopback_host, is_same_origin, refusal
from kinematics.viewer.teach_page import TeachServer
from kinematics.viewer.teach_session import TeachSession

ROOT = Path(__file__).resolve().parent.parent
WS_GUID = "258EAFA5-E914-47DA-95CA-C5AB0DC85B11"  # RFC 6455 §1.3


@pytest.fixture(scope="module")
def puma():
    return kin.load(str(ROOT / "robots" / "puma560.toml"))


@pytest.fixture(scope="module")
def youbot():
    return kin.load(str(ROOT / "robots" / "youbot_like.toml"))


@pytest.fixture(scope="module")
def planar():
    return kin.load(str(ROOT / "robots" / "planar_2r.toml"))


# -- the Host and Origin rules the teach server applies (kinematics.viewer.security, shared with the viewer's server) --
@pytest.mark.parametrize("host", ["127.0.0.1", "127.0.0.1:7000", "localhost", "localhost:1", "LocalHost:65535",
                                  "[::1]", "[::1]:8888"])
def test_loopback_names_with_any_port_are_accepted(host):
    assert is_loopback_host(host)


@pytest.mark.parametrize("host", ["", None, "evil.example", "evil.example:7000", "127.0.0.2:7000", "0.0.0.0:7000",
                                  "localhost.", "localhost.evil.example", "127.0.0.1.nip.io", "127.0.0.1:0",
                                  "127.0.0.1:65536", "127.0.0.1:70000", "127.0.0.1:", "user@127.0.0.1",
                                  "127.0.0.1 :7000", "[::2]:7000", "::1", "[::1", "127.1",
                                  "2130706433", "localhost:7000:7000", "[::ffff:127.0.0.1]"])
def test_other_hosts_are_refused(host):
    assert not is_loopback_host(host)


@pytest.mark.parametrize(("origin", "host"), [
    ("http://127.0.0.1:7000", "127.0.0.1:7000"), ("http://localhost:7001", "LOCALHOST:7001"),
    ("http://localhost:80", "localhost"), ("http://[::1]:9", "[::1]:9"),
])
def test_the_pages_own_origin_is_the_same_origin(origin, host):
    assert is_same_origin(origin, host)


@pytest.mark.parametrize(("origin", "host"), [
    ("http://evil.example", "127.0.0.1:7000"), ("http://127.0.0.1:7001", "127.0.0.1:7000"),
    ("http://localhost:7000", "127.0.0.1:7000"), ("null", "127.0.0.1:7000"), ("", "127.0.0.1:7000"),
    ("file://", "127.0.0.1:7000"), ("ws://127.0.0.1:7000", "127.0.0.1:7000"),
    ("http://127.0.0.1:7000/x", "127.0.0.1:7000"), ("http://a@127.0.0.1:7000", "127.0.0.1:7000"),
    ("http://127.0.0.1:7000", "evil.example"), ("http://127.0.0.1:99999", "127.0.0.1:7000"),
])
def test_other_origins_are_refused(origin, host):
    assert not is_same_origin(origin, host) and refusal(host, origin) is not None


def test_a_rebound_name_is_refused_though_its_page_is_same_origin():
    assert is_same_origin("http://evil.example:7000", "evil.example:7000")  # to the browser, it is
    assert "loopback" in refusal("evil.example:7000", "http://evil.example:7000")
    assert refusal("localhost:7000", "http://localhost:7000") is None and refusal("[::1]", None) is None


# -- the page's sliders ----------------------------------------------------------------------------
class Inputs(HTMLParser):
    def __init__(self):
        super().__init__()
        self.inputs = []

    def handle_starttag(self, tag, attrs):
        if tag == "input":
            self.inputs.append(dict(attrs))


def sliders_of(page: bytes) -> list[dict]:
    parser = Inputs()
    parser.feed(page.decode("utf-8"))
    return [i for i in parser.inputs if i.get("type") == "range" and "data-joint" in i]


def test_one_slider_per_degree_of_freedom_with_the_joint_limits(panda):
    with kin.viewer.teach(panda, quiet=True) as page:
        sliders = sliders_of(page._page)
    assert [s["data-joint"] for s in sliders] == panda.joint_names
    np.testing.assert_array_equal([float(s["min"]) for s in sliders], panda.lower)
    np.testing.assert_array_equal([float(s["max"]) for s in sliders], panda.upper)
    values = np.array([float(s["value"]) for s in sliders])
    assert np.all((panda.lower <= values) & (values <= panda.upper))  # the neutral q, moved into the limits
    assert all(s["step"] == "any" for s in sliders)  # as fine as a double


def test_a_mobile_base_gets_x_y_theta_sliders_and_unbounded_ranges(youbot):
    session = TeachSession(youbot)
    page = sliders_of(session_page(session))
    assert [s["data-joint"] for s in page[:3]] == ["base_x", "base_y", "base_theta"]
    assert [(float(s["min"]), float(s["max"]), s["data-unit"]) for s in page[:3]] == [
        (-1.0, 1.0, "m"), (-1.0, 1.0, "m"), (-math.pi, math.pi, "rad")]
    np.testing.assert_array_equal([float(s["min"]) for s in page[3:]], youbot.lower[3:])
    # x, y, θ move the base: its pose is Rz(θ) with the origin at (x, y, 0), written out by hand
    x, y, theta = 0.4, -0.3, 2.5
    state = answer(session, type="set_q", q=[x, y, theta, 0.1, 0.2, -0.3, 0.4, 0.5])
    c, s = math.cos(theta), math.sin(theta)
    expected = np.array([[c, -s, 0, x], [s, c, 0, y], [0, 0, 1, 0], [0, 0, 0, 1]])
    np.testing.assert_allclose(matrix(state, "robot/base_footprint"), expected, atol=1e-12)
    # beyond the ±1 m of the slider an unbounded length is taken as it is, and the slider widens
    state = answer(session, type="set_joint", joint="base_x", value="2.5")
    assert state["q"][0] == 2.5 and state["ranges"][0] == [-1.0, 2.5] and state["level"] == "info"
    # an unbounded angle is wrapped into (−π, π]: the same heading
    state = answer(session, type="set_joint", joint="base_theta", value=3 * math.pi / 2)
    assert state["q"][2] == pytest.approx(-math.pi / 2)


HOSTILE = """<robot name="r&lt;/title&gt;"><link name="a"/><link name="b&lt;!--&lt;script&gt;"/>
  <joint name="j&quot;&gt;&lt;/script&gt;&lt;script&gt;alert(1)&lt;/script&gt;&amp;" type="revolute"><parent link="a"/>
    <child link="b&lt;!--&lt;script&gt;"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""


def test_names_from_the_urdf_cannot_break_out_of_the_page():
    robot = kin.Robot.from_urdf(HOSTILE)
    page = session_page(TeachSession(robot)).decode()
    parser = Inputs()
    parser.feed(page)
    sliders = [i for i in parser.inputs if i.get("type") == "range"]
    assert [s["data-joint"] for s in sliders] == robot.joint_names == ['j"></script><script>alert(1)</script>&']
    tag = '<script id="teach-config" type="application/json">'
    start = page.index(tag) + len(tag)
    script = page[start:page.index("</script>", start)]
    assert not set("<>&") & set(script)  # nothing in it can end the element or start a comment
    config = json.loads(script)
    assert config["frames"] == robot.frame_names and config["robot"] == "r</title>"
    assert page.count("<script") == 3  # meshcat.js, the configuration, teach.js: no other


def session_page(session):
    from kinematics.viewer.teach_page import _render_page

    return _render_page(session, "token")


def answer(session, **message):
    reply = session.handle(json.dumps(message)).reply
    assert reply["type"] == "state"
    return reply


def matrix(state, path):
    """A scene node's pose from the state: meshcat's 16 numbers, column by column."""
    return np.array(state["transforms"][f"/meshcat/{path}"]).reshape(4, 4).T


# -- the read-outs ------------------------------------------------------------------------------
def dh_jacobian(table, q, h=1e-6):
    """Central differences of the DH product: J_v = ∂p/∂q, [J_ω]× = (∂R/∂q) Rᵀ (seed Eq. 3.212)."""
    R = table.fk(q)[:3, :3]
    J = np.empty((6, len(q)))
    for i in range(len(q)):
        step = np.zeros(len(q))
        step[i] = h
        plus, minus = table.fk(q + step), table.fk(q - step)
        J[:3, i] = (plus[:3, 3] - minus[:3, 3]) / (2 * h)
        W = (plus[:3, :3] - minus[:3, :3]) / (2 * h) @ R.T
        J[3:, i] = [W[2, 1], W[0, 2], W[1, 0]]
    return J


def test_readouts_agree_with_the_dh_product_scipy_and_finite_differences(puma):
    session = TeachSession(puma)
    table = puma.dh
    for q in puma.random_q_batch(5, rng=3):
        state = answer(session, type="set_q", q=q.tolist())
        H = table.fk(q)
        np.testing.assert_allclose(state["position"], H[:3, 3], atol=1e-12)
        np.testing.assert_allclose(state["transform"], H, atol=1e-12)
        np.testing.assert_allclose(matrix(state, "frames/ee"), H, atol=1e-12)
        np.testing.assert_allclose(matrix(state, f"robot/{puma.ee_frame}"), H, atol=1e-12)
        x, y, z, w = Rotation.from_matrix(H[:3, :3]).as_quat()
        np.testing.assert_allclose(state["quaternion"], np.sign(w) * np.array([w, x, y, z]), atol=1e-12)
        np.testing.assert_allclose(state["rpy"], Rotation.from_matrix(H[:3, :3]).as_euler("xyz"), atol=1e-10)
        J = dh_jacobian(table, q)
        sigma = svdvals(J)
        assert state["manipulability"] == pytest.approx(abs(np.linalg.det(J)), rel=1e-6)
        assert state["sigma_min"] == pytest.approx(sigma[-1], rel=1e-5, abs=1e-8)
        assert state["singular"] == (sigma[-1] < 0.01)
    state = answer(session, type="rows", rows="linear")  # the position task: J_v (3 × 6)
    assert state["sigma_min"] == pytest.approx(svdvals(dh_jacobian(table, np.array(state["q"]))[:3])[-1], rel=1e-5)


def test_a_singular_configuration_is_flagged(puma):
    session = TeachSession(puma)
    state = answer(session, type="set_q", q=[0.3, 0.4, -0.2, 0.5, 0.0, 0.7])  # θ5 = 0: wrist axes 4 and 6 align
    assert state["singular"] and state["sigma_min"] < 1e-9 and state["manipulability"] < 1e-9
    assert not answer(session, type="set_joint", joint="joint5", value=0.6)["singular"]


def test_another_frame_moves_the_readouts_and_the_frame_triad(puma):
    session = TeachSession(puma)
    q = puma.random_q(5)
    answer(session, type="set_q", q=q.tolist())
    state = answer(session, type="frame", frame="frame_3")
    partial = kin.DHTable(puma.dh.links[:3], base=puma.dh.base).fk(q[:3])  # the first three DH rows
    np.testing.assert_allclose(state["position"], partial[:3, 3], atol=1e-12)
    np.testing.assert_allclose(matrix(state, "frames/ee"), partial, atol=1e-12)
    # only joints 1–3 move frame_3: its Jacobian health is that of their three columns, not a 6 × 6 of rank 3
    sigma = svdvals(dh_jacobian(kin.DHTable(puma.dh.links[:3], base=puma.dh.base), q[:3]))
    assert state["jacobian_columns"] == 3 and state["sigma_min"] == pytest.approx(sigma[-1], rel=1e-5)
    assert state["manipulability"] == pytest.approx(np.prod(sigma), rel=1e-5)
    state = answer(session, type="frame", frame=puma.frame_names[0])  # the world: no joint moves it
    assert state["jacobian_columns"] == 0 and not state["singular"] and state["level"] == "info"


def test_the_first_configuration_is_clamped_into_the_limits_with_a_note(panda):
    session = TeachSession(panda, [0, 0, 0, 0.5, 0, 0, 0, 0.01, 0.01])
    assert session.q[3] == panda.upper[3] and "panda_joint4" in session.notice and "clamped" in session.notice
    with pytest.raises(kin.KinematicsError, match="q"):
        TeachSession(panda, [0.0] * 3)
    with pytest.raises(kin.KinematicsError, match="robot"):
        TeachSession("panda")
    for bad in (-1.0, "small", math.nan):
        with pytest.raises(kin.KinematicsError, match="singular_below"):
            TeachSession(panda, singular_below=bad)


# -- bad input from the page ------------------------------------------------------------------
@pytest.mark.parametrize(("message", "words"), [
    ("not json", "not JSON"), ("[1, 2]", "JSON object"), ('{"type": "fly"}', "unknown message"),
    ('{"type": "set_q", "q": [1, 2]}', "6 numbers"), ('{"type": "set_q", "q": "0 0 0 0 0 0"}', "6 numbers"),
    ('{"type": "set_q", "q": [0, 0, NaN, 0, 0, 0]}', "q[2] must be a finite number"),
    ('{"type": "set_q", "q": [0, 0, 0, 0, true, 0]}', "q[4] must be a number"),
    ('{"type": "set_joint", "joint": "joint2", "value": "abc"}', "joint2 must be a number"),
    ('{"type": "set_joint", "joint": "joint2", "value": "inf"}', "finite"),
    ('{"type": "set_joint", "joint": "elbow", "value": 1}', "joint must be one of joint1"),
    ('{"type": "set_q_text", "text": "1 2 three 4 5 6"}', "must be a number"),
    ('{"type": "set_q_text", "text": "1 2"}', "6 numbers"),
    ('{"type": "frame", "frame": "<script>"}', "frame must be one of"),
    ('{"type": "rows", "rows": "some"}', "rows must be one of"),
    ('{"type": "ik", "position": [0.3, "x", 0.2], "rpy": null}', "target position[1] must be a number"),
    ('{"type": "ik", "position": [0.3, 0.1, 0.2], "rpy": [0, 0]}', "roll, pitch, yaw must be a list of 3"),
])
def test_bad_values_leave_q_alone_and_are_answered_with_a_message(puma, message, words):
    session = TeachSession(puma, [0.1, 0.2, -0.3, 0.4, 0.5, 0.6])
    before = session.q.copy()
    result = session.handle(message)
    assert not result.changed and result.reply["level"] == "error" and words in result.reply["notice"]
    np.testing.assert_array_equal(session.q, before)
    np.testing.assert_allclose(result.reply["position"], puma.dh.fk(before)[:3, 3], atol=1e-12)  # the state as it was


def test_values_outside_the_limits_are_clamped_with_a_note(puma):
    session = TeachSession(puma)
    state = answer(session, type="set_q_text", text="[10, 0.2, -0.3, 0.4, 0.5, -10]")
    assert state["q"][0] == puma.upper[0] and state["q"][5] == puma.lower[5]
    assert state["q"][1:5] == [0.2, -0.3, 0.4, 0.5]
    assert state["level"] == "warning" and "joint1" in state["notice"] and "joint6" in state["notice"]
    np.testing.assert_allclose(state["position"], puma.dh.fk(np.array(state["q"]))[:3, 3], atol=1e-12)
    assert session.handle('{"type": "ping", "seq": 7}').reply == {"type": "pong", "seq": 7}


# -- inverse kinematics -------------------------------------------------------------------------
def test_ik_reaches_a_typed_pose_from_the_current_configuration(puma):
    session = TeachSession(puma)
    q0 = np.array([0.2, 0.6, -0.5, 0.3, 0.8, -0.4])
    answer(session, type="set_q", q=q0.tolist())
    target = puma.dh.fk(q0 + 0.05)
    rpy = Rotation.from_matrix(target[:3, :3]).as_euler("xyz")
    state = answer(session, type="ik", seq=3, position=[f"{x:.12f}" for x in target[:3, 3]],  # typed text
                   rpy=[float(a) for a in rpy])
    assert state["seq"] == 3 and state["ik"]["success"] and not state["ik"]["restarted"]
    assert "target reached" in state["notice"]
    np.testing.assert_allclose(puma.dh.fk(np.array(state["q"])), target, atol=1e-6)
    np.testing.assert_allclose(state["q"], q0 + 0.05, atol=1e-5)  # followed from q0: the same branch
    T = np.array(state["target"]["transform"]).reshape(4, 4).T  # the target triad's pose
    np.testing.assert_allclose(T, target, atol=1e-11)


def test_ik_position_only_and_out_of_reach(planar):
    session = TeachSession(planar, [0.3, 0.4])
    state = answer(session, type="ik", position=[0.5, 0.7, 0.0], rpy=None)
    assert state["ik"]["success"] and "orientation" not in state["ik"]["message"]
    l1, l2 = planar.dh.links[0].a, planar.dh.links[1].a  # the chapter's 2R arm, Eq. 3.170
    t1, t2 = state["q"]
    np.testing.assert_allclose([l1 * math.cos(t1) + l2 * math.cos(t1 + t2), l1 * math.sin(t1) + l2 * math.sin(t1 + t2)],
                               [0.5, 0.7], atol=1e-6)
    state = answer(session, type="ik", position=[5.0, 0.0, 0.0], rpy=None)
    reach = l1 + l2
    assert not state["ik"]["success"] and state["level"] == "warning" and "not reached" in state["notice"]
    assert 5.0 - reach - 1e-9 <= state["ik"]["position_error"] <= 5.0 - reach + 0.01  # stretched toward it


# -- the server ----------------------------------------------------------------------------------
def socket_inodes(pid: int) -> set[str]:
    """The inodes of the sockets process ``pid`` holds open (empty once it has gone)."""
    found = set()
    try:
        entries = os.listdir(f"/proc/{pid}/fd")
    except OSError:
        return found
    for entry in entries:
        with contextlib.suppress(OSError):
            target = os.readlink(f"/proc/{pid}/fd/{entry}")
            if target.startswith("socket:["):
                found.add(target[8:-1])
    return found


def listening(port: int, pid: int | None = None) -> set[str]:
    """Local addresses (hex, as in /proc/net/tcp) with a listening TCP socket on ``port`` (held by ``pid``, if
    given: other engineers' servers on this shared machine may take a port as soon as it is free)."""
    inodes = None if pid is None else socket_inodes(pid)
    found = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        with open(table) as file:
            for line in file.readlines()[1:]:
                fields = line.split()
                address, hex_port = fields[1].rsplit(":", 1)
                if fields[3] == "0A" and int(hex_port, 16) == port and (inodes is None or fields[9] in inodes):
                    found.add(address)
    return found


def children(pid: int) -> list[int]:
    """The processes whose parent is ``pid``."""
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            with contextlib.suppress(OSError):
                if int(Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()[1]) == pid:
                    found.append(int(entry))
    return found


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def http(port: int, path: str, host: str | None = "", headers: str = "", version: str = "1.1") -> tuple[int, bytes]:
    """One GET written by hand; ``host=""`` sends the server's own address, None sends no Host."""
    host = f"127.0.0.1:{port}" if host == "" else host
    request = f"GET {path} HTTP/{version}\r\n" + (f"Host: {host}\r\n" if host is not None else "")
    with socket.create_connection(("127.0.0.1", port), timeout=10) as connection:
        connection.sendall((request + headers + "Connection: close\r\n\r\n").encode())
        data = b""
        while chunk := connection.recv(65536):
            data += chunk
    head, _, body = data.partition(b"\r\n\r\n")
    return int(head.split()[1]), body


class RawWebSocket:
    """A websocket client written out after RFC 6455: the upgrade request, masked frames out, frames in."""

    def __init__(self, port: int, path: str, host: str | None = None, origin: str | None = None):
        self.connection = socket.create_connection(("127.0.0.1", port), timeout=10)
        key = base64.b64encode(os.urandom(16)).decode()
        lines = [f"GET {path} HTTP/1.1", f"Host: {host or f'127.0.0.1:{port}'}", "Upgrade: websocket",
                 "Connection: Upgrade", f"Sec-WebSocket-Key: {key}", "Sec-WebSocket-Version: 13"]
        lines += [f"Origin: {origin}"] if origin else []
        self.connection.sendall(("\r\n".join(lines) + "\r\n\r\n").encode())
        self.buffer = b""
        while b"\r\n\r\n" not in self.buffer:
            chunk = self.connection.recv(65536)
            assert chunk, "the server closed the connection during the handshake"
            self.buffer += chunk
        head, _, self.buffer = self.buffer.partition(b"\r\n\r\n")
        self.status = int(head.split()[1])
        fields = {k.lower(): v for k, v in (line.split(": ", 1) for line in head.decode().split("\r\n")[1:])}
        accept = base64.b64encode(hashlib.sha1((key + WS_GUID).encode()).digest()).decode()
        assert self.status != 101 or fields["sec-websocket-accept"] == accept

    def _read(self, n: int) -> bytes:
        while len(self.buffer) < n:
            chunk = self.connection.recv(1 << 20)
            assert chunk, "the server closed the connection"
            self.buffer += chunk
        data, self.buffer = self.buffer[:n], self.buffer[n:]
        return data

    def receive(self) -> tuple[int, bytes]:
        first, second = self._read(2)
        assert first & 0x80, "fragmented frames are not expected"
        length = second & 0x7F
        if length == 126:
            length = struct.unpack("!H", self._read(2))[0]
        elif length == 127:
            length = struct.unpack("!Q", self._read(8))[0]
        return first & 0x0F, self._read(length)

    def send(self, message: dict) -> None:
        payload = json.dumps(message).encode()
        mask = os.urandom(4)
        header = bytes([0x81]) + (bytes([0x80 | len(payload)]) if len(payload) < 126
                                  else bytes([0x80 | 126]) + struct.pack("!H", len(payload)))
        self.connection.sendall(header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))

    def state(self) -> dict:
        """The next JSON message (binary frames, the scene, are skipped)."""
        while True:
            opcode, payload = self.receive()
            if opcode == 0x1:
                return json.loads(payload)
            assert opcode == 0x2, f"unexpected opcode {opcode}"

    def close(self) -> None:
        self.connection.close()


@pytest.fixture(scope="module")
def server(planar):
    page = TeachServer(planar, quiet=True)
    yield page
    page.close()


def test_the_server_listens_on_127_0_0_1_only_and_prints_a_url_with_a_token(planar, capsys):
    with kin.viewer.teach(planar) as page:
        out = capsys.readouterr().out
        assert out.startswith(f"kinematics teach: http://127.0.0.1:{page.port}/?token=")
        assert page.url in out and len(page.token) >= 32
        assert listening(page.port) == {"0100007F"}  # no 0.0.0.0, no ::
        assert page.port >= 7000
    assert listening(page.port, os.getpid()) == set()


@pytest.mark.parametrize("host", ["127.0.0.1:{port}", "localhost:{port}", "localhost:12345", "[::1]:8888",
                                  "127.0.0.1"])
def test_loopback_hosts_with_the_token_get_the_page(server, host):
    status, body = http(server.port, f"/?token={server.token}", host=host.format(port=server.port))
    assert status == 200 and b'data-joint="joint1"' in body


@pytest.mark.parametrize(("path", "host", "headers"), [
    ("/?token={token}", "evil.example:{port}", ""),  # DNS rebinding
    ("/?token={token}", "127.0.0.1.evil.example:{port}", ""),
    ("/?token={token}", None, ""),
    ("/teach.js", "evil.example", ""),
    ("/meshcat.js", "attacker.test:{port}", ""),
    ("/", "127.0.0.1:{port}", ""),  # no token
    ("/?token=", "127.0.0.1:{port}", ""),
    ("/?token={wrong}", "127.0.0.1:{port}", ""),
    ("/?token={token}", "127.0.0.1:{port}", "Origin: http://evil.example\r\n"),
])
def test_foreign_hosts_origins_and_missing_tokens_are_refused(server, path, host, headers):
    fill = {"port": server.port, "token": server.token, "wrong": server.token[:-1] + "x"}
    status, body = http(server.port, path.format(**fill), host=None if host is None else host.format(**fill),
                        headers=headers, version="1.0" if host is None else "1.1")
    assert status == 403 and b"joint" not in body


def test_the_page_may_not_be_framed_and_runs_only_its_own_scripts(server):
    with socket.create_connection(("127.0.0.1", server.port), timeout=10) as connection:
        connection.sendall(f"GET /?token={server.token} HTTP/1.1\r\nHost: localhost:{server.port}\r\n"
                           "Connection: close\r\n\r\n".encode())
        data = b""
        while chunk := connection.recv(65536):
            data += chunk
    head = data.partition(b"\r\n\r\n")[0].decode()
    fields = {k.lower(): v for k, v in (line.split(": ", 1) for line in head.split("\r\n")[1:])}
    assert fields["x-frame-options"] == "DENY" and fields["referrer-policy"] == "no-referrer"
    policy = dict(part.strip().split(" ", 1) for part in fields["content-security-policy"].split(";"))
    assert policy["script-src"] == "'self' 'unsafe-eval'" and policy["connect-src"] == "'self'"
    assert policy["frame-ancestors"] == "'none'"


def test_the_assets_need_no_token_but_a_loopback_host(server):
    for name in ("teach.js", "teach.css", "meshcat.js"):
        status, body = http(server.port, f"/{name}", host=f"localhost:{server.port}")
        assert status == 200 and len(body) > 1000
    assert http(server.port, "/other")[0] == 404 and http(server.port, "/favicon.ico")[0] == 204


@pytest.mark.parametrize(("path", "host", "origin"), [
    ("/ws?token={token}", "127.0.0.1:{port}", "http://evil.example"),
    ("/ws?token={token}", "127.0.0.1:{port}", "http://127.0.0.1:1"),  # another port: another origin
    ("/ws?token={token}", "127.0.0.1:{port}", "http://localhost:{port}"),  # another name: another origin
    ("/ws?token={token}", "evil.example:{port}", "http://evil.example:{port}"),  # rebinding: same origin, foreign Host
    ("/ws", "127.0.0.1:{port}", "http://127.0.0.1:{port}"),
    ("/ws?token=nope", "127.0.0.1:{port}", "http://127.0.0.1:{port}"),
])
def test_websockets_from_other_origins_or_without_the_token_are_refused(server, path, host, origin):
    fill = {"port": server.port, "token": server.token}
    ws = RawWebSocket(server.port, path.format(**fill), host.format(**fill), origin.format(**fill))
    ws.close()
    assert ws.status == 403


def test_a_websocket_gets_the_scene_then_states_and_broadcasts(server, planar):
    origin = f"http://localhost:{server.port}"
    first = RawWebSocket(server.port, f"/ws?token={server.token}", f"localhost:{server.port}", origin)
    assert first.status == 101
    binary = 0
    while True:  # the scene (meshcat's commands, binary), then the state
        opcode, payload = first.receive()
        if opcode == 0x1:
            break
        binary += 1
    assert binary == len(server.session.scene) and json.loads(payload)["type"] == "state"
    second = RawWebSocket(server.port, f"/ws?token={server.token}")  # no Origin: not a browser
    assert second.status == 101
    second.state()
    first.send({"type": "set_q", "q": [0.5, -1.0], "seq": 41})
    mine, theirs = first.state(), second.state()
    assert mine["seq"] == 41 and theirs["seq"] is None
    l1, l2 = planar.dh.links[0].a, planar.dh.links[1].a
    expected = [l1 * math.cos(0.5) + l2 * math.cos(-0.5), l1 * math.sin(0.5) + l2 * math.sin(-0.5), 0.0]
    for state in (mine, theirs):
        np.testing.assert_allclose(state["position"], expected, atol=1e-12)
    server.set_q([0.1, 0.2])  # from Python: every page follows
    for ws in (first, second):
        assert ws.state()["q"] == [0.1, 0.2]
    np.testing.assert_array_equal(server.q, [0.1, 0.2])
    first.send({"type": "ping", "seq": 5})
    assert first.state() == {"type": "pong", "seq": 5}
    first.close()
    second.close()


def test_a_port_given_is_used_or_refused_and_close_frees_it(planar):
    port = free_port()
    with TeachServer(planar, port=port, quiet=True) as page:
        assert page.port == port and listening(port) == {"0100007F"}
        with pytest.raises(kin.KinematicsError, match=f"port {port}"):
            TeachServer(planar, port=port, quiet=True)
        with TeachServer(planar, quiet=True) as other:  # no port given: the next free one
            assert other.port != port
    assert listening(port, os.getpid()) == set() and not page._thread.is_alive()
    page.close()  # twice is fine
    with pytest.raises(kin.KinematicsError, match="closed"):
        page.set_q([0.0, 0.0])
    for bad in (0, 70000, "7000", True, 1.5):
        with pytest.raises(kin.KinematicsError, match="port"):
            TeachServer(planar, port=bad, quiet=True)
    with TeachServer(planar, port=np.int64(free_port()), quiet=True) as page:  # any integer, as Viewer takes
        assert isinstance(page.port, int)


def test_teach_loads_a_path_as_load_does():
    path = Path(__file__).resolve().parent.parent / "robots" / "planar_2r.toml"
    with kin.viewer.teach(path, quiet=True) as page:
        assert page.robot.joint_names == kin.load(path).joint_names


# -- the command ----------------------------------------------------------------------------------
def start_teach(*args: str) -> tuple[subprocess.Popen, str]:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}  # never open a browser
    process = subprocess.Popen([sys.executable, "-m", "kinematics.cli", "teach", *args], stdin=subprocess.DEVNULL,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT, env=env)
    line = process.stdout.readline()
    assert line.startswith("kinematics teach: http://127.0.0.1:"), line + process.stderr.read()
    return process, line.split(": ", 1)[1].strip()


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT, signal.SIGKILL])
def test_the_command_serves_until_a_signal_and_leaves_nothing_behind(sig):
    process, url = start_teach("robots/planar_2r.toml", "--q", "0.25", "-1e-1")
    try:
        port = int(url.split(":")[2].split("/")[0])
        assert process.stdout.readline().startswith("Serving until interrupted")
        status, body = http(port, url.split(str(port), 1)[1])
        assert status == 200 and b'value="0.25"' in body and b'value="-0.1"' in body
        assert listening(port, process.pid) == {"0100007F"}
        assert children(process.pid) == []  # the server is a thread of the command: nothing to outlive it
    finally:
        process.send_signal(sig)
        returncode = process.wait(30)
    assert returncode == (-signal.SIGKILL if sig == signal.SIGKILL else 0)
    assert process.stderr.read() == ""


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_while_a_page_still_receives_the_scene_stops_quietly(sig):
    """The writes still queued are cancelled; tornado's callbacks on them raised CancelledError, which the event
    loop printed (150 lines of traceback for the UR5's meshes)."""
    process, url = start_teach("ur5")
    try:
        port = int(url.split(":")[2].split("/")[0])
        assert process.stdout.readline().startswith("Serving until interrupted")
        page = RawWebSocket(port, "/ws?" + urllib.parse.urlsplit(url).query)  # ?token=...
        assert page.status == 101
        page.receive()  # the first frame; the rest of the scene is still queued
    finally:
        process.send_signal(sig)
        returncode = process.wait(30)
    page.close()
    assert returncode == 0
    assert process.stderr.read() == ""


def test_the_command_reports_bad_input_in_one_line():
    result = subprocess.run([sys.executable, "-m", "kinematics.cli", "teach", "robots/planar_2r.toml", "--q", "1"],
                            capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr.count("\n") == 1 and "--q must give 2 numbers" in result.stderr


def test_a_script_that_never_closes_the_page_exits_and_frees_the_port():
    script = ("import kinematics as kin\n"
              "page = kin.viewer.teach('robots/planar_2r.toml', quiet=True)\n"
              "print(page.port, flush=True)\n")  # and ends without close(): the server ends with it
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert result.returncode == 0 and result.stderr == "" and int(result.stdout) >= 7000, result.stderr


def test_the_page_paints_links_in_self_collision_as_robot_collision_pairs_says():
    """The Panda folded (link 7 driven into link 1) shows its colliding pairs and paints exactly those links'
    visuals red; back at the SRDF's default state, the same visuals get their own colours again."""
    from kinematics.viewer.teach_session import TeachSession
    from kinematics.viewer.viewer import COLLISION_COLOR

    panda = kin.load("panda")
    folded = np.array([0.0, 0.0, 0.0, -3.0, 0.0, 0.0, 0.0, 0.01, 0.01])
    session = TeachSession(panda, panda.named_q("default"))
    assert session.state()["collisions"] == []
    session.set_q(folded)
    state = session.state()
    pairs = panda.collision_pairs(folded)
    assert state["collisions"] == [f"{a} – {b}" for a, b, _ in pairs] and pairs
    links = {link for a, b, _ in pairs for link in (a, b)}
    painted = {item["path"].split("/")[3] for item in state["paint"]}
    assert painted == links & set(session.viewer._colors)
    assert all(item["color"] == list(COLLISION_COLOR) for item in state["paint"])
    assert session.state()["paint"] == []  # nothing changed since: nothing to repaint
    session.set_q(panda.named_q("default"))
    restored = session.state()["paint"]
    assert {item["path"].split("/")[3] for item in restored} == painted
    assert all(item["color"] != list(COLLISION_COLOR) for item in restored)
