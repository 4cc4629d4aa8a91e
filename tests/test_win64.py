"""The win64 binaries of the FMUs, tested here: every shipped DLL imports only what a Windows machine has,
and the Windows test master (fmu/test-master built for x86_64-pc-windows-gnu) runs under Wine 8 every
loop the Linux one runs (both plants, six methods, two 5 s trials, FMU states restored and deserialised
halfway) with the win64 DLLs of the same `.fmu` files, through FMI 2.0 and through FMI 3.0, to the Linux
numbers; and the same for the arm controller FMU of an MJCF with the MuJoCo plant FMU of that MJCF.

`make test` builds what it needs first (`make fmus test-master cross-check`); the two-link FMUs are those
of target/cross-check (both platforms in each archive), the arm's are packaged here.
"""

from __future__ import annotations

import csv
import os
import shutil
import subprocess
import zipfile
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parent.parent
TARGET = REPO / "target"
CROSS_CHECK = TARGET / "cross-check" / "fmus"
WIN64_BIN = TARGET / "x86_64-pc-windows-gnu" / "release"
MASTER_LINUX = TARGET / "release" / "fmu-test-master"
MASTER_WIN64 = WIN64_BIN / "fmu-test-master.exe"
WINE = "/usr/lib/wine/wine64"
MODELS = ("fosmc_controller", "fosmc_plant", "fosmc_mujoco")
METHODS = ("ismc", "rism", "fism", "rfism", "fismsc", "rfismsc")

# Windows' own DLLs (every Windows 10 and later has them): what Rust's standard library and MinGW-w64's
# static C runtime import.
SYSTEM_DLLS = {"kernel32.dll", "ntdll.dll", "msvcrt.dll", "userenv.dll", "ws2_32.dll", "bcryptprimitives.dll",
               "api-ms-win-core-synch-l1-2-0.dll", "advapi32.dll"}
# mujoco.dll as DeepMind builds it (MSVC) imports the Universal C Runtime (part of Windows 10) and the
# Visual C++ 2015-2022 runtime, which the mujoco wheel relies on too.
UCRT_PREFIX = "api-ms-win-crt-"
VC_RUNTIME = {"msvcp140.dll", "msvcp140_atomic_wait.dll", "vcruntime140.dll", "vcruntime140_1.dll"}


# `make test PLATFORMS=linux64` builds no Windows binaries (make passes its command-line variables on).
if "win64" not in os.environ.get("PLATFORMS", "win64").split():
    pytest.skip("built with PLATFORMS=linux64: no win64 binaries", allow_module_level=True)


def fmu_files() -> list[Path]:
    found = sorted(CROSS_CHECK.glob("*/cs/win64/fosmc/*/*/*.fmu"))
    if not found:
        pytest.fail(f"no win64 FMU under {CROSS_CHECK}: run `make cross-check` (win64 needs the default PLATFORMS)")
    return found


def imports(dll: Path) -> set[str]:
    """The DLL names in the import table of `dll` (MinGW's objdump)."""
    text = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)], capture_output=True, text=True, check=True).stdout
    return {line.split("DLL Name:")[1].strip().lower() for line in text.splitlines() if "DLL Name:" in line}


def test_every_fmu_carries_both_platforms():
    for fmu in fmu_files():
        names = set(zipfile.ZipFile(fmu).namelist())
        model = fmu.stem
        linux, windows = ("linux64", "win64") if "/2.0/" in str(fmu) else ("x86_64-linux", "x86_64-windows")
        assert {f"binaries/{linux}/{model}.so", f"binaries/{windows}/{model}.dll"} <= names, fmu
        if model == "fosmc_mujoco":
            assert {f"binaries/{linux}/libmujoco.so.3.17.0", f"binaries/{windows}/mujoco.dll"} <= names, fmu


