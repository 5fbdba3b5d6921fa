"""Read docker/Dockerfile and replay it without a Docker engine (helpers of tests/docker only).

:func:`parse_dockerfile` returns the instructions. A :class:`Rebase` maps container paths
(``/opt/venv``, ``/netmrac``, ...) to host directories standing in for the image's file
system; :func:`image_environment` evaluates the ``ENV`` lines with it, and
:func:`replay` executes ``WORKDIR``/``COPY``/``RUN`` for real with every container path in
them rebased (except the step that creates the image's user: :func:`image_user`).
"""
from __future__ import annotations

import json
import os
import re
import shlex
import shutil
import subprocess
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOCKERFILE = ROOT / "docker" / "Dockerfile"
COPY_IGNORED = shutil.ignore_patterns("__pycache__", "*.pyc", "*.egg-info")
"""What docker/Dockerfile.dockerignore keeps out of the copied directories."""

PASSED_VARIABLES = ("HOME", "LANG", "LC_ALL", "TMPDIR", "SSL_CERT_FILE", "SSL_CERT_DIR",
                    "REQUESTS_CA_BUNDLE", "CURL_CA_BUNDLE", "http_proxy", "https_proxy",
                    "no_proxy", "HTTP_PROXY", "HTTPS_PROXY", "NO_PROXY")
"""Host variables a replayed step may see (pip needs the certificates, proxy and its cache)."""


@dataclass(frozen=True)
class Instruction:
    keyword: str
    args: str
    line: int


def parse_dockerfile(path: Path = DOCKERFILE) -> list[Instruction]:
    """Instructions in order; continuation lines joined, comment lines dropped (as Docker does)."""
    out: list[Instruction] = []
    parts: list[str] = []
    start = 0
    for number, raw in enumerate(path.read_text().splitlines(), 1):
        text = raw.strip()
        if not parts and (not text or text.startswith("#")):
            continue
        if parts and text.startswith("#"):
            continue
        if not parts:
            start = number
        if text.endswith("\\"):
            parts.append(text[:-1].strip())
            continue
        parts.append(text)
        keyword, _, args = " ".join(p for p in parts if p).partition(" ")
        out.append(Instruction(keyword.upper(), args.strip(), start))
        parts = []
    return out


def env_pairs(args: str) -> list[tuple[str, str]]:
    """``ENV A=1 B=2`` (or the legacy ``ENV A 1``) as (name, raw value) pairs."""
    words = shlex.split(args, posix=True)
    if words and "=" not in words[0]:
        return [(words[0], " ".join(words[1:]))]
    return [tuple(w.split("=", 1)) for w in words]  # type: ignore[misc]


def exec_form(args: str) -> list[str]:
    """The JSON array of an ``ENTRYPOINT``/``CMD`` in exec form."""
    value = json.loads(args)
    assert isinstance(value, list), f"not exec form: {args}"
    return [str(v) for v in value]


class Rebase:
    """Container path prefixes -> host paths (longest prefix wins)."""

    def __init__(self, mapping: Mapping[str, str | os.PathLike[str]]):
        self.mapping = {k.rstrip("/"): str(v) for k, v in mapping.items()}
        prefixes = sorted(self.mapping, key=len, reverse=True)
        self._pattern = re.compile(r"(?<![\w./-])(" + "|".join(map(re.escape, prefixes))
                                   + r")(?=[/\s'\":]|$)")

    def path(self, container_path: str) -> Path:
        """Host path of an absolute container path (which must lie under a mapped prefix)."""
        rebased = self.text(container_path)
        assert rebased != container_path, f"{container_path} is outside {list(self.mapping)}"
        return Path(rebased)

    def text(self, text: str) -> str:
        """``text`` with every mapped container path replaced by its host path."""
        return self._pattern.sub(lambda m: self.mapping[m.group(1)], text)


def _expand(value: str, env: Mapping[str, str]) -> str:
    return re.sub(r"\$\{?(\w+)\}?", lambda m: env.get(m.group(1), ""), value)


