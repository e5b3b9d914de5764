# All targets set themselves up on a fresh machine. The virtual environment is kept
# outside the clone, in $(XDG_CACHE_HOME or ~/.cache)/fopid-uam/venv-KEY, KEY a hash of
# pyproject.toml's [project] and [build-system] tables and of the Python version: it is
# created, and the package installed with its extras, only when no environment for
# these requirements exists yet; clones with the same requirements share it. make runs
# this clone's code in it (PYTHONPATH below goes before the editable install, which
# points at the clone that created the environment); .venv in the clone is a link to
# it, for commands typed by hand from the clone's root (`.venv/bin/python -m pytest`).
# VENV=path puts it elsewhere (VENV=.venv: the clone's own, as before); a clone that
# already has a .venv directory of its own keeps using it.
PYTHON ?= python3
VENV_KEY := $(shell $(PYTHON) -c 'import hashlib, sys, tomllib; d = tomllib.load(open("pyproject.toml", "rb")); print(hashlib.sha256(repr((d["project"], d["build-system"], sys.version)).encode()).hexdigest()[:12])')
ifeq ($(shell test -d .venv && ! test -L .venv && echo own),own)
VENV ?= .venv
else
VENV ?= $(or $(XDG_CACHE_HOME),$(HOME)/.cache)/fopid-uam/venv-$(VENV_KEY)
endif
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-$(VENV_KEY)
LOCK := $(if $(shell command -v flock),flock "$(VENV).lock")
export PYTHONPATH := $(CURDIR)$(if $(PYTHONPATH),:$(PYTHONPATH))
export MPLBACKEND := Agg
# bytecode of the clone's modules is written (__pycache__, ignored by git) even where the
# environment turns it off: each of the run's processes (the test workers, Sphinx, the
# kernels) would otherwise compile every module again, and pytest rewrite every test
# module (about 4 s of a worker's start)
export PYTHONDONTWRITEBYTECODE :=
# one BLAS thread per process: the tests run in 2 processes on 2 cores, and OpenBLAS's
# threads on small matrices (expm in step_info) cost up to 5x under that load
export OPENBLAS_NUM_THREADS ?= 1

.PHONY: all venv kernels kernels-kinematic kernels-dynamic report test quick slow-list lint pytest docs bench bench-publish \
	simulate table1 clean clean-venv

all: test

# (under a lock: two clones starting at once create it once)
$(STAMP):
	@mkdir -p "$(dir $(abspath $(VENV)))"
	@unset PYTHONPATH; $(LOCK) sh -ec 'test -f "$(STAMP)" && exit 0; \
	  echo "creating the virtual environment $(VENV) (once for these requirements)"; \
	  $(PYTHON) -m venv "$(VENV)"; \
	  "$(BIN)/python" -m pip install --quiet --upgrade pip; \
	  "$(BIN)/python" -m pip install --quiet -e ".[test,docs,distributed]"; \
	  touch "$(STAMP)"'

# a shared environment's editable install points at the clone that created it: when
# that clone is gone, it is pointed at this one (commands typed by hand, without make's
# PYTHONPATH, then still find the package)
venv: $(STAMP)
	@if test "$(VENV)" != .venv && ! { test -d .venv && ! test -L .venv; }; then \
	  ln -sfn "$(abspath $(VENV))" .venv; fi
	@env -u PYTHONPATH "$(BIN)/python" -c 'import importlib.util as u, os, sys; \
	  s = u.find_spec("fotf"); sys.exit(not (s and s.origin and os.path.exists(s.origin)))' \
	  || { unset PYTHONPATH; $(LOCK) "$(BIN)/python" -m pip install --quiet --no-deps -e .; }

report: venv
	$(BIN)/fopid-uam report --studies --out report

# everything: ruff, every test and doctest, the docs (-W) and their offline check. The
# simulator's numba kernels are compiled first (once per clone; then loaded from numba's
# cache in seconds), so that no two processes compile them at once; then the docs and
# the tests run side by side, the tests in $(JOBS) processes (pytest-xdist), and the
# tests' output, the ten slowest last, is printed when both are done.
JOBS ?= 2
PYTEST_LOG := .pytest-last.log

test: lint kernels
	@status=0; $(MAKE) --no-print-directory -j2 --output-sync=target docs pytest-to-log \
	  || status=$$?; cat $(PYTEST_LOG); exit $$status

