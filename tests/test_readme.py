"""The README's Python tour runs as written, and says what it computes."""

import re
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def test_the_python_tour_runs(monkeypatch, capsys):
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.DOTALL)
    assert len(blocks) == 1
    monkeypatch.chdir(ROOT)  # the tour names files under robots/
    namespace: dict = {}
    exec(compile(blocks[0], "README.md", "exec"), namespace)
    kin, panda, ur5 = namespace["kin"], namespace["panda"], namespace["ur5"]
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
