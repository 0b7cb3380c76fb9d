"""Shipped robots as a pip user gets them: the wheel built from this checkout, unpacked outside it, loads
every description of ``robots/`` by name from a temporary folder; ``robot_names`` and ``kinematics list``.

The reference for what a shipped robot is: the description file in the checkout, loaded by path here.
"""

import json
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
import tomllib

import kinematics as kin
from kinematics.cli import main
from kinematics.robot.example_robot_data import ROBOTS

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = sorted(path.stem for path in (ROOT / "robots").glob("*.toml"))


def test_shipped_names_are_the_robots_folder_and_never_example_robot_data_names():
    from kinematics.descriptions.shipped import shipped_names

    assert shipped_names() == SHIPPED and len(SHIPPED) >= 6
    assert not set(SHIPPED) & set(ROBOTS)
    assert {"ur5_dh", "panda_mdh", "puma560", "stanford_arm", "scara", "planar_2r", "youbot_like"} <= set(SHIPPED)
    assert kin.robot_names() == sorted({*SHIPPED, *ROBOTS})


@pytest.mark.parametrize("name", SHIPPED)
def test_a_shipped_name_loads_the_robots_file(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # not the checkout: the name alone finds the file
    by_name, by_path = kin.load(name), kin.load(ROOT / "robots" / f"{name}.toml")
    assert by_name.name == name == by_path.name
    assert by_name.joint_names == by_path.joint_names and by_name.ee_frame == by_path.ee_frame
    q = by_path.random_q(0)
    np.testing.assert_array_equal(by_name.fk(q), by_path.fk(q))


def test_every_subpackage_is_listed_in_pyproject():
    """The package list is explicit (kinematics._robots is mapped onto robots/): a new subpackage must join it."""
    setuptools = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["setuptools"]
    found = {".".join(path.parent.relative_to(ROOT).parts) for path in (ROOT / "kinematics").rglob("__init__.py")}
    assert set(setuptools["packages"]) == found | {"kinematics._robots"}
    assert setuptools["package-dir"] == {"kinematics._robots": "robots"}


@pytest.fixture(scope="module")
def wheel_site(tmp_path_factory):
    """The wheel built from a copy of the checkout (``pip wheel``), unpacked into a fresh folder."""
    tmp = tmp_path_factory.mktemp("wheel")
    source = tmp / "source"
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for folder in ("kinematics", "robots"):
        shutil.copytree(ROOT / folder, source / folder, ignore=ignore)
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, source / name)
    result = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(tmp / "dist"),
         str(source)], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-2000:]
    (wheel,) = (tmp / "dist").glob("*.whl")
    site = tmp / "site"
    with zipfile.ZipFile(wheel) as archive:
        archive.extractall(site)
    return site


def run_installed(site, cwd, *args):
    env = {"PYTHONPATH": str(site), "PATH": "/usr/bin:/bin", "HOME": str(cwd)}
    result = subprocess.run([sys.executable, *args], capture_output=True, text=True, timeout=300, cwd=cwd, env=env)
    assert result.returncode == 0, result.stderr[-2000:]
    return result.stdout


def test_the_installed_wheel_loads_every_shipped_robot_by_name_from_a_temporary_folder(wheel_site, tmp_path):
    assert sorted(p.stem for p in (wheel_site / "kinematics" / "_robots").glob("*.toml")) == SHIPPED
    code = (
        "import json, numpy as np, kinematics as kin\n"
        "from kinematics.descriptions.shipped import shipped_dir, shipped_names\n"
        "out = {'package': kin.__file__, 'folder': str(shipped_dir()), 'robots': {}}\n"
        "for name in shipped_names():\n"
        "    r = kin.load(name)\n"
        "    q = r.random_q(0)\n"
        "    out['robots'][name] = [r.joint_names, q.tolist(), r.fk(q).tolist()]\n"
        "print(json.dumps(out))\n"
    )
    report = json.loads(run_installed(wheel_site, tmp_path, "-c", code))
    assert Path(report["package"]).is_relative_to(wheel_site)  # the installed copy, not the checkout
    assert Path(report["folder"]) == wheel_site / "kinematics" / "_robots"
    assert sorted(report["robots"]) == SHIPPED
    for name, (joints, q, H) in report["robots"].items():
        reference = kin.load(ROOT / "robots" / f"{name}.toml")
        assert joints == reference.joint_names
        np.testing.assert_allclose(H, reference.fk(np.array(q)), atol=1e-12)


def test_the_installed_command_lists_shipped_and_example_robot_data_names(wheel_site, tmp_path):
    listing = json.loads(run_installed(wheel_site, tmp_path, "-m", "kinematics.cli", "list", "--json"))
    sources = {entry["name"]: entry["source"] for entry in listing["robots"]}
    assert sources == {**dict.fromkeys(ROBOTS, "example-robot-data"), **dict.fromkeys(SHIPPED, "shipped")}
    info = run_installed(wheel_site, tmp_path, "-m", "kinematics.cli", "info", "stanford_arm")
    assert "stanford_arm" in info and "DH table" in info


def test_list_prints_every_name_with_its_source(capsys):
    assert main(["list", "--json"]) == 0
    listing = json.loads(capsys.readouterr().out)
    assert list(listing) == ["robots"] and all(set(e) == {"name", "source"} for e in listing["robots"])
    assert [e["name"] for e in listing["robots"]] == kin.robot_names()
    assert main(["list"]) == 0
    text = capsys.readouterr().out
    assert all(name in text for name in ("puma560", "panda", "shipped", "example-robot-data"))


def test_urdf_command_takes_a_shipped_name(capsys):
    assert main(["urdf", "scara"]) == 0
    assert capsys.readouterr().out == kin.load_description(ROOT / "robots" / "scara.toml").to_urdf()
