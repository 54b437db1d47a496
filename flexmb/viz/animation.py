"""``animation.html``: in this release an honest placeholder page, not an animation.

The 3-D animation of the deformed bodies (a self-contained meshcat page) is planned for a later
release. Until then the page names the run, says so, and points at the plots and ``results.h5``.
It is self-contained: no script, no style sheet, no font or image fetched from the network; the
only links are relative ones to files next to it.
"""
from __future__ import annotations

import html
from pathlib import Path


def write_animation_placeholder(results, path, *, plot_files=None) -> Path:
    """Write the placeholder ``animation.html`` for ``results`` at ``path``.

    Parameters
    ----------
    results : flexmb.Results
    path : path-like
        The HTML file to write (its directory is created if missing).
    plot_files : iterable of str, optional
        Plot file names relative to the page's directory (e.g. ``'plots/shaft_bending.png'``)
        to link to; by default the ``plots/*.png`` found next to ``path``.

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if plot_files is None:
        plot_files = sorted(f"plots/{p.name}" for p in (path.parent / "plots").glob("*.png"))
    plot_files = list(plot_files)
    name = html.escape(results.name or "flexmb run")
    desc = html.escape(results.description)
    if plot_files:
        items = "\n".join(f'      <li><a href="{html.escape(f)}">{html.escape(f)}</a></li>'
                          for f in plot_files)
        plots_html = f"    <p>Time histories of the elastic coordinates and joint rates:</p>\n" \
                     f"    <ul>\n{items}\n    </ul>\n"
    else:
        plots_html = "    <p>No plots were written for this run " \
                     "(run without <code>--no-plots</code> to get them).</p>\n"
    page = f"""<!DOCTYPE html>
<html lang="en">
<head>
  <meta charset="utf-8">
  <title>{name} - flexmb</title>
</head>
<body style="font-family: sans-serif; max-width: 48em; margin: 2em auto; line-height: 1.5;">
  <h1>{name}</h1>
  {f'<p><em>{desc}</em></p>' if desc else ''}
  <p><strong>No animation yet.</strong> The 3-D animation of the deformed bodies is planned for a
  later release of flexmb; this page is a placeholder and shows nothing moving.</p>
  <p>Run status: {html.escape(results.status)}; simulated time reached:
  {results.time_reached:.6g} s of {results.t_end:.6g} s requested.</p>
{plots_html}  <p>The full results (time, elastic coordinates <code>q_f</code>, reference frames,
  joint coordinates) are in <a href="results.h5"><code>results.h5</code></a> (HDF5), readable with
  <code>flexmb.Results.load("results.h5")</code> or h5py; <code>summary.json</code> holds the
  largest elastic amplitudes.</p>
</body>
</html>
"""
    path.write_text(page, encoding="utf-8")
    return path
