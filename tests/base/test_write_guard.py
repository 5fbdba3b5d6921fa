"""Class guard: every file netmrac writes goes through one helper (netmrac.base.files).

Nothing is written through a link planted in an output folder (docs/security.md, "Files
netmrac writes"): a file is created under a new temporary name (O_CREAT | O_EXCL |
O_NOFOLLOW) and renamed into place, a streamed file is created new, a folder netmrac makes
is a real directory. That rule lives in ``netmrac/base/files.py`` only; this test reads
every module of the package (the symlinked ``netmrac/agent``, ``leader`` and ``graph``
folders included) and fails on any other way to write, create, rename or delete a file:
``open(..., "w"/"a"/"x"/"+")``, ``os.fdopen`` for writing, ``Path.write_text`` /
``write_bytes`` / ``mkdir`` / ``touch`` / ``unlink`` / ``rename`` / ``replace`` /
``symlink_to``, ``savefig``, ``os.open`` with a writing flag, ``os.mkdir`` / ``makedirs`` /
``rename`` / ``replace`` / ``remove`` / ``unlink`` / ``link`` / ``symlink`` / ``truncate``,
``shutil`` copies and moves, ``tempfile.mkstemp``, ``json.dump`` / ``yaml.dump`` /
``pickle.dump`` / ``numpy.save*`` into a stream, ``to_csv``. A new writer uses
``write_file`` / ``write_with`` / ``open_output`` / ``create_new_file`` / ``make_dir``.
"""
from __future__ import annotations

import ast
import os
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "netmrac"
HELPER = "base/files.py"

ALLOWED = {
    # the domain locks: their own O_NOFOLLOW / O_EXCL / fstat rules on a shared directory
    # (docs/reliability.md, "the domain lock directory"), with fcntl locks on the descriptor
    ("launch/domains.py", "os.open"): "lock files",
    ("launch/domains.py", "os.mkdir"): "the lock directory, mode 0700, lstat-checked",
    ("launch/domains.py", "mkdir"): "the lock directory's parent (/tmp)",
    ("launch/domains.py", "os.ftruncate"): "its own lock file, held (fcntl) and fstat-checked",
    # removes the empty run folder it has just made (rmdir cannot remove a file)
    ("launch/run.py", "rmdir"): "its own empty run folder",
    # Fast DDS shared-memory files in /dev/shm that appeared during a run and nobody uses
    ("launch/supervisor.py", "os.unlink"): "Fast DDS /dev/shm leftovers",
}

WRITE_MODES = set("wax+")
PATH_METHODS = {"write_text", "write_bytes", "mkdir", "touch", "unlink", "rmdir", "rename",
                "symlink_to", "hardlink_to", "link_to", "savefig", "to_csv", "to_parquet",
                "tofile"}
MODULE_CALLS = {
    "os": {"mkdir", "makedirs", "rename", "renames", "replace", "remove", "unlink", "rmdir",
           "removedirs", "link", "symlink", "truncate", "ftruncate", "mkfifo", "mknod"},
    "shutil": {"copy", "copy2", "copyfile", "copytree", "move", "rmtree", "copyfileobj"},
    "tempfile": {"mkstemp", "NamedTemporaryFile", "TemporaryFile", "SpooledTemporaryFile"},
    "np": {"save", "savez", "savez_compressed", "savetxt"},
    "numpy": {"save", "savez", "savez_compressed", "savetxt"},
    "pickle": {"dump"},
    "json": {"dump"},
}
WRITE_FLAGS = {"O_WRONLY", "O_RDWR", "O_CREAT", "O_APPEND", "O_TRUNC"}


def _modules() -> dict[str, Path]:
    found = {}
    for directory, _, files in os.walk(PACKAGE, followlinks=True):
        for name in files:
            if name.endswith(".py"):
                path = Path(directory) / name
                found[path.relative_to(PACKAGE).as_posix()] = path
    return found


def _mode(call: ast.Call, position: int) -> str | None:
    """The literal mode argument of an open-like call ('r' if absent, None if not literal)."""
    node = call.args[position] if len(call.args) > position else next(
        (k.value for k in call.keywords if k.arg == "mode"), None)
    if node is None:
        return "r"
    return node.value if isinstance(node, ast.Constant) and isinstance(node.value, str) else None


