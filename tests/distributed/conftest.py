"""The Ray cluster fixture (see local_cluster)."""

from __future__ import annotations

import shutil
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest
from local_cluster import LocalCluster


@pytest.fixture
def ray_cluster() -> Iterator[LocalCluster]:
    """A cluster to start (head, then nodes).  Every process of it, and every process the test
    starts with its ``env_for``, is killed afterwards, whatever the test's outcome."""
    pytest.importorskip("ray")
    if not sys.platform.startswith("linux"):
        pytest.skip("finds a node's processes in /proc")
    # short: Ray's socket paths (under the temporary folder) must fit in 107 bytes
    root = Path(tempfile.mkdtemp(prefix="tgpso-ray-"))
    cluster = LocalCluster(root)
    try:
        yield cluster
    finally:
        cluster.stop()
        shutil.rmtree(root, ignore_errors=True)
