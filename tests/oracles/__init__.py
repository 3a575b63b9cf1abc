"""Independent numpy/scipy oracles used by the tests (and, for ritz_numpy, by benches/)."""
