# Two commands do all set-up on a fresh machine: `make train` and `make test`.
PYTHON ?= python3.11
VENV   := .venv
PY     := $(VENV)/bin/python
PIP    := $(PY) -m pip
STAMP  := $(VENV)/.installed-dev
DOCS_STAMP := $(VENV)/.installed-docs
# torch must be pinned and installed first: an unpinned torch pulls a multi-GB CUDA build.
TORCH  := torch==2.13.0
# The scripted gait make train compares with: tuned once by CMA-ES (make tune-gait), committed.
GAIT   := benchmarks/results/scripted/forward_serpenoid.json

.PHONY: venv install test test-slow test-convergence lint format docs train tune-gait tune-configs results clean fig2 fig-shapes bench

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PIP) install --upgrade pip setuptools wheel

$(STAMP): $(PY) pyproject.toml
	$(PIP) install $(TORCH)
	$(PIP) install -e ".[dev]"
	@# compile the numba kernels into their cache once, here, not in every first process
	$(PY) -m snake_env.warmup
	touch $(STAMP)

venv install: $(STAMP)

lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .

format: $(STAMP)
	$(VENV)/bin/ruff format .
	$(VENV)/bin/ruff check --fix .

# -n auto: one pytest worker per core (pytest-xdist); plain `pytest -q` runs serially.
test: lint
	$(VENV)/bin/pytest -q -n auto

# The docs site into site/: strict, so a broken link, anchor or API reference fails (CI runs it).
# mkdocstrings reads the sources without importing them: the docs extra needs no torch.
$(DOCS_STAMP): $(PY) pyproject.toml
	$(PIP) install -e ".[docs]"
	touch $(DOCS_STAMP)

docs: $(DOCS_STAMP)
	NO_MKDOCS_2_WARNING=1 $(VENV)/bin/mkdocs build --strict --site-dir site

# the slow tests CI runs; the physics-convergence check is its own target (below)
test-slow: $(STAMP)
	$(VENV)/bin/pytest -m "slow and not convergence"

# The convergence table as a test (every case at its family's default rate against the committed
# reference at 8x that rate; a few minutes on 2 cores, rolling's 1920 Hz the longest). Not in CI:
# the reference was made on one machine, and a learned policy's closed loop can differ in the last
# digits on another CPU (numba compiles for the host), which would move the thinnest margins
# (rolling's power: 8.2 of 10 %).
test-convergence: $(STAMP)
	$(VENV)/bin/pytest -m convergence -n auto

train: $(STAMP)
	$(VENV)/bin/snake train configs/forward_ppo.yaml --run-dir runs/forward_ppo --overwrite
	@# the policy's evaluation and the scripted gait's, side by side (one core each); then both outputs
	$(VENV)/bin/snake baseline configs/forward_ppo.yaml --from $(GAIT) \
	    --json runs/forward_ppo/baseline.json > runs/forward_ppo/baseline.log 2>&1 & pid=$$!; \
	$(VENV)/bin/snake evaluate runs/forward_ppo --episodes 10 --json runs/forward_ppo/eval.json; \
	status=$$?; wait $$pid; base=$$?; cat runs/forward_ppo/baseline.log; \
	[ $$status -eq 0 ] && [ $$base -eq 0 ]
	$(VENV)/bin/snake report runs/forward_ppo
	@grep -m1 "scripted gait\*\*" runs/forward_ppo/report.md || true
	@echo "Report: runs/forward_ppo/report.md"

# Search the scripted reference gait again (128 CMA-ES evaluations of 2 full episodes; minutes).
tune-gait: $(STAMP)
	$(VENV)/bin/snake baseline configs/forward_ppo.yaml --json $(GAIT)

# Tune PPO for every action space with the same budget (one Optuna study each: 6 trials x
# 32 768 steps, from the scripted gaits of the collected scripted sweep; about 2.5 h on 2
# cores) and write configs/tuned/. Resumable: a study is joined, and runs what it lacks.
tune-configs: $(STAMP)
	$(PY) -m agents.tune_families

# The experiment suite as sweep files (about two days of CPU on 2 cores; not part of CI), then
# docs/RESULTS.md from their results. Resumable: running it again skips finished trials and
# resumes interrupted ones. SWEEPS=DIR puts the run folders elsewhere; SNAKE_SWEEP_ARGS adds
# e.g. `--address auto` (a Ray cluster) or `--max-concurrent 1`.
SWEEPS ?= runs/sweeps
# The scripted gaits are collected before the learning sweeps: families_tuned and families_warm
# start each family at the gait committed under benchmarks/results/sweeps/scripted/, and
# families_tuned takes its PPO settings from configs/tuned/ (make tune-configs).
LEARNING := default_seeds families_tuned families_warm families goal path terrain terrain_slope terrain_tuned
results: $(STAMP)
	for s in scripted $(LEARNING); do $(VENV)/bin/snake sweep configs/sweeps/$$s.yaml --check > /dev/null || exit 1; done
	$(VENV)/bin/snake sweep configs/sweeps/scripted.yaml --storage $(SWEEPS) $(SNAKE_SWEEP_ARGS)
	$(PY) -m benchmarks.report collect --storage $(SWEEPS)
	for s in $(LEARNING); do \
	    $(VENV)/bin/snake sweep configs/sweeps/$$s.yaml --storage $(SWEEPS) $(SNAKE_SWEEP_ARGS) || exit 1; done
	$(PY) -m benchmarks.report all --storage $(SWEEPS)

fig2: $(STAMP)
	$(PY) -m snake_env.figures fig2 --out docs/figures/fig2_bezier_chain.png

fig-shapes: $(STAMP)
	$(PY) -m snake_env.figures shapes --out docs/figures/shape_gallery.png

bench: $(STAMP)
	$(PY) -m benchmarks.geometry.discretization
	$(PY) -m benchmarks.physics.convergence
	$(PY) -m benchmarks.physics.throughput
	$(PY) -m benchmarks.physics.env_throughput
	$(PY) -m benchmarks.physics.env_overhead

clean:
	rm -rf $(VENV) build site *.egg-info .pytest_cache .ruff_cache
