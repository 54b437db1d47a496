"""Trust, for files, pages and the network ("nothing silently dropped, nothing escapes, nothing hangs"):

1. SIGTERM and SIGHUP mid-run are handled like Ctrl-C: the partial history is kept as results.partial.h5
   (status 'interrupted'), an earlier run's files stay byte-identical, exit 130 for all three (as ``flexmb
   sweep``); a signal during the moves into place is held until the directory is whole;
2. an --out that cannot be written (or has no room) is refused before the run; a write that fails after the
   run keeps the results in a rescue folder that is named, and leaves the run directory as it was;
3. results.py refuses names that are not plain names (no '/', '.', '..');
4. nothing of a run's texts reaches animation.html as markup (structure unchanged by hostile strings in every
   text field; the injected beacon is never fetched by Chromium);
5. ``flexmb view`` listens on 127.0.0.1 only (every listening socket of its server), ``--host`` otherwise, with
   a warning;
6. a missing, empty, random, truncated, foreign or bit-flipped results.h5 is one line naming the file (exit 2
   from ``flexmb view``), never wrong data; a damaged fe_solid cache entry is rebuilt, and said; a full disk
   (a real one where a tmpfs can be mounted) is one line, the partial output removed, the previous run intact;
7. every file is written aside and moved into place (a failure while writing leaves the old file).

Each waits a bounded time; the subprocess tests are the few that need a process of their own.
"""
from __future__ import annotations

import errno
import html.parser
import json
import os
import pty
import re
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from flexmb import cli
from flexmb.files.storage import ResultsError
from flexmb.results.data import ForceResult, Results

REPO = Path(__file__).resolve().parents[1]
SHAFT = str(REPO / "scenarios" / "shaft_base.yaml")
ENV = {**os.environ, "PYTHONPATH": str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", "")}
# a time-varying drive: integrated step by step (not by one matrix exponential), so a signal lands mid-run
LONG = ["--set", "drivers.spin={ramp_exp: {final_speed: 2250 rpm, tau: 12 1/s}}",
        "--set", "solver.t_end=30 s", "--set", "solver.output_step=1e-3 s"]


def snapshot(directory: Path) -> dict[str, bytes]:
    return {str(p.relative_to(directory)): p.read_bytes()
            for p in sorted(directory.rglob("*")) if p.is_file()}


def short_run(out: Path, *extra: str, scenario: str = SHAFT) -> None:
    assert cli.main(["run", scenario, "--out", str(out), "--set", "solver.t_end=0.01 s", "--quiet",
                     *extra]) == 0


def leftovers(folder: Path) -> list[str]:
    """Temporary files or folders flexmb may have left (its names start with '.')."""
    return sorted(p.name for p in folder.rglob(".*"))


# ============================================================================ 1. signals
def test_sigterm_mid_run_keeps_partial_and_the_earlier_run(tmp_path):
    """A real ``flexmb run`` process, SIGTERM from outside while it integrates (the progress bar on a
    terminal shows it is): exit 130, results.partial.h5 with status 'interrupted' and the message naming the
    signal, the earlier run's results.h5 (and every other file) byte-identical."""
    out = tmp_path / "run"
    short_run(out, "--no-plots")
    before = snapshot(out)
    master, slave = pty.openpty()            # stderr on a terminal: the progress bar shows
    proc = subprocess.Popen([sys.executable, "-m", "flexmb", "run", SHAFT, "--out", str(out), "--no-plots", *LONG],
                            cwd=tmp_path, env=ENV, stdout=subprocess.PIPE, stderr=slave, text=True)
    os.close(slave)
    seen, deadline = b"", time.monotonic() + 90
    try:
        while b"t = " not in seen and time.monotonic() < deadline:   # integrating
            if select.select([master], [], [], 0.2)[0]:
                seen += os.read(master, 4096)
        assert b"t = " in seen, seen
        time.sleep(0.3)
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=60)
        while select.select([master], [], [], 0.2)[0]:
            try:
                chunk = os.read(master, 4096)
            except OSError:
                break
            if not chunk:
                break
            seen += chunk
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        os.close(master)
    err = seen.decode(errors="replace")
    assert proc.returncode == 130, (proc.returncode, err)
    assert "terminated by SIGTERM at t = " in err and "results.partial.h5" in err, err
    after = snapshot(out)
    assert {k: after[k] for k in before} == before                 # the earlier run, byte-identical
    assert set(after) == set(before) | {"results.partial.h5", "summary.partial.json"}
    partial = Results.load(out / "results.partial.h5")
    assert partial.status == "interrupted" and "terminated by SIGTERM" in partial.message
    assert 0 < partial.time_reached < 30 and len(partial.time) == len(partial["shaft"].q_f)
    assert json.loads((out / "summary.partial.json").read_text())["status"] == "interrupted"


_SELF_SIGNAL = r"""
import os, sys
from flexmb import cli
real = cli.run_simulation
sig = int(sys.argv[1])
def run_and_signal(sc, progress):          # the signal arrives from the integrator's own progress call
    sent = []
    def p(t, t_end):
        if t > 0.01 and not sent:
            sent.append(t)
            os.kill(os.getpid(), sig)
        progress(t, t_end)
    return real(sc, p)
cli.run_simulation = run_and_signal
sys.exit(cli.main(sys.argv[2:]))
"""


