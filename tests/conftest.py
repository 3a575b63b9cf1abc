"""Shared pytest configuration: a deterministic hypothesis profile for CI."""

import os

# Before numpy loads: the tests' dense eigenproblems are small, and a multi-threaded BLAS on a
# shared 2-core machine makes a 120×120 eigvals ~100× slower than one thread.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from hypothesis import HealthCheck, settings

settings.register_profile(
    "ci",
    derandomize=True,
    max_examples=40,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)
settings.register_profile("dev", max_examples=60, deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else os.environ.get("HYPOTHESIS_PROFILE", "dev"))
