"""Opening a file a user named, safely: regular files only, a size cap, one clear line.

Every input file netmrac reads (scenario, graph, ROS params, bags) goes through
:func:`open_input_file` or :func:`read_input_text`; every file netmrac writes goes through
:func:`write_file` / :func:`write_with` / :func:`open_output` / :func:`create_new_file`, every
folder it makes through :func:`make_dir` (the writing rule is at the end of this module). What a user may name is anything: a FIFO
(which would block a plain ``open``), ``/dev/zero`` (endless), a directory, a symlink loop,
a name with a NUL byte, a file of gigabytes. Each of these ends in one :class:`ConfigError`
naming the file, never a hang, a traceback or an exhausted memory.
"""
from __future__ import annotations

import contextlib
import errno
import fcntl
import os
import secrets
import stat
from pathlib import Path
from typing import BinaryIO, Callable, TextIO

from netmrac.base.errors import ConfigError, quote

MAX_TEXT_BYTES = 1 << 20
"""Size cap (1 MiB) of a YAML input file: scenario, graph or ROS params (the shipped ones are
below 10 kB; a cap keeps a hostile file from costing minutes or gigabytes)."""

_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
          (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
          (stat.S_ISSOCK, "a socket"))


def file_kind(mode: int) -> str:
    """Words for the kind of file of an ``st_mode`` ("a regular file", "a FIFO (named pipe)")."""
    if stat.S_ISREG(mode):
        return "a regular file"
    for test, words in _KINDS:
        if test(mode):
            return words
    return "not a regular file"


def size_text(n: int) -> str:
    """``1048576`` -> ``"1 MiB"``; bytes, KiB, MiB or GiB."""
    for unit, size in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if n >= size:
            return f"{n / size:.4g} {unit}"
    return f"{n} bytes"


def path_exists(path: str | os.PathLike[str], *, file: bool = False) -> bool:
    """Whether ``path`` names something (a regular file with ``file``), False for any path
    the system refuses to look at: too long a name, a directory we may not search, a NUL
    byte. ``Path.exists()`` raises for those, and a user's path must never be a traceback;
    opening it with :func:`open_input_file` then names the reason in one line."""
    try:
        mode = os.stat(path).st_mode
    except (OSError, ValueError):
        return False
    return stat.S_ISREG(mode) if file else True


def _path_error(path: str, what: str, exc: OSError) -> ConfigError:
    """The one line for an ``os.stat``/``os.open`` failure on a user-given ``path``."""
    code = exc.errno
    if code == errno.ENOENT:
        return ConfigError(path, "", f"{what} file does not exist",
                           f"the path of an existing {what} file")
    if code == errno.ELOOP:
        problem = "is a symlink loop (too many levels of symbolic links)"
    elif code == errno.ENOTDIR:
        problem = "a part of the path is not a directory"
    elif code == errno.ENAMETOOLONG:
        problem = "the name is too long"
    elif code in (errno.EACCES, errno.EPERM):
        problem = "cannot be read (permission denied)"
    else:
        problem = f"cannot be read ({exc.strerror or type(exc).__name__})"
    return ConfigError(path, "", f"{what} file: {problem}", f"a readable {what} file")


def _check_name(path: str | os.PathLike[str], what: str) -> str:
    try:
        name = os.fspath(path)
    except TypeError:
        raise ConfigError(quote(path), "", f"is not a file name ({type(path).__name__})",
                          f"the path of a {what} file") from None
    if isinstance(name, bytes):
        name = os.fsdecode(name)
    if "\0" in name:
        raise ConfigError(quote(name), "", "the file name holds a NUL byte",
                          f"the path of a {what} file")
    if not name:
        raise ConfigError("''", "", "is an empty file name", f"the path of a {what} file")
    return name