@pytest.mark.parametrize("signame", ["SIGHUP", "SIGINT", "SIGTERM"])
def test_every_stop_signal_keeps_the_partial_history(tmp_path, signame):
    """SIGHUP (a closed terminal), SIGINT and SIGTERM delivered at a known point of the integration (t > 0.01 s,
    from its progress callback: deterministic, no timing): the same outcome for each, exit 130."""
    out = tmp_path / "run"
    sig = int(getattr(signal, signame))
    r = subprocess.run([sys.executable, "-c", _SELF_SIGNAL, str(sig), "run", SHAFT, "--out", str(out), "--quiet",
                        "--no-plots", "--no-animation", *LONG], env=ENV, capture_output=True, text=True, timeout=120)
    assert r.returncode == 130, (r.returncode, r.stderr)
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    partial = Results.load(out / "results.partial.h5")
    assert partial.status == "interrupted" and 0.01 <= partial.time_reached < 1.0   # the samples up to the signal
    assert not (out / "results.h5").exists()
    if signame != "SIGINT":
        assert f"terminated by {signame}" in partial.message and f"terminated by {signame}" in r.stderr


def test_a_hangup_ignored_at_start_stays_ignored(tmp_path):
    """Under ``nohup`` (SIGHUP ignored when flexmb starts) a hang-up does not stop the run: it completes."""
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-c", _SELF_SIGNAL, str(int(signal.SIGHUP)), "run", SHAFT, "--out", str(out),
                        "--quiet", "--no-plots", "--no-animation", *LONG, "--set", "solver.t_end=0.03 s"], env=ENV,
                       capture_output=True, text=True, timeout=120,
                       preexec_fn=lambda: signal.signal(signal.SIGHUP, signal.SIG_IGN))
    assert r.returncode == 0, r.stderr
    assert Results.load(out / "results.h5").status == "complete"


def test_a_signal_during_the_moves_is_held_until_the_directory_is_whole(tmp_path, monkeypatch):
    """Ctrl-C between two of the renames that put a finished run in place: the renames finish first (the
    directory then holds the new run, whole, not a mix of two runs), then the interrupt is delivered."""
    from flexmb.run import output
    out = tmp_path / "run"
    short_run(out, "--no-plots")
    old = snapshot(out)
    res = Results.load(out / "results.h5")
    res.message = "the second run"
    real_replace = os.replace
    calls = []

    def replace_then_interrupt(src, dst):
        real_replace(src, dst)
        if Path(dst).parent == out:
            calls.append(Path(dst).name)
            if len(calls) == 1:                  # after the first file of the run directory
                os.kill(os.getpid(), signal.SIGINT)

    monkeypatch.setattr(os, "replace", replace_then_interrupt)
    with pytest.raises(KeyboardInterrupt) as info:
        output.write_run(res, out, plots=False, animation=True)
    monkeypatch.undo()
    assert len(calls) == 3                       # animation, summary, results: all three moved
    assert info.value.written["results"] == out / "results.h5"
    assert Results.load(out / "results.h5").message == "the second run"
    assert json.loads((out / "summary.json").read_text())["message"] == "the second run"
    assert (out / "animation.html").read_bytes() != b"" and set(snapshot(out)) == set(old)
    assert leftovers(tmp_path) == []


