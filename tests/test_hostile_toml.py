"""The hostile description corpus (``tests/data/hostile/toml/``): every case raises the error EXPECTED.toml names,
on every route (``kinematics.load``, ``load_description``, the command line: exit 2 and one line), quickly, with a
short message; generated cases (FIFOs, links to devices and to a secret, files too big to commit) run in a
subprocess with a time and a memory limit, which also checks that the secret is never opened.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import re
import resource
import secrets
import subprocess
import sys
from pathlib import Path

import pytest
import tomllib
from timing import time_limit

import kinematics as kin
from kinematics.cli import main
from kinematics.descriptions.toml_limits import MAX_TOML_BYTES

CORPUS = Path(__file__).parent / "data" / "hostile" / "toml"
EXPECTED = tomllib.loads((CORPUS / "EXPECTED.toml").read_text(encoding="utf-8"))
GENERATED = EXPECTED.pop("generated")
VALID = ("base.toml",)
"""Files of the corpus that are no case: what the manipulator cases name."""
CASE_SECONDS = 5.0
SUBPROCESS_SECONDS = 120.0
SUBPROCESS_BYTES = 1536 * 2**20
"""Address-space limit of the generated cases' subprocess (the 39 KiB dotted key used to take 1.6 GB)."""
RESIDENT_MB = 400
MESSAGE_CHARS = 1200


def cli(argv: list[str]) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        status = main(argv)
    return status, err.getvalue()


def test_every_file_of_the_corpus_has_an_expectation():
    assert sorted(p.name for p in CORPUS.glob("*.toml") if p.name not in ("EXPECTED.toml", *VALID)) == sorted(EXPECTED)
    for case in (*EXPECTED.values(), *GENERATED.values()):
        assert issubclass(getattr(kin, case["error"]), kin.KinematicsError)
    assert kin.load(str(CORPUS / "base.toml")).dof == 3  # the control: the base the cases name is valid


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_hostile_description_raises_the_expected_error_on_every_route(name):
    case, path = EXPECTED[name], CORPUS / name
    error_type = getattr(kin, case["error"])
    for route, call in {"load(str)": lambda: kin.load(str(path)), "load(Path)": lambda: kin.load(path),
                        "load_description": lambda: kin.load_description(path)}.items():
        with time_limit(CASE_SECONDS), pytest.raises(error_type) as error:
            call()
        message = str(error.value)
        assert type(error.value) is error_type, f"{name} via {route}: {type(error.value).__name__}"
        assert re.search(case["match"], message), f"{name} via {route}: {message[:300]!r} lacks {case['match']!r}"
        assert len(message) <= MESSAGE_CHARS, f"{name} via {route}: message of {len(message)} characters"
        assert "root:x:" not in message
    with time_limit(CASE_SECONDS):
        status, err = cli(["info", str(path)])
    assert status == 2 and err.count("\n") == 1 and err.startswith("kinematics info: error:"), err[-500:]


# -- generated cases, in a subprocess with a time and a memory limit --------------------------------

WORKER = r"""
import json, resource, sys
from pathlib import Path

cases, secret = json.loads(sys.argv[1]), sys.argv[2]
opened = []
sys.addaudithook(lambda event, args: opened.append(str(args[0]))
                 if event == "open" and secret in str(args[0]) else None)
import kinematics as kin

for name, path in cases:
    try:
        kin.load(path)
        result = [None, ""]
    except BaseException as error:
        result = [type(error).__name__, str(error)]
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(json.dumps({"name": name, "result": result, "opened": opened, "rss_mb": rss}), flush=True)
"""
MANIPULATOR = 'kind = "mobile_manipulator"\nname = "mm"\nbase = "{base}"\n[arm]\ndescription = "{arm}"\n'


def write_generated(name: str, folder: Path, secret: Path) -> Path:
    """Write the generated case ``name`` into ``folder`` (``secret`` lies outside it); its path."""
    path = folder / f"{name}.toml"
    if name == "fifo":
        os.mkfifo(path)
    elif name == "dev_zero_symlink":
        path.symlink_to("/dev/zero")
    elif name == "folder":
        path.mkdir()
    elif name == "too_big":
        path.write_text('kind = "dh"\n# ' + "x" * (2 * MAX_TOML_BYTES) + "\n")
    elif name == "dotted_key_20000_parts":
        path.write_text("a" + ".a" * 20_000 + " = 1\n")  # 39 KiB: tomllib took 1.6 GB
    elif name == "nested_100000_brackets":
        path.write_text("x = " + "[" * 100_000 + "\n")  # tomllib: RecursionError
    elif name == "int_100000_digits":
        path.write_text("x = " + "9" * 100_000 + "\n")
    elif name == "base_symlink_to_secret":
        (folder / "secret_link.toml").symlink_to(secret)
        path.write_text(MANIPULATOR.format(base="secret_link.toml", arm="arm.urdf"))
    elif name == "base_dotdot_to_secret":
        path.write_text(MANIPULATOR.format(base=f"../{secret.name}", arm="arm.urdf"))
    elif name == "arm_symlink_to_secret":
        (folder / "base.toml").write_bytes((CORPUS / "base.toml").read_bytes())
        (folder / "secret_arm.urdf").symlink_to(secret)
        path.write_text(MANIPULATOR.format(base="base.toml", arm="secret_arm.urdf"))
    elif name == "base_fifo":
        os.mkfifo(folder / "base_fifo_base.toml")
        path.write_text(MANIPULATOR.format(base="base_fifo_base.toml", arm="arm.urdf"))
    else:
        raise AssertionError(f"no generator for {name}")
    return path


def _limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (SUBPROCESS_BYTES, SUBPROCESS_BYTES))


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    top = tmp_path_factory.mktemp("hostile_toml")
    token = secrets.token_hex(16)
    secret = top / "secret.toml"
    secret.write_text(f'kind = "SECRET {token}"\n')
    folder = top / "descriptions"
    folder.mkdir()
    cases = [(name, str(write_generated(name, folder, secret))) for name in sorted(GENERATED)]
    try:
        done = subprocess.run([sys.executable, "-c", WORKER, json.dumps(cases), str(secret)], capture_output=True,
                              text=True, timeout=SUBPROCESS_SECONDS, preexec_fn=_limit_memory)
    except subprocess.TimeoutExpired as expired:
        pytest.fail(f"no answer within {SUBPROCESS_SECONDS} s (a hang) after: {(expired.stdout or b'')[-300:]!r}")
    return {r["name"]: r for r in map(json.loads, done.stdout.splitlines())}, done, token


@pytest.mark.parametrize("name", sorted(GENERATED))
def test_generated_hostile_description_fails_fast_with_bounded_memory_and_reads_nothing_outside(name, generated):
    reports, done, token = generated
    assert name in reports, f"{name}: the process died (status {done.returncode}): {done.stderr[-2000:]}"
    case, report = GENERATED[name], reports[name]
    error_type, message = report["result"]
    assert error_type == case["error"], f"{name}: {error_type}: {message[:500]}"
    assert re.search(case["match"], message), f"{name}: message {message[:300]!r} lacks {case['match']!r}"
    assert len(message) <= MESSAGE_CHARS
    assert token not in done.stdout + done.stderr
    assert report["opened"] == [], f"{name}: the secret file was opened"
    assert report["rss_mb"] < RESIDENT_MB, f"{name}: {report['rss_mb']:.0f} MiB resident"