def open_input_file(path: str | os.PathLike[str], what: str, *,
                    max_bytes: int | None = None) -> BinaryIO:
    """Open a user-given file for reading in binary mode, refusing anything but a regular file.

    The path is checked with ``os.stat`` before it is opened, and opened with ``O_NONBLOCK``
    (a FIFO swapped in between the two cannot block) and checked again with ``fstat``.

    Parameters
    ----------
    path : path
        The file the user named (symlinks are followed: a link to a regular file is fine).
    what : str
        What the file should be, for messages: ``"scenario"``, ``"graph"``, ``"bag"``.
    max_bytes : int, optional
        Refuse a larger file (no cap if omitted).

    Returns
    -------
    binary file
        Open for reading, positioned at 0; the caller closes it.

    Raises
    ------
    ConfigError
        One line: missing, a directory/FIFO/device/socket, a symlink loop, a NUL byte in the
        name, unreadable, or larger than ``max_bytes``.
    """
    name = _check_name(path, what)
    try:
        st = os.stat(name)
    except OSError as exc:
        raise _path_error(name, what, exc) from None
    _check_stat(name, what, st.st_mode, st.st_size, max_bytes)
    try:
        fd = os.open(name, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC | getattr(os, "O_NOCTTY", 0))
    except OSError as exc:
        raise _path_error(name, what, exc) from None
    try:
        st = os.fstat(fd)
        _check_stat(name, what, st.st_mode, st.st_size, max_bytes)
        flags = fcntl.fcntl(fd, fcntl.F_GETFL)
        fcntl.fcntl(fd, fcntl.F_SETFL, flags & ~os.O_NONBLOCK)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


def _check_stat(name: str, what: str, mode: int, size: int, max_bytes: int | None) -> None:
    if not stat.S_ISREG(mode):
        raise ConfigError(name, "", f"cannot be read as a {what} file: it is {file_kind(mode)}",
                          f"a regular {what} file")
    if max_bytes is not None and size > max_bytes:
        raise ConfigError(name, "", f"is {size_text(size)}, more than the {size_text(max_bytes)} "
                          f"cap for a {what} file", f"a {what} file of at most "
                          f"{size_text(max_bytes)}")


def read_input_bytes(path: str | os.PathLike[str], what: str, *,
                     max_bytes: int = MAX_TEXT_BYTES) -> bytes:
    """The content of a user-given regular file of at most ``max_bytes`` (see
    :func:`open_input_file`); a file that grows past the cap while read is refused too."""
    with open_input_file(path, what, max_bytes=max_bytes) as fh:
        try:
            data = fh.read(max_bytes + 1)
        except OSError as exc:
            raise _path_error(os.fspath(path), what, exc) from None
    if len(data) > max_bytes:
        _check_stat(os.fspath(path), what, stat.S_IFREG, len(data), max_bytes)
    return data


def read_input_text(path: str | os.PathLike[str], what: str, *,
                    max_bytes: int = MAX_TEXT_BYTES) -> str:
    """:func:`read_input_bytes` decoded as UTF-8 (a file that is not UTF-8 is one line)."""
    data = read_input_bytes(path, what, max_bytes=max_bytes)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(os.fspath(path), "", f"is not UTF-8 text (byte {exc.start})",
                          f"a UTF-8 {what} YAML file") from None


def _existing_ancestor(name: str, option: str, allowed: str) -> tuple[str, os.stat_result]:
    """The nearest existing path of ``name`` and its parents, with its ``stat``; one line for
    a symlink loop or an unreadable part of the path."""
    current = os.path.abspath(name)
    while True:
        try:
            return current, os.stat(current)
        except FileNotFoundError:
            parent = os.path.dirname(current)
            if parent == current:
                raise ConfigError(option, "", f"{quote(name, 160)}: no part of it exists", allowed) \
                    from None
            current = parent
        except OSError as exc:
            if exc.errno == errno.ENOTDIR:          # a file somewhere above: find which
                parent = os.path.dirname(current)
                if parent == current:
                    raise ConfigError(option, "", f"{quote(name, 160)}: not a directory path",
                                      allowed) from None
                current = parent
                continue
            raise ConfigError(option, "", f"{quote(name, 160)}: cannot be used "
                              f"({exc.strerror or type(exc).__name__})", allowed) from None


