# slosh: set-up, run, test and benchmark targets. Everything installs itself into .venv.
PYTHON ?= python3
VENV   := .venv
# single-threaded BLAS: the solvers are sparse (see slosh_cli/cli/__init__.py)
export OPENBLAS_NUM_THREADS ?= 1
# Python's bytecode cache on: with PYTHONDONTWRITEBYTECODE set (some sandboxes and CI images set
# it) no .pyc is ever written, and every interpreter — each test worker, each `slosh` process a
# test or a sweep starts — compiles its ~900 modules from source: 8.5 s to import the package
# instead of 2.5 s (docs/performance.md "CI time"). The cache files go to __pycache__ (ignored).
unexport PYTHONDONTWRITEBYTECODE
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp

# pytest workers of `make test` / `make test-fast` (pytest-xdist; whole files per worker so that a
# module-scoped fixture is built once) and of `make mutants`. One OpenMP thread per worker: the
# BEM (Capytaine) would otherwise take both cores from the other worker's long DP runs.
JOBS   ?= 2
XDIST  := -n $(JOBS) --dist loadfile
PAR    := OMP_NUM_THREADS=1

.PHONY: browser install run paper paper-elcentro paper-baseline paper-rao test test-fast test-slow mutants bench lint clean regression-update

# uv (from PyPI, into the venv) resolves and installs in seconds what pip takes a minute or more
# for; pip when uv cannot be had or fails (the same lower bounds of pyproject.toml either way)
$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	if $(BIN)/python -m pip install --quiet uv; then \
		$(BIN)/uv pip install --quiet --python $(BIN)/python -e ".[test,hydro]"; \
	else false; fi || { \
		$(BIN)/python -m pip install --quiet --upgrade pip && \
		$(BIN)/python -m pip install --quiet -e ".[test,hydro]"; }
	touch $(STAMP)

install: $(STAMP)

## run: the baseline case: natural sloshing modes of the paper's rectangular tank, with pictures
run: install
	$(BIN)/slosh modes cases/paper_rect_tank.yaml --plot outputs/modes
	$(BIN)/slosh run cases/supply80_coupled_tank.yaml -o outputs/baseline --overwrite

## paper: the seed paper's studies (cases/paper/README.md, docs/paper.md) into outputs/paper/:
## the single runs, slosh rao of both ships and every sweep as JOBS parallel jobs (one worker
## process each, the longest first), then the figures from the HDF5 results.
## PAPER_OPTS=--quiet hides the progress; a re-run skips the finished sweep cases.
PAPER  := outputs/paper
SWEEPS := cylinder_fill cylinder_fill_lightship thrusters kim_fill coupling hs wave_direction wind_direction \
          current_direction hemisphere_vs_cylinder
PAPER_JOBS := paper-baseline paper-baseline-nonlinear $(addprefix paper-sweep-,$(SWEEPS)) paper-elcentro \
              paper-rao
paper: install
	mkdir -p $(PAPER)
	$(MAKE) --no-print-directory -j $(JOBS) $(PAPER_JOBS)
	$(BIN)/python -m slosh_cli.plots.paper $(PAPER)

paper-elcentro:
	$(BIN)/slosh run cases/paper_rect_elcentro.yaml -o $(PAPER)/elcentro --overwrite $(PAPER_OPTS)
paper-baseline:
	$(BIN)/slosh run cases/paper/supply80_baseline.yaml -o $(PAPER)/baseline --overwrite $(PAPER_OPTS)
paper-baseline-nonlinear:
	$(BIN)/slosh run cases/paper/supply80_baseline_nonlinear.yaml -o $(PAPER)/baseline_nonlinear --overwrite $(PAPER_OPTS)
paper-rao:
	$(BIN)/slosh rao cases/paper/supply80_baseline.yaml -o $(PAPER)/baseline_rao --overwrite -n 300 $(PAPER_OPTS)
	$(BIN)/slosh rao cases/paper/kim_ship.yaml -o $(PAPER)/kim_rao --overwrite -n 300 $(PAPER_OPTS)
paper-sweep-%:
	f=cases/paper/$*.yaml; test -f $$f || f=cases/paper/$*_sweep.yaml; \
	$(BIN)/slosh sweep $$f -o $(PAPER)/$* -j 1 $(PAPER_OPTS)

## browser: Chromium and ChromeDriver from the system packages (the browser test of slosh report)
browser:
	.ci/install-browser

## test: the WHOLE test suite, slow acceptance checks included (what CI runs: .ci/run); the
## browser test of `slosh report` must run there (SLOSH_REQUIRE_BROWSER=1: a missing browser fails)
test: install browser
	SLOSH_REQUIRE_BROWSER=1 $(PAR) $(BIN)/python -m pytest -q -m "slow or not slow" $(XDIST) --durations=15

## test-fast: the quick suite for development (everything but the slow checks)
test-fast: install
	$(PAR) $(BIN)/python -m pytest -q $(XDIST)

## test-slow: the slow acceptance checks alone
test-slow: install
	$(PAR) $(BIN)/python -m pytest -q -m slow $(XDIST)

## mutants: perturb each physical term of tests/mutants/mutants.yaml in a copy of the repository
## and check that the quick suite fails (exit 1 if a mutant survives). Subset: MUTANTS=a,b
mutants: install
	$(BIN)/python tests/mutants/run.py --jobs $(JOBS) $(if $(MUTANTS),--only $(MUTANTS))

## regression-update: regenerate the regression references of tests/regression/ (after a deliberate
## change of the results; then add a line to tests/regression/CHANGELOG.md). One: REGRESSION=ship.yaml
regression-update: install
	$(BIN)/python -m tests.regression.update $(REGRESSION)

## bench: the speed figures the issues ask for
bench: install
	$(BIN)/python -m slosh_cli.bench

lint: install
	$(BIN)/ruff check slosh_cli tests
	$(BIN)/ruff format --check slosh_cli tests
	$(BIN)/lint-imports

clean:
	rm -rf $(VENV) .pytest_cache
