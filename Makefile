# The two commands of the README: `make reproduce` (the paper's comparison into results/) and
# `make test` (every Rust and Python test, with all set-up). Both work on a fresh machine.
VENV := tests/.venv
PY := $(VENV)/bin/python
APT_PACKAGES := libclang-dev libfontconfig1-dev libfreetype-dev pkg-config fonts-dejavu-core

.PHONY: reproduce test deps rust-test py-test fmus ssp venv bench python-module mujoco-lib mujoco-fmu controller-fmu doc arm-experiment \
	tune lint win64-deps mujoco-win64 win64-libs test-master cross-check video-deps video

# Debian packages the build needs: libclang for the `fmi` importer's bindgen (tests); fontconfig, freetype,
# pkg-config and a font for the text in the figures. Installed only when missing (we run as root).
deps:
	@if ! dpkg -s $(APT_PACKAGES) >/dev/null 2>&1; then \
		apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $(APT_PACKAGES); \
	fi

reproduce: deps
	cargo run --release -- reproduce

# The videos (video/, `--video` of `fosmc reproduce` and `arm-experiment`, `render-trajectory`): MuJoCo's
# renderer offscreen in a surfaceless EGL context needs Mesa's EGL (libegl1, libegl-mesa0) and its software
# rasteriser (libgl1-mesa-dri; no display, no GPU); ffmpeg encodes H.264 (libx264) and the GIF. Installed
# only when missing.
VIDEO_APT_PACKAGES := libegl1 libegl-mesa0 libgl1-mesa-dri ffmpeg

video-deps:
	@if ! dpkg -s $(VIDEO_APT_PACKAGES) >/dev/null 2>&1; then \
		apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $(VIDEO_APT_PACKAGES); \
	fi

# `make reproduce` with a video of each method's first and last trial: results/videos/<method>.mp4, .gif.
video: deps video-deps mujoco-lib
	cargo build --release -p fosmc-video
	cargo run --release -- reproduce --video

test: deps rust-test py-test

# One build profile for everything (release): the experiments in the tests run in seconds, not minutes.
# The API docs are built too, with warnings as errors (a broken intra-doc link fails the run; ~10 s).
rust-test: mujoco-lib doc lint
	cargo test --workspace --release

# The habits CI keeps: the tree as rustfmt.toml formats it, and clippy's default set clean (warnings as
# errors) on every crate and target.
lint: mujoco-lib
	@cargo fmt --version >/dev/null 2>&1 && cargo clippy --version >/dev/null 2>&1 || rustup component add rustfmt clippy
	cargo fmt --all -- --check
	cargo clippy --release --workspace --all-targets -- -D warnings

doc: mujoco-lib
	RUSTDOCFLAGS="-D warnings" cargo doc --release --no-deps --workspace

bench: deps mujoco-lib
	cargo bench -p fosmc --bench benchmarks
	cargo bench -p fosmc --bench endless
	cargo bench -p fosmc-report --bench reproduce
	cargo bench -p fosmc-mujoco-fmu --bench mujoco_fmu
	cargo bench -p fosmc-mujoco-fmu --bench arm

# requirements-nodeps.txt: packages the tests take files from (the Jaco MJCF of dm-control), without their
# dependency trees, which would conflict with requirements.txt's pins.
$(PY): tests/requirements.txt tests/requirements-nodeps.txt
	python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r tests/requirements.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps -r tests/requirements-nodeps.txt
	touch $(PY)

venv: $(PY)

# MuJoCo for the MuJoCo crates (mujoco/, fmu/mujoco, report/arm; mujoco-rs): the pinned wheel's
# libmujoco.so.3.17.0 (its SONAME, so the FMU's library records exactly that file as NEEDED) and its
# licence texts (Apache-2.0, and
# the third-party notices; packaged into the FMU's licenses/) copied into a link folder with the
# libmujoco.so link the linker looks for. .cargo/config.toml points MUJOCO_DYNAMIC_LINK_DIR here; every
# cargo command that builds the workspace needs this folder first. Nothing is downloaded.
MUJOCO_LIB_DIR := target/mujoco-lib
MUJOCO_SO := libmujoco.so.3.17.0

MUJOCO_WHEEL = $(firstword $(wildcard $(VENV)/lib/python3*/site-packages/mujoco) mujoco-wheel-missing-from-$(VENV))

$(MUJOCO_LIB_DIR)/libmujoco.so: $(PY)
	mkdir -p $(MUJOCO_LIB_DIR)
	cp -f $(MUJOCO_WHEEL)/$(MUJOCO_SO) $(MUJOCO_LIB_DIR)/$(MUJOCO_SO)
	cp -f $(MUJOCO_WHEEL)-*.dist-info/licenses/LICENSE $(MUJOCO_LIB_DIR)/LICENSE
	cp -f $(MUJOCO_WHEEL)-*.dist-info/licenses/LICENSES_THIRD_PARTY.md $(MUJOCO_LIB_DIR)/LICENSES_THIRD_PARTY.md
	ln -sf $(MUJOCO_SO) $@