def check_output_dir(path: str | os.PathLike[str], option: str, *, own: bool = False) -> str:
    """Check, before anything runs, that ``path`` is a directory or can be made one.

    It may exist (a directory) or be missing below an existing, writable directory; a file, a
    device, a path through a file, an empty name or a NUL byte is one :class:`ConfigError`
    line naming ``option`` (``"--plot"``). ``own``: a folder netmrac makes inside an output
    folder (compose's ``params/``), which may not be a symbolic link either (the folder a user
    names may be one: that is the user's choice). Returns the name; nothing is created.
    """
    allowed = "a directory, or a new one inside an existing directory"
    name = _output_name(path, option, allowed)
    if own and os.path.islink(name):
        raise ConfigError(option, "", f"{quote(name, 160)} is a symbolic link; netmrac makes its "
                          "own folders and never writes through a link", "a real directory, "
                          "or no file of that name")
    where, st = _existing_ancestor(name, option, allowed)
    if not stat.S_ISDIR(st.st_mode):
        part = "it" if where == os.path.abspath(name) else where
        raise ConfigError(option, "", f"{quote(name, 160)}: {part} is {file_kind(st.st_mode)}, "
                          "not a directory", allowed)
    if not os.access(where, os.W_OK | os.X_OK):
        raise ConfigError(option, "", f"{quote(name, 160)}: {where} is not writable", allowed)
    return name


def check_output_file(path: str | os.PathLike[str], option: str, *,
                      make_parents: bool = False) -> str:
    """Check, before anything runs, that ``path`` can be written as a regular file.

    It may be an existing regular file (overwritten) or a new name in an existing directory
    (``make_parents``: or below one, the caller creating the folders); a device, a FIFO, a
    directory, a missing folder, a path through a file or a NUL byte is one
    :class:`ConfigError` line naming ``option`` (``"-o"``). Returns the name.
    """
    allowed = ("a regular file in an existing directory" if not make_parents
               else "a regular file (its folder is created if missing)")
    name = _output_name(path, option, allowed)
    if os.path.islink(name):
        raise ConfigError(option, "", f"{quote(name, 160)} is a symbolic link; netmrac replaces "
                          "the files it writes and never writes through a link",
                          "the path of the link's target, or a name that is not a link")
    try:
        st = os.stat(name)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        if exc.errno != errno.ENOTDIR:
            raise ConfigError(option, "", f"{quote(name, 160)}: cannot be written "
                              f"({exc.strerror or type(exc).__name__})", allowed) from None
        st = None
    if st is not None:
        if not stat.S_ISREG(st.st_mode):
            raise ConfigError(option, "", f"{quote(name, 160)} is {file_kind(st.st_mode)}, not a "
                              "regular file", allowed)
        return name
    folder = os.path.dirname(os.path.abspath(name))
    if not make_parents and not os.path.exists(folder) and not os.path.islink(folder):
        where, fst = _existing_ancestor(folder, option, allowed)
        if stat.S_ISDIR(fst.st_mode):
            raise ConfigError(option, "", f"cannot write file {quote(name, 160)}: its folder "
                              f"{quote(folder, 160)} does not exist", allowed)
    where, fst = _existing_ancestor(folder, option, allowed)
    if not stat.S_ISDIR(fst.st_mode):
        raise ConfigError(option, "", f"cannot write file {quote(name, 160)}: {where} is "
                          f"{file_kind(fst.st_mode)}, not a directory", allowed)
    if not os.access(where, os.W_OK | os.X_OK):
        raise ConfigError(option, "", f"cannot write file {quote(name, 160)}: {where} is not "
                          "writable", allowed)
    return name


def _output_name(path: str | os.PathLike[str], option: str, allowed: str) -> str:
    try:
        return _check_name(path, "output")
    except ConfigError as exc:
        raise ConfigError(option, "", f"{exc.source}: {exc.problem}", allowed) from None


# -- writing: the one rule for every file netmrac writes -----------------------------------------
#
# A file is never opened for writing by its name: it is created under a new temporary name in
# its folder (O_CREAT | O_EXCL | O_NOFOLLOW: a planted link or file at that name fails the
# create, nothing is followed), written, and renamed onto its name. Whatever stood there -- a
# symbolic link planted in an output folder, a hard link to someone's file, an older output --
# is replaced as a directory entry; its target is never written. A file that is streamed
# (a log, the bag's MCAP file) is created the same way first; one that is appended to must be
# a regular file with one link. A folder netmrac makes inside an output folder is a real
# directory (not a link to one). Names netmrac composes (``<prefix><kind>.png``) are one path
# component: a name or prefix that leaves the folder is refused. tests/test_architecture.py
# fails on any direct write elsewhere in the package.

_CREATE = os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC


