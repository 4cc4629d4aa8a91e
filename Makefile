# The two commands of the README: `make reproduce` (the paper's comparison into results/) and
# `make test` (every Rust and Python test, with all set-up). Both work on a fresh machine.
VENV := tests/.venv
PY := $(VENV)/bin/python
APT_PACKAGES := libclang-dev libfontconfig1-dev libfreetype-dev pkg-config fonts-dejavu-core

.PHONY: reproduce test deps rust-test py-test fmus venv bench python-module

# Debian packages the build needs: libclang for the `fmi` importer's bindgen (tests); fontconfig, freetype,
# pkg-config and a font for the text in the figures. Installed only when missing (we run as root).
deps:
	@if ! dpkg -s $(APT_PACKAGES) >/dev/null 2>&1; then \
		apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $(APT_PACKAGES); \
	fi

reproduce: deps
	cargo run --release -- reproduce

test: deps rust-test py-test

# One build profile for everything (release): the experiments in the tests run in seconds, not minutes.
rust-test:
	cargo test --workspace --release

bench: deps
	cargo bench -p fosmc --bench benchmarks
	cargo bench -p fosmc-report --bench reproduce

$(PY): tests/requirements.txt
	python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r tests/requirements.txt
	touch $(PY)

venv: $(PY)

# Both FMI 2.0 Co-Simulation FMUs into target/fmu/ (fosmc_controller.fmu, fosmc_plant.fmu).
# `cargo run` alone builds only the rlib the packager links, not the cdylib it packages: build both.
fmus:
	cargo build --release -p fosmc-fmu --lib
	cargo run --release -p fosmc-fmu --bin package-fmus

# The Python module `fosmc` (python/: PyO3 + maturin) as an abi3 wheel into target/wheels, installed into
# the test venv (a user: `pip install ./python`).
python-module: venv
	rm -f target/wheels/fosmc-*.whl
	$(VENV)/bin/maturin build --release --quiet -m python/Cargo.toml -o target/wheels
	$(PY) -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps target/wheels/fosmc-*.whl

py-test: venv fmus python-module
	$(PY) -m pytest tests -q
