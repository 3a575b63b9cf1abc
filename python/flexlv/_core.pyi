# Type stub of the extension flexlv._core (one section per stage).
import numpy as np
from typing import Any

from numpy.typing import NDArray

def __getattr__(name: str) -> Any: ...  # partial stub: the other stages add their sections

# -- integrate (issue 5): Newmark-beta and RK4 on q'' + C q' + K q = b F(t), M = I ----------------

def integrate_modal(
    method: str,  # "newmark" | "rk4"
    k: NDArray[np.float64],  # (n, n)
    b: NDArray[np.float64],  # (n,)
    dt: float,
    forces: NDArray[np.float64],  # (m + 1,) F at t0 + j dt
    midpoints: NDArray[np.float64] | None = None,  # (m,) F at the middle of each step
    c: NDArray[np.float64] | None = None,  # (n, n) damping
    c_diag: NDArray[np.float64] | None = None,  # (n,) diagonal damping
    q0: NDArray[np.float64] | None = None,
    qdot0: NDArray[np.float64] | None = None,
    t0: float = 0.0,
    divergence_bound: float = 1e100,
    with_velocity: bool = True,
) -> tuple[NDArray[np.float64], NDArray[np.float64] | None, int, float | None]:
    """(q, qdot, steps, diverged_at); rows 0..=steps of the (m + 1, n) arrays are filled."""

class ModalStepper:
    def __init__(
        self,
        method: str,
        k: NDArray[np.float64],
        b: NDArray[np.float64],
        dt: float,
        c: NDArray[np.float64] | None = None,
        c_diag: NDArray[np.float64] | None = None,
        divergence_bound: float = 1e100,
    ) -> None: ...
    def set_state(self, t: float, q: list[float], qdot: list[float], force: float = 0.0) -> None: ...
    def step(self, f_start: float, f_end: float, f_mid: float | None = None) -> None: ...
    @property
    def q(self) -> NDArray[np.float64]: ...
    @property
    def qdot(self) -> NDArray[np.float64]: ...
    @property
    def time(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def n(self) -> int: ...
    @property
    def method(self) -> str: ...