def host_environment(path: str) -> dict[str, str]:
    """A clean starting environment (no venv, ROS or library paths leak in) with ``PATH``."""
    env = {k: v for k, v in os.environ.items()
           if k in PASSED_VARIABLES or (k.startswith("PIP_") and k != "PIP_NO_CACHE_DIR")}
    env["PATH"] = path
    return env


def image_environment(instructions: list[Instruction], rebase: Rebase,
                      base: Mapping[str, str]) -> dict[str, str]:
    """``base`` plus every ``ENV`` of the Dockerfile, container paths rebased."""
    env = dict(base)
    for ins in instructions:
        if ins.keyword == "ENV":
            for name, value in env_pairs(ins.args):
                env[name] = _expand(rebase.text(value), env)
    return env


def _copy(sources: list[Path], target: Path) -> None:
    if len(sources) > 1 or str(target).endswith("/"):
        target.mkdir(parents=True, exist_ok=True)
    for src in sources:
        if src.is_dir():
            shutil.copytree(src, target, ignore=COPY_IGNORED, dirs_exist_ok=True,
                            symlinks=True)
        elif target.is_dir():
            shutil.copy2(src, target / src.name)
        else:
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, target)


ACCOUNT_COMMANDS = ("useradd", "groupadd", "adduser", "addgroup")
"""A ``RUN`` of one of these alone creates the image's user: not replayed (it would change the
host's accounts); :func:`image_user` reads it instead."""


def is_account_step(ins: Instruction) -> bool:
    words = shlex.split(ins.args)
    return (ins.keyword == "RUN" and bool(words) and words[0] in ACCOUNT_COMMANDS
            and not {"&&", "||", ";", "|"} & set(words))


def image_user(instructions: list[Instruction]) -> tuple[str, int | None]:
    """The last ``USER`` (``root`` if none) and the uid its ``useradd --uid`` gives it."""
    name = next((i.args for i in reversed(instructions) if i.keyword == "USER"), "root")
    for ins in instructions:
        words = shlex.split(ins.args)
        if is_account_step(ins) and words[0] == "useradd" and words[-1] == name \
                and "--uid" in words:
            return name, int(words[words.index("--uid") + 1])
    return name, 0 if name in ("root", "0") else None


def replay(instructions: list[Instruction], rebase: Rebase, env: dict[str, str], *,
           context: Path = ROOT, skip_env: tuple[str, ...] = ("PIP_NO_CACHE_DIR",),
           timeout: float = 600.0) -> tuple[dict[str, str], Path | None]:
    """Execute the Dockerfile on the host; returns the final environment and working dir.

    ``ENV`` names in ``skip_env`` are not applied (by default the pip cache stays on, so a
    replay reuses the wheels ``make`` downloaded).
    """
    workdir: Path | None = None
    for ins in instructions:
        if is_account_step(ins):
            continue
        if ins.keyword in ("COPY", "RUN"):
            assert workdir is not None, f"Dockerfile line {ins.line}: {ins.keyword} before WORKDIR"

        if ins.keyword == "ENV":
            for name, value in env_pairs(ins.args):
                if name not in skip_env:
                    env[name] = _expand(rebase.text(value), env)
        elif ins.keyword == "WORKDIR":
            assert ins.args.startswith("/") or workdir, f"line {ins.line}: relative WORKDIR"
            workdir = rebase.path(ins.args) if ins.args.startswith("/") else workdir / ins.args
            workdir.mkdir(parents=True, exist_ok=True)
        elif ins.keyword == "COPY":
            *sources, dest = shlex.split(ins.args)
            target = rebase.path(dest) if dest.startswith("/") else workdir / dest
            if dest.endswith("/"):
                target.mkdir(parents=True, exist_ok=True)
            _copy([context / s for s in sources], target)
        elif ins.keyword == "RUN":
            done = subprocess.run(["/bin/sh", "-c", rebase.text(ins.args)], cwd=workdir, env=env,
                                  capture_output=True, text=True, timeout=timeout)
            assert done.returncode == 0, (f"Dockerfile line {ins.line}: RUN failed "
                                          f"({done.returncode}):\n{done.stdout}\n{done.stderr}")
    return env, workdir