# ============================================================================ 2. --out checked, writes rescued
def test_an_unwritable_out_is_refused_before_the_run(tmp_path, monkeypatch, capsys):
    """The write probe fails (as on a read-only file system, where root's os.access still says yes): exit 2, one
    line naming the folder and the reason, and the simulation never started."""
    out = tmp_path / "ro" / "run"
    (tmp_path / "ro").mkdir()
    real_mkstemp = tempfile.mkstemp

    def read_only(*args, **kw):
        if Path(kw.get("dir", "")).resolve().is_relative_to((tmp_path / "ro").resolve()):
            raise OSError(errno.EROFS, os.strerror(errno.EROFS))
        return real_mkstemp(*args, **kw)

    monkeypatch.setattr(tempfile, "mkstemp", read_only)
    started = []
    monkeypatch.setattr(cli, "run_simulation", lambda sc, progress: started.append(1))
    code = cli.main(["run", SHAFT, "--out", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and not started, err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert str(out) in err and "Read-only file system" in err and "--out" in err


def test_out_without_room_is_refused_before_the_run(tmp_path, monkeypatch, capsys):
    """Less free space than the results' estimate (flexmb.run.budget's output histories, once, plus 4 MB for the
    page and plots): exit 2, one line with both sizes, nothing started."""
    import flexmb.files.storage
    monkeypatch.setattr(flexmb.files.storage, "free_bytes", lambda path: 100_000)
    started = []
    monkeypatch.setattr(cli, "run_simulation", lambda sc, progress: started.append(1))
    code = cli.main(["run", SHAFT, "--out", str(tmp_path / "run"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and not started and err.count("\n") == 1, err
    assert str(tmp_path / "run") in err and "free" in err and "97.7 kB" in err


def test_a_full_disk_after_the_run_keeps_the_results_elsewhere(tmp_path, monkeypatch, capsys):
    """results.h5 cannot be written into the run directory (ENOSPC, injected into the writer after the run):
    exit 2, one line naming the file and the reason and where the results are kept instead (the temporary
    folder here), the kept results complete; the earlier run's files byte-identical, nothing left behind."""
    out = tmp_path / "run"
    short_run(out, "--no-plots")
    before = snapshot(out)
    rescue_root = tmp_path / "tmp"
    rescue_root.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(rescue_root))
    real_save = Results.save

    def save_or_full(self, path):
        if not Path(path).resolve().is_relative_to(rescue_root.resolve()):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real_save(self, path)

    monkeypatch.setattr(Results, "save", save_or_full)
    code = cli.main(["run", SHAFT, "--out", str(out), "--quiet", "--no-plots",
                     "--set", "solver.t_end=0.02 s"])
    err = capsys.readouterr().err
    monkeypatch.undo()
    assert code == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert f"{out / 'results.h5'}: " in err and "No space left on device" in err
    kept = Path(re.search(r"kept in (\S+results\.h5)", err).group(1))
    assert kept.is_relative_to(rescue_root) and kept.is_file()
    res = Results.load(kept)
    assert res.status == "complete" and res.time_reached == pytest.approx(0.02, abs=1e-12)
    assert json.loads((kept.parent / "summary.json").read_text())["time_reached"] == res.time_reached
    assert snapshot(out) == before and leftovers(tmp_path) == []


def _can_mount_tmpfs() -> bool:
    if shutil.which("unshare") is None:
        return False
    r = subprocess.run(["unshare", "-m", "sh", "-c", "d=$(mktemp -d) && mount -t tmpfs -o size=64k tmpfs $d"],
                       capture_output=True, timeout=30)
    return r.returncode == 0


_NO_ROOM_CHECK = r"""
import sys
import flexmb.files.storage
flexmb.files.storage.free_bytes = lambda path: None      # skip the room check: let the disk fill for real
from flexmb import cli
sys.exit(cli.main(sys.argv[1:]))
"""


def _in_tmpfs(mount: Path, options: str, argv: list[str], *, env=None):
    """Run ``argv`` in a mount namespace of its own where ``mount`` is a fresh tmpfs (gone with the process)."""
    script = f'mount -t tmpfs -o {options} tmpfs "$0" && exec "$@"'
    return subprocess.run(["unshare", "-m", "sh", "-c", script, str(mount), *argv], env=env or ENV,
                          capture_output=True, text=True, timeout=180)


@pytest.mark.skipif(not _can_mount_tmpfs(), reason="needs 'unshare -m' and tmpfs mounts (root): a real full or "
                                                   "read-only file system")
def test_real_read_only_and_full_file_systems(tmp_path):
    """On a real read-only tmpfs: refused before the run (exit 2, within seconds although the run asks for 30 s
    of simulated time). On a real 300 kB tmpfs (room check skipped): the write fails with ENOSPC, one line, the
    results kept in the temporary folder, nothing half-written left on the full file system."""
    mount = tmp_path / "mnt"
    mount.mkdir()
    t0 = time.monotonic()
    r = _in_tmpfs(mount, "ro,size=1m", [sys.executable, "-m", "flexmb", "run", SHAFT, "--out",
                                        str(mount / "run"), "--quiet", *LONG])
    assert r.returncode == 2, r.stderr
    assert time.monotonic() - t0 < 60 and len(r.stderr.splitlines()) == 1
    assert f"{mount / 'run'}: " in r.stderr and "Read-only file system" in r.stderr
    rescue = tmp_path / "rescue"
    rescue.mkdir()
    argv = [sys.executable, "-c", _NO_ROOM_CHECK, "run", SHAFT, "--out", str(mount / "run"), "--quiet",
            "--no-plots", "--set", "solver.t_end=0.02 s"]
    script = 'mount -t tmpfs -o size=300k tmpfs "$0" && "$@"; code=$?; ls -A "$0"; exit $code'
    r = subprocess.run(["unshare", "-m", "sh", "-c", script, str(mount), *argv],
                       env={**ENV, "TMPDIR": str(rescue)}, capture_output=True, text=True, timeout=180)
    assert r.returncode == 2, r.stderr
    assert len(r.stderr.splitlines()) == 1 and "No space left on device" in r.stderr, r.stderr
    assert r.stdout.strip() == "", r.stdout        # the full file system holds nothing of the run
    kept = Path(re.search(r"kept in (\S+results\.h5)", r.stderr).group(1))
    assert kept.is_relative_to(rescue) and Results.load(kept).status == "complete"


def test_a_run_directory_in_a_read_only_parent_is_written_from_inside(tmp_path, monkeypatch):
    """The run directory exists and can be written, its parent cannot (a mount point, a shared folder): the
    outputs are staged inside the run directory instead of beside it, moved into place, nothing left over."""
    from flexmb.run import output
    out = tmp_path / "run"
    short_run(out, "--no-plots", "--no-animation")
    res = Results.load(out / "results.h5")
    res.message = "again"
    real_mkdtemp = tempfile.mkdtemp

    def parent_read_only(*args, **kw):
        if Path(kw.get("dir", "")) == tmp_path:
            raise OSError(errno.EROFS, os.strerror(errno.EROFS))
        return real_mkdtemp(*args, **kw)

    monkeypatch.setattr(tempfile, "mkdtemp", parent_read_only)
    output.write_run(res, out, plots=False, animation=False)
    assert Results.load(out / "results.h5").message == "again"
    assert leftovers(tmp_path) == [] and sorted(p.name for p in out.iterdir()) == ["results.h5", "summary.json"]


# ============================================================================ 3. plain names
@pytest.mark.parametrize("field", ["bodies", "joints", "points", "forces", "constraints"])
@pytest.mark.parametrize("name", ["a/b", "..", ".", "../../escape", ""])
def test_results_refuse_names_that_are_not_plain(tmp_path, field, name):
    """A name that would put data outside its group is refused before anything is written, naming it."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from test_results import make_results
    res = make_results(5)
    n = len(res.time)
    entry = {"bodies": lambda: res.bodies["hub"], "joints": lambda: res.joints["spin"],
             "points": lambda: __import__("flexmb.results.data", fromlist=["PointResult"]).PointResult(
                 "shaft", np.zeros(3), np.zeros((n, 3)), np.zeros((n, 3))),
             "forces": lambda: ForceResult("force", np.zeros((n, 3)), np.zeros((n, 3))),
             "constraints": lambda: __import__("flexmb.results.data", fromlist=["ConstraintResult"]).ConstraintResult(
                 "revolute", *(np.zeros((n, 3)),) * 4)}[field]()
    getattr(res, field)[name] = entry
    with pytest.raises(ValueError, match="expected a plain name") as info:
        res.save(tmp_path / "results.h5")
    assert repr(name) in str(info.value)
    assert list(tmp_path.iterdir()) == []


# ============================================================================ 4. nothing escapes into the page
@pytest.fixture(scope="module")
def closed_chain(tmp_path_factory):
    """A short run with bodies, joints, recorded points and a constraint (arm_link_closed), and a spring
    element added between the constraint's two points, so that every kind of name reaches the page."""
    out = tmp_path_factory.mktemp("closed") / "run"
    short_run(out, "--no-plots", "--no-animation", scenario=str(REPO / "scenarios" / "arm_link_closed.yaml"))
    res = Results.load(out / "results.h5")
    c = next(iter(res.constraints.values()))
    res.forces["spring"] = ForceResult("spring_damper", np.zeros_like(c.force), np.zeros_like(c.force),
                                       c.point1, c.point2, None, tuple(c.bodies), "", tuple(c.anchors))
    return res


def hostile(res: Results, text) -> Results:
    """A copy of ``res`` whose every text that can reach the page (name, description, status, body, joint,
    point, force, constraint and coordinate names, and the bodies' references to each other) is ``text(field)``."""
    import copy
    r = copy.deepcopy(res)
    bodies = {b: text(f"body-{i}") for i, b in enumerate(r.bodies)}
    joints = {j: text(f"joint-{i}") for i, j in enumerate(r.joints)}
    ref = {**bodies, **joints}
    r.name, r.status = text("name"), text("status")
    r.extra["description"] = text("description")
    r.bodies = {bodies[k]: b for k, b in r.bodies.items()}
    for i, b in enumerate(r.bodies.values()):
        b.names = tuple(text(f"coordinate-{i}-{k}") for k in range(len(b.names)))
    r.joints = {joints[k]: j for k, j in r.joints.items()}
    for j in r.joints.values():
        j.parent, j.child = ref.get(j.parent, j.parent), ref.get(j.child, j.child)
        if j.anchor is not None:
            j.anchor.body = ref.get(j.anchor.body, j.anchor.body)
    r.points = {text(f"point-{i}"): p for i, p in enumerate(r.points.values())}
    for p in r.points.values():
        p.body = bodies.get(p.body, p.body)
    for group in ("forces", "constraints"):
        items = {text(f"{group}-{i}"): e for i, e in enumerate(getattr(r, group).values())}
        for e in items.values():
            e.bodies = tuple(bodies.get(b, b) for b in e.bodies)
            for a in e.anchors:
                a.body = bodies.get(a.body, a.body)
        setattr(r, group, items)
    for key in ("joint_types",):
        if key in r.extra:
            r.extra[key] = {joints.get(k, k): v for k, v in r.extra[key].items()}
    r.extra["driven_joints"] = [joints.get(k, k) for k in r.extra.get("driven_joints", [])]
    return r


def _evil(port: int):
    return lambda field: (f"x</script><img src=http://127.0.0.1:{port}/{field}.png><script>y<!--"
                          f"</style><iframe src=http://127.0.0.1:{port}/{field}-frame>&amp;\"'\u2028]]>")


class _Structure(html.parser.HTMLParser):
    """The page's element structure: the tags, in order, and the number of script elements."""

    def __init__(self):
        super().__init__()
        self.tags: list[str] = []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)

    def handle_endtag(self, tag):
        self.tags.append("/" + tag)


def _structure(page: str) -> list[str]:
    p = _Structure()
    p.feed(page)
    return p.tags


def test_hostile_texts_do_not_change_the_page_structure(closed_chain):
    """The same run with every text replaced by a string that closes the script, opens tags and comments: the
    page has exactly the elements of the benign one (the meshcat bundle's own '<img' and '</script' counts
    unchanged), and the texts arrive intact in the page's data and panel."""
    from flexmb.viz.animation import scene_page
    from flexmb.viz.scene import build_scene
    benign = scene_page(build_scene(hostile(closed_chain, lambda f: f"plain-{f}")))
    evil = _evil(8)
    page = scene_page(build_scene(hostile(closed_chain, evil)))
    assert _structure(page) == _structure(benign)
    for needle in ("<img", "</script", "<script", "<iframe", "<!--", "</style"):
        assert page.count(needle) == benign.count(needle), needle
    data = re.search(r"var FLEXMB_INFO = (.*);\n", page).group(1)
    info = json.loads(data)                          # the \u003c escapes read back as the characters
    assert info["description"] == evil("description") and info["name"] == evil("name")
    assert any(evil("body-0") in line for line in info["lines"])
    assert any(evil("coordinate-0-0") in line for line in info["lines"])
    assert any(line.startswith(f"run status: {evil('status')}") for line in info["lines"])


def chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        path = shutil.which(name)
        if path:
            return path
    return None


def _load_in_chromium(browser: str, page: Path, profile: Path) -> None:
    args = [browser, "--headless=new", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
            "--disable-background-networking", "--disable-component-update", "--no-first-run", "--disable-sync",
            "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1", f"--user-data-dir={profile}",
            "--virtual-time-budget=4000", "--dump-dom", page.resolve().as_uri()]
    subprocess.run(args, capture_output=True, text=True, timeout=120)


def test_chromium_never_fetches_an_injected_url(closed_chain, tmp_path):
    """animation.html of a run whose every text carries a beacon (<img src=http://127.0.0.1:PORT/...>),
    opened in headless Chromium: the local server counting requests sees none. A control page with one plain
    <img> to the same server is fetched (so the count can see a fetch here)."""
    import http.server
    browser = chromium()
    if browser is None:
        pytest.skip("no Chromium executable found (chromium, chromium-browser, google-chrome); install Debian's "
                    "'chromium' package to run the browser test")
    hits: list[str] = []

    class Count(http.server.BaseHTTPRequestHandler):
        def do_GET(self):
            hits.append(self.path)
            self.send_response(404)
            self.end_headers()

        def log_message(self, *args):
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Count)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        port = server.server_address[1]
        control = tmp_path / "control.html"
        control.write_text(f'<!DOCTYPE html><html><body><img src="http://127.0.0.1:{port}/control.png">'
                           '</body></html>')
        _load_in_chromium(browser, control, tmp_path / "profile-control")
        if hits != ["/control.png"]:
            pytest.skip(f"this Chromium does not fetch from 127.0.0.1 even for a plain <img> (saw {hits}): the "
                        "beacon count would prove nothing")
        hits.clear()
        from flexmb.viz.animation import write_animation
        page = write_animation(hostile(closed_chain, _evil(port)), tmp_path / "animation.html").path
        _load_in_chromium(browser, page, tmp_path / "profile-page")
        assert hits == [], f"the page fetched {hits}"
    finally:
        server.shutdown()
        server.server_close()


# ============================================================================ 5. view on loopback only
def _listening(pid: int) -> list[tuple[str, int]]:
    """(address, port) of every listening TCP socket of process ``pid`` (from /proc: its socket inodes,
    looked up in /proc/net/tcp and tcp6)."""
    inodes = set()
    for fd in os.listdir(f"/proc/{pid}/fd"):
        try:
            target = os.readlink(f"/proc/{pid}/fd/{fd}")
        except OSError:
            continue
        m = re.match(r"socket:\[(\d+)\]", target)
        if m:
            inodes.add(m.group(1))
    out = []
    for table, width in (("tcp", 8), ("tcp6", 32)):
        with open(f"/proc/net/{table}") as f:
            next(f)
            for line in f:
                cols = line.split()
                local, state, inode = cols[1], cols[3], cols[9]
                if state != "0A" or inode not in inodes:          # 0A: LISTEN
                    continue
                addr_hex, port_hex = local.split(":")
                raw = bytes.fromhex(addr_hex)
                if width == 8:
                    addr = ".".join(str(b) for b in raw[::-1])
                else:
                    words = [raw[i:i + 4][::-1] for i in range(0, 16, 4)]
                    import ipaddress
                    addr = str(ipaddress.IPv6Address(b"".join(words)))
                out.append((addr, int(port_hex, 16)))
    return out


def _children(pid: int) -> list[int]:
    kids = []
    for task in os.listdir(f"/proc/{pid}/task"):
        with open(f"/proc/{pid}/task/{task}/children") as f:
            kids += [int(k) for k in f.read().split()]
    return kids


def _view(run: Path, *extra: str):
    proc = subprocess.Popen([sys.executable, "-m", "flexmb", "view", str(run), *extra], env=ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    text, deadline = "", time.monotonic() + 60
    while time.monotonic() < deadline and not re.search(r"http://\S+/static/", text):
        if select.select([proc.stdout], [], [], 0.2)[0]:
            line = proc.stdout.readline()
            if not line and proc.poll() is not None:
                break
            text += line
    assert re.search(r"http://\S+/static/", text), (text, proc.poll())
    return proc, text


def _stop(proc) -> str:
    proc.send_signal(signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return err


@pytest.fixture(scope="module")
def plain_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("view") / "run"
    short_run(out, "--no-plots", "--no-animation")
    return out


def test_view_listens_on_loopback_only(plain_run):
    """Every listening socket of the server ``flexmb view`` starts (web and ZMQ) is on 127.0.0.1: none on
    0.0.0.0 or on IPv6's [::], which anyone on the network could reach."""
    proc, text = _view(plain_run)
    try:
        servers = _children(proc.pid)
        assert len(servers) == 1, servers
        sockets = _listening(servers[0])
        port = int(re.search(r"http://127\.0\.0\.1:(\d+)/static/", text).group(1))
    finally:
        err = _stop(proc)
    assert proc.returncode == 0, err
    assert port in {p for _, p in sockets} and len(sockets) == 2, sockets       # the web server and ZMQ
    assert all(addr == "127.0.0.1" for addr, _ in sockets), sockets


def test_view_host_option_listens_there_and_warns(plain_run):
    """``--host 0.0.0.0`` reaches the network, as asked: the web server listens there, a warning says so, the ZMQ
    socket (scene commands) stays on 127.0.0.1; an address that is not one is a usage error (exit 2)."""
    proc, text = _view(plain_run, "--host", "0.0.0.0")
    try:
        sockets = _listening(_children(proc.pid)[0])
        port = int(re.search(r"http://127\.0\.0\.1:(\d+)/static/", text).group(1))
    finally:
        err = _stop(proc)
    assert ("0.0.0.0", port) in sockets and sum(a == "127.0.0.1" for a, _ in sockets) == 1, sockets
    assert "warning: the viewer listens on 0.0.0.0" in err
    assert cli.main(["view", str(plain_run), "--host", "everywhere"]) == 2


# ============================================================================ 6. damaged files: one line each
@pytest.fixture(scope="module")
def good_file(plain_run):
    return (plain_run / "results.h5").read_bytes()


def _damaged(kind: str, good: bytes, tmp_path: Path) -> Path:
    run = tmp_path / kind
    run.mkdir()
    path = run / "results.h5"
    rng = np.random.default_rng(3)
    if kind == "empty":
        path.write_bytes(b"")
    elif kind == "random":
        path.write_bytes(rng.integers(0, 256, 50_000, dtype=np.uint8).tobytes())
    elif kind == "truncated":
        path.write_bytes(good[: len(good) // 2])
    elif kind == "truncated_head":
        path.write_bytes(good[:4])
    elif kind == "foreign":
        with h5py.File(path, "w") as f:
            f["data"] = np.arange(3)
    elif kind == "bit_flipped":                       # one bit in the middle of the shaft's q_f data
        with _h5(good, tmp_path) as f:
            ds = f["bodies/shaft/q_f"]
            start = ds.id.get_offset() if ds.chunks is None else ds.id.get_chunk_info(0).byte_offset
        b = bytearray(good)
        b[start + 40] ^= 0x10
        path.write_bytes(bytes(b))
    elif kind == "seal":                              # the checksum written at its start damaged
        b = bytearray(good)
        b[30] ^= 0x40
        path.write_bytes(bytes(b))
    elif kind == "wrong_rows":
        path.write_bytes(good)
        with h5py.File(path, "r+") as f:
            q, attrs = f["bodies/shaft/q_f"][()], dict(f["bodies/shaft/q_f"].attrs)
            del f["bodies/shaft/q_f"]
            f["bodies/shaft/q_f"] = q[:-3]                # three rows short, its attributes kept
            f["bodies/shaft/q_f"].attrs.update(attrs)
        from flexmb.results.data import _seal
        _seal(path)                                       # sealed as written: as a buggy writer would leave it
    return path


class _h5:
    """An h5py file opened on a copy of ``data``."""

    def __init__(self, data: bytes, tmp_path: Path):
        self.path = tmp_path / ".copy.h5"
        self.path.write_bytes(data)

    def __enter__(self):
        self.f = h5py.File(self.path, "r")
        return self.f

    def __exit__(self, *exc):
        self.f.close()
        self.path.unlink()


DAMAGE = {"empty": "an empty file", "random": "not HDF5", "truncated": "truncated",
          "truncated_head": "not HDF5", "foreign": "another HDF5 file", "bit_flipped": "checksum does not match",
          "seal": "seal at its start intact", "wrong_rows": "one row per output time"}


@pytest.mark.parametrize("kind", list(DAMAGE))
def test_view_of_a_damaged_results_file_is_one_line_naming_it(kind, good_file, tmp_path, capsys):
    """``flexmb view`` (and Results.load) on an empty, random, truncated, foreign, bit-flipped or inconsistent
    results.h5: exit 2, one line naming the file, what was expected and what was found; no traceback."""
    path = _damaged(kind, good_file, tmp_path)
    with pytest.raises(ResultsError) as info:
        Results.load(path)
    assert str(info.value).startswith(f"{path}: expected ") and DAMAGE[kind] in str(info.value)
    assert "\n" not in str(info.value)
    code = cli.main(["view", str(path.parent)])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err and "internal error" not in err, err
    assert str(path) in err and DAMAGE[kind] in err


def test_no_flipped_bit_gives_wrong_data_or_hangs(good_file, tmp_path):
    """One bit flipped at each of 400 places spread over a results.h5 (every byte's bit 0-7 in turn): each
    load either refuses the file (ResultsError) or reads exactly the original; never different numbers or
    names, and never a hang (HDF5 loops forever on some damaged global heaps: the seal is checked before HDF5
    reads the file)."""
    ref = Results.load(_write(tmp_path / "ref.h5", good_file))
    step = max(1, len(good_file) // 400)
    outcomes = {"refused": 0, "same": 0}
    for k, pos in enumerate(range(0, len(good_file), step)):
        b = bytearray(good_file)
        b[pos] ^= 1 << (k % 8)
        path = _write(tmp_path / "flip.h5", bytes(b))
        try:
            back = Results.load(path)
        except ResultsError:
            outcomes["refused"] += 1
            continue
        _assert_identical(ref, back, where=pos)
        outcomes["same"] += 1
    assert outcomes["refused"] >= 390, outcomes        # all but flips in the seal's unused padding or magic


def test_a_file_of_an_earlier_version_without_seal_still_loads(tmp_path):
    """results.h5 written before the seal (no user block) loads as before."""
    import flexmb
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from test_results import assert_same, make_results
    res = make_results(20)
    with h5py.File(tmp_path / "results.h5", "w") as f:
        res._write_h5(f, h5py, flexmb.__version__)
    assert_same(res, Results.load(tmp_path / "results.h5"))


def _write(path: Path, data: bytes) -> Path:
    path.write_bytes(data)
    return path


def _assert_identical(a: Results, b: Results, *, where) -> None:
    assert a.summary() == b.summary(), where
    assert (a.name, a.description, a.scenario_yaml, a.status, a.message, a.warnings, a.extra) == \
        (b.name, b.description, b.scenario_yaml, b.status, b.message, b.warnings, b.extra), where
    np.testing.assert_array_equal(a.time, b.time)
    for group in ("bodies", "joints", "points", "forces", "constraints"):
        ga, gb = getattr(a, group), getattr(b, group)
        assert list(ga) == list(gb), (where, group)
        for name in ga:
            for key, va in vars(ga[name]).items():
                vb = getattr(gb[name], key)
                if isinstance(va, np.ndarray):
                    np.testing.assert_array_equal(va, vb, err_msg=f"{where}: {group}/{name}/{key}")
                elif key == "drawing" and va is not None:
                    for k in ("vertices", "faces", "normals", "colors", "shapes"):
                        np.testing.assert_array_equal(getattr(va, k), getattr(vb, k), err_msg=f"{where}: {k}")
                    assert va.size == vb.size
                elif key not in ("anchor", "anchors"):
                    assert va == vb, (where, group, name, key)
    if a.energy is not None:
        for k in a.energy:
            np.testing.assert_array_equal(a.energy[k], b.energy[k])


# ---------------------------------------------------------------------------- the fe_solid cache
def _solid(monkeypatch, cache: Path):
    from flexmb.description.spec import FESolid, Material, SolidMesh, SolidRegion
    from flexmb.shapes.fe_solid import SolidShapeSet
    monkeypatch.setenv("FLEXMB_CACHE", str(cache))
    E, nu, rho = 2.07e11, 0.3, 7700.0
    spec = FESolid(SolidMesh("box", (0.3, 0.02, 0.02), (4, 1, 1), bounds=((0, -0.01, -0.01), (0.3, 0.01, 0.01))),
                   supports=(SolidRegion((0, 0, 0), 0.0142),), modes=3)
    return lambda: SolidShapeSet(spec, None, Material(E, rho, E / (2 * (1 + nu))))


def _rewrite_npz(path: Path, change) -> None:
    with np.load(path, allow_pickle=False) as z:
        d = {k: z[k] for k in z.files}
    change(d)
    with open(path, "wb") as f:
        np.savez(f, **d)


@pytest.mark.parametrize("damage", ["truncated", "wrong_shape", "bit_flip", "empty"])
def test_a_damaged_cache_entry_is_rebuilt_and_said(tmp_path, monkeypatch, damage):
    """A cache entry cut short, of the wrong shape (a basis with a row less, as a buggy or foreign writer would
    leave, its checksum recomputed so that only the shape check can tell), with one flipped bit in its data, or
    empty: not loaded but rebuilt (the same basis bit for bit as the first build), the reason and the file in
    ``build_info['rebuilt']``, and the entry replaced (the next build loads it)."""
    from flexmb.shapes import fe_solid as solid_mod
    build = _solid(monkeypatch, tmp_path)
    first = build()
    entry = first.cache_file
    assert not first.from_cache and entry.is_file()
    if damage == "truncated":
        entry.write_bytes(entry.read_bytes()[:-200])
    elif damage == "empty":
        entry.write_bytes(b"")
    elif damage == "wrong_shape":
        def shorter(d):
            d["basis"] = d["basis"][:-1]
            fields = {k: v for k, v in d.items() if k != "digest"}
            d["digest"] = np.array(solid_mod._digest(fields))
        _rewrite_npz(entry, shorter)
    else:
        def flip(d):
            d["basis"] = d["basis"].copy()
            d["basis"].view(np.uint64).flat[7] ^= np.uint64(1 << 3)
        _rewrite_npz(entry, flip)
    second = build()
    assert not second.from_cache
    said = second.build_info.get("rebuilt", "")
    assert str(entry) in said and "rebuilt" in said, said
    assert {"wrong_shape": "shape", "bit_flip": "checksum"}.get(damage, "") in said
    np.testing.assert_array_equal(second.basis, first.basis)
    third = build()
    assert third.from_cache and "rebuilt" not in third.build_info


def test_a_run_says_it_rebuilt_a_damaged_cache_entry(tmp_path, monkeypatch, capsys):
    """``flexmb run`` (even --quiet) prints one note naming the body and the entry it rebuilt."""
    monkeypatch.setenv("FLEXMB_CACHE", str(tmp_path / "cache"))
    scen = str(REPO / "scenarios" / "solid_cantilever.yaml")
    args = ["run", scen, "--out", str(tmp_path / "run"), "--no-plots", "--no-animation", "--quiet",
            "--set", "solver.t_end=0.002 s"]
    assert cli.main(args) == 0
    assert capsys.readouterr().err == ""
    (entry,) = list((tmp_path / "cache").rglob("*.npz"))
    entry.write_bytes(entry.read_bytes()[:1000])
    assert cli.main(args) == 0
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("flexmb: note: body 'bar': the cache entry ") and str(entry) in err
    info = json.loads((tmp_path / "run" / "summary.json").read_text())["bodies_built"]["bar"]
    assert info["from_cache"] is False and "rebuilt" in info["rebuilt"]


# ============================================================================ 7. every file written aside
def test_a_failing_page_write_leaves_the_earlier_page(tmp_path, monkeypatch, closed_chain):
    """animation.html: a page that cannot be encoded (a lone surrogate, standing in for any failure while
    writing) leaves the earlier page as it was and no temporary file."""
    from flexmb.viz import animation
    path = tmp_path / "animation.html"
    animation.write_animation(closed_chain, path)
    before = path.read_bytes()
    monkeypatch.setattr(animation, "scene_page", lambda scene: "<!DOCTYPE html>" + "x" * 100_000 + "\ud800")
    with pytest.raises(UnicodeEncodeError):
        animation.write_animation(closed_chain, path)
    assert path.read_bytes() == before and [p.name for p in tmp_path.iterdir()] == ["animation.html"]


def test_a_failing_plot_write_leaves_the_earlier_plot(tmp_path, monkeypatch):
    """plots/*.png: a figure whose writing fails half-way (ENOSPC after some bytes) leaves the earlier file as it
    was and no temporary file."""
    import matplotlib.figure

    from flexmb.viz.plots import plot_results
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from test_results import make_results
    res = make_results(50)
    first = plot_results(res, tmp_path)
    before = {p.name: p.read_bytes() for p in first}

    def half_then_full(self, fname, **kw):
        data = b"\x89PNG\r\n\x1a\n" + b"\0" * 100
        if hasattr(fname, "write"):
            fname.write(data)
        else:
            Path(fname).write_bytes(data)
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", half_then_full)
    with pytest.raises(OSError, match="No space left"):
        plot_results(res, tmp_path)
    assert {p.name: p.read_bytes() for p in (tmp_path / "plots").iterdir()} == before


# --------------------------------------------------------------------------- the class: one way to write a file

_WRITES = re.compile(r"\.savefig\(|\.write_text\(|\.write_bytes\(|\.to_netcdf\(|np\.save[z]?\(|\.tofile\(|"
                     r"\bopen\([^)]*['\"][wax]b?\+?['\"]|h5py\.File\([^)]*['\"][wax]['\"]")


def test_every_file_the_package_writes_goes_through_atomic_write():
    """No module of flexmb writes a file but through ``flexmb.files.storage.atomic_write`` (a temporary name, renamed
    into place when complete): each line that writes (savefig, write_text, to_netcdf, numpy's save, open for
    writing, an h5py file opened for writing) is inside an ``atomic_write(...)`` call, or is one of the listed
    writes that are not files of a run (the null device; HDF5's in-memory image, which ``Results.save`` hands to
    atomic_write). A new writer that bypasses it fails here."""
    import flexmb
    root = Path(flexmb.__file__).parent
    allowed = {("viz/live.py", "os.devnull"), ("results.py", 'driver="core", backing_store=False')}
    bad = []
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root).as_posix()
        if rel == "files/storage.py":
            continue
        for no, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if not _WRITES.search(line) or "atomic_write(" in line:
                continue
            if any(rel == f and token in line for f, token in allowed):
                continue
            bad.append(f"flexmb/{rel}:{no}: {line.strip()}")
    assert not bad, "writes that bypass flexmb.files.storage.atomic_write:\n" + "\n".join(bad)
