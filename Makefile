# flexlv — the two commands of the README do all set-up on a fresh machine:
#   make demo   set-up + the main job (flexlv paper), with the runtime dependencies only
#   make test   set-up + every test (cargo test for the core, the no_std build, pytest with the
#               report in headless Chromium, the doctests, the wheel smoke test, the documentation
#               with warnings as errors), then the quality gates (make lint)
# Other targets: make build (editable install), make wheel, make docs, make lint, make bench.
SHELL := /bin/bash
VENV ?= .venv
PY := $(VENV)/bin/python
DEPS := $(VENV)/.deps-installed
OUT ?= out/paper
DIST ?= dist
DOCS_OUT ?= build/docs
WHEEL_VENV ?= build/wheel-venv
export VIRTUAL_ENV := $(abspath $(VENV))
export PATH := $(abspath $(VENV))/bin:$(PATH)

.PHONY: setup build build-demo demo test test-rust test-python test-wheel wheel docs docs-strict \
	doctest lint chromium bench clean

# Python environment: the interpreter's venv and the build tool.
$(DEPS): pyproject.toml requirements-build.txt
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -r requirements-build.txt
	touch $@

setup: $(DEPS)

# Builds the Rust extension in release mode and installs flexlv (editable) with the extras
# every developer target needs: tests, docs, quality gates (pyproject.toml).
# A version-specific extension left by an older, non-abi3 build would shadow the abi3 one.
build: $(DEPS)
	rm -f python/flexlv/_core.cpython-*.so
	$(VENV)/bin/maturin develop --release -E test,docs,dev -q

# The main job installs only what it needs: flexlv and its runtime dependencies. The release
# build prints cargo's progress (the first build compiles the Rust core: minutes on 2 cores).
build-demo: $(DEPS)
	rm -f python/flexlv/_core.cpython-*.so
	@echo "make demo: building the Rust extension in release mode (first build: several minutes)..."
	$(VENV)/bin/maturin develop --release
	@echo "make demo: built; running flexlv paper --out $(OUT)"

demo: build-demo
	$(PY) -m flexlv paper --out $(OUT)

# Quality gates (all must be clean); stubtest checks python/flexlv/_core.pyi against the built
# extension (classes, signatures, constants), with no allowlist.
lint: build
	cargo fmt --all -- --check
	cargo clippy --workspace --all-targets --release -- -D warnings
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(VENV)/bin/mypy
	$(PY) -m mypy.stubtest flexlv._core

test-rust:
	cargo test --release -p flexlv-core
	cargo build --release -p flexlv-core --no-default-features

# Headless Chromium for the report test, from the distribution's packages (idempotent).
chromium:
	bash .ci/install-chromium

test-python: build chromium
	CI=$${CI:-} $(PY) -m pytest

# The sdist, then the abi3 wheel (CPython >= 3.10) built from it (unpacked in a temporary folder)
# by the venv's maturin, offline; the compiled dependencies in target/ are reused. maturin tags the
# wheel with the oldest manylinux policy whose glibc symbols it satisfies (the build machine's
# glibc: manylinux_2_35 on Debian 12); make test-wheel checks that tag with auditwheel.
wheel: $(DEPS)
	rm -rf $(DIST)
	$(VENV)/bin/maturin sdist -o $(DIST)
	@echo "make wheel: building the wheel from $$(ls $(DIST)/*.tar.gz) (release build; cargo's progress follows)"
	tmp=$$(mktemp -d) && tar -xzf $(DIST)/flexlv-*.tar.gz -C $$tmp && \
	CARGO_TARGET_DIR=$(abspath target) $(VENV)/bin/maturin build --release \
		--manifest-path $$tmp/flexlv-*/Cargo.toml -i $(PY) -o $(abspath $(DIST)) && rm -rf $$tmp
	@ls -l $(DIST)

# The wheel's platform tag checked by auditwheel, then the wheel in a fresh venv, no Rust
# toolchain on PATH, run from outside the source tree.
test-wheel: wheel
	$(VENV)/bin/auditwheel show $(DIST)/*.whl | tee $(DIST)/auditwheel-show.txt
	$(PY) .ci/check_wheel_tag.py $(DIST)/auditwheel-show.txt $(DIST)/*.whl
	rm -rf $(WHEEL_VENV)
	python3 -m venv $(WHEEL_VENV)
	$(WHEEL_VENV)/bin/python -m pip install -q $(DIST)/*.whl
	tmp=$$(mktemp -d) && cp .ci/wheel_smoke.py $$tmp/ && cd $$tmp && \
	env -i HOME="$$HOME" PATH="$(abspath $(WHEEL_VENV))/bin:/usr/bin:/bin" \
		python wheel_smoke.py && rm -rf $$tmp

# The documentation site (Sphinx): user guide, API reference, gallery executed at build time.
docs: build
	$(PY) -m sphinx -q -b html docs $(DOCS_OUT)
	@echo "documentation: $(DOCS_OUT)/index.html"

# The same from scratch with warnings as errors (the gallery runs again).
docs-strict: build
	rm -rf $(DOCS_OUT) docs/generated docs/auto_examples
	$(PY) -m sphinx -q -W --keep-going -b html docs $(DOCS_OUT)
	@echo "documentation: $(DOCS_OUT)/index.html"

# The examples in the docstrings, run as doctests.
doctest: build
	OPENBLAS_NUM_THREADS=1 $(PY) -m pytest -q -p no:cacheprovider --doctest-modules python/flexlv

test: test-rust test-python doctest test-wheel docs-strict lint

# One benchmark run (criterion + the Python benches) written into docs/benchmarks.md.
bench: build
	$(PY) benches/write_benchmarks.py --out docs/benchmarks.md $(BENCH_ARGS)

clean:
	rm -rf $(VENV) target out build $(DIST) docs/generated docs/auto_examples
	rm -f python/flexlv/_core*.so
