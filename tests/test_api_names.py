"""Every dotted Python name the README documents (``flexmb.analysis.modes.unbalance_response``, ``flexmb.Results.load``,
...) resolves after a plain ``import flexmb`` in a fresh interpreter, as a user would write it. Before 0.7,
``flexmb.analysis.modes`` raised AttributeError unless the submodule had been imported by something else first."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def documented_names() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    names = sorted(set(re.findall(r"\bflexmb(?:\.[A-Za-z_]\w*)+", text)))
    return [n for n in names if not n.endswith((".yaml", ".h5", ".json", ".py"))]


def test_readme_names_resolve_after_plain_import():
    names = documented_names()
    assert "flexmb.analysis.modes.unbalance_response" in names      # the README's call the issue names
    code = ("import flexmb, functools, sys\n"
            "bad = []\n"
            f"for n in {names!r}:\n"
            "    try:\n"
            "        functools.reduce(getattr, n.split('.')[1:], flexmb)\n"
            "    except AttributeError as e:\n"
            "        bad.append(f'{n}: {e}')\n"
            "print('\\n'.join(bad)); sys.exit(1 if bad else 0)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr


def test_every_submodule_is_an_attribute_and_unknown_names_are_not():
    """Every module of the package, at any depth (``flexmb.analysis.modes``, ``flexmb.run.engine``, ...), is reached
    by attributes from a plain ``import flexmb``; an unknown name is still an AttributeError."""
    code = ("import flexmb, functools, pkgutil\n"
            "names = [m.name for m in pkgutil.walk_packages(flexmb.__path__, 'flexmb.')\n"
            "         if not m.name.rsplit('.', 1)[-1].startswith('_')]\n"
            "assert 'flexmb.analysis.modes' in names and 'flexmb.run.engine' in names, names\n"
            "for n in names:\n"
            "    assert functools.reduce(getattr, n.split('.')[1:], flexmb).__name__ == n, n\n"
            "for bad in ('flexmb.no_such_thing', 'flexmb.run.no_such_thing'):\n"
            "    try:\n"
            "        functools.reduce(getattr, bad.split('.')[1:], flexmb)\n"
            "    except AttributeError:\n"
            "        pass\n"
            "    else:\n"
            "        raise SystemExit(bad + ' resolved')\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