def output_name(folder: str | os.PathLike[str], name: str, option: str = "name") -> Path:
    """``folder / name`` where ``name`` is one path component (no ``/``, not ``.`` or ``..``,
    no NUL, not empty); anything else is one :class:`ConfigError` line naming ``option``
    (e.g. ``"prefix"``): a name netmrac composes never leaves its folder."""
    text = name if isinstance(name, str) else str(name)
    problem = ("is empty" if not text else "holds a NUL byte" if "\0" in text
               else "holds a path separator '/', which would leave the folder" if os.sep in text
               or (os.altsep and os.altsep in text)
               else "names the folder itself or its parent" if text in (".", "..") else None)
    if problem:
        raise ConfigError(option, "", f"{quote(text)} {problem}",
                          "a plain file name (no '/', NUL, '.' or '..')")
    return Path(folder) / text


def make_dir(path: str | os.PathLike[str], *, user_named: bool = False,
             exist_ok: bool = True) -> Path:
    """Create the folder ``path`` and its missing parents; return it.

    A folder netmrac makes (``user_named`` False: a run folder, ``logs/``, ``params/``, a bag
    directory) that already exists must be a real directory: a symbolic link there raises
    ``OSError(ELOOP)`` and nothing is written through it. The folder a user named
    (``--plot DIR``, ``--out DIR``) may be a link to a directory, the user's choice.
    ``exist_ok=False`` raises FileExistsError for an existing one (a new run folder).
    """
    name = os.fspath(path)
    parent = os.path.dirname(os.path.abspath(name))
    if not os.path.isdir(parent):
        os.makedirs(parent, exist_ok=True)
    try:
        os.mkdir(name)
        return Path(name)
    except FileExistsError:
        if not exist_ok:
            raise
    st = os.lstat(name)
    if stat.S_ISLNK(st.st_mode) and not user_named:
        raise OSError(errno.ELOOP, "is a symbolic link, which netmrac does not write through",
                      name)
    if not os.path.isdir(name):
        raise NotADirectoryError(errno.ENOTDIR, "exists and is not a directory", name)
    return Path(name)


def _temporary_name(target: str) -> str:
    """A fresh hidden name beside ``target`` for a file or link to be renamed onto it."""
    folder, base = os.path.split(os.path.abspath(target))
    return os.path.join(folder, f".{base[:80]}.{secrets.token_hex(6)}.tmp")


def _rename_into_place(tmp: str, name: str) -> None:
    """``os.replace(tmp, name)``; if that fails the temporary is removed and the error raised."""
    try:
        os.replace(tmp, name)
    except BaseException:
        _discard(tmp)
        raise


def _discard(tmp: str) -> None:
    with contextlib.suppress(OSError):
        os.unlink(tmp)


def _new_temporary(target: str) -> tuple[int, str]:
    """A descriptor on a new, empty file beside ``target`` (created with O_EXCL|O_NOFOLLOW)."""
    for _ in range(64):
        tmp = _temporary_name(target)
        try:
            return os.open(tmp, _CREATE, 0o666), tmp
        except FileExistsError:
            continue
    raise FileExistsError(errno.EEXIST, "no free temporary name", target)


def _as_config_error(exc: OSError, name: str, option: str) -> ConfigError:
    return ConfigError(option, "", f"cannot write {quote(name, 160)}: "
                       f"{exc.strerror or type(exc).__name__}",
                       "a writable file in an existing folder")


def write_with(path: str | os.PathLike[str], fill: Callable[[BinaryIO], None], *,
               option: str | None = None) -> Path:
    """Write a file by ``fill(binary_file)`` under a new temporary name beside ``path``, then
    rename it onto ``path`` (see the rule above); return ``path``.

    ``option`` (``"-o"``, ``"--plot"``): an ``OSError`` becomes one :class:`ConfigError` line
    naming it; without, the ``OSError`` is raised (e.g. a full disk during a run, reported by
    the launcher). The temporary file is removed on any failure.
    """
    name = _check_name(path, "output")
    try:
        fd, tmp = _new_temporary(name)
        try:
            with os.fdopen(fd, "wb") as fh:
                fill(fh)
        except BaseException:
            _discard(tmp)
            raise
        _rename_into_place(tmp, name)
    except OSError as exc:
        if option is None:
            raise
        raise _as_config_error(exc, name, option) from None
    return Path(name)