def test_every_shipped_dll_imports_only_windows_dlls_and_mujoco(tmp_path):
    """The model libraries link MinGW's runtime statically (.cargo/config.toml): they import Windows' own
    DLLs and, for the MuJoCo FMUs, mujoco.dll beside them; mujoco.dll imports Windows' and MSVC's runtime."""
    checked = defaultdict(int)
    for fmu in fmu_files():
        with zipfile.ZipFile(fmu) as z:
            for name in z.namelist():
                if not name.endswith(".dll"):
                    continue
                dll = tmp_path / fmu.parent.name / name
                dll.parent.mkdir(parents=True, exist_ok=True)
                dll.write_bytes(z.read(name))
                found = imports(dll)
                if dll.name == "mujoco.dll":
                    other = {d for d in found - SYSTEM_DLLS - VC_RUNTIME if not d.startswith(UCRT_PREFIX)}
                else:
                    other = found - SYSTEM_DLLS - {"mujoco.dll"}
                    assert ("mujoco.dll" in found) == (fmu.stem == "fosmc_mujoco"), (fmu, name, found)
                assert other == set(), (fmu, name, other)
                checked[dll.name] += 1
    # FMI 2.0 and 3.0: each model library twice, mujoco.dll in both MuJoCo FMUs.
    assert checked == {"fosmc_controller.dll": 2, "fosmc_plant.dll": 2, "fosmc_mujoco.dll": 2, "mujoco.dll": 2}


def dll_exports(dll: Path) -> set[str]:
    """The names in the export table of `dll` (MinGW's objdump: the lines after `[Ordinal/Name Pointer] Table`)."""
    lines = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)], capture_output=True, text=True, check=True).stdout.splitlines()
    start = next(i for i, line in enumerate(lines) if "[Ordinal/Name Pointer] Table" in line) + 1
    names = set()
    for line in lines[start:]:
        if not line.strip().startswith("["):
            break
        names.add(line.split()[-1])
    return names


def so_exports(so: Path) -> set[str]:
    text = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True).stdout
    return {line.split()[-1] for line in text.splitlines() if line.split()[-1].startswith("fmi")}


def test_every_win64_library_exports_the_linux64_librarys_fmi_functions(tmp_path):
    """Every FMI 2.0 and FMI 3.0 function the Linux library exports, the Windows one exports too (the loops
    below call the ones a Co-Simulation master calls)."""
    for fmu in fmu_files():
        model = fmu.stem
        linux, windows = ("linux64", "win64") if "/2.0/" in str(fmu) else ("x86_64-linux", "x86_64-windows")
        unpacked = tmp_path / fmu.relative_to(CROSS_CHECK).parts[0]  # one folder per FMI version
        with zipfile.ZipFile(fmu) as z:
            z.extract(f"binaries/{linux}/{model}.so", unpacked)
            z.extract(f"binaries/{windows}/{model}.dll", unpacked)
        root = unpacked / "binaries"
        exported = so_exports(root / linux / f"{model}.so")
        assert {n for n in exported if n.startswith("fmi2")} and {n for n in exported if n.startswith("fmi3")}, (fmu, exported)
        assert dll_exports(root / windows / f"{model}.dll") == exported, fmu


def wine_path(path: Path) -> str:
    """`path` as Windows code under Wine sees it (Wine maps drive Z: to /)."""
    return "Z:" + str(path.resolve()).replace("/", "\\")


WINE_ENV = dict(os.environ, WINEPREFIX=str(TARGET / "wine"), WINEDEBUG="-all", WINEDLLOVERRIDES="mscoree,mshtml=")


def run_masters(out: Path, *args: Path | str) -> dict[str, dict[tuple[str, str], dict[str, np.ndarray]]]:
    """Both masters with the same arguments (paths given as Path are translated for Wine); their result
    files read back by platform."""
    for exe in (MASTER_LINUX, MASTER_WIN64):
        if not exe.is_file():
            pytest.fail(f"{exe} is missing: run `make test-master`")
    out.mkdir(parents=True, exist_ok=True)
    linux_args = [str(a) for a in args]
    subprocess.run([str(MASTER_LINUX), *linux_args, "--out", str(out / "linux64.csv")], check=True, capture_output=True)
    (TARGET / "wine").mkdir(exist_ok=True)
    wine_args = [wine_path(a) if isinstance(a, Path) else a for a in args]
    wine = subprocess.run([WINE, str(MASTER_WIN64), *wine_args, "--out", wine_path(out / "win64.csv")],
                          env=WINE_ENV, capture_output=True, text=True, timeout=600)
    assert wine.returncode == 0, wine.stderr[-3000:]
    return {"linux64": read_loops(out / "linux64.csv"), "win64": read_loops(out / "win64.csv")}


