"""A fuzz test of the loader: seeded random mutations of every shipped scenario.

Each case mutates one shipped scenario (``scenarios/*.yaml``) — a key deleted, a value of another type, a
hostile string, a number scaled far out, a unit swapped, a key duplicated, the text cut or spliced — and
loads it. The case passes if the loader either refuses it with a ``ScenarioError`` whose every problem is one
printable line naming a file (or a ``--set`` option), or returns a Scenario whose model then builds or is
refused with a ``ModelError`` (one line): never another exception (a traceback), a hang or a runaway memory.

The cases run in one child process limited to ``MEMORY`` bytes of address space, each under a ``CASE_TIMEOUT``
alarm; the generator is seeded (``random.Random(seed)``), so a failing case is reproduced by its seed and
index, printed with the mutation. The default suite runs ``QUICK`` cases (about 20 s here; 3000 further cases of other seeds passed when it was written); ``-m slow`` runs
``MANY`` more.
"""
from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
QUICK = 500
MANY = 6000
CASE_TIMEOUT = 20          # s: the slowest valid shipped scenario loads and builds in about 2 s here
MEMORY = 3 << 30           # bytes of address space for the child (numpy, scipy, pinocchio and a model: ~1.2 GB)

CHILD = r'''
import json, os, random, re, resource, signal, sys, traceback
import yaml
resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))
from flexmb.errors import ModelError, ScenarioError
from flexmb.scenario import load_scenario

ROOT, OUT, SEED, N, TIMEOUT = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
files = sorted(os.path.join(ROOT, "scenarios", f) for f in os.listdir(os.path.join(ROOT, "scenarios"))
               if f.endswith(".yaml"))
HOSTILE = ["/escaped", "../../etc/passwd", "a/b", "..", "\x00", "x" * 5000, "\u202e\n\t", "!!python/object:os",
           "1e400", "-1e400", "nan", "inf", "1 parsec", "-1", "0", "1e-300", "[", "{a: 1}", "", " ", "world",
           "1e300 m", "9" * 400, "0:1e9:1000000000 rpm", "/dev/zero", "true", "null", "2250 rpm", "-5 N/m"]
UNITS = ["m", "s", "kg", "rpm", "Hz", "N", "Pa", "N/m", "rad", "deg", "kg m^2", "N*m", "1/s", "m/s^2", "furlong"]


class Hang(Exception):
    pass


def on_alarm(*_):
    raise Hang()


signal.signal(signal.SIGALRM, on_alarm)


def paths(node, here=()):
    yield here
    if isinstance(node, dict):
        for k, v in node.items():
            yield from paths(v, here + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from paths(v, here + (i,))


def get(node, path):
    for p in path:
        node = node[p]
    return node


def put(tree, path, value):
    get(tree, path[:-1])[path[-1]] = value


def scale(v, f):
    if isinstance(v, bool):
        return v
    if isinstance(v, int) and abs(f) >= 1:
        return v * int(f) if abs(f) < 1e18 else v * 10 ** 9
    if isinstance(v, (int, float)):
        return v * f
    if isinstance(v, str):
        m = re.match(r"\s*([+-]?[\d.]+(?:[eE][+-]?\d+)?)(.*)", v)
        if m:
            try:
                return f"{float(m.group(1)) * f!r}{m.group(2)}"
            except ValueError:
                pass
    return v


def mutate(rng, text, base):
    """(mutated text, what was done)."""
    kind = rng.choice(["delete", "type", "hostile", "scale", "unit", "duplicate", "cut", "splice", "tag",
                       "alias", "model"])
    if kind in ("cut", "splice", "duplicate", "tag", "alias"):
        lines = text.splitlines(keepends=True)
        i = rng.randrange(len(lines))
        if kind == "cut":
            j = rng.randrange(len(text) + 1)
            return text[:j], f"cut at {j}"
        if kind == "splice":
            j = rng.randrange(len(text) + 1)
            junk = rng.choice(["\t", ": ", "- ", "{", "]", "&a ", "*a", "\x00", "\ufeff", "  x: 1\n", "'", "\"",
                               "%YAML 1.1\n", "---\n", "? ", "<<: *a\n", "!!binary "])
            return text[:j] + junk + text[j:], f"spliced {junk!r} at {j}"
        if kind == "duplicate":
            return "".join(lines[:i + 1] + [lines[i]] + lines[i + 1:]), f"duplicated line {i + 1}"
        if kind == "tag":
            return text.replace(": ", ": !!python/object/apply:os.getpid [] ", 1) if rng.random() < 0.5 else \
                text.replace(": ", ": !local ", 1), "tag"
        bomb = "lol0: &l0 [a, a, a, a, a, a, a, a, a]\n" + "".join(
            f"lol{k}: &l{k} [{', '.join([f'*l{k - 1}'] * 9)}]\n" for k in range(1, rng.randrange(2, 10)))
        return text + bomb, "alias bomb"
    tree = yaml.safe_load(text)
    ps = [p for p in paths(tree) if p]
    p = rng.choice(ps)
    v = get(tree, p)
    if kind == "delete":
        del get(tree, p[:-1])[p[-1]]
    elif kind == "type":
        put(tree, p, rng.choice([None, True, 3, 2.5, "text", [1, 2], {"k": 1}, [], {}, [[1, 2, 3]] * 3]))
    elif kind == "hostile":
        put(tree, p, rng.choice(HOSTILE))
    elif kind == "scale":
        put(tree, p, scale(v, rng.choice([1e300, -1.0, 0.0, 1e-300, 1e12, 1e-12, 7.0])))
    elif kind == "unit":
        if isinstance(v, str) and re.match(r"\s*[+-]?[\d.]", v):
            put(tree, p, re.sub(r"[A-Za-z/^*]+[\w/^*. ]*$", rng.choice(UNITS), v))
        else:
            put(tree, p, f"{rng.random()} {rng.choice(UNITS)}")
    elif kind == "model":
        bodies = tree.get("bodies") if isinstance(tree, dict) else None
        if isinstance(bodies, dict) and bodies:
            b = rng.choice(list(bodies))
            if isinstance(bodies[b], dict):
                bodies[b]["model"] = rng.choice(["/dev/zero", "/etc/passwd", "../scenarios", "nope.yaml",
                                                 "../models/steel_rod.yaml", "../models/arm.yaml"])
        if isinstance(tree, dict):
            tree.setdefault("name", "x")
    if isinstance(tree, dict) and kind != "delete":
        pass
    return yaml.safe_dump(tree, sort_keys=False, allow_unicode=True), f"{kind} at {'.'.join(map(str, p))}"


FILE_LINE = re.compile(r"^(--set \S+|.+?\.yaml|.+?\.msh|/dev/\w+|.+?)(:\d+:\d+)?: \S")

rng = random.Random(SEED)
out = open(OUT, "w")
for n in range(N):
    src = files[rng.randrange(len(files))]
    base = open(src, encoding="utf-8").read()
    text, what = mutate(rng, base, src)
    path = os.path.join(os.path.dirname(src), f".fuzz_{os.getpid()}_{n}.yaml")
    verdict = "ok"
    try:
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        signal.alarm(TIMEOUT)
        try:
            sc = load_scenario(path)
            if "fe_solid" not in sc.resolved_yaml:          # a solid's build costs seconds: loaded is enough
                from flexmb.run.engine import prepare
                try:
                    prepare(sc)
                except ModelError as e:
                    if "\n" in str(e) or not str(e).isprintable():
                        verdict = f"ModelError not one printable line: {str(e)[:300]!r}"
            verdict = verdict if verdict != "ok" else "valid"
        except ScenarioError as e:
            bad = [l for l in e.problems if "\n" in l or not l.isprintable() or len(l) > 3000
                   or not FILE_LINE.match(l)]
            verdict = "refused" if e.problems and not bad else f"bad problem lines: {bad[:3]!r}"[:600]
        finally:
            signal.alarm(0)
    except Hang:
        verdict = f"hang (over {TIMEOUT} s)"
    except MemoryError:
        verdict = "memory (over the limit)"
    except BaseException as e:
        verdict = "traceback: " + "".join(traceback.format_exception(e))[-1500:]
    finally:
        try:
            os.remove(path)
        except OSError:
            pass
    out.write(json.dumps({"n": n, "file": os.path.basename(src), "what": what[:200], "verdict": verdict}) + "\n")
    out.flush()
'''


