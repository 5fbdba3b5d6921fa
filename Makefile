# netmrac: the two commands a user needs are `make run` and `make test`.
# Both start from nothing but Python 3.11 (and, for the Ubuntu 24.04 tier of `make test`,
# Python 3.12) and the package registry: they create .venv (pinned: requirements.lock) and,
# for that tier, .ubuntu2404 + .venv312. System packages the tests need (the freetype and
# qhull headers to build matplotlib 3.6.3 for Python 3.12, iptables for the lossy-link test)
# are installed with apt-get when missing and we are root or have passwordless sudo; else one
# line names them (tools/system-packages). Tiers, markers and what each target runs:
# tests/README.md.
PYTHON ?= python3.11
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

# Python 3.12 for the Ubuntu 24.04 tier: pyenv's 3.12.x, else python3.12 on PATH.
PYTHON312 ?= $(or $(lastword $(sort $(wildcard $(shell pyenv root 2>/dev/null)/versions/3.12.*/bin/python3.12))),$(shell command -v python3.12 2>/dev/null))
SYSTEM312 := .ubuntu2404
VENV312   := .venv312
PY312     := $(VENV312)/bin/python
STAMP312  := $(VENV312)/.installed
LOCK312   := requirements-ubuntu2404.lock
# what building matplotlib 3.6.3 for .ubuntu2404 needs (it has no cp312 wheel)
PACKAGES312 := libfreetype-dev libqhull-dev pkg-config g++

# The tiers (tests/README.md): `make test` = test-main + test312; `make test-all` = the whole
# matrix, test-main-all + test312-all (tools/test-tiers: set-up, order, times, summary).
XDIST       := -n 2
U2404_ENV   := NETMRAC_UBUNTU2404=1 MPLSETUPCFG=$(CURDIR)/$(SYSTEM312)/mplsetup.cfg
U2404_TEST  := $(U2404_ENV) $(PY312) -m pytest -q $(XDIST) -p no:cacheprovider
U2404_STACK := tests/compat tests/packaging/test_install.py

.PHONY: run test test-all test-fast test-main test-main-all test312 test312-all ubuntu2404-ready \
        bench clean venv venv312 system-packages

venv: $(STAMP)

$(STAMP): pyproject.toml requirements.lock
	@command -v $(PYTHON) >/dev/null 2>&1 || { echo "make: $(PYTHON) not found; set PYTHON=/path/to/python3.11"; exit 2; }
	@tools/timed "set-up .venv" sh -c '\
	  $(PYTHON) -m venv $(VENV) && \
	  $(PY) -m pip install -q --upgrade pip && \
	  $(PY) -m pip install -q -c requirements.lock -e ".[ros,test]"'
	touch $(STAMP)

venv312: $(STAMP312)

# .ubuntu2404: a system Python 3.12 holding Ubuntu 24.04's numpy, scipy, matplotlib, PyYAML;
# .venv312: `python3 -m venv --system-site-packages` over it, with this checkout editable.
$(STAMP312): pyproject.toml $(LOCK312) tools/ubuntu2404_env.py
	@test -n "$(PYTHON312)" && "$(PYTHON312)" -c 'import sys; assert sys.version_info[:2] == (3, 12)' 2>/dev/null || { \
	  echo "make: no Python 3.12 found (looked in \$$(pyenv root)/versions/3.12.* and PATH); set PYTHON312=/path/to/python3.12"; exit 2; }
	@tools/system-packages $(PACKAGES312) || exit 2
	@tools/timed "set-up .ubuntu2404 + .venv312" "$(PYTHON312)" tools/ubuntu2404_env.py \
	  --system $(SYSTEM312) --venv $(VENV312) --lock $(LOCK312) --editable $(CURDIR)
	touch $(STAMP312)

run: $(STAMP)
	$(VENV)/bin/netmrac launch default --out runs

# make test: the main tier, then the Ubuntu 24.04 tier. Without Python 3.12, or without the
# headers and no way to install them, `make test` skips the Ubuntu tier with a notice;
# `make test312` and `make test-all` fail instead.
test:
	@tools/system-packages --optional iptables
	@MAKE="$(MAKE)" tools/test-tiers default

test-all:
	@tools/system-packages --optional iptables
	@MAKE="$(MAKE)" tools/test-tiers all

test-fast: $(STAMP)
	@tools/timed "tier fast" $(PY) -m pytest -q $(XDIST) -m "not ros and not system and not slow" tests

test-main: $(STAMP)
	$(PY) -m pytest -q $(XDIST) -m "not exhaustive" tests

test-main-all: $(STAMP)
	$(PY) -m pytest -q $(XDIST) tests

# Ubuntu 24.04's versions (.venv312): the fast loop's tests (test312-all: every test without
# ROS or processes), then the stack itself -- the versions and where they import from, the
# paper's cell and plots, one ROS sync run, and `pip install '<wheel>[ros]'` into a new
# --system-site-packages venv that must keep the distro's packages.
test312: $(STAMP312)
	$(U2404_TEST) -m "not ros and not system and not slow" tests
	$(U2404_TEST) --dist loadfile $(U2404_STACK)

test312-all: $(STAMP312)
	$(U2404_TEST) -m "not ros and not system" tests
	$(U2404_TEST) --dist loadfile $(U2404_STACK)

# exit 0: .venv312 is up to date or can be made; 3: it cannot (one line says what is missing)
ubuntu2404-ready:
	@$(MAKE) -q venv312 2>/dev/null && exit 0; \
	test -n "$(PYTHON312)" && "$(PYTHON312)" -c 'import sys; assert sys.version_info[:2] == (3, 12)' 2>/dev/null || { \
	  echo "make: no Python 3.12 found (looked in \$$(pyenv root)/versions/3.12.* and PATH); set PYTHON312=/path/to/python3.12" >&2; exit 3; }; \
	tools/system-packages $(PACKAGES312)

system-packages:
	@tools/system-packages $(PACKAGES312)
	@tools/system-packages --optional iptables

bench: $(STAMP)
	$(PY) benchmarks/bench_sim.py

clean:
	rm -rf $(VENV) $(VENV312) $(SYSTEM312) runs .pytest_cache
