"""``flexmb view``: play a run in a meshcat server on this machine (loopback only by default).

The server is meshcat's own bridge (``meshcat.servers.zmqserver.ZMQWebSocketBridge``: ZMQ on 127.0.0.1
from port 6000, the web server from port 7000), started by this module's own entry point (``python -m
flexmb.viz.live --host ADDRESS``) rather than meshcat's, whose web server listens on every interface
(0.0.0.0 and [::]) while printing 127.0.0.1: here the web server listens on ``host`` only (127.0.0.1 unless
``flexmb view --host`` says otherwise, with a warning), and the ZMQ socket that accepts scene commands always
on 127.0.0.1. It runs as a child process so that it can be made to die with us: on Linux it gets
``PR_SET_PDEATHSIG`` (SIGTERM when this process dies, even by SIGKILL), and ``MeshcatServer.stop`` (also run at
exit) terminates it and waits.
``meshcat.Visualizer(zmq_url=...)`` connects to it; the scene's commands
(``flexmb.viz.scene.build_scene``) are sent in order. The server replays its scene tree to every
browser that connects, walking it in insertion order; the animation is stored under a key created
after all objects (``commands.ANIMATION_STORE``), so a browser that connects later still receives the
objects before the animation that drives them.
"""
from __future__ import annotations

import atexit
import os
import signal
import subprocess
import sys
import time

from .scene import Scene


def _die_with_parent() -> None:       # runs in the child between fork and exec (Linux only)
    try:
        import ctypes
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGTERM)   # PR_SET_PDEATHSIG
    except Exception:  # noqa: BLE001 - best effort; stop() and atexit still apply
        pass


LOOPBACK = "127.0.0.1"


class ServerError(RuntimeError):
    """The viewer's server could not start (e.g. ``--host`` an address of no interface of this machine)."""


class MeshcatServer:
    """A meshcat server child process whose web server listens on ``host`` (default 127.0.0.1) and whose
    ZMQ socket on 127.0.0.1. ``zmq_url``, ``web_url``; ``stop()`` ends it."""

    def __init__(self, *, host: str = LOOPBACK, timeout: float = 30.0):
        from pathlib import Path
        args = [sys.executable, "-u", "-m", "flexmb.viz.live", "--host", host]
        root = str(Path(__file__).resolve().parents[2])         # the directory holding flexmb/
        env = dict(os.environ)
        env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
        kwargs = {}
        if sys.platform.startswith("linux"):
            kwargs["preexec_fn"] = _die_with_parent
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                     stdin=subprocess.DEVNULL, env=env, **kwargs)
        atexit.register(self.stop)
        self.host = host
        self.zmq_url = self.web_url = None
        deadline = time.monotonic() + timeout
        while self.web_url is None:
            line = self.proc.stdout.readline().decode("utf-8", "replace").strip()
            if line.startswith("error="):
                self.stop()
                raise ServerError(line.split("=", 1)[1])
            if not line and self.proc.poll() is not None:
                raise ServerError(f"the meshcat server exited at start (code {self.proc.returncode})")
            if line.startswith("zmq_url="):
                self.zmq_url = line.split("=", 1)[1]
            elif line.startswith("web_url="):
                self.web_url = line.split("=", 1)[1]
            if time.monotonic() > deadline:
                self.stop()
                raise ServerError("the meshcat server did not report its URLs in time")

    @property
    def pid(self) -> int:
        return self.proc.pid

    def stop(self, timeout: float = 5.0) -> None:
        """Terminate the server and wait for it (kill after ``timeout`` s). Idempotent."""
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        if self.proc.stdout is not None:
            self.proc.stdout.close()


class _Raw:
    """A prepared meshcat command for ``ViewerWindow.send`` (which calls ``lower()``)."""

    def __init__(self, cmd: dict):
        self.cmd = cmd

    def lower(self) -> dict:
        return self.cmd


def send_scene(vis, scene: Scene) -> int:
    """Send every command of ``scene`` (objects, markers, then the animation) to the meshcat
    visualizer ``vis``; returns the number of commands sent."""
    cmds = list(scene.commands) + [scene.animation]
    for cmd in cmds:
        vis.window.send(_Raw(cmd))
    return len(cmds)


