"""Negative tests through fmpy's low-level API (`FMU2Slave` and the raw fmi2* functions): each misuse
returns the documented status with a logged message naming the problem, and the process survives (a
healthy instance still works afterwards, in the same process)."""

from __future__ import annotations

import math

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

import state_bytes
from conftest import DT, capturing_callbacks

ERROR, DISCARD = 3, 2


def expect_status(status: int, slave, call, *parts: str) -> str:
    with pytest.raises(FMICallException) as info:
        call()
    assert info.value.status == status, info.value
    message = slave.last_error() if status >= ERROR else slave.messages[-1][2]
    for p in parts:
        assert p in message, message
    return message


def still_works(open_fmu, loop, tag: str) -> None:
    ctrl = open_fmu("controller", f"healthy-{tag}")
    plant = open_fmu("plant", f"healthy-plant-{tag}")
    record = loop(ctrl, plant, 0, 10)
    assert all(math.isfinite(v) for v in record[-1])


def test_wrong_guid_is_refused_at_instantiate(unzipped, descriptions, open_fmu, loop):
    messages = []
    md = descriptions["controller"]
    fmu = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=str(unzipped["controller"]),
                    modelIdentifier="fosmc_controller", instanceName="wrong-guid")
    with pytest.raises(Exception, match="Failed to instantiate"):
        fmu.instantiate(callbacks=capturing_callbacks(messages))
    assert messages and messages[-1][0] == ERROR
    assert "GUID {00000000-0000-0000-0000-000000000000} is not one of this binary's" in messages[-1][2]
    assert md.guid in messages[-1][2], "the message lists the GUIDs the binary serves"
    # The plant's GUID against the controller's archive works: one binary serves both, by GUID.
    fmu2 = FMU2Slave(guid=descriptions["plant"].guid, unzipDirectory=str(unzipped["controller"]),
                     modelIdentifier="fosmc_controller", instanceName="plant-via-controller-binary")
    fmu2.instantiate(callbacks=capturing_callbacks([]))
    fmu2.freeInstance()
    still_works(open_fmu, loop, "guid")


def test_wrong_call_order(open_fmu, loop):
    c = open_fmu("controller", "order", init=False)
    expect_status(ERROR, c, lambda: c.fmu.doStep(0.0, DT), "fmi2DoStep", "illegal call sequence", "instantiated")
    expect_status(ERROR, c, lambda: c.fmu.exitInitializationMode(), "illegal call sequence")
    expect_status(ERROR, c, lambda: c.fmu.getReal([c.vrs["tau1"]]), "fmi2GetReal", "illegal call sequence")
    # Refused calls change nothing: the normal sequence still runs.
    c.fmu.setupExperiment(startTime=0.0)
    c.fmu.enterInitializationMode()
    c.fmu.exitInitializationMode()
    c.fmu.doStep(0.0, DT)
    c.fmu.terminate()
    expect_status(ERROR, c, lambda: c.fmu.doStep(DT, DT), "illegal call sequence", "terminated")
    still_works(open_fmu, loop, "order")


def test_bad_value_reference(open_fmu, loop):
    c = open_fmu("controller", "bad-vr")
    expect_status(ERROR, c, lambda: c.fmu.getReal([9999]), "fmi2GetReal", "unknown value reference 9999")
    # The error state: no step until fmi2Reset.
    expect_status(ERROR, c, lambda: c.fmu.doStep(0.0, DT), "illegal call sequence", "state error")
    c.fmu.reset()
    c.fmu.setupExperiment(startTime=0.0)
    c.fmu.enterInitializationMode()
    expect_status(ERROR, c, lambda: c.fmu.setReal([c.vrs["method"]], [2.0]), "`method`", "of type Integer")
    still_works(open_fmu, loop, "vr")


def test_bad_steps_and_communication_points(open_fmu, loop):
    """Any step h > 0 is taken (tests/test_master_clock.py checks what each FMU does with it); a step that
    is not finite or not positive, or one from another time than the FMU's, is refused."""
    c = open_fmu("controller", "bad-h")
    expect_status(ERROR, c, lambda: c.fmu.doStep(0.0, -DT), "h = -0.001", "finite number > 0")
    c2 = open_fmu("controller", "bad-t")
    expect_status(ERROR, c2, lambda: c2.fmu.doStep(1.0, DT), "currentCommunicationPoint t = 1", "time 0 s")
    p = open_fmu("plant", "bad-plant-h")
    p.fmu.doStep(0.0, 0.5 * DT)
    expect_status(ERROR, p, lambda: p.fmu.doStep(0.0, DT), "does not match this FMU's time 0.0005 s")
    still_works(open_fmu, loop, "h")


