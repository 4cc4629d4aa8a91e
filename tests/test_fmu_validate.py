"""Both FMUs as files: fmpy's validator finds no problem, the archive has the FMI 2.0 layout, the model
description announces what SPEC §5 asks, and `simulate_fmu` runs each FMU alone."""

from __future__ import annotations

import zipfile

import numpy as np
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import DT, items_of


def test_validate_fmu_finds_no_problem(fmu_paths):
    for kind, path in fmu_paths.items():
        assert validate_fmu(str(path)) == [], kind


def test_archive_layout(fmu_paths, descriptions):
    for kind, path in fmu_paths.items():
        ident = descriptions[kind].coSimulation.modelIdentifier
        names = set(zipfile.ZipFile(path).namelist())
        assert {"modelDescription.xml", f"binaries/linux64/{ident}.so", "documentation/_main.html",
                "documentation/LICENSE.txt", "documentation/README.md"} <= names, kind


def test_model_description_announces_the_spec(descriptions):
    for kind, md in descriptions.items():
        cs = md.coSimulation
        assert md.fmiVersion == "2.0"
        assert cs.modelIdentifier == f"fosmc_{kind}"
        assert cs.canHandleVariableCommunicationStepSize is True
        assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
        assert cs.canNotUseMemoryManagementFunctions
        units = {u.name: u.baseUnit for u in md.unitDefinitions}
        assert {"rad", "rad/s", "N.m", "s"} <= set(units), kind
        assert (units["N.m"].kg, units["N.m"].m, units["N.m"].s) == (1, 2, -2)
        assert [c.name for c in md.logCategories] == ["logStatusError", "logStatusWarning", "logEvents", "logCalls"]
        assert md.defaultExperiment.stepSize == "0.001"
        assert md.outputs and all(u.variable.causality == "output" for u in md.outputs)
        assert md.initialUnknowns, kind
    ctrl = {v.name: v for v in descriptions["controller"].modelVariables}
    # Integers, not Enumerations (some masters ignore or reject Enumerations), with their items
    # numbered in the description.
    assert all(ctrl[n].type == "Integer" for n in ("method", "reference", "fractional_method"))
    assert list(items_of(ctrl["method"]).items()) == [
        ("ismc", 1), ("rism", 2), ("fism", 3), ("rfism", 4), ("fismsc", 5), ("rfismsc", 6)]
    assert list(items_of(ctrl["reference"])) == ["sine", "step", "external"]
    assert list(items_of(ctrl["fractional_method"])) == [
        "grunwald_letnikov", "short_memory", "caputo", "oustaloup", "fast_grunwald_letnikov"]
    assert ctrl["trial"].type == "Integer" and ctrl["keep_weights"].type == "Boolean"
    assert ctrl["tau1"].unit == "N.m" and ctrl["dq1"].unit == "rad/s"


def test_simulate_controller_alone(fmu_paths):
    # Measured inputs stay at their start values (0): the controller sees e = qd(t) and reacts.
    r = simulate_fmu(str(fmu_paths["controller"]), stop_time=0.2, output=["tau1", "tau2", "e2", "trial"])
    assert len(r) == 201
    assert r["trial"][0] == 1 and np.all(r["trial"] == 1)
    assert r["tau1"][0] == 0.0, "nothing is computed before the first step"
    assert np.all(np.isfinite(r["tau1"])) and np.all(r["tau1"][1:] != 0.0)
    np.testing.assert_allclose(r["e2"][1:], np.cos(3 * r["time"][:-1]), rtol=0, atol=1e-12,
                               err_msg="e2 = cos 3t - 0 at the sample that produced each output (1e-12: only sin/cos round-off)")


def test_simulate_plant_alone_restarts_each_trial(fmu_paths):
    r = simulate_fmu(str(fmu_paths["plant"]), stop_time=5.5, output_interval=DT * 50,
                     start_values={"trial_length": 5.0, "disturbance_enabled": False})
    first = [r[n][0] for n in ("q1", "q2", "dq1", "dq2")]
    assert first == [0.0, 1.0, 3.0, 0.0], "outputs before the first step are the initial state"
    at_t = {round(t, 9): i for i, t in enumerate(r["time"])}
    i5 = at_t[5.0]
    assert [r[n][i5] for n in ("q1", "q2", "dq1", "dq2")] == first, "restart after the step that reaches T = 5 s"
    assert r["q1"][at_t[2.5]] != 0.0