pytest-to-log: venv
	@$(BIN)/python -m pytest -q -n $(JOBS) --dist loadgroup --durations=10 > $(PYTEST_LOG) 2>&1

# the kinematic simulator's kernels and the dynamic model's (its generated terms and its
# compiled loop) in two processes side by side: each compiles once here, not in both
# test processes
kernels: venv
	@$(MAKE) --no-print-directory -j2 kernels-kinematic kernels-dynamic

kernels-kinematic: venv
	@$(BIN)/python -c "from uam import paper; [paper.run(v, t_final=0.05) for v in paper.VARIANTS]"

kernels-dynamic: venv
	@$(BIN)/python -c "from uam import paper; paper.table1(model='dynamic', inner_bandwidth=5.0, \
	  payload=0.0, t_final=0.05, amplitude=0.01)" >/dev/null

# the developer's loop: ruff and the tests in tests/ not marked slow (no doctests, no
# Sphinx), in $(JOBS) processes like make test (about a minute of CPU in all)
quick: lint
	$(BIN)/python -m pytest -q -n $(JOBS) -m "not slow" --durations=5 tests

# rewrite tests/slow_tests.txt: the tests that take >= 0.3 s of CPU time (tests/timing.py),
# in one process (-p no:xdist) so that each is timed alone
slow-list: venv
	FOPID_SLOW_LIST=tests/slow_tests.txt $(BIN)/python -m pytest -q -p no:xdist \
		-p tests.timing -m "not slow" tests

lint: venv
	$(BIN)/ruff check .

pytest: venv
	$(BIN)/python -m pytest -q -n $(JOBS) --dist loadgroup --durations=10

# Sphinx runs only when a file the pages are built from is newer than the last
# successful build (the stamp); Sphinx itself then rebuilds only the pages that
# changed, docs/scripts/* rerun only when their inputs changed and sphinx-gallery
# reruns only the examples whose source changed.
DOCS_STAMP := docs/_build/.built
DOCS_INPUTS := $(shell find docs fotf uam analysis \
	\( -path docs/_build -o -path docs/auto_examples -o -path docs/api/generated \
	   -o -path docs/_static/generated -o -name __pycache__ \) -prune \
	-o -type f \( -name '*.py' -o -name '*.rst' -o -name '*.txt' \) -print) \
	benchmarks/results.json

docs: venv $(DOCS_STAMP)

$(DOCS_STAMP): $(STAMP) $(DOCS_INPUTS)
	$(BIN)/sphinx-build -W --keep-going -q -b html docs docs/_build/html
	$(BIN)/python docs/check_offline.py docs/_build/html
	touch $@

table1: venv
	$(BIN)/fopid-uam table1 --variant all

simulate: venv
	$(BIN)/fopid-uam simulate --plot report/figs

# make bench writes an untracked file (or BENCH_OUT=path); make bench-publish copies
# that run to the committed benchmarks/results.json the performance page shows
BENCH_OUT ?= benchmarks/latest.json

bench: venv
	$(BIN)/python benchmarks/run.py --json $(BENCH_OUT)

bench-publish:
	@test -f $(BENCH_OUT) || { echo "no $(BENCH_OUT): run make bench first"; exit 1; }
	cp $(BENCH_OUT) benchmarks/results.json
	@echo "benchmarks/results.json updated from $(BENCH_OUT): commit it"

# the clone's outputs; its .venv only when it is the clone's own (a link is just removed)
clean:
	rm -rf .venv docs/_build report .pytest_cache .ruff_cache $(PYTEST_LOG)

# the shared environment this clone uses (the next target creates it again)
clean-venv:
	rm -rf "$(VENV)" "$(VENV).lock" .venv

# tests/analysis/test_report_page.py lays the report out in headless Chromium (Debian's
# package): installed on first use when missing, as root or through sudo
.PHONY: chromium
chromium:
	@command -v chromium >/dev/null 2>&1 || { \
		SUDO=$$([ "$$(id -u)" = 0 ] || echo sudo); \
		$$SUDO apt-get install -y chromium || \
		{ $$SUDO apt-get update && $$SUDO apt-get install -y chromium; }; }

pytest pytest-to-log: chromium
