# All set-up on a fresh Debian machine: `make demo` or `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
APT_PACKAGES := liggghts liggghts-doc openmpi-bin
# a single-node Slurm for the `slurm` tests (tests/slurm/start.sh starts it; the test
# session stops what it started, tests/slurm/stop.sh, and says so at its end)
APT_PACKAGES += slurmctld slurmd slurm-client munge
# srun --mpi=pmix: Slurm's PMIx plugin loads the unversioned libpmix.so (docs/how-to/run-on-slurm.md)
APT_PACKAGES += libpmix-dev
# headless Chromium for the `browser` test that opens the report's page (tests/test_report.py)
APT_PACKAGES += chromium
JOBS   ?= $(shell nproc)

.PHONY: install apt venv test test-fast test-solver test-slurm demo bench reliability scaling scene-code golden golden-record lint format clean

install: apt venv

# Debian packages, only when one is missing; --no-install-recommends keeps
# ParaView and a desktop stack out.
apt:
	@missing=""; for p in $(APT_PACKAGES); do \
	  dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  SUDO=""; [ "$$(id -u)" = 0 ] || SUDO=sudo; \
	  $$SUDO apt-get update -q && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q --no-install-recommends $$missing; \
	fi

venv: $(BIN)/.installed

$(BIN)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -e '.[test]'
	touch $@

test: install
	$(BIN)/python -m pytest -q

# ruff (lint, import order, layout) and mypy over the modules [tool.mypy] lists
lint: install
	$(BIN)/ruff check gslrun tests scripts
	$(BIN)/ruff format --check gslrun tests scripts
	$(BIN)/mypy

format: install
	$(BIN)/ruff check --fix gslrun tests scripts
	$(BIN)/ruff format gslrun tests scripts

# the three kinds of test, each on its own (`make test` runs them all)
test-fast: install
	$(BIN)/python -m pytest -q -m "not solver and not slurm and not browser"
test-solver: install
	$(BIN)/python -m pytest -q -m "solver and not slurm"
test-slurm: install
	$(BIN)/python -m pytest -q -m slurm

demo: install
	$(BIN)/gslrun sweep studies/quick.yaml --jobs $(JOBS)
	$(BIN)/gslrun compare studies/quick.yaml

bench: install
	$(BIN)/gslrun bench

# The trust counts of docs/results/reliability.md: tracebacks, wrong acceptances,
# silent drops, damaged results believed, orphans (all must be 0); then the
# generated-input properties with 10 times `make test`'s examples.
reliability: install
	$(BIN)/python scripts/reliability_report.py
	HYPOTHESIS_PROFILE=reliability $(BIN)/python -m pytest -q tests/test_properties.py

# Solver throughput, memory and 1 against 2 MPI ranks on the paper's grain
# (docs/results/speed-and-cost.md, gslrun/batch/estimate.py); tens of minutes, best on a quiet machine.
scaling: install
	nice -n 19 $(BIN)/python scripts/mpi_scaling.py

# The result regression guard (docs/explanation/golden.md): rerun the golden
# study from an empty folder and compare it with studies/golden/record.json.
golden: install
	rm -rf runs/golden && GSLRUN_BED_CACHE=runs/golden/beds $(BIN)/gslrun golden --output runs/golden
golden-record: install
	rm -rf runs/golden && GSLRUN_BED_CACHE=runs/golden/beds $(BIN)/gslrun golden --output runs/golden --record "$(REASON)"

# Re-record the scene code's hash for the guard test (tests/test_scene_version.py),
# after bumping SCENE_VERSION in gslrun/store/keys.py or after a refactor that changes no result.
scene-code: venv
	$(BIN)/python -m gslrun.store.keys > tests/data/scene_code.json

clean:
	rm -rf $(VENV) runs