def read_loops(path: Path) -> dict[tuple[str, str], dict[str, np.ndarray]]:
    """`(plant, method) -> {column: values over the steps}` of a test master's result file (`step`, `trial`,
    the plant's state, then the controller's torques and, for the arm, its tracking errors)."""
    rows = defaultdict(list)
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        assert header[:4] == ["plant", "method", "step", "trial"], header
        for row in reader:
            rows[row[0], row[1]].append([float(v) for v in row[2:]])
    columns = header[2:]
    return {k: dict(zip(columns, np.array(v).T)) for k, v in rows.items()}


def angles(loop: dict[str, np.ndarray]) -> np.ndarray:
    """The joint angles of a loop, steps × joints (`q1, q2` or `q_<joint>`)."""
    return np.array([v for k, v in loop.items() if k in ("q1", "q2") or k.startswith("q_")]).T


FMI_VERSIONS = ("2.0", "3.0")


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, dict[str, dict[tuple[str, str], dict[str, np.ndarray]]]]:
    """Both masters' runs of the two-link FMUs of the cross-check layout (the same archives), through
    FMI 2.0 (the `fmi` crate) and FMI 3.0 (the master's own fmi3* calls): `{fmi: {platform: loops}}`."""
    fmus = tmp_path_factory.mktemp("fmus")
    (fmus / "fmi3").mkdir()
    for fmi, folder in (("2.0", fmus), ("3.0", fmus / "fmi3")):
        for model in MODELS:
            (src,) = CROSS_CHECK.glob(f"{fmi}/cs/linux64/fosmc/*/{model}/{model}.fmu")
            shutil.copy(src, folder / f"{model}.fmu")
    out = tmp_path_factory.mktemp("runs")
    return {fmi: run_masters(out / fmi, "--fmi", fmi[0], "--fmu-dir", fmus) for fmi in FMI_VERSIONS}


@pytest.mark.parametrize("fmi", FMI_VERSIONS)
def test_wine_runs_every_loop_and_restores_every_state(runs, fmi):
    """The master exits 0 only if every call succeeded and both replays from the saved FMU states (set
    directly, and deserialised into fresh instances) gave its first run's second half bit for bit."""
    by_platform = runs[fmi]
    assert sorted(by_platform["win64"]) == sorted(by_platform["linux64"]) == sorted((p, m) for p in ("fosmc_plant", "fosmc_mujoco") for m in METHODS)
    for key, loop in by_platform["win64"].items():
        assert set(loop) == {"step", "trial", "q1", "q2", "dq1", "dq2", "tau1", "tau2"}, key
        values = np.array(list(loop.values()))
        assert values.shape == (8, 10_000) and np.isfinite(values).all(), key


# The Windows libraries' sin, cos, exp, pow, ln and expm1 are MinGW-w64's C runtime's, not glibc's: for a
# small fraction of arguments they round the other way in the last bit (the first difference of a loop is
# one of those, ~1e-17 rad). Ten of the twelve loops stay within 1e-12 rad over both trials (at most
# 2e-14 measured). rfism (RBF network + fractional surface + the pure sign(s) of the robust term) amplifies
# it: from the disturbance pulse (t = 3 s) on, sign(s) switches at a sample a step apart on the two
# platforms where s passes through zero, and the difference grows to 2e-9 rad in the first trial and
# 4e-8 rad in the second (measured); bounded here at 1e-6 rad.
LAST_BIT = 1e-15  # rad: a few ulp of angles of order 1
TOLERANCE = defaultdict(lambda: 1e-12, {"rfism": 1e-6})  # rad


