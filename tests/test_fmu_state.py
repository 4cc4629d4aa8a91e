"""fmi2GetFMUstate/fmi2SetFMUstate and (de)serialisation through fmpy: a state saved after trial 5 and
restored reproduces trials 6–10 exactly (tolerance 0: the whole learned state comes back, and the JSON
form round-trips every f64), also via bytes into fresh instances."""

from __future__ import annotations


import numpy as np

import state_bytes
from conftest import SAMPLES_PER_TRIAL as N


def test_state_after_trial_5_replays_trials_6_to_10(open_fmu, loop):
    ctrl = open_fmu("controller", "state-ctrl", {"method": "rfismsc"})
    plant = open_fmu("plant", "state-plant")
    loop(ctrl, plant, 0, 5 * N)
    c_state, p_state = ctrl.fmu.getFMUstate(), plant.fmu.getFMUstate()
    c_bytes, p_bytes = ctrl.fmu.serializeFMUstate(c_state), plant.fmu.serializeFMUstate(p_state)
    first = loop(ctrl, plant, 5 * N, 5 * N)
    assert first[0, -1] == 6 and first[-1, -1] == 10

    ctrl.fmu.setFMUstate(c_state)
    plant.fmu.setFMUstate(p_state)
    again = loop(ctrl, plant, 5 * N, 5 * N)
    np.testing.assert_array_equal(again, first)
    ctrl.fmu.freeFMUstate(c_state)
    plant.fmu.freeFMUstate(p_state)

    ctrl2 = open_fmu("controller", "state-ctrl-2", {"method": "ismc"})  # other parameters: replaced by the state
    plant2 = open_fmu("plant", "state-plant-2", {"q1_0": 0.5})
    c2, p2 = ctrl2.fmu.deSerializeFMUstate(c_bytes), plant2.fmu.deSerializeFMUstate(p_bytes)
    ctrl2.fmu.setFMUstate(c2)
    plant2.fmu.setFMUstate(p2)
    assert ctrl2.fmu.serializeFMUstate(ctrl2.fmu.getFMUstate()) == c_bytes, "serialise ∘ deserialise = identity"
    replay = loop(ctrl2, plant2, 5 * N, 5 * N)
    np.testing.assert_array_equal(replay, first)


def test_the_state_holds_the_learned_quantities(open_fmu, loop):
    ctrl = open_fmu("controller", "state-content", {"method": "rfismsc"})
    plant = open_fmu("plant", "state-content-plant")
    loop(ctrl, plant, 0, N + 10)
    _, state = state_bytes.decode(ctrl.fmu.serializeFMUstate(ctrl.fmu.getFMUstate()))
    # The controller is saved as its configuration and the learned and remembered state of its law.
    c = state["model"]["controller"]["state"]
    assert c["trial"] == 2 and c["sample"] == 10
    joint = c["joints"][0]
    assert any(w != 0.0 for w in joint["rbf"]["weights"]), "RBF weights"
    assert joint["surface_integral"] and joint["reaching_derivative"], "fractional operators"
    assert any(a != [0.0, 0.0] for a in c["learning"]["feedforward"]), "learned feed-forward after trial 1"
