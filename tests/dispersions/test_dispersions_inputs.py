"""Bad files and services give clear errors, fast: a device or FIFO as a config or checkpoint,
TOML with a wrong type or nested too deeply, a service at the scheduler address that is not Dask."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import threading

import pytest
import scipy.stats as st

import flexlv
from fault_campaign import no_hang
from flexlv.study.cli import main

GOOD = 'n_samples = 2\np0 = [0.0]\nnotches = ["none"]\n[parameters.kr]\ndistribution = "uniform"\nargs = [0.5, 1.0]\n'


def _cli(capsys, *args):
    rc = main(["dispersions", *args, "--quiet"])
    return rc, capsys.readouterr().err


def test_dev_zero_as_config_fails_fast_in_a_subprocess(tmp_path):
    """`flexlv dispersions --config /dev/zero` is refused without reading (it used to read GBs)."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    r = subprocess.run(
        [sys.executable, "-m", "flexlv", "dispersions", "--config", "/dev/zero", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,  # a hang would be caught; the refusal itself reads nothing
        env=env,
    )
    assert r.returncode == 2 and "not a regular file" in r.stderr and "Traceback" not in r.stderr


def test_fifo_as_config_or_checkpoint_is_an_error_not_a_hang(tmp_path, capsys):
    fifo = tmp_path / "cfg.toml"
    os.mkfifo(fifo)
    rc, err = _cli(capsys, "--config", str(fifo), "--out", str(tmp_path / "o"))
    assert rc == 2 and "not a regular file" in err
    ck = tmp_path / "ck.flexlv"
    os.mkfifo(ck)
    loop, params = flexlv.PitchLoop(n_modes=4), {"tau": st.uniform(0.8, 0.4)}
    with pytest.raises(ValueError, match="checkpoint.*not a regular file"):  # not a hang
        no_hang(flexlv.dispersions, loop, params, 2, [0.0], checkpoint=ck, progress=False, timeout=60)


def test_large_config_refused_without_reading_it_all(tmp_path, capsys):
    cfg = tmp_path / "big.toml"
    cfg.write_text(GOOD + "# " + "x" * (2 << 20) + "\n")
    rc, err = _cli(capsys, "--config", str(cfg), "--out", str(tmp_path / "o"))
    assert rc == 2 and "larger than" in err


@pytest.mark.parametrize(
    "text, message",
    [
        (
            "n_samples = 2\np0 = 'abc'\n[parameters.kr]\ndistribution = 'uniform'\n",
            "p0 must be a non-empty list",
        ),
        (
            "n_samples = 2\np0 = ['abc']\n[parameters.kr]\ndistribution = 'uniform'\n",
            "p0 must be a non-empty list",
        ),
        ("x = " + "[" * 5000 + "]" * 5000 + "\n", "not valid TOML"),
        ("x = " + "{a = " * 3000 + "1" + "}" * 3000 + "\n", "not valid TOML"),
    ],
)
def test_bad_toml_values_are_clear_errors(tmp_path, capsys, text, message):
    cfg = tmp_path / "c.toml"
    cfg.write_text(text)
    rc, err = _cli(capsys, "--config", str(cfg), "--out", str(tmp_path / "o"))
    assert rc == 2 and message in err and "Traceback" not in err


@pytest.fixture
def garbage_server():
    """A TCP server on 127.0.0.1 that answers every connection with garbage bytes."""
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(8)
    stop = threading.Event()

    def serve():
        srv.settimeout(0.2)
        while not stop.is_set():
            try:
                c, _ = srv.accept()
            except OSError:
                continue
            try:
                c.sendall(b"\xff" * 64 + b"HTTP/1.1 200 OK\r\n\r\nhello" * 8)
            except OSError:
                pass
            finally:
                c.close()

    t = threading.Thread(target=serve, daemon=True)
    t.start()
    yield f"tcp://127.0.0.1:{srv.getsockname()[1]}"
    stop.set()
    t.join(5)
    srv.close()


def test_a_service_that_is_not_dask_is_a_clear_error(garbage_server):
    with pytest.raises((ValueError, TimeoutError)) as info:
        flexlv.stability_map([0.2], [3000.0], [3000.0], executor=garbage_server, progress=False)
    msg = str(info.value)
    assert isinstance(info.value, ValueError) and "did not answer as a Dask scheduler" in msg
    assert garbage_server in msg and "MemoryError" not in msg and "EiB" not in msg


def test_cli_takes_a_field_path_and_a_normal_and_counts_the_failed(tmp_path):
    """norm(1, 1) on segments[1].ei: the Latin hypercube's lowest stratum of 8 draws a factor
    below 1 + ppf(1/8) < 0, so at least one sample fails, is counted and not clipped."""
    import json

    cfg = tmp_path / "c.toml"
    cfg.write_text(
        'n_samples = 8\np0 = [0.0]\nnotches = ["none"]\n'
        '[parameters."segments[1].ei"]\ndistribution = "norm"\nargs = [1.0, 1.0]\n'
    )
    out = tmp_path / "o"
    assert main(["dispersions", "--config", str(cfg), "--out", str(out), "--quiet", "--no-checkpoint"]) == 0
    summary = json.loads((out / "dispersions_summary.json").read_text())
    from flexlv.dispersions.probability import load

    ds = load(out / "dispersions.nc")
    bad = ds["segments[1].ei"].values <= 0
    assert bad.any() and summary["failed"] == int(bad.sum()) == int(ds["failed"].sum())


def test_flexlv_dispersions_stays_the_function_whatever_was_imported_first():
    """`import flexlv.dispersions.cli` first (as `flexlv dispersions` does) used to turn
    `flexlv.dispersions` into the subpackage ('module' object is not callable)."""
    code = (
        "import flexlv.dispersions.cli, flexlv, flexlv.dispersions.run\n"
        "assert callable(flexlv.dispersions) and flexlv.dispersions.__name__ == 'dispersions'\n"
        "from flexlv.dispersions import load, stable_probability\n"
        "assert flexlv.stable_probability is stable_probability\n"
    )
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, env=env)
    assert r.returncode == 0, r.stderr
