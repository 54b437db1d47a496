"""Every dotted Python name the README documents (``flexmb.linear.unbalance_response``, ``flexmb.Results.load``,
...) resolves after a plain ``import flexmb`` in a fresh interpreter, as a user would write it. Before 0.7,
``flexmb.linear`` raised AttributeError unless the submodule had been imported by something else first."""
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
    assert "flexmb.linear.unbalance_response" in names      # the README's call the issue names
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
    code = ("import flexmb, pkgutil\n"
            "names = [m.name for m in pkgutil.iter_modules(flexmb.__path__) if not m.name.startswith('_')]\n"
            "assert 'linear' in names and 'sweeps' in names, names\n"
            "for n in names:\n"
            "    assert getattr(flexmb, n).__name__ == 'flexmb.' + n\n"
            "try:\n"
            "    flexmb.no_such_thing\n"
            "except AttributeError:\n"
            "    pass\n"
            "else:\n"
            "    raise SystemExit('flexmb.no_such_thing resolved')\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
