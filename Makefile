# railsym: the two commands that do everything on a fresh machine are `make demo` and `make test`.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: setup generate regenerate test test-fast test-numpy lint format docs doctest demo bench clean

setup: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test,generate,plots,lint,docs]'
	touch $(STAMP)

# Rebuild generated/ from generator/ and templates/ (skips models whose sources are unchanged).
generate: $(STAMP)
	$(PY) -m generator

regenerate: $(STAMP)
	$(PY) -m generator --force

# The whole suite (CI runs this); test-fast leaves out the tests marked slow. ROOM=<room>
# runs one room's tests (tests/<room>/: a room of src/railsym, generator, house, docs, cli).
ROOMS := $(notdir $(patsubst %/,%,$(filter-out tests/data/ tests/__pycache__/,$(wildcard tests/*/))))
TESTS := $(if $(ROOM),$(if $(filter $(ROOM),$(ROOMS)),tests/$(ROOM),$(error ROOM=$(ROOM) is no test room; the rooms: $(ROOMS))))
# The tests run on every core (pytest-xdist); PARALLEL= runs them in one process.
PARALLEL ?= -n auto --dist worksteal
test: $(STAMP)
	$(PY) -m pytest $(PARALLEL) $(TESTS)

test-fast: $(STAMP)
	$(PY) -m pytest $(PARALLEL) -m "not slow" $(TESTS)

# The nonlinear tests once more on the NumPy path a machine without a C compiler takes
# (CI runs it after make test: the two paths must give the same answers).
NONLINEAR_TESTS := $(wildcard tests/nonlinear/test_nonlinear*.py tests/hunting/test_bifurcation.py \
	tests/studies/test_nonlinear_study.py tests/cli/test_simulate_cli.py \
	tests/hunting/test_lyapunov.py tests/nonlinear/test_en14363.py tests/contact/test_creep_laws.py \
	tests/present/test_hunting_report.py tests/nonlinear/test_two_point.py \
	$(foreach t,bifurcation nonlinear_study en14363 hunting_report two_point,tests/cli/test_$(t)_cli.py))
test-numpy: $(STAMP)
	CC=/nonexistent $(PY) -m pytest $(PARALLEL) -p no:warnings $(NONLINEAR_TESTS)

# The lint gate: ruff's rules and its formatting (generated/ is checked, not reformatted).
lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .

format: $(STAMP)
	$(VENV)/bin/ruff check --fix .
	$(VENV)/bin/ruff format .

# The documentation site (docs/ and the API reference from the docstrings), warnings as
# errors; and the docstrings' examples run as doctests.
docs: $(STAMP)
	$(PY) -m sphinx -E -W --keep-going -q -b html docs build/docs

doctest: $(STAMP)
	$(PY) -m pytest -p no:cacheprovider --doctest-modules src/railsym

# The main job on the built-in ICF coach.
demo: $(STAMP)
	$(VENV)/bin/railsym modes --model icf37 --speed 80
	$(VENV)/bin/railsym report --model icf37 --speed-range 5 600 --output railsym-out/icf37

bench: $(STAMP)
	$(PY) benchmarks/run.py

clean:
	rm -rf $(VENV) build *.egg-info src/*.egg-info .pytest_cache