def point_link(link: str | os.PathLike[str], target: str, *, option: str) -> Path | None:
    """Make ``link`` a symbolic link to ``target`` (relative text), by the rule above: a new
    temporary link beside it renamed over the name, so a link someone planted there is
    replaced (never followed; nothing it points to is touched). A real directory at the name
    is left alone and None returned (nothing of a user's is ever deleted); an ``OSError`` is
    one :class:`ConfigError` line naming ``option``."""
    name = _check_name(link, "output")
    if os.path.isdir(name) and not os.path.islink(name):
        return None
    try:
        tmp = _temporary_name(name)
        os.symlink(target, tmp)
        _rename_into_place(tmp, name)
    except OSError as exc:
        raise ConfigError(option, "", f"cannot make the link {quote(name, 160)}: "
                          f"{exc.strerror or type(exc).__name__}", "a writable folder") from None
    return Path(name)


def write_file(path: str | os.PathLike[str], data: str | bytes, *,
               option: str | None = None) -> Path:
    """Write ``data`` (text as UTF-8, or bytes) to ``path`` by :func:`write_with`."""
    payload = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    return write_with(path, lambda fh: fh.write(payload), option=option)


def create_new_file(path: str | os.PathLike[str]) -> BinaryIO:
    """A new regular file ``path`` open for writing, unbuffered (O_CREAT|O_EXCL|O_NOFOLLOW:
    it must not exist, a link there is not followed); for a file that is streamed and must
    never replace anything (the bag's MCAP file, a stop note)."""
    fd = os.open(_check_name(path, "output"), _CREATE, 0o666)
    return os.fdopen(fd, "wb", buffering=0)


def move_aside(path: str | os.PathLike[str], word: str = "attempt") -> Path:
    """Rename ``path`` (a file or a folder) to the first free ``<name>.<word>-<n>`` beside it
    and return the new path: an earlier recording is kept, byte for byte, never deleted."""
    name = os.path.abspath(_check_name(path, "output"))
    for n in range(1, 10_000):
        aside = f"{name}.{word}-{n}"
        if os.path.lexists(aside):
            continue
        try:
            os.rename(name, aside)      # a directory onto a non-empty one or a file: an error
        except (FileExistsError, IsADirectoryError, NotADirectoryError, OSError) as exc:
            if exc.errno in (errno.EEXIST, errno.ENOTEMPTY, errno.EISDIR, errno.ENOTDIR):
                continue                # taken meanwhile: the next name
            raise
        return Path(aside)
    raise FileExistsError(errno.EEXIST, f"no free name {name}.{word}-<n>", name)


def remove_own_file(path: str | os.PathLike[str]) -> None:
    """Remove a file netmrac wrote itself that holds no recorded data (the recorder's marker);
    only a regular file or a link is removed (a missing one is fine), never a directory."""
    name = _check_name(path, "output")
    try:
        mode = os.lstat(name).st_mode
    except FileNotFoundError:
        return
    if stat.S_ISREG(mode) or stat.S_ISLNK(mode):
        with contextlib.suppress(FileNotFoundError):
            os.unlink(name)


def open_output(path: str | os.PathLike[str], *, append: bool = False) -> TextIO:
    """A text file ``path`` open for writing, line-buffered, for a log.

    New (``append`` False): created beside and renamed into place as by :func:`write_with`,
    then written. ``append``: an existing file must be a regular file of this user with one
    link, opened without following a link (a missing one is created).
    """
    name = _check_name(path, "output")
    if not append:
        fd, tmp = _new_temporary(name)
        try:
            _rename_into_place(tmp, name)
        except BaseException:
            os.close(fd)
            raise
    else:
        try:
            fd = os.open(name, os.O_WRONLY | os.O_APPEND | os.O_NOFOLLOW | os.O_CLOEXEC)
        except FileNotFoundError:
            fd = os.open(name, _CREATE | os.O_APPEND, 0o666)
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode) or st.st_nlink != 1 or st.st_uid != os.geteuid():
            os.close(fd)
            raise OSError(errno.EPERM, "is not a regular file of this user with one link",
                          name)
    return os.fdopen(fd, "a", encoding="utf-8", buffering=1)


__all__ = ["MAX_TEXT_BYTES", "check_output_dir", "check_output_file", "create_new_file",
           "file_kind", "make_dir", "move_aside", "open_input_file", "open_output", "output_name",
           "read_input_bytes", "read_input_text", "remove_own_file", "size_text", "write_file",
           "write_with"]