def _writes(call: ast.Call) -> str | None:
    """The name of the writing operation ``call`` is, or None."""
    func = call.func
    if isinstance(func, ast.Name):
        if func.id == "open":
            mode = _mode(call, 1)
            return "open" if mode is None or WRITE_MODES & set(mode) else None
        return None
    if not isinstance(func, ast.Attribute):
        return None
    owner = func.value.id if isinstance(func.value, ast.Name) else None
    attr = func.attr
    if owner == "os" and attr == "open":
        flags = {n.attr if isinstance(n, ast.Attribute) else n.id
                 for arg in call.args[1:2] for n in ast.walk(arg)
                 if isinstance(n, (ast.Attribute, ast.Name))}
        return "os.open" if flags & WRITE_FLAGS or not call.args[1:2] else None
    if owner in ("os", "io") and attr in ("fdopen", "open"):
        mode = _mode(call, 1)
        return f"{owner}.{attr}" if mode is None or WRITE_MODES & set(mode) else None
    if owner in MODULE_CALLS and attr in MODULE_CALLS[owner]:
        return f"{owner}.{attr}"
    if owner == "yaml" and attr in ("dump", "safe_dump", "dump_all", "safe_dump_all"):
        into_stream = len(call.args) > 1 or any(k.arg == "stream" for k in call.keywords)
        return f"yaml.{attr}" if into_stream else None
    if attr in PATH_METHODS:
        return attr
    if attr == "replace" and len(call.args) == 1 and not call.keywords:   # Path.replace
        return "replace"
    return None


def _inside_write_with(tree: ast.AST) -> set[int]:
    """Calls inside a lambda handed to ``write_with`` (``write_with(path, lambda fh:
    fig.savefig(fh, ...))``): they write into the helper's new temporary file."""
    inside = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and getattr(node.func, "id", getattr(
                node.func, "attr", None)) == "write_with":
            for arg in node.args:
                if isinstance(arg, ast.Lambda):
                    inside.update(id(n) for n in ast.walk(arg.body) if isinstance(n, ast.Call))
    return inside


def find_writes(source: str, module: str) -> list[str]:
    """``module:line: operation`` of every direct write in ``source`` not in ALLOWED."""
    out = []
    tree = ast.parse(source)
    inside = _inside_write_with(tree)
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and id(node) not in inside:
            op = _writes(node)
            if op is not None and (module, op) not in ALLOWED:
                out.append(f"{module}:{node.lineno}: {op}")
    return out


def test_every_write_goes_through_the_helper():
    offenders = []
    for module, path in sorted(_modules().items()):
        if module != HELPER:
            offenders += find_writes(path.read_text(), module)
    assert not offenders, ("direct file writes outside netmrac/base/files.py (use write_file, "
                           "write_with, open_output, create_new_file or make_dir): "
                           + "; ".join(offenders))


def test_the_guard_sees_each_kind_of_write():
    probe = "\n".join([
        "open(p, 'w')", "open(p, mode='ab')", "open(p, m)", "Path(p).write_text('x')",
        "fig.savefig(p)", "os.open(p, os.O_WRONLY | os.O_CREAT)", "os.replace(a, b)",
        "p.replace(q)", "p.mkdir()", "shutil.copy(a, b)", "json.dump(d, fh)",
        "yaml.safe_dump(d, fh)", "tempfile.mkstemp()", "os.fdopen(fd, 'w')", "p.unlink()",
        # and these are not writes
        "open(p)", "open(p, 'rb')", "write_with(p, lambda fh: fig.savefig(fh, dpi=9))", "os.open(p, os.O_RDONLY | os.O_NOFOLLOW)",
        "yaml.safe_dump(d)", "json.dumps(d)", "s.replace('a', 'b')", "os.fdopen(fd, 'rb')",
    ])
    found = find_writes(probe, "probe.py")
    assert [f.split(": ")[1] for f in found] == [
        "open", "open", "open", "write_text", "savefig", "os.open", "os.replace", "replace",
        "mkdir", "shutil.copy", "json.dump", "yaml.safe_dump", "tempfile.mkstemp",
        "os.fdopen", "unlink"], found
