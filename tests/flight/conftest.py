"""What the flight stage's tests share: the 70 m launcher and its pitch loop with the flight
parts."""

import pytest

import flexlv
from flexlv.flight import example_launcher


@pytest.fixture(scope="module")
def launcher():
    return example_launcher()


@pytest.fixture(scope="module")
def launcher_loop(launcher):
    """``launcher_loop(**parts)``: the pitch loop of the launcher with its engine, slosh modes,
    sensors and actuator at the lift-off thrust, the loop's other parts as given (the loop's own
    defaults for the rest)."""

    def make(**parts):
        return flexlv.PitchLoop(
            launcher.vehicle,
            engine=launcher.engine,
            slosh=list(launcher.slosh),
            sensors=list(launcher.sensors),
            actuator=launcher.actuator,
            thrust=launcher.thrust,
            **parts,
        )

    return make