mujoco-lib: $(MUJOCO_LIB_DIR)/libmujoco.so

# The platforms every FMU carries: `make fmus PLATFORMS=linux64` builds this machine's only (no MinGW, no
# Wine, no Windows MuJoCo). win64 is cross-compiled (x86_64-pc-windows-gnu through rustup, MinGW-w64's
# linker from Debian; .cargo/config.toml links the C runtime statically) and tested under Wine (win64-test).
PLATFORMS ?= linux64 win64
WIN64 := $(filter win64,$(PLATFORMS))
WIN64_TARGET := x86_64-pc-windows-gnu
WIN64_LIB_DIR := target/$(WIN64_TARGET)/release
WIN64_APT_PACKAGES := gcc-mingw-w64-x86-64 mingw-w64-tools wine64
# Debian's wine64 package installs the 64-bit loader here (the `wine` wrapper is another package).
WINE ?= /usr/lib/wine/wine64
# Wine's own prefix (created on its first start, ~20 s), kept in target/ so nothing outside the tree changes.
WINE_ENV = WINEPREFIX=$(abspath target/wine) WINEDEBUG=-all WINEDLLOVERRIDES="mscoree,mshtml="

# MinGW-w64 (the linker; gendef and dlltool for the import library), Wine (the tests) and the Rust target,
# each only when missing (we run as root).
win64-deps:
	@if ! dpkg -s $(WIN64_APT_PACKAGES) >/dev/null 2>&1; then \
		apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $(WIN64_APT_PACKAGES); \
	fi
	@rustup target list --installed | grep -qx $(WIN64_TARGET) || rustup target add $(WIN64_TARGET)

# MuJoCo for Windows: mujoco.dll from the pinned win_amd64 wheel (tests/requirements-win64.txt, fetched from
# PyPI like the venv; the same release as libmujoco, so the FMUs' licences/ cover it), and the import library
# mujoco.lib that mujoco-rs looks for in MUJOCO_DYNAMIC_LINK_DIR (MinGW's ld takes it for -lmujoco), made
# from the DLL's export table.
MUJOCO_WIN64_DIR := target/mujoco-win64

$(MUJOCO_WIN64_DIR)/mujoco.lib: tests/requirements-win64.txt | $(PY) win64-deps
	rm -rf $(MUJOCO_WIN64_DIR) && mkdir -p $(MUJOCO_WIN64_DIR)/wheel
	$(PY) -m pip download --quiet --disable-pip-version-check --no-deps --only-binary=:all: --platform win_amd64 \
		--python-version 3.11 --implementation cp -r tests/requirements-win64.txt -d $(MUJOCO_WIN64_DIR)/wheel
	cd $(MUJOCO_WIN64_DIR) && $(abspath $(PY)) -c 'import glob, zipfile; \
		open("mujoco.dll", "wb").write(zipfile.ZipFile(glob.glob("wheel/mujoco-*.whl")[0]).read("mujoco/mujoco.dll"))'
	cd $(MUJOCO_WIN64_DIR) && gendef mujoco.dll 2>/dev/null && x86_64-w64-mingw32-dlltool -d mujoco.def -D mujoco.dll -l mujoco.lib

mujoco-win64: $(MUJOCO_WIN64_DIR)/mujoco.lib

# The two FMU libraries for Windows (fosmc_fmu_cdylib.dll, fosmc_mujoco_fmu_cdylib.dll) into
# target/x86_64-pc-windows-gnu/release/, linked against the Windows MuJoCo.
win64-libs: mujoco-win64
	MUJOCO_DYNAMIC_LINK_DIR=$(abspath $(MUJOCO_WIN64_DIR)) cargo build --release --target $(WIN64_TARGET) -p fosmc-fmu-cdylib -p fosmc-mujoco-fmu-cdylib

