"""Writing the files of a result: whole or not at all, never through a link.

A file is written as a temporary file in its folder and renamed over its name, so a reader
sees the old file or the new one, never half of one, and a symlink planted at the name is
replaced, not followed. :func:`point_link` makes a symlink the same way (``runs/latest``).
"""
from __future__ import annotations

import os
import secrets
from pathlib import Path

from netmrac.base.errors import ConfigError, quote


def _temporary(folder: Path, name: str) -> Path:
    return folder / f".{name}.{secrets.token_hex(6)}.tmp"


def write_bytes_replacing(path: str | os.PathLike[str], data: bytes, what: str) -> Path:
    """Write ``data`` to ``path`` (its folder created if missing) by temp file + rename.

    ``what`` names the caller in the one-line :class:`ConfigError` raised when it cannot be
    written (``"Scenario.save"``, ``"--out"``).
    """
    path = Path(path)
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        if path.is_dir() and not path.is_symlink():
            raise IsADirectoryError(21, "is a directory")
        tmp = _temporary(path.parent, path.name)
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC,
                     0o644)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
        tmp = None
    except OSError as exc:
        raise ConfigError(what, "", f"cannot write {quote(str(path), 160)}: "
                          f"{exc.strerror or exc}", "a writable file in a writable folder") \
            from None
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass
    return path


def write_text_replacing(path: str | os.PathLike[str], text: str, what: str) -> Path:
    """:func:`write_bytes_replacing` of ``text`` in UTF-8."""
    return write_bytes_replacing(path, text.encode("utf-8"), what)


def point_link(link: str | os.PathLike[str], target: str, what: str) -> Path | None:
    """Make ``link`` a symlink to ``target`` (relative text), replacing what is there.

    A temporary symlink renamed over ``link``: a link that someone planted at the name is
    replaced (never followed, nothing it points to is touched); a real directory at the name
    is left alone and None returned (nothing of a user's is ever deleted).
    """
    link = Path(link)
    if link.is_dir() and not link.is_symlink():
        return None
    tmp = _temporary(link.parent, link.name)
    try:
        os.symlink(target, tmp)
        os.replace(tmp, link)
    except OSError as exc:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise ConfigError(what, "", f"cannot make the link {quote(str(link), 160)}: "
                          f"{exc.strerror or exc}", "a writable folder") from None
    return link