def serve(scene: Scene, *, host: str = LOOPBACK, out=None, stop_after: float | None = None) -> int:
    """Start a server whose web page is served on ``host`` (default 127.0.0.1: this machine only), print its
    URL to ``out`` (default stdout), play ``scene`` there and wait until Ctrl-C or SIGTERM (or ``stop_after``
    seconds); always stops the server. Returns 0, or 2 when the server cannot listen on ``host``."""
    import meshcat

    out = out if out is not None else sys.stdout
    if not _is_loopback(host):
        print(f"flexmb view: warning: the viewer listens on {host}: anyone who can reach this machine on its "
              "port can watch the run (the server takes scene commands on 127.0.0.1 only); omit --host to keep "
              "it to this machine", file=sys.stderr, flush=True)
    try:
        server = MeshcatServer(host=host)
    except ServerError as exc:
        print(f"flexmb view: --host {host}: expected an address this machine can listen on, got: {exc}",
              file=sys.stderr, flush=True)
        return 2
    try:
        # meshcat prints its own two lines ("You can open the visualizer ..." and the URL);
        # keep them off our output
        with open(os.devnull, "w") as devnull:
            saved, sys.stdout = sys.stdout, devnull
            try:
                vis = meshcat.Visualizer(zmq_url=server.zmq_url)
            finally:
                sys.stdout = saved
        send_scene(vis, scene)
        url = server.web_url
        print(f"flexmb view: {scene.name} at {url}", file=out, flush=True)
        print(f"  open it in a browser; a URL ending in #t=0.25 is not supported here (use the "
              f"player: Open Controls -> Animations); Ctrl-C stops the server", file=out,
              flush=True)
        t0 = time.monotonic()

        def on_term(signum, frame):     # `kill` / a service manager: stop like Ctrl-C
            raise KeyboardInterrupt

        previous = signal.signal(signal.SIGTERM, on_term)
        try:
            while stop_after is None or time.monotonic() - t0 < stop_after:
                time.sleep(0.2)
        except KeyboardInterrupt:
            pass
        finally:
            signal.signal(signal.SIGTERM, previous)
        try:
            vis.window.zmq_socket.close(linger=0)
        except Exception:  # noqa: BLE001 - closing a socket of a server that is going away
            pass
    finally:
        server.stop()
    print("flexmb view: server stopped", file=out, flush=True)
    return 0


def _is_loopback(host: str) -> bool:
    import ipaddress
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return host == "localhost"


def _url_host(host: str) -> str:
    """The host part of a URL for ``host`` (IPv6 in brackets; the unspecified address as this machine's
    loopback, where a browser here reaches it)."""
    import ipaddress
    try:
        ip = ipaddress.ip_address(host)
    except ValueError:
        return host
    if ip.is_unspecified:
        return LOOPBACK if ip.version == 4 else "[::1]"
    return f"[{ip}]" if ip.version == 6 else str(ip)


def _server_main(argv=None) -> int:
    """The child: meshcat's ZMQ-to-WebSocket bridge with its web server bound to ``--host`` only and its ZMQ
    socket to 127.0.0.1; prints ``zmq_url=``, ``web_url=`` (or ``error=``) and serves until terminated."""
    import argparse
    parser = argparse.ArgumentParser(prog="python -m flexmb.viz.live")
    parser.add_argument("--host", default=LOOPBACK)
    host = parser.parse_args(argv).host
    try:
        from meshcat.servers import zmqserver

        class Bridge(zmqserver.ZMQWebSocketBridge):
            def make_app(self):                 # meshcat's listen(port) binds every interface: bind one
                app = super().make_app()
                listen = app.listen
                app.listen = lambda port, **kw: listen(port, address=host, **kw)
                return app

        bridge = Bridge(host=LOOPBACK)          # ZMQ on loopback; the web server on `host` (make_app)
        web_url = f"http://{_url_host(host)}:{bridge.fileserver_port}/static/"
    except Exception as exc:  # noqa: BLE001 - reported to the parent in one line
        print(f"error={type(exc).__name__}: {' '.join(str(exc).split())}", flush=True)
        return 2
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={web_url}", flush=True)
    sys.stdout = open(os.devnull, "w")          # nobody reads the pipe any more: never block on it
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":
    sys.exit(_server_main())
