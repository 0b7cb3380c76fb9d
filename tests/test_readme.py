"""The README's Python tour and command lines run as written, from any folder, and say what they compute."""

import re
from pathlib import Path

import numpy as np

import kinematics as kin
from kinematics.cli import main

ROOT = Path(__file__).resolve().parents[1]


def test_the_python_tour_runs(monkeypatch, capsys, tmp_path):
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.DOTALL)
    assert len(blocks) == 1
    monkeypatch.chdir(tmp_path)  # as after `pip install`: no checkout here, robots load by name
    namespace: dict = {}
    exec(compile(blocks[0], "README.md", "exec"), namespace)
    panda, ur5 = namespace["panda"], namespace["ur5"]
    np.testing.assert_allclose(panda.fk(namespace["result"].q), namespace["H"], atol=3e-6)
    branches = namespace["branches"]
    assert 1 <= len(branches) <= 8
    target = ur5.fk(ur5.random_q(0))
    for q in branches:
        np.testing.assert_allclose(ur5.fk(q), target, atol=1e-9)
    assert capsys.readouterr().out.strip() == str(panda.configuration_space())
    assert isinstance(namespace["table"], kin.DHTable) and namespace["puma"].dof == 6
    for q in namespace["rows"]:  # at scale: every branch reproduces its target, the batch and the map are arrays
        np.testing.assert_allclose(ur5.fk(q), ur5.fk(ur5.random_q(1)), atol=1e-9)
    assert namespace["batch"].q.shape == (500, 6) and namespace["batch"].success.mean() >= 0.99
    assert namespace["path"].q.shape == (20, 6) and namespace["reach"].reachability.min() >= 0.0


def test_the_command_lines_run_from_any_folder(monkeypatch, capsys, tmp_path):
    """Each `kinematics` line that prints at once (not demo, view, teach, check) runs outside the checkout;
    a line on a file of the reader's own (robot.urdf.xacro) is only shown."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    lines = [line.split("#")[0].split() for block in re.findall(r"```bash\n(.*?)```", text, flags=re.DOTALL)
             for line in block.splitlines() if line.startswith("kinematics ")]
    names = set(kin.robot_names())
    monkeypatch.chdir(tmp_path)
    ran = 0
    for words in lines:
        if words[1] in ("demo", "view", "teach", "check"):
            continue
        if words[1] != "list" and words[2] not in names:
            assert "/" not in words[2], words  # a file of the reader's own, not a path into the checkout
            continue
        assert main(words[1:]) == 0, words
        ran += 1
    capsys.readouterr()
    assert ran >= 6
