"""A local Dask cluster and a client of it, for the tests that run on Dask (a test using it is
skipped where ``distributed`` is not installed)."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from typing import Any

import pytest


@contextlib.contextmanager
def local_client(
    n_workers: int, threads_per_worker: int, *, processes: bool, timeout: str = "60s", **cluster: Any
) -> Iterator[Any]:
    """A ``distributed.Client`` of a fresh ``LocalCluster`` (no dashboard unless ``cluster`` asks
    for one), both closed on exit."""
    distributed = pytest.importorskip("distributed")
    cluster.setdefault("dashboard_address", ":0")
    with (
        distributed.LocalCluster(
            n_workers=n_workers, threads_per_worker=threads_per_worker, processes=processes, **cluster
        ) as c,
        distributed.Client(c, timeout=timeout) as client,
    ):
        yield client
