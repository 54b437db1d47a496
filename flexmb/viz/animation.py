"""``animation.html``: a self-contained meshcat page that plays a run's motion.

The page embeds meshcat's viewer JavaScript from the *installed* meshcat package
(``meshcat/viewer/dist/main.min.js``) and the scene of ``flexmb.viz.scene.build_scene`` as
msgpack-encoded meshcat commands (base64), decoded and handed to the viewer in order by a few
lines of script. Nothing is fetched: the page works offline from the file alone (``file://``).
(``meshcat.Visualizer.static_html`` is not used: it needs a running server, emits the animation
before the objects it animates and keeps every property update ever sent.)

What the page adds to meshcat's viewer:

- an information panel (top left): scenario name and description, the simulated time of the
  frame on screen, the slow-motion factor and what it was chosen from, the exaggeration of the
  deflections (and whether translations are exaggerated), the morph targets used and, when the
  shapes were reduced, the reconstruction error; the run's status if it did not complete;
- ``#t=0.25`` in the URL seeks to simulated time 0.25 s and pauses (repeatable screenshots;
  changing the hash seeks again); the space bar plays and pauses;
- meshcat's own player (Open Controls, top right: Animations -> play, pause, reset, time,
  timeScale) works as usual; its ``time`` is playback time (simulated time x slow motion).

Nothing of the run reaches the page as markup: every text (scenario name and description, the names of
bodies, joints, points, elements and coordinates in the panel's lines, notes, status) is HTML-escaped in the
markup and, in the script's data, JSON with ``<``, ``>``, ``&`` and the line separators written as ``\\uXXXX``
escapes (``script_json``), so no text can close the script element or open a tag; the meshcat commands are
base64. The page is written with ``flexmb.files.storage.atomic_write``.
"""
from __future__ import annotations

import base64
import html
import json
import time as _time
from dataclasses import dataclass
from pathlib import Path


from ..files.storage import atomic_write
from .scene import MAX_MORPH_TARGETS, Scene, build_scene

_SCRIPT_ESCAPES = {"<": "\\u003c", ">": "\\u003e", "&": "\\u0026", "\u2028": "\\u2028", "\u2029": "\\u2029"}


def script_json(data) -> str:
    """``data`` as JSON that is safe inside an HTML ``<script>`` element: ``<``, ``>``, ``&`` (and U+2028/2029)
    as ``\\uXXXX`` escapes, which JavaScript reads back as the same characters, so that no string can end
    the element (``</script>``) or start a comment or tag there."""
    text = json.dumps(data)
    for ch, esc in _SCRIPT_ESCAPES.items():
        text = text.replace(ch, esc)
    return text


@dataclass(frozen=True)
class AnimationInfo:
    """What ``write_animation`` wrote and chose."""
    path: Path
    size_bytes: int
    seconds: float                 # wall time to build and write the page
    frames: int
    slow_motion: float
    scale: float
    morph_targets: dict            # {body: number of morph targets}
    reduced: dict                  # {body: (rms error, max error)} for reduced bodies


def viewer_javascript() -> str:
    """The meshcat viewer bundle shipped with the installed meshcat package."""
    import importlib.util
    spec = importlib.util.find_spec("meshcat")      # located, not imported (that pulls in zmq)
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError("meshcat is not installed (pip install meshcat)")
    path = Path(list(spec.submodule_search_locations)[0]) / "viewer" / "dist" / "main.min.js"
    return path.read_text(encoding="utf-8")


def encode_command(cmd: dict) -> str:
    """One meshcat command as base64 msgpack (the viewer's wire format)."""
    import umsgpack
    return base64.b64encode(umsgpack.packb(cmd)).decode("ascii")


def _fmt(x: float, digits: int = 3) -> str:
    """``digits`` significant digits, without an exponent from 1e-3 to 1e6 (1000, not 1e+03)."""
    if x != 0 and 1e-3 <= abs(x) < 1e6:
        return f"{float(f'{x:.{digits}g}'):.10g}"
    return f"{x:.{digits}g}"


def describe(scene: Scene) -> dict:
    """The facts the page shows, as plain strings and numbers (also used by ``flexmb view``)."""
    lines = []
    f, what = scene.fastest
    if scene.slow_motion > 1:
        lines.append(f"slow motion {_fmt(scene.slow_motion)}x: 1 s on screen = "
                     f"{_fmt(1e3 / scene.slow_motion)} ms simulated"
                     + (f" (fastest motion: {what}, {_fmt(f)} Hz)" if f > 0 else ""))
    else:
        lines.append("real time" + (f" (fastest motion: {what}, {_fmt(f)} Hz)" if f > 0 else ""))
    defl = [b for b in scene.bodies if b.max_deflection > 0]
    if defl:
        worst = max(defl, key=lambda b: b.max_deflection / max(b.length, 1e-300))
        lines.append(f"deflections x{_fmt(scene.scale)} (largest {_fmt(worst.max_deflection * 1e3)}"
                     f" mm on '{worst.name}' drawn as {_fmt(worst.max_deflection * scene.scale * 1e3)}"
                     f" mm)")
    else:
        lines.append("no elastic deflection")
    lines.append("translations of the frames x" + _fmt(scene.translation_scale)
                 if scene.translation_scale != 1 else "translations and rotations at true scale")
    for b in scene.bodies:
        if not len(b.targets):
            continue
        if b.reduced:
            lines.append(f"'{b.name}': {len(b.coordinates)} moving coordinates reduced to "
                         f"{len(b.targets)} dominant shapes (POD), error "
                         f"{b.rms_error * 100:.2g} % RMS, {b.max_error * 100:.2g} % max")
        else:
            lines.append(f"'{b.name}': {len(b.targets)} morph targets = its shapes "
                         f"{', '.join(b.coordinates)} (exact)")
    lines.append(f"{scene.n_frames} keyframes (every {scene.stride} output samples), "
                 f"playback {_fmt(scene.duration)} s")
    lines.extend(scene.notes)
    if scene.status != "complete":
        lines.append(f"run status: {scene.status} (partial results)")
    return {"name": scene.name, "description": scene.description, "lines": lines,
            "slow": scene.slow_motion, "t0": float(scene.times[0]),
            "t_last": float(scene.times[-1]), "t_end": scene.t_end}


