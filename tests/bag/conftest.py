"""Fixtures of the netmrac.bag tests."""
from __future__ import annotations

import pytest
from bag_synthetic import SyntheticBag, write_synthetic_bag


@pytest.fixture(scope="session")
def synthetic_bag(tmp_path_factory: pytest.TempPathFactory) -> SyntheticBag:
    """About 5.4k messages in 3 zstd chunks (256 KiB uncompressed each), closed properly."""
    return write_synthetic_bag(tmp_path_factory.mktemp("bags") / "run", steps=600,
                               chunk_size=1 << 18)


@pytest.fixture(scope="session")
def large_synthetic_bag(tmp_path_factory: pytest.TempPathFactory) -> SyntheticBag:
    """About 22k messages in 3 zstd chunks (1 MB uncompressed each): data is most of the file."""
    return write_synthetic_bag(tmp_path_factory.mktemp("bags") / "run", steps=2500)