@pytest.mark.parametrize("fmi", FMI_VERSIONS)
def test_wine_results_equal_linux_to_the_last_bits_of_the_math_libraries(runs, fmi):
    for key, linux in runs[fmi]["linux64"].items():
        dq = np.abs(angles(runs[fmi]["win64"][key]) - angles(linux)).max(axis=1)
        differs = np.flatnonzero(dq > 0)
        if differs.size:
            assert dq[differs[0]] <= LAST_BIT, (key, differs[0], dq[differs[0]])
        assert dq.max() <= TOLERANCE[key[1]], (key, dq.max())


def test_fmi3_loops_equal_fmi2_loops_bit_for_bit_on_each_platform(runs):
    """Each archive carries one library for both standards: on one platform the FMI 3.0 calls give the
    FMI 2.0 calls' numbers exactly (tolerance 0)."""
    for platform in ("linux64", "win64"):
        fmi2, fmi3 = runs["2.0"][platform], runs["3.0"][platform]
        assert sorted(fmi2) == sorted(fmi3)
        for key, loop in fmi2.items():
            for column, values in loop.items():
                assert np.array_equal(values, fmi3[key][column]), (platform, key, column)


# The arm controller FMU of an MJCF with the MuJoCo plant FMU of the same MJCF: the six-joint gallery arm
# (models/six_joint_arm.xml), both FMUs packaged here for linux64 and win64, FMI 2.0 and 3.0.
ARM = REPO / "models" / "six_joint_arm.xml"
WIN64_MUJOCO_DIR = TARGET / "mujoco-win64"
WIN64_MUJOCO_FMU_LIB = WIN64_BIN / "fosmc_mujoco_fmu_cdylib.dll"


@pytest.fixture(scope="module")
def arm_runs(tmp_path_factory) -> dict[str, dict[str, dict[tuple[str, str], dict[str, np.ndarray]]]]:
    """Both masters' runs of the arm pair (`--arm`: six methods, two 5 s trials, states restored and
    deserialised halfway): `{fmi: {platform: loops}}`."""
    from conftest import MUJOCO_LIB, MUJOCO_PACKAGER

    for needed in (MUJOCO_PACKAGER, WIN64_MUJOCO_FMU_LIB, WIN64_MUJOCO_DIR / "mujoco.dll"):
        if not needed.exists():
            pytest.fail(f"{needed} is missing: run `make fmus` (win64 needs the default PLATFORMS)")
    d = tmp_path_factory.mktemp("arm")
    win64 = ["--win64-lib", str(WIN64_MUJOCO_FMU_LIB), "--win64-mujoco-dir", str(WIN64_MUJOCO_DIR)]
    result = {}
    for fmi in FMI_VERSIONS:
        controller, plant = d / fmi / "controller.fmu", d / fmi / "plant.fmu"
        for role, out in (["--controller"], controller), ([], plant):
            subprocess.run([str(MUJOCO_PACKAGER), *role, "--mjcf", str(ARM), "--out", str(out), "--fmi", fmi[0],
                            "--mujoco-dir", str(MUJOCO_LIB), *win64], check=True, capture_output=True)
        result[fmi] = run_masters(d / fmi / "runs", "--fmi", fmi[0], "--arm", controller, plant)
    return result


ARM_JOINTS = ("base_yaw", "shoulder", "elbow", "wrist_roll", "wrist_pitch", "flange_roll")


@pytest.mark.parametrize("fmi", FMI_VERSIONS)
def test_wine_runs_the_arm_controller_fmu_with_its_mujoco_plant(arm_runs, fmi):
    by_platform = arm_runs[fmi]
    assert sorted(by_platform["win64"]) == sorted(by_platform["linux64"]) == sorted(("plant", m) for m in METHODS)
    columns = {"step", "trial"} | {f"{k}_{j}" for k in ("q", "dq", "tau", "e") for j in ARM_JOINTS}
    for key, loop in by_platform["win64"].items():
        assert set(loop) == columns, key
        values = np.array(list(loop.values()))
        assert values.shape == (len(columns), 10_000) and np.isfinite(values).all(), key


