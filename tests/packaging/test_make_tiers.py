"""`make test` / `make test-all` as orchestrated by tools/test-tiers, and tools/system-packages.

tools/test-tiers runs against a stand-in ``make`` that records the targets it is asked for and
answers ``ubuntu2404-ready`` and the tiers with chosen exit codes, so the order, the timing
lines, the summary and the skip rule are checked without running the suite.
tools/system-packages looks for its files under a stand-in root (NETMRAC_SYSROOT) where
nothing is installed, and then never installs anything.
"""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

pytestmark = pytest.mark.system

ROOT = Path(__file__).resolve().parents[2]
FAKE_MAKE = """#!/bin/sh
# the last argument is the target
for target; do :; done
echo "$target" >> "$FAKE_LOG"
case "$target" in
    ubuntu2404-ready) [ "$FAKE_READY" = 3 ] && echo "make: missing system packages: libqhull-dev" >&2
                      exit "$FAKE_READY" ;;
    test-main|test-main-all) exit "$FAKE_MAIN" ;;
esac
exit 0
"""


def tiers(tmp_path: Path, mode: str, ready: int = 0, main: int = 0):
    make = tmp_path / "make"
    make.write_text(FAKE_MAKE)
    make.chmod(0o755)
    log = tmp_path / "targets.log"
    log.unlink(missing_ok=True)
    env = {**os.environ, "MAKE": str(make), "FAKE_LOG": str(log), "FAKE_READY": str(ready),
           "FAKE_MAIN": str(main)}
    done = subprocess.run(["tools/test-tiers", mode], cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=60)
    targets = log.read_text().split() if log.exists() else []
    return done, targets


def test_make_test_runs_the_main_tier_then_the_ubuntu_tier_and_times_them(tmp_path) -> None:
    done, targets = tiers(tmp_path, "default")
    assert done.returncode == 0, done.stderr
    assert targets == ["venv", "ubuntu2404-ready", "venv312", "test-main", "test312"]
    summary = done.stdout.split("summary of make test:", 1)[1]
    assert "tier main (test-main): passed in 0m" in summary
    assert "tier ubuntu2404 (test312): passed in 0m" in summary
    assert "total:" in summary and "(passed)" in summary


def test_make_test_all_runs_the_whole_matrix(tmp_path) -> None:
    done, targets = tiers(tmp_path, "all")
    assert done.returncode == 0, done.stderr
    assert targets == ["venv", "ubuntu2404-ready", "venv312", "test-main-all", "test312-all"]
    assert "summary of make test-all:" in done.stdout


def test_without_what_the_ubuntu_tier_needs_make_test_skips_it_loudly(tmp_path) -> None:
    done, targets = tiers(tmp_path, "default", ready=3)
    assert done.returncode == 0, done.stderr
    assert targets == ["venv", "ubuntu2404-ready", "test-main"]
    assert done.stderr.count("NOTICE: the Ubuntu 24.04 tier is SKIPPED") == 2   # start and end
    assert "missing system packages: libqhull-dev" in done.stderr
    assert "tier ubuntu2404: SKIPPED" in done.stdout


def test_make_test_all_fails_instead_of_skipping(tmp_path) -> None:
    done, targets = tiers(tmp_path, "all", ready=3)
    assert done.returncode == 2 and targets == ["venv", "ubuntu2404-ready"], done.stdout


def test_a_failed_main_tier_stops_and_is_reported(tmp_path) -> None:
    done, targets = tiers(tmp_path, "default", main=1)
    assert done.returncode == 1
    assert targets == ["venv", "ubuntu2404-ready", "venv312", "test-main"]
    assert "tier main (test-main): FAILED (exit code 1)" in done.stdout
    assert "(FAILED)" in done.stdout


def system_packages(tmp_path: Path, *args: str) -> subprocess.CompletedProcess[str]:
    root = tmp_path / "sysroot"
    root.mkdir(exist_ok=True)
    return subprocess.run(["tools/system-packages", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=60, env={**os.environ, "NETMRAC_SYSROOT": str(root)})


def test_missing_system_packages_are_one_line_naming_them(tmp_path) -> None:
    done = system_packages(tmp_path, "libfreetype-dev", "libqhull-dev", "pkg-config", "g++")
    assert done.returncode == 3 and done.stdout == ""
    (line,) = done.stderr.splitlines()
    assert line.startswith("make: missing system packages: libfreetype-dev libqhull-dev "
                           "pkg-config g++")
    assert line.endswith("sudo apt-get install libfreetype-dev libqhull-dev pkg-config g++")


def test_a_missing_optional_package_is_a_notice(tmp_path) -> None:
    done = system_packages(tmp_path, "--optional", "iptables")
    assert done.returncode == 0
    (line,) = done.stderr.splitlines()
    assert "notice: iptables missing" in line and "skipped" in line


def test_present_packages_are_found(tmp_path) -> None:
    root = tmp_path / "sysroot"
    (root / "usr/include/freetype2").mkdir(parents=True)
    (root / "usr/include/freetype2/ft2build.h").write_text("")
    (root / "usr/bin").mkdir()
    (root / "usr/bin/pkg-config").write_text("#!/bin/sh\n")
    (root / "usr/bin/pkg-config").chmod(0o755)
    done = system_packages(tmp_path, "libfreetype-dev", "pkg-config")
    assert done.returncode == 0 and done.stderr == "", done.stderr
    done = system_packages(tmp_path, "libfreetype-dev", "libqhull-dev")
    assert done.returncode == 3 and "libqhull-dev" in done.stderr
    assert "libfreetype-dev" not in done.stderr.split("(")[0]
