# flexlv — the two commands of the README do all set-up on a fresh machine:
#   make demo   set-up + the main job (flexlv paper)
#   make test   set-up + every test (cargo test for the core, the no_std build, pytest)
SHELL := /bin/bash
VENV ?= .venv
PY := $(VENV)/bin/python
DEPS := $(VENV)/.deps-installed
OUT ?= out/paper
export VIRTUAL_ENV := $(abspath $(VENV))
export PATH := $(abspath $(VENV))/bin:$(PATH)

.PHONY: setup build demo test test-rust test-python bench bench-rust bench-python clean

# Python environment: the interpreter's venv, the build tool, and the package's own
# dependencies (runtime + the [test] extra of pyproject.toml).
$(DEPS): pyproject.toml requirements-build.txt
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -r requirements-build.txt
	touch $@

setup: $(DEPS)

# Builds the Rust extension in release mode and installs flexlv (editable) with its test extra.
build: $(DEPS)
	$(VENV)/bin/maturin develop --release -E test -q

demo: build
	$(PY) -m flexlv paper --out $(OUT)

test-rust:
	cargo test --release -p flexlv-core
	cargo build --release -p flexlv-core --no-default-features

test-python: build
	CI=$${CI:-} $(PY) -m pytest

test: test-rust test-python

bench-rust:
	cargo bench -p flexlv-core

bench-python: build
	@for f in benches/bench_*.py; do echo "== $$f"; $(PY) $$f || exit 1; done

bench: bench-rust bench-python

clean:
	rm -rf $(VENV) target out