# The test master (fmu/test-master) for both platforms: the Windows one runs under Wine
# (tests/test_win64.py). FMI 2.0 goes through the `fmi` crate, FMI 3.0 through the master's own calls
# (fmu/test-master/src/fmi3.rs). bindgen (the `fmi` crate's FMI headers) parses MinGW's headers with libclang,
# which needs its own intrinsics headers named for this target. The stand-in bcryptprimitives.dll (see its
# source) goes beside the Windows executable, for Wine 8 only.
TEST_MASTER_WIN64 := $(WIN64_LIB_DIR)/fmu-test-master.exe
CLANG_INCLUDE = $(firstword $(wildcard /usr/lib/llvm-*/lib/clang/*/include))

test-master: deps $(if $(WIN64),win64-deps)
	cargo build --release -p fosmc-fmu-test-master
ifneq ($(WIN64),)
	BINDGEN_EXTRA_CLANG_ARGS_x86_64_pc_windows_gnu="-isystem $(CLANG_INCLUDE)" cargo build --release --target $(WIN64_TARGET) -p fosmc-fmu-test-master
	x86_64-w64-mingw32-gcc -O2 -shared -static-libgcc -o $(WIN64_LIB_DIR)/bcryptprimitives.dll fmu/test-master/wine/bcryptprimitives.c -ladvapi32
endif

# The FMI Cross-Check layout of the FMUs just built (FMI 2.0 and 3.0 under
# target/cross-check/fmus/<2.0|3.0>/cs/<linux64|win64>/fosmc/<version>/<model>/: the .fmu, _in.csv, _ref.csv,
# _ref.opt, ReadMe.txt), each platform's and standard's part written by the test master from its own run of
# the loops through that standard's C ABI (the win64 part under Wine). tests/test_cross_check.py validates it
# with fmpy.
CROSS_CHECK_DIR := target/cross-check
WINE_PATH = Z:$(subst /,\,$(abspath $(1)))

cross-check: fmus test-master
	rm -rf $(CROSS_CHECK_DIR) && mkdir -p $(CROSS_CHECK_DIR) target/test-master
	for fmi in 2 3; do \
		target/release/fmu-test-master --fmi $$fmi --fmu-dir target/fmu --out target/test-master/linux64-fmi$$fmi-loops.csv \
			--cross-check $(CROSS_CHECK_DIR) || exit 1; \
	done
ifneq ($(WIN64),)
	mkdir -p target/wine
	for fmi in 2 3; do \
		$(WINE_ENV) $(WINE) $(TEST_MASTER_WIN64) --fmi $$fmi --fmu-dir '$(call WINE_PATH,target/fmu)' \
			--out '$(call WINE_PATH,target/test-master)\win64-fmi'$$fmi'-loops.csv' --cross-check '$(call WINE_PATH,$(CROSS_CHECK_DIR))' || exit 1; \
	done
endif

# The packagers' options for the win64 half of an archive (empty with PLATFORMS=linux64).
WIN64_FMU_OPTIONS = $(if $(WIN64),--win64-lib $(WIN64_LIB_DIR)/fosmc_fmu_cdylib.dll)
WIN64_MUJOCO_OPTIONS = $(if $(WIN64),--win64-lib $(WIN64_LIB_DIR)/fosmc_mujoco_fmu_cdylib.dll --win64-mujoco-dir $(MUJOCO_WIN64_DIR))

# Both FMI 2.0 Co-Simulation FMUs into target/fmu/ (fosmc_controller.fmu, fosmc_plant.fmu), and the MuJoCo FMU;
# the same three in FMI 3.0 into target/fmu/fmi3/ under the same names; each with the PLATFORMS above
# (linux64 and win64 by default).
# The packager links the models (fmu/fosmc), not the shared library it packages (fmu/fosmc/cdylib): build both.
fmus: mujoco-fmu
	cargo build --release -p fosmc-fmu-cdylib
	cargo run --release -p fosmc-fmu --bin package-fmus -- $(WIN64_FMU_OPTIONS)
	cargo run --release -p fosmc-mujoco-fmu --bin package-mujoco-fmu -- --mjcf models/two_link_arm.xml --out target/fmu/fmi3/fosmc_mujoco.fmu --plant-compat --fmi 3 $(WIN64_MUJOCO_OPTIONS)

# The closed loop as one SSP 1.0 archive, target/fmu/fosmc_loop.ssp (fmu/ssp): the controller FMU and the
# MuJoCo plant FMU, their connections, the default experiment, one parameter set per method (.ssv) and one
# variant SSD per method. Packaged from the FMUs just built.
ssp: fmus
	cargo run --release -p fosmc-ssp --bin package-ssp

# The MuJoCo plant FMU of an MJCF (fmu/mujoco, its shared library fmu/mujoco/cdylib):
# `make mujoco-fmu MJCF=arm.xml OUT=arm.fmu`. The project's arm is packaged with --plant-compat (the plant FMU's names and disturbance: a drop-in for fosmc_plant.fmu).
# FMI=3 packages the FMI 3.0 FMU instead (default OUT under target/fmu/fmi3/); the same for controller-fmu.
MJCF ?= models/two_link_arm.xml
FMI ?= 2
FMU_DIR = $(if $(filter 3,$(FMI)),target/fmu/fmi3,target/fmu)
OUT ?= $(FMU_DIR)/fosmc_mujoco.fmu
MUJOCO_FMU_OPTIONS ?= $(if $(CONFIG),,$(if $(filter models/two_link_arm.xml ./models/two_link_arm.xml,$(MJCF)),--plant-compat))
# An arm's plant starts every trial where arm-experiment starts it: on its defaults (the reference sized to
# the arm), NO_SIZING=1 as `arm-experiment --no-sizing`, CONFIG=results/arm/configs/ismc.toml as that file
# (its MJCF unless MJCF= is given too); package the controller FMU with the same choice.
PLANT_START = $(if $(CONFIG),--config $(CONFIG))$(if $(NO_SIZING), --no-sizing)

mujoco-fmu: mujoco-lib $(if $(WIN64),win64-libs)
	cargo build --release -p fosmc-mujoco-fmu-cdylib
	cargo run --release -p fosmc-mujoco-fmu --bin package-mujoco-fmu -- $(CONTROLLER_MJCF) $(PLANT_START) --out $(OUT) $(MUJOCO_FMU_OPTIONS) --fmi $(FMI) $(WIN64_MUJOCO_OPTIONS)

# The Python module `fosmc` (python/: PyO3 + maturin) as an abi3 wheel into target/wheels, installed into
# the test venv (a user: `pip install ./python`).
python-module: venv
	rm -f target/wheels/fosmc-*.whl
	$(VENV)/bin/maturin build --release --quiet -m python/Cargo.toml -o target/wheels
	$(PY) -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps target/wheels/fosmc-*.whl

# The controller FMU of an MJCF arm (fmu/mujoco): `make controller-fmu MJCF=arm.xml OUT=arm_controller.fmu`,
# optionally NOMINAL=nominal.xml (a separate nominal MJCF; default: the arm's own, scaled by model_scale).
# Its parameters start sized to the arm as arm-experiment sizes them, for METHOD (default ismc);
# CONFIG=results/arm/configs/rfismsc.toml starts them from a file arm-experiment wrote (its MJCF unless MJCF=
# is given too), NO_SIZING=1 from the library's defaults.
CONTROLLER_OUT = $(if $(filter command line,$(origin OUT)),$(OUT),$(FMU_DIR)/fosmc_arm_controller.fmu)
CONTROLLER_MJCF = $(if $(CONFIG),$(if $(filter command line,$(origin MJCF)),--mjcf $(MJCF)),--mjcf $(MJCF))
CONTROLLER_START = $(if $(CONFIG),--config $(CONFIG))$(if $(METHOD), --method $(METHOD))$(if $(NO_SIZING), --no-sizing)

controller-fmu: mujoco-lib $(if $(WIN64),win64-libs)
	cargo build --release -p fosmc-mujoco-fmu-cdylib
	cargo run --release -p fosmc-mujoco-fmu --bin package-mujoco-fmu -- --controller $(CONTROLLER_MJCF) $(CONTROLLER_START) --out $(CONTROLLER_OUT) $(if $(NOMINAL),--nominal $(NOMINAL)) --fmi $(FMI) $(WIN64_MUJOCO_OPTIONS)

# The six methods on an MJCF arm natively, with its report (report/arm, crate fosmc-arm):
# `make arm-experiment CONFIG=models/six_joint_arm.toml OUT=results/six_joint_arm` writes tables.md,
# metrics.csv, figures/*.png and trajectories/<method>.csv; MJCF=arm.xml instead of (or over) a CONFIG, and
# ARM_OPTIONS for any other flag of `arm-experiment --help` (e.g. "--trials 3 --no-trajectories").
ARM_OUT = $(if $(filter command line,$(origin OUT)),$(OUT),results/arm)

arm-experiment: deps mujoco-lib
	cargo run --release -p fosmc-arm --bin arm-experiment -- $(if $(CONFIG),--config $(CONFIG)) $(if $(filter command line,$(origin MJCF)),--mjcf $(MJCF)) --out $(ARM_OUT) $(ARM_OPTIONS)

# Each method's gains searched on an MJCF arm (report/arm, `tune --help`): `make tune MJCF=arm.xml` writes
# results/tune/<method>.toml (for `make arm-experiment CONFIG=...`) and results/tune/tune.md.
TUNE_OUT = $(if $(filter command line,$(origin OUT)),$(OUT),results/tune)

tune: deps mujoco-lib
	cargo run --release -p fosmc-arm --bin tune -- $(if $(CONFIG),--config $(CONFIG)) $(if $(filter command line,$(origin MJCF)),--mjcf $(MJCF)) --out $(TUNE_OUT) $(TUNE_OPTIONS)

py-test: venv video-deps fmus ssp python-module test-master cross-check
	$(PY) -m pytest tests -q