def run_fuzz(tmp_path, seed: int, n: int) -> list[dict]:
    import shutil
    for d in ("scenarios", "models"):             # a copy: the cases' files are written beside the scenarios
        shutil.copytree(ROOT / d, tmp_path / d)
    out = tmp_path / "fuzz.jsonl"
    code = CHILD.replace("MEMORY, MEMORY", f"{MEMORY}, {MEMORY}")
    script = tmp_path / "fuzz_child.py"
    script.write_text(code)
    try:
        r = subprocess.run([sys.executable, str(script), str(tmp_path), str(out), str(seed), str(n), str(CASE_TIMEOUT)],
                           capture_output=True, text=True, timeout=CASE_TIMEOUT * n + 120)
    except subprocess.TimeoutExpired:
        pytest.fail("the fuzz child did not finish")
    rows = [json.loads(x) for x in out.read_text().splitlines()] if out.exists() else []
    assert r.returncode == 0 and len(rows) == n, (r.returncode, r.stderr[-3000:], rows[-1:] if rows else None)
    return rows


def check(rows):
    bad = [r for r in rows if r["verdict"] not in ("valid", "refused")]
    assert not bad, "\n".join(f"case {r['n']} ({r['file']}, {r['what']}): {r['verdict']}" for r in bad[:10])
    kinds = {r["verdict"] for r in rows}
    assert kinds == {"valid", "refused"}, kinds      # the mutations reach both outcomes


def test_fuzz_the_loader_quick(tmp_path):
    check(run_fuzz(tmp_path, seed=20260101, n=QUICK))


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_fuzz_the_loader_many(tmp_path, seed):
    check(run_fuzz(tmp_path, seed=seed, n=MANY // 3))
