"""Hostile URDF input (CONTRACT "Errors"; issue 7): every file of ``tests/data/hostile`` raises the
``URDFError`` that ``EXPECTED.toml`` lists for it, through every way of loading it, quickly and with a
short message; never another exception, a crash, a hang, unbounded memory or a read outside the package.

The heavy cases (a huge file, entity expansion, a secret file behind an external entity, too many
elements, links or degrees of freedom) are generated here and run in a subprocess with a time and a
memory limit, so that a hang or a blow-up fails the test instead of the machine.
"""

from __future__ import annotations

import json
import os
import re
import resource
import secrets
import subprocess
import sys
import time
from pathlib import Path

import pytest
import tomllib
from timing import time_limit

import kinematics as kin

HOSTILE = Path(__file__).parent / "data" / "hostile"
EXPECTED = tomllib.loads((HOSTILE / "EXPECTED.toml").read_text(encoding="utf-8"))
GENERATED = EXPECTED.pop("generated")
CASE_SECONDS = 5.0
"""Wall-clock limit of one committed case (they take milliseconds)."""
SUBPROCESS_SECONDS = 60.0
"""Wall-clock limit of the subprocess that loads every generated case, start-up included."""
SUBPROCESS_BYTES = 1536 * 2**20
"""Address-space limit of the generated cases' subprocess (the interpreter with Pinocchio needs ~250 MiB)."""
RESIDENT_MB = 512
"""Largest resident memory of the subprocess after each generated case [MiB]."""
MESSAGE_CHARS = 1200
"""Longest error message accepted: hostile names and urdfdom's output are cut."""




def routes(path: Path) -> dict:
    """Every way of handing the file to the package: paths, text and bytes (when they read as URDF)."""
    raw = path.read_bytes()
    ways = {"load(str)": lambda: kin.load(str(path)), "from_urdf(Path)": lambda: kin.Robot.from_urdf(path)}
    if raw.lstrip().startswith(b"<"):
        ways["from_urdf(bytes)"] = lambda: kin.Robot.from_urdf(raw)
        try:
            text = raw.decode("utf-8")
            ways["load(text)"] = lambda: kin.load(text)
        except UnicodeDecodeError:
            pass
    return ways


def assert_expected(error: BaseException, case: dict, where: str) -> None:
    assert type(error).__name__ == case["error"], f"{where}: {type(error).__name__}: {error}"
    message = str(error)
    assert re.search(case["match"], message), f"{where}: message {message!r} lacks {case['match']!r}"
    assert len(message) <= MESSAGE_CHARS, f"{where}: message of {len(message)} characters"
    assert "root:x:" not in message  # the first line of /etc/passwd, which several files point at


def test_every_file_of_the_corpus_has_an_expectation():
    assert sorted(p.name for p in HOSTILE.glob("*.urdf")) == sorted(EXPECTED)
    for case in (*EXPECTED.values(), *GENERATED.values()):
        assert issubclass(getattr(kin, case["error"]), kin.KinematicsError)
        assert case.get("stage", "load") in ("load", "mesh")


@pytest.mark.parametrize("name", sorted(n for n, c in EXPECTED.items() if c.get("stage", "load") == "load"))
def test_hostile_file_raises_the_expected_error_on_every_route(name):
    case, error_type = EXPECTED[name], getattr(kin, EXPECTED[name]["error"])
    for route, call in routes(HOSTILE / name).items():
        start = time.perf_counter()
        with time_limit(CASE_SECONDS), pytest.raises(error_type) as error:
            call()
        assert_expected(error.value, case, f"{name} via {route}")
        assert time.perf_counter() - start < CASE_SECONDS


@pytest.mark.parametrize("name", sorted(n for n, c in EXPECTED.items() if c.get("stage") == "mesh"))
def test_hostile_mesh_filenames_never_resolve(name):
    case, error_type = EXPECTED[name], getattr(kin, EXPECTED[name]["error"])
    path = HOSTILE / name
    filenames = re.findall(r'filename="([^"]*)"', path.read_text(encoding="utf-8"))
    assert filenames
    robot = kin.load(str(path))
    for filename in filenames:
        with time_limit(CASE_SECONDS), pytest.raises(error_type) as error:
            robot.mesh_path(filename)
        assert_expected(error.value, case, f"{name}: mesh_path({filename!r})")


# -- meshes and a secret: nothing outside the package is ever returned --------------------------------


@pytest.fixture
def package_with_a_secret_outside(tmp_path):
    """``tmp/pkg`` (a package: package.xml, urdf/r.urdf, meshes/) and ``tmp/secret.txt`` next to it."""
    token = secrets.token_hex(16)
    secret = tmp_path / "secret.txt"
    secret.write_text(f"SECRET {token}\n")
    for folder in ("urdf", "meshes"):
        (tmp_path / "pkg" / folder).mkdir(parents=True)
    (tmp_path / "pkg" / "package.xml").write_text("<package/>")
    (tmp_path / "pkg" / "meshes" / "arm.stl").write_text("solid arm\nendsolid arm\n")
    (tmp_path / "pkg" / "meshes" / "link_to_secret.stl").symlink_to(secret)
    urdf = tmp_path / "pkg" / "urdf" / "r.urdf"
    urdf.write_text((HOSTILE / "mesh_absolute.urdf").read_text())
    return kin.Robot.from_urdf(urdf), secret, token


