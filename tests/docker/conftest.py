"""Marker of the slow Docker test: deselect it with ``-m "not docker_install"``."""


def pytest_configure(config) -> None:
    config.addinivalue_line(
        "markers", "docker_install: replays docker/Dockerfile's pip install in a fresh venv "
                   "(real install from the package index, about 25-75 s)")
