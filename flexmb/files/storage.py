"""Files flexmb writes and reads: one way to write a file, one way to say what is wrong with one.

- ``atomic_write(path, write)``: every file flexmb writes (``results.h5``, ``summary.json``, the plots,
  ``animation.html``, the solid bodies' cache) is written under a temporary name in its own folder, flushed to
  disk and renamed into place with ``os.replace`` only once complete; on any error (a full disk, Ctrl-C, a
  bug) the temporary file is removed and a file already at ``path`` stays as it was. A reader therefore
  never sees a half-written file under a final name.
- ``FileError`` (and ``ResultsError`` for a results file that cannot be read): a file problem as one line,
  ``FILE: expected ..., got ...``; the command line maps it to exit code 2 like any other bad input.
- ``check_writable(folder)``: a write probe (a file created and removed, which a read-only file system
  refuses even to root, where ``os.access`` says yes) and the free space there, before a run spends its time.
- ``plain_name(name)``: the names flexmb turns into HDF5 groups or file names must be plain (no ``/``, not
  ``.`` or ``..``, no NUL): nothing can land outside its group or folder.

Layering: this module imports nothing of flexmb but ``errors``, so every layer may use it.
"""
from __future__ import annotations

import errno
import os
import shutil
import tempfile
from pathlib import Path

from ..errors import FlexmbError


class FileError(FlexmbError):
    """A file or folder flexmb cannot use, as one line naming it: ``PATH: expected ..., got ...``.

    ``path`` is the file or folder concerned."""

    def __init__(self, path, message: str):
        self.path = Path(path) if path is not None else None
        super().__init__(f"{path}: {message}" if path is not None else message)


class ResultsError(FileError):
    """A results file (``results.h5``) that is missing, not HDF5, truncated, damaged or not flexmb's."""


class WriteFailed(FileError):
    """A file or folder that could not be written (a full disk, a read-only file system, no permission);
    ``reason`` says why in words. Nothing of the failed write is left behind."""

    def __init__(self, path, reason: str):
        self.reason = reason
        super().__init__(path, f"expected to write it, got '{reason}'")


def os_reason(exc: BaseException) -> str:
    """The reason of an ``OSError`` in words ('No space left on device'), without the file name, which the
    caller puts first. h5py's errors carry the C library's text; their errno, when they have one, wins."""
    code = getattr(exc, "errno", None)
    if isinstance(code, int) and code in errno.errorcode:
        return os.strerror(code)
    text = " ".join(str(exc).split())
    for code in (errno.ENOSPC, errno.EROFS, errno.EACCES, errno.EDQUOT):
        if os.strerror(code).lower() in text.lower() or f"errno = {code}," in text:
            return os.strerror(code)
    return text or type(exc).__name__


def default_file_mode() -> int:
    """0666 less the process umask: the mode ``open()`` would give a new file."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def atomic_write(path, write, *, mode: str = "wb") -> Path:
    """Write the file ``path`` through ``write`` all or nothing.

    Parameters
    ----------
    path : path-like
        The final name; its folder is created if missing.
    write : callable
        ``write(f)`` gets the open temporary file (``mode`` 'wb' or 'w', UTF-8), or with ``mode='path'`` the
        temporary file's path (for writers that open the file themselves, as h5py and matplotlib do).
    mode : {'wb', 'w', 'path'}

    Returns
    -------
    Path
        ``path``. The temporary file (``.<name>.XXXX.tmp`` beside it) is flushed to disk before the rename;
        on any exception, ``KeyboardInterrupt`` included, it is removed and the exception propagates.
    """
    if mode not in ("wb", "w", "path"):
        raise ValueError(f"atomic_write: mode expected 'wb', 'w' or 'path', got {mode!r}")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    tmp = Path(tmp_name)
    try:
        os.close(fd)
        os.chmod(tmp, default_file_mode())    # mkstemp makes 0600; an output is a normal file
        if mode == "path":
            write(tmp)
        else:
            with open(tmp, mode, **({"encoding": "utf-8"} if mode == "w" else {})) as f:
                write(f)
        with open(tmp, "rb") as fh:            # the data reaches the disk before the rename
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def plain_name(name, what: str = "name") -> str:
    """``name`` if it can be one HDF5 group or one file name (a non-empty string without '/' or NUL, not '.' or
    '..'); else ``ValueError`` naming it (defence in depth: the scenario loader refuses such names first)."""
    if not isinstance(name, str) or not name or name in (".", "..") or "/" in name or "\0" in name:
        raise ValueError(f"{what}: expected a plain name (no '/', not '.' or '..', no NUL), got {name!r}")
    return name


def existing_ancestor(path) -> Path:
    """The nearest folder of ``path`` (itself included) that exists."""
    p = Path(os.path.abspath(path))
    while not p.exists() and p != p.parent:
        p = p.parent
    return p


def free_bytes(path) -> int | None:
    """Bytes free for this process on the file system holding ``path`` (or its nearest existing folder); None
    if it cannot be told."""
    try:
        return int(shutil.disk_usage(existing_ancestor(path)).free)
    except OSError:
        return None


def check_writable(folder, *, need_bytes: float | None = None, what: str = "the run's outputs") -> Path:
    """Refuse (``FileError``) a folder flexmb could not write ``what`` into, before any work is done.

    The probe creates and removes a file in ``folder`` if it exists, else in its nearest existing parent (where
    it would be created): a read-only file system or a missing permission shows there, even for root. With
    ``need_bytes``, also refuse when the file system has clearly less free space than that.

    Returns the folder probed.
    """
    folder = Path(folder)
    where = existing_ancestor(folder)
    if not where.is_dir():
        raise FileError(folder, f"expected a folder to write {what} into, got a file at {where}")
    try:
        fd, probe = tempfile.mkstemp(prefix=".flexmb-write-probe-", dir=where)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise FileError(folder, f"expected a folder flexmb can write {what} into, got '{os_reason(exc)}' "
                                f"writing in {where}; choose another --out") from None
    if need_bytes:
        free = free_bytes(where)
        if free is not None and free < need_bytes:
            raise FileError(folder, f"expected about {_size(need_bytes)} free for {what}, got {_size(free)} free "
                                    f"on the file system of {where}; free space or choose another --out")
    return where


def _size(n: float) -> str:
    n = float(n)
    for unit, scale in (("GB", 2 ** 30), ("MB", 2 ** 20), ("kB", 2 ** 10)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n:.0f} bytes"


def rescue_folders() -> list[Path]:
    """Where results that could not be written where asked are kept instead, in order of preference: the
    temporary folder (``$TMPDIR``, ...), the home folder, the working folder."""
    out = [Path(tempfile.gettempdir())]
    home = os.path.expanduser("~")
    if home and home != "~":
        out.append(Path(home))
    out.append(Path.cwd())
    seen, unique = set(), []
    for p in out:
        key = os.path.abspath(p)
        if key not in seen:
            seen.add(key)
            unique.append(p)
    return unique