def test_meshes_that_point_at_a_secret_outside_the_package_are_rejected(package_with_a_secret_outside):
    robot, secret, token = package_with_a_secret_outside
    assert robot.mesh_path("../meshes/arm.stl").is_file()  # the control: a mesh inside the package resolves
    assert robot.mesh_path("package://pkg/meshes/arm.stl").is_file()
    hostile = {
        str(secret): "absolute paths and URLs are not allowed",
        f"file://{secret}": "absolute paths and URLs are not allowed",
        "../../secret.txt": "escapes its package folder",
        "package://pkg/../secret.txt": "escapes its package folder",
        "package://pkg/meshes/link_to_secret.stl": "escapes its package folder",  # a symlink out of the package
        f"package://{secret.parent.name}/secret.txt": "not found",  # a folder above that is no package
        "package:///" + str(secret).lstrip("/"): "must be followed by a package name",
        "package://pkg/meshes/\x00.stl": "must not contain NUL",
        "package://pkg/meshes/" + "a" * 5000 + ".stl": "cannot look it up",
    }
    for filename, fragment in hostile.items():
        with pytest.raises(kin.URDFError, match=re.escape(fragment)) as error:
            robot.mesh_path(filename)
        assert token not in str(error.value)


@pytest.mark.parametrize("filename", [None, 3, b"package://pkg/a.stl", ["a.stl"]])
def test_mesh_filenames_that_are_not_strings_are_rejected(package_with_a_secret_outside, filename):
    with pytest.raises(kin.URDFError, match="mesh filename must be a string"):
        package_with_a_secret_outside[0].mesh_path(filename)


# -- generated cases, each in a subprocess with a time and a memory limit --------------------------

WORKER = r"""
import json, resource, sys
from pathlib import Path

cases, secret = json.loads(sys.argv[1]), sys.argv[2]
opened = []
sys.addaudithook(lambda event, args: opened.append(str(args[0]))
                 if event == "open" and secret in str(args[0]) else None)
import kinematics as kin

for name, path in cases:
    path, results = Path(path), []
    for route in ("load(str)", "from_urdf(Path)", "from_urdf(text)"):
        try:
            if route == "load(str)":
                kin.load(str(path))
            elif route == "from_urdf(Path)":
                kin.Robot.from_urdf(path)
            elif path.is_file() and not str(path.resolve()).startswith(("/proc/", "/sys/")):  # text of what is a file
                kin.Robot.from_urdf(path.read_bytes().decode("utf-8", errors="surrogateescape"))
            else:
                continue
            results.append([route, None, ""])
        except BaseException as error:
            results.append([route, type(error).__name__, str(error)])
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(json.dumps({"name": name, "results": results, "opened": opened, "rss_mb": rss}), flush=True)
"""


def _robot(body: str, name: str = "generated") -> str:
    return f'<robot name="{name}">{body}</robot>'


def _link(i: int) -> str:
    return f'<link name="l{i}"/>'


def _revolute(i: int, parent: str, child: str) -> str:
    return (f'<joint name="j{i}" type="revolute"><parent link="{parent}"/><child link="{child}"/>'
            '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>')


def huge_file(path: Path, secret: Path) -> None:
    """A robot padded with a comment to just over 16 MiB, written in pieces."""
    with path.open("w") as file:
        file.write('<robot name="huge"><link name="a"/><!--')
        for _ in range(17):
            file.write("x" * 2**20)
        file.write("--></robot>")


def billion_laughs(path: Path, secret: Path) -> None:
    entities = ['<!ENTITY lol "lol">']
    entities += [f'<!ENTITY lol{i} "{f"&lol{i - 1};" * 10 if i > 1 else "&lol;" * 10}">' for i in range(1, 10)]
    path.write_text(f'<?xml version="1.0"?><!DOCTYPE robot [{"".join(entities)}]>' + _robot('<link name="&lol9;"/>'))


def external_entity_secret(path: Path, secret: Path) -> None:
    path.write_text(
        f'<?xml version="1.0"?><!DOCTYPE robot [<!ENTITY s SYSTEM "file://{secret}">'
        f'<!ENTITY % p SYSTEM "file://{secret}"> %p;]>'
        + _robot('<link name="&s;"/>', name="&s;")
    )


def too_many_elements(path: Path, secret: Path) -> None:
    """3.5 million elements in 14 MB, under the byte limit: parsing must stop at the element limit."""
    with path.open("w") as file:
        file.write('<robot name="many"><link name="a">')
        for _ in range(35):
            file.write("<x/>" * 100_000)
        file.write("</link></robot>")


