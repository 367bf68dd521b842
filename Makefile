# The README's two commands are `make demo` and `make test`; every target builds
# .venv on first use so a fresh clone needs nothing but python3.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed

.PHONY: demo test test-all reproduce bench bench-sb3 lint clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev,gym,ray,tune]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/animat reproduce --chapter 2

# two pytest workers, a test file each (pytest-xdist): about 7 minutes on two cores, 14 serially
test: $(STAMP)
	$(BIN)/python -m pytest -q -n 2 --dist loadfile

test-all: $(STAMP)
	$(BIN)/python -m pytest -q -n 2 --dist loadfile -m ''

reproduce: $(STAMP)
	$(BIN)/animat reproduce

# engine against hand-written loops, raw pymunk and `import numpy`; each ends with RATIO lines (benchmarks/README.md)
bench: $(STAMP)
	$(BIN)/python benchmarks/overhead.py
	$(BIN)/python benchmarks/gbf_step.py
	$(BIN)/python benchmarks/cartpole_throughput.py
	$(BIN)/python benchmarks/arena_throughput.py
	$(BIN)/python benchmarks/startup.py
	$(BIN)/python benchmarks/pruning.py
	$(BIN)/python benchmarks/sweep_rows.py

# animat's pole balancers against SB3's PPO/A2C/DQN on CartPole-v1 (issue 5); needs the extra bench
# (stable-baselines3, torch==2.13.0 CPU). Options: make bench-sb3 BENCH_ARGS="--seeds 5 --budget 200000"
bench-sb3: $(STAMP)
	$(BIN)/python -m pip install --quiet -e '.[bench]'
	$(BIN)/python benchmarks/cartpole_vs_sb3.py $(BENCH_ARGS)

# ruff, then the import contracts of pyproject.toml ([tool.importlinter]; docs/architecture.md)
lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/python tools/lint_imports.py

clean:
	rm -rf $(VENV) runs .pytest_cache
