"""fmpy as a foreign master: a sampled controller stepped at a period other
than its sample_period returns fmi2Error from fmi2DoStep and logs a message
naming both periods and the fix; at its own period it steps."""

import pytest
from fmpy.fmi1 import FMICallException

CONTROLLERS = ["HydraulicForceController", "ElectricTorqueController"]


def started(master, name, sample_period):
    m = master(name)
    s = m.instantiate()
    s.setupExperiment(startTime=0.0)
    s.setReal([m.vr["sample_period"]], [sample_period])
    s.enterInitializationMode()
    s.exitInitializationMode()
    return m, s


@pytest.mark.parametrize("name", CONTROLLERS)
def test_a_step_of_another_size_is_refused_with_both_periods(master, name):
    m, s = started(master, name, 1e-4)
    with pytest.raises(FMICallException) as e:
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    assert e.value.status == 3  # fmi2Error
    logged = " ".join(m.errors())
    assert "communicationStepSize 0.001 s differs from sample_period 0.0001 s" in logged, logged
    assert "set sample_period to the master's step" in logged, logged
    s.freeInstance()


@pytest.mark.parametrize("name", CONTROLLERS)
def test_at_its_own_period_the_controller_steps(master, name):
    m, s = started(master, name, 1e-3)
    t = 0.0
    for _ in range(10):
        s.doStep(currentCommunicationPoint=t, communicationStepSize=1e-3)
        t += 1e-3
    assert m.errors() == []
    s.terminate()
    s.freeInstance()
