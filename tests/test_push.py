"""`python -m pipeline.push`: a job's successful trial pushed while it balances, its balance
beside another, the files it writes and the input it refuses."""

from __future__ import annotations

import json

import pytest

from pipeline.push import main

# Floating-point results: `make test` runs this module again as on another CPU.
pytestmark = pytest.mark.numerics


def test_a_push_beside_the_papers_balance_writes_its_files(tmp_path, capsys):
    """Seed 0 pushed by 0.5 and 1 rad/s: the default holds both well inside the workspace,
    the paper's balance runs the hand into the limit at 1; json, md and png."""
    out = tmp_path / "push"
    main(["--kicks", "0.5", "1", "--plot-kick", "1", "--out", str(out)])
    assert sorted(p.name for p in out.iterdir()) == ["push.json", "push.md", "push.png"]
    results = json.loads((out / "push.json").read_text())
    runs = {(r["balance"], r["kick_rad_s"]): r for r in results["runs"]}
    assert sorted(runs) == [("balance=paper", 0.5), ("balance=paper", 1.0), ("default", 0.5),
                            ("default", 1.0)]
    for kick in (0.5, 1.0):
        own = runs["default", kick]
        assert own["balanced_at_end"] and not own["at_limit"] and own["peak_hand_m"] < 0.48
    assert runs["balance=paper", 1.0]["at_limit"]
    assert not runs["balance=paper", 1.0]["balanced_at_end"]
    text = (out / "push.md").read_text()
    assert "| 0 | default | held, " in text and "push.png" in text
    assert "| 0 | default |" in capsys.readouterr().out


@pytest.mark.parametrize("args, named", [
    (["--kicks", "1", "--plot-kick", "2"], "--plot-kick"),
    (["--compare", "balance=bogus"], "balance=bogus"),
    (["trials.max=0"], "trials.max"),
    (["--seeds", "-1"], "seed"),
])
def test_bad_push_values_exit_2_with_one_line(args, named, tmp_path, capsys):
    """A bad value: exit status 2, one line naming it, nothing written."""
    with pytest.raises(SystemExit) as stopped:
        main([*args, "--out", str(tmp_path / "push")])
    assert stopped.value.code == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and named in error, error
    assert not list(tmp_path.iterdir())
