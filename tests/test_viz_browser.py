"""``animation.html`` in a real browser: headless Chromium opens the page from file:// with every
host name unresolvable (so nothing can be fetched), at two simulated times given in the URL
(``#t=...`` seeks and pauses), and the screenshots must show the shaft (its copper colour, which
neither meshcat's blue background nor the grey markers have) where the camera puts it, and show
it moved between the two times.

Needs Chromium (Debian package ``chromium``; ``.ci/run`` installs it). Skipped, saying so, only
where no Chromium executable is found.
"""
from __future__ import annotations

import shutil
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from flexmb import cli

REPO = Path(__file__).resolve().parents[1]
WIDTH, HEIGHT = 1000, 700


def chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        path = shutil.which(name)
        if path:
            return path
    return None


def screenshot(browser: str, page: Path, fragment: str, out: Path, profile: Path) -> np.ndarray:
    from PIL import Image
    args = [browser, "--headless=new", "--no-sandbox", "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader", "--disable-background-networking",
            "--disable-component-update", "--no-first-run", "--disable-sync",
            "--host-resolver-rules=MAP * ~NOTFOUND",            # offline: no name resolves
            f"--user-data-dir={profile}", f"--screenshot={out}",
            f"--window-size={WIDTH},{HEIGHT}", page.resolve().as_uri() + fragment]
    proc = subprocess.run(args, capture_output=True, text=True, timeout=120)
    assert out.is_file(), f"no screenshot (exit {proc.returncode}): {proc.stderr[-2000:]}"
    return np.asarray(Image.open(out).convert("RGB"), dtype=int)


def copper(img: np.ndarray) -> np.ndarray:
    """Mask of the shaft's pixels: red well above blue (the background is blue, markers grey,
    the info panel near-white/black)."""
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (r - b > 70) & (r > 120) & (g > 40)


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "shaft_base"
    code = cli.main(["run", str(REPO / "scenarios" / "shaft_base.yaml"), "--out", str(out),
                     "--set", "solver.t_end=0.03 s", "--no-plots", "--quiet"])
    assert code == 0
    return out / "animation.html"


def test_shaft_is_drawn_and_moves(page, tmp_path):
    browser = chromium()
    if browser is None:
        pytest.skip("no Chromium executable found (chromium, chromium-browser, google-chrome); "
                    "install Debian's 'chromium' package (apt-get install -y chromium) to run "
                    "the browser test — .ci/run installs it")
    t0 = time.perf_counter()
    a = screenshot(browser, page, "#t=0.004", tmp_path / "a.png", tmp_path / "profile-a")
    b = screenshot(browser, page, "#t=0.016", tmp_path / "b.png", tmp_path / "profile-b")
    elapsed = time.perf_counter() - t0
    assert a.shape == b.shape == (HEIGHT, WIDTH, 3)
    # the expected region: the camera looks at the scene centre from the front left, the 1 m
    # shaft spans most of the width around the middle; the info panel (top left) and meshcat's
    # controls (top right) are outside it
    region = (slice(250, 600), slice(100, 950))
    ma, mb = copper(a), copper(b)
    assert ma[region].sum() > 2000 and mb[region].sum() > 2000, "shaft not drawn"
    outside = ma.sum() - ma[region].sum()
    assert outside < 0.02 * ma.sum(), "shaft drawn outside the expected region"
    # both ends (the supports) are in the left and right thirds of the region
    cols = np.nonzero(ma[region].any(axis=0))[0]
    assert cols.min() < 200 and cols.max() > 650
    # it moved: the copper pixels differ by many pixels between the two times
    moved = (ma ^ mb)[region].sum()
    assert moved > 0.2 * min(ma[region].sum(), mb[region].sum()), f"only {moved} pixels changed"
    # the page states the simulated time it was sought to (rendered text is not checked here;
    # the seek itself shows in the pixels)
    assert elapsed < 60
