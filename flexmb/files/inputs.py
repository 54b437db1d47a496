"""Reading the files a scenario names (the scenario, its model files, mesh files): regular files only, of
a stated size at most, never blocking.

A scenario may name any path, and a path may be a FIFO (``open`` waits for a writer for ever), a device
(``/dev/zero`` reads for ever), a directory or a huge file. ``read_bytes`` opens without blocking, asks the
opened file what it is, refuses anything but a regular file, and reads at most its limit (plus one byte,
to see a file that grew past it), so that no input can hang the loader or fill the memory.

Limits (bytes):

- ``YAML_LIMIT`` = 4 MiB for scenario and model files (the shipped ones are below 10 kB; a YAML file of
  4 MiB parses in about a second and builds well under 200 MB);
- ``MESH_LIMIT`` = 256 MiB for mesh files (a gmsh file of a million tetrahedra is about 100 MB).

This module sits below the scenario layer (``flexmb.numerics.meshes`` uses it too) and raises ``InputFileError``,
whose message is one line without the path (the caller names the file and the key that gave it).
"""
from __future__ import annotations

import os
import stat

__all__ = ["YAML_LIMIT", "MESH_LIMIT", "InputFileError", "read_bytes", "check_regular", "describe_size"]

YAML_LIMIT = 4 * 1024 * 1024
"""Largest scenario or model file (bytes)."""

MESH_LIMIT = 256 * 1024 * 1024
"""Largest mesh file (bytes)."""


class InputFileError(Exception):
    """The file cannot be read as an input: not there, not a regular file, or too large. ``str()`` is
    one line (no path)."""


def describe_size(n: int) -> str:
    """``'4 MiB'``, ``'50.3 MiB'``, ``'812 bytes'``."""
    if n < 1024:
        return f"{n} bytes"
    for unit, f in (("GiB", 1024 ** 3), ("MiB", 1024 ** 2), ("KiB", 1024)):
        if n >= f:
            x = n / f
            return f"{x:.0f} {unit}" if x == int(x) else f"{x:.1f} {unit}"
    return f"{n} bytes"  # pragma: no cover


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISCHR(mode):
        return "a character device"
    if stat.S_ISBLK(mode):
        return "a block device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def _open(path: str, what: str) -> int:
    try:
        # O_NONBLOCK: opening a FIFO without a writer returns at once instead of waiting for one
        return os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as e:
        raise InputFileError(str(e.strerror or e)) from None


def _check_fd(fd: int, what: str, limit: int) -> int:
    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode):
        raise InputFileError(f"expected {what} (a regular file), got {_kind(st.st_mode)}")
    if st.st_size > limit:
        raise InputFileError(f"expected {what} of at most {describe_size(limit)}, got {describe_size(st.st_size)}")
    return st.st_size


def check_regular(path: str, what: str, limit: int) -> None:
    """Raise ``InputFileError`` unless ``path`` is a regular file of at most ``limit`` bytes (for files
    another library reads by name)."""
    fd = _open(path, what)
    try:
        _check_fd(fd, what, limit)
    finally:
        os.close(fd)


def read_bytes(path: str, what: str, limit: int) -> bytes:
    """The bytes of the regular file ``path``, at most ``limit`` of them.

    Parameters
    ----------
    path : str
        The file.
    what : str
        Its role in messages, with an article: ``'a scenario file'``, ``'a mesh file'``.
    limit : int
        The largest size accepted (bytes).

    Raises
    ------
    InputFileError
        Missing or unreadable, not a regular file (FIFO, device, directory, socket), or larger than
        ``limit`` (also one that grows past it while it is read).
    """
    fd = _open(path, what)
    try:
        _check_fd(fd, what, limit)
        os.set_blocking(fd, True)
        chunks, got = [], 0
        while True:
            try:
                b = os.read(fd, min(1 << 20, limit + 1 - got))
            except OSError as e:
                raise InputFileError(str(e.strerror or e)) from None
            if not b:
                break
            chunks.append(b)
            got += len(b)
            if got > limit:
                raise InputFileError(f"expected {what} of at most {describe_size(limit)}, got a file that "
                                     f"grew past it while it was read")
        return b"".join(chunks)
    finally:
        os.close(fd)
