import flexlv


def test_extension_loads():
    assert flexlv.__version__
    assert issubclass(flexlv.ConvergenceError, RuntimeError)