def test_nan_input(open_fmu, loop):
    c = open_fmu("controller", "nan")
    expect_status(ERROR, c, lambda: c.fmu.setReal([c.vrs["dq2"]], [float("nan")]), "`dq2` = NaN", "finite")
    p = open_fmu("plant", "nan-plant")
    expect_status(ERROR, p, lambda: p.fmu.setReal([p.vrs["tau1"]], [float("-inf")]), "`tau1` = -inf")
    still_works(open_fmu, loop, "nan")


@pytest.mark.parametrize("name,value,expected", [
    ("beta", 1.5, "expected a number in the open interval (0, 1)"),
    ("c1", -40.0, "expected a finite number > 0"),
    ("Gamma", -1.0, "expected a finite number >= 0"),
    ("method", 7, "expected one of 1 = ismc"),
    ("fractional_method", 0, "1 = grunwald_letnikov"),
    ("oustaloup_order", -1, ">= 0"),
])
def test_invalid_parameter_is_named_at_exit_initialization(name, value, expected, open_fmu, loop):
    c = open_fmu("controller", f"invalid-{name}", {name: value}, init=False)
    c.fmu.setupExperiment(startTime=0.0)
    c.fmu.enterInitializationMode()
    expect_status(ERROR, c, c.fmu.exitInitializationMode, "fmi2ExitInitializationMode", f"`{name}` = {value:g}", expected)
    still_works(open_fmu, loop, f"param-{name}")


def test_invalid_plant_parameter(open_fmu):
    p = open_fmu("plant", "invalid-plant", {"b": 20.0}, init=False)
    p.fmu.setupExperiment(startTime=0.0)
    p.fmu.enterInitializationMode()
    expect_status(ERROR, p, p.fmu.exitInitializationMode, "`b` = 20", "positive definite")


def test_tampered_state_is_refused_at_deserialization(open_fmu, loop):
    # A hand-edited state (fism claimed, ismc's operators kept) contradicts its own configuration: the
    # library refuses to deserialise it, so fmi2DeSerializeFMUstate returns fmi2Error naming the problem
    # instead of handing back a state that could misbehave. (A panic becoming fmi2Fatal is tested on the
    # FMU's call guard itself, `fmu/glue/src/ffi/guard.rs`: no model path is known to panic.)
    c = open_fmu("controller", "tampered")
    guid, data = state_bytes.decode(c.fmu.serializeFMUstate(c.fmu.getFMUstate()))
    data["model"]["controller"]["config"]["method"] = "fism"
    expect_status(ERROR, c, lambda: c.fmu.deSerializeFMUstate(state_bytes.encode(guid, data)),
                  "fmi2DeSerializeFMUstate", "inconsistent saved state", "joint 1")
    still_works(open_fmu, loop, "tampered")


def test_status_queries(open_fmu):
    from fmpy.fmi2 import fmi2DoStepStatus, fmi2LastSuccessfulTime, fmi2Terminated
    c = open_fmu("controller", "status")
    c.fmu.doStep(0.0, DT)
    assert c.fmu.getRealStatus(fmi2LastSuccessfulTime) == DT
    assert c.fmu.getBooleanStatus(fmi2Terminated) is False
    expect_status(DISCARD, c, lambda: c.fmu.getStatus(fmi2DoStepStatus), "never returns fmi2Pending")
    c.fmu.doStep(DT, DT)


def test_null_resource_location_and_null_callbacks(unzipped, descriptions):
    md = descriptions["plant"]
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(unzipped["plant"]), modelIdentifier="fosmc_plant",
                    instanceName="nulls")
    # Raw fmi2Instantiate: NULL fmuResourceLocation and NULL fmi2CallbackFunctions*.
    fmu.component = fmu.fmi2Instantiate(b"nulls", 1, md.guid.encode(), None, None, 0, 0)
    assert fmu.component, "accepted"
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.doStep(0.0, DT)
    assert fmu.getReal([md.modelVariables[0].valueReference]) == [13.33]
    with pytest.raises(FMICallException):  # an error without a logger: status still returned
        fmu.doStep(0.0, DT)
    assert fmu.fmi2Instantiate(None, 1, md.guid.encode(), None, None, 0, 0) is None, "NULL instanceName"
    assert fmu.fmi2Instantiate(b"me", 0, md.guid.encode(), None, None, 0, 0) is None, "Model Exchange"
    fmu.freeInstance()
