"""Reading the files of other programs: only a regular file of bounded size, named in every error.

Every reader of :mod:`flexlv.io` and :meth:`flexlv.ascent.Ascent.from_csv` goes through
:func:`read_regular`: a folder, a FIFO, a device (``/dev/zero``) or a symlink to one is refused
before it is opened for reading (a FIFO is opened without blocking and checked again on the open
descriptor, so a file swapped for a FIFO in between cannot block), and no more than the limit is
ever read.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from flexlv._validate import regular_file

__all__ = ["as_path", "read_regular"]


def as_path(name: str, value) -> Path:
    """``Path(value)`` for a file name (``str`` or ``os.PathLike`` of ``str``).

    Raises
    ------
    TypeError
        ``value`` is not a file name (a number, ``None``, bytes...), naming ``name``.
    ValueError
        An empty name or one with a NUL character, naming ``name``.
    """
    if isinstance(value, (str, os.PathLike)):
        s = os.fspath(value)
        if isinstance(s, str):
            if not s:
                raise ValueError(f"{name}: an empty file name")
            if "\x00" in s:
                raise ValueError(f"{name} = {s!r}: a file name cannot hold a NUL character")
            return Path(s)
    raise TypeError(f"{name} must be a file name (str or os.PathLike), got {type(value).__name__}")


def read_regular(name: str, path: Path, max_bytes: int) -> bytes:
    """The bytes of the regular file ``path`` of at most ``max_bytes``.

    Raises
    ------
    ValueError
        Naming ``name`` and the file: it does not exist or cannot be read, is not a regular file
        (folder, FIFO, device), or is larger than ``max_bytes``.
    """
    regular_file(name, path, max_bytes)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as e:
        raise ValueError(f"{name}: {path}: cannot read it ({e.strerror})") from None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):  # swapped since the stat above
            raise ValueError(f"{name}: {path} is not a regular file (it was swapped since it was checked)")
        with os.fdopen(fd, "rb", closefd=False) as f:
            data = f.read(max_bytes + 1)
    except OSError as e:
        raise ValueError(f"{name}: {path}: cannot read it ({e.strerror})") from None
    finally:
        os.close(fd)
    if len(data) > max_bytes:
        raise ValueError(f"{name}: {path} is larger than allowed: at most {max_bytes} bytes")
    return data