# The arm's loops differ between the platforms from the last bits on too (first difference ≤ LAST_BIT),
# here also from mujoco.dll (MSVC's build) against libmujoco.so (GCC's) in the controller's mj_inverse
# and the plant's mj_step. The controller FMU starts from gains sized to this arm, as `arm-experiment`
# sizes them, so no method chatters and the differences stay at the last bits: measured ≤ 3.2e-14 rad,
# rfism 7.4e-9 rad (its network's weights integrate them over the trial, as on the two-link loops).
# Bounded as the two-link loops are. (With the library's unsized gains the robust variants chattered and
# the platforms parted by up to 7e-3 rad; `--no-sizing` still packages that controller.)
ARM_TOLERANCE = defaultdict(lambda: 1e-12, {"rfism": 1e-6})  # rad


@pytest.mark.parametrize("fmi", FMI_VERSIONS)
def test_wine_arm_results_equal_linux_to_the_math_libraries(arm_runs, fmi):
    for key, linux in arm_runs[fmi]["linux64"].items():
        win = arm_runs[fmi]["win64"][key]
        dq = np.abs(angles(win) - angles(linux)).max(axis=1)
        differs = np.flatnonzero(dq > 0)
        if differs.size:
            assert dq[differs[0]] <= LAST_BIT, (key, differs[0], dq[differs[0]])
        assert dq.max() <= ARM_TOLERANCE[key[1]], (key, dq.max())


#: The arms of the test below. The Franka kitchen (its MJCF's `../franka_assets/` staged under
#: resources/model/) passes it too, but takes 36 s here against the Jaco's 6 s (the test master instantiates
#: each FMU several times per method, compiling the kitchen's 14 MB of meshes under Wine each time); it was
#: run once (5 s trial: Windows against Linux ≤ 1.1e-14 rad) and is left out of `make test` for its time.
WINE_MESH_ARMS = ["jaco"]


@pytest.mark.parametrize("arm", WINE_MESH_ARMS)
def test_wine_runs_the_fmus_of_mjcfs_with_files_in_other_folders(arm, tmp_path):
    """The MuJoCo FMUs of a published arm whose MJCF names files in other folders (the Jaco's meshes below
    it) instantiate under Wine: the GUID holds the files' SHA-256 with `/`-separated names on both
    platforms (with the host's separator a Windows FMU refused its own files). 0.5 s of each method, FMI
    2.0, bounded against Linux as the six-joint arm (measured on 5 s: ≤ 1.6e-14 rad)."""
    from conftest import MUJOCO_LIB, MUJOCO_PACKAGER
    from test_arms_nobody_here_wrote import ARM_JOINTS, ARMS, package_file

    mjcf = package_file(*ARMS[arm])
    win64 = ["--win64-lib", str(WIN64_MUJOCO_FMU_LIB), "--win64-mujoco-dir", str(WIN64_MUJOCO_DIR)]
    controller, plant = tmp_path / "controller.fmu", tmp_path / "plant.fmu"
    for role, out in (["--controller"], controller), ([], plant):
        subprocess.run([str(MUJOCO_PACKAGER), *role, "--mjcf", str(mjcf), "--out", str(out), "--mujoco-dir", str(MUJOCO_LIB),
                        *win64], check=True, capture_output=True)
    runs = run_masters(tmp_path / "runs", "--arm", controller, plant, "--trial-length", "0.5", "--trials", "1")
    assert sorted(runs["win64"]) == sorted(runs["linux64"]) == sorted(("plant", m) for m in METHODS)
    for key, linux in runs["linux64"].items():
        win = runs["win64"][key]
        assert angles(win).shape == (500, len(ARM_JOINTS[arm])) and np.isfinite(angles(win)).all(), key
        assert np.abs(angles(win) - angles(linux)).max() <= ARM_TOLERANCE[key[1]], key
