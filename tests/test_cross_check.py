"""The FMI Cross-Check layout `make cross-check` writes under target/cross-check/ (each platform's part by the
test master from its own run of the loops; win64 under Wine), checked by fmpy 0.3.32's own tools:
`fmpy.cross_check.validate_vendor_repo` (file sizes, the model description against the schema, the FMI
version and type of the path, the options file, the CSVs naming only the FMU's variables) and
`fmpy.cross_check.cross_check` (each FMU simulated from its `_in.csv` with fmpy and compared with its
`_ref.csv` in fmpy's band: 10 % of the signal's range, 20 of 1000 samples in time).

`make test` runs `make cross-check` before pytest; run it after any change to the FMUs.
"""

from __future__ import annotations

import re
from pathlib import Path

import fmpy
import pytest
from fmpy.cross_check.cross_check import cross_check
from fmpy.cross_check.validate_vendor_repo import validate_repo, validate_test_fmu
from fmpy.util import read_csv

REPO = Path(__file__).resolve().parent.parent
CROSS_CHECK = REPO / "target" / "cross-check"
MODELS = ("fosmc_controller", "fosmc_plant", "fosmc_mujoco")
VERSION = "0.1.0"  # the workspace's version, the FMUs' `library_version`
FMI_VERSIONS = ("2.0", "3.0")


def platforms() -> list[str]:
    """The platforms `make cross-check` wrote (win64 unless built with PLATFORMS=linux64)."""
    return sorted(p.name for p in (CROSS_CHECK / "fmus" / "2.0" / "cs").iterdir())


@pytest.fixture(scope="module")
def model_dirs() -> list[Path]:
    if not (CROSS_CHECK / "fmus").is_dir():
        pytest.fail(f"{CROSS_CHECK} is missing: run `make cross-check`")
    return [CROSS_CHECK / "fmus" / fmi / "cs" / platform / "fosmc" / VERSION / model
            for fmi in FMI_VERSIONS for platform in platforms() for model in MODELS]


def test_the_layout_holds_every_model_for_both_standards(model_dirs):
    assert "linux64" in platforms()
    for d in model_dirs:
        model = d.name
        files = {p.name for p in d.iterdir()}
        assert {f"{model}.fmu", f"{model}_in.csv", f"{model}_ref.csv", f"{model}_ref.opt", "ReadMe.txt"} <= files, d


def test_the_vendor_repository_validator_finds_no_problem(model_dirs):
    fmu_count, result_count, problems = validate_repo(str(CROSS_CHECK))
    assert problems == []
    assert fmu_count == len(model_dirs) and result_count == 0
    # validate_repo validates FMI 1.0 and 2.0 only (it counts the 3.0 folders but skips them); its check of
    # one folder applies to FMI 3.0 unchanged (the version in the path against the model description's).
    for d in model_dirs:
        assert validate_test_fmu(str(d)) == [], d


def test_every_file_is_within_the_validators_size_limits(model_dirs):
    for d in model_dirs:
        for p in d.iterdir():
            limit = 10e6 if p.suffix == ".fmu" else 1e6
            assert p.stat().st_size <= limit, (p, p.stat().st_size)


def test_fmpys_cross_check_passes_every_fmi2_fmu_on_linux64(tmp_path):
    """fmpy's cross-check run, with the simulate function of `python -m fmpy.cross_check --simulate`: every
    FMI 2.0 linux64 FMU passes with no sample outside the band (the report's result cell: 100 %)."""
    simulated = {}

    def simulate(options):
        inputs = read_csv(options["input_filename"]) if "input_filename" in options else None
        result = fmpy.simulate_fmu(filename=options["fmu_filename"], validate=False, step_size=options["step_size"],
                                   stop_time=options["stop_time"], input=inputs, output=options["output_variable_names"])
        simulated[Path(options["fmu_filename"]).stem] = result
        return result

    report = tmp_path / "report.html"
    cross_check(fmus_dir=str(CROSS_CHECK / "fmus" / "2.0"), report=str(report), result_dir=None, simulate=simulate,
                tool_name="FMPy", tool_version=fmpy.__version__, skip=lambda options: options["platform"] != "linux64",
                readme=None)
    assert sorted(simulated) == sorted(MODELS)
    rows = re.findall(r"<tr><td>(.*?)</td>(.*?)</tr>", report.read_text(), re.S)
    assert sorted(Path(root).name for root, _ in rows) == sorted(MODELS)
    for root, cells in rows:
        statuses = re.findall(r'<span class="label (label-[a-z]+)"[^>]*>([^<]*)</span>', cells)
        # FMU (schema), options, inputs, reference, documentation, simulation, result: the documentation cell
        # is n/a (FMI 2.0's documentation/index.html; these FMUs' entry point is _main.html).
        names = ("fmu", "opt", "in", "ref", "doc", "sim", "res")
        cell = dict(zip(names, statuses))
        for name in ("fmu", "opt", "in", "ref", "sim"):
            assert cell[name][0] == "label-success", (root, name, cell[name])
        assert cell["res"] == ("label-success", "100 %"), (root, cell["res"])
    # The run covered the reference's whole span at the reference's own step.
    for model, result in simulated.items():
        assert result["time"][-1] == pytest.approx(1.0, abs=1e-9), model
        assert len(result) == 1001, (model, len(result))