def very_deep_nesting(path: Path, secret: Path) -> None:
    path.write_text(_robot('<link name="a">' + "<x>" * 100_000 + "</x>" * 100_000 + "</link>"))


def too_many_attributes(path: Path, secret: Path) -> None:
    path.write_text(_robot('<link name="a" ' + " ".join(f'x{i}="1"' for i in range(100_000)) + "/>"))


def too_many_links(path: Path, secret: Path) -> None:
    joints = "".join(f'<joint name="j{i}" type="fixed"><parent link="l0"/><child link="l{i}"/></joint>'
                     for i in range(1, 10_002))
    path.write_text(_robot("".join(_link(i) for i in range(10_002)) + joints))


def too_many_dof(path: Path, secret: Path) -> None:
    """A chain of 129 revolute joints (Pinocchio's Data would need nv³ numbers)."""
    links = "".join(_link(i) for i in range(130))
    joints = "".join(_revolute(i, f"l{i}", f"l{i + 1}") for i in range(129))
    path.write_text(_robot(links + joints))


def very_long_name(path: Path, secret: Path) -> None:
    name = "a" * 1_000_000
    path.write_text(_robot(f'<link name="{name}"/><link name="{name}"/>'))


def lone_surrogate(path: Path, secret: Path) -> None:
    """A name with the UTF-8-like bytes of a lone surrogate (U+DCFF), which no valid UTF-8 holds."""
    path.write_bytes(_robot('<link name="a\xed\xb3\xbf"/>').encode("latin-1"))


def _chain(n: int, moving: int = 0) -> str:
    """A chain of n joints, ``moving`` of them revolute (spread along it), the rest fixed."""
    period = max(n // moving, 1) if moving else n + 1
    joints = "".join(
        _revolute(i, f"l{i}", f"l{i + 1}") if moving and i % period == 0 and i // period < moving
        else f'<joint name="j{i}" type="fixed"><parent link="l{i}"/><child link="l{i + 1}"/></joint>'
        for i in range(n))
    return _robot("".join(_link(i) for i in range(n + 1)) + joints)


def deep_fixed_chain(path: Path, secret: Path) -> None:
    """The issue's 515 KB file: 4,000 links joined by fixed joints (under the 10,000-link cap)."""
    path.write_text(_chain(4000))


def deep_mixed_chain(path: Path, secret: Path) -> None:
    path.write_text(_chain(3800, moving=120))


def fifo(path: Path, secret: Path) -> None:
    os.mkfifo(path)


def symlink_to_dev_zero(path: Path, secret: Path) -> None:
    path.symlink_to("/dev/zero")


def symlink_to_proc_kmsg(path: Path, secret: Path) -> None:
    path.symlink_to("/proc/kmsg")  # reading it blocks (for root): the name alone must be enough to refuse it


def test_every_generated_case_has_a_generator():
    assert all(callable(globals().get(name)) for name in GENERATED)


def _limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (SUBPROCESS_BYTES, SUBPROCESS_BYTES))


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    """Write every generated case and load each in one subprocess: ``(name -> report, secret token, output)``."""
    folder = tmp_path_factory.mktemp("hostile")
    token = secrets.token_hex(16)
    secret = folder / "secret.txt"
    secret.write_text(f"SECRET {token}\n")
    cases = []
    for name in sorted(GENERATED):
        globals()[name](folder / f"{name}.urdf", secret)
        cases.append((name, str(folder / f"{name}.urdf")))
    try:
        done = subprocess.run(
            [sys.executable, "-c", WORKER, json.dumps(cases), str(secret)], capture_output=True, text=True,
            timeout=SUBPROCESS_SECONDS, preexec_fn=_limit_memory,
        )
    except subprocess.TimeoutExpired as expired:
        pytest.fail(f"no answer within {SUBPROCESS_SECONDS} s (a hang) after: {(expired.stdout or b'')[-300:]!r}")
    reports = {report["name"]: report for report in map(json.loads, done.stdout.splitlines())}
    return reports, done, token


@pytest.mark.parametrize("name", sorted(GENERATED))
def test_generated_hostile_case_fails_fast_with_bounded_memory_and_reads_nothing(name, generated):
    reports, done, token = generated
    assert name in reports, f"{name}: the process died (status {done.returncode}): {done.stderr[-2000:]}"
    case, report = GENERATED[name], reports[name]
    for route, error_type, message in report["results"]:
        where = f"{name} via {route}"
        assert error_type == case["error"], f"{where}: {error_type}: {message[:500]}"
        assert re.search(case["match"], message), f"{where}: message {message[:300]!r} lacks {case['match']!r}"
        assert len(message) <= MESSAGE_CHARS, f"{where}: message of {len(message)} characters"
    assert token not in done.stdout + done.stderr
    assert report["opened"] == [], f"{name}: the secret file was opened"
    assert report["rss_mb"] < RESIDENT_MB, f"{name}: {report['rss_mb']:.0f} MiB resident"