_STYLE = """
body { margin: 0; }
#meshcat-pane { width: 100vw; height: 100vh; overflow: hidden; }
#flexmb-info { position: absolute; left: 8px; top: 8px; max-width: 36em; padding: 6px 9px;
  background: rgba(255, 255, 255, 0.78); border-radius: 4px; color: #111;
  font: 12px/1.4 sans-serif; pointer-events: none; }
#flexmb-info h1 { font-size: 15px; margin: 0 0 2px 0; }
#flexmb-info .t { font: bold 14px monospace; margin: 3px 0; }
#flexmb-info ul { margin: 2px 0 0 0; padding-left: 1.2em; }
#flexmb-info .hint { color: #444; margin-top: 3px; }
#flexmb-info.brief ul, #flexmb-info.brief .desc, #flexmb-info.brief .hint { display: none; }
"""

_SCRIPT = """
(function () {
  var info = FLEXMB_INFO;
  var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
  window.viewer = viewer;
  for (var i = 0; i < FLEXMB_COMMANDS.length; i++) {
    var s = atob(FLEXMB_COMMANDS[i]);
    var bytes = new Uint8Array(s.length);
    for (var k = 0; k < s.length; k++) bytes[k] = s.charCodeAt(k);
    viewer.handle_command_bytearray(bytes);
  }
  var anim = viewer.animator;
  var clock = document.getElementById("flexmb-time");
  function simTime() {
    var a = anim.actions.length ? anim.actions[0].time : 0;
    return info.t0 + a / info.slow;
  }
  function seekFromHash() {
    var m = /(?:^#|&)t=([-+0-9.eE]+)/.exec(window.location.hash);
    if (!m) return false;
    var t = Math.min(Math.max(parseFloat(m[1]), info.t0), info.t_last);
    anim.pause();
    anim.seek((t - info.t0) * info.slow);
    anim.display_progress((t - info.t0) * info.slow);
    viewer.set_dirty();
    return true;
  }
  function tick() {
    clock.textContent = "t = " + simTime().toFixed(5) + " s of " + info.t_last.toPrecision(4)
      + " s simulated" + (anim.playing ? "" : " (paused)");
    window.requestAnimationFrame(tick);
  }
  seekFromHash();
  window.addEventListener("hashchange", seekFromHash);
  window.addEventListener("keydown", function (e) {
    if (e.code === "Space") { if (anim.playing) anim.pause(); else anim.play(); e.preventDefault(); }
    if (e.code === "KeyI") document.getElementById("flexmb-info").classList.toggle("brief");
  });
  window.flexmbSimTime = simTime;
  tick();
})();
"""


def scene_page(scene: Scene) -> str:
    """The HTML text of ``animation.html`` for ``scene``."""
    facts = describe(scene)
    items = "".join(f"<li>{html.escape(line)}</li>" for line in facts["lines"])
    desc = html.escape(facts["description"])
    js = viewer_javascript().replace("</script", "<\\/script")
    commands = [encode_command(c) for c in scene.commands] + [encode_command(scene.animation)]
    data = (f"var FLEXMB_INFO = {script_json(facts)};\n"
            f"var FLEXMB_COMMANDS = [\n" + ",\n".join(f'"{c}"' for c in commands) + "];\n")
    name = html.escape(scene.name or "flexmb run")
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{name} - flexmb animation</title>
<style>{_STYLE}</style>
</head>
<body>
<div id="meshcat-pane"></div>
<div id="flexmb-info">
<h1>{name}</h1>
{f'<div class="desc">{desc}</div>' if desc else ''}
<div class="t" id="flexmb-time">t = {facts['t0']:.5f} s</div>
<ul>{items}</ul>
<div class="hint">space: play/pause; i: fold this panel; URL #t=0.25 seeks to t = 0.25 s; drag to
orbit, scroll to zoom; player: Open Controls (top right) &rarr; Animations</div>
</div>
<script>
{js}
</script>
<script>
{data}{_SCRIPT}</script>
</body>
</html>
"""


def write_animation(results, path, *, scale: float | None = None,
                    slow_motion: float | None = None) -> AnimationInfo:
    """Write ``animation.html`` for ``results`` at ``path`` (directory created if missing).

    ``scale`` (elastic exaggeration) and ``slow_motion`` (playback seconds per simulated second)
    default to automatic choices (``flexmb.viz.scene``). Returns what was written and chosen.
    """
    t0 = _time.perf_counter()
    scene = build_scene(results, scale=scale, slow_motion=slow_motion)
    page = scene_page(scene)
    path = atomic_write(path, lambda f: f.write(page), mode="w")
    return AnimationInfo(
        path=path, size_bytes=path.stat().st_size, seconds=_time.perf_counter() - t0,
        frames=scene.n_frames, slow_motion=scene.slow_motion, scale=scene.scale,
        morph_targets={b.name: int(len(b.targets)) for b in scene.bodies},
        reduced={b.name: (b.rms_error, b.max_error) for b in scene.bodies if b.reduced})


__all__ = ["AnimationInfo", "MAX_MORPH_TARGETS", "scene_page", "script_json", "write_animation"]
