# litterlab: `make figures` and `make test` are the whole quickstart.
# Every target creates .venv and installs the pinned stack on first use.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
PYTEST := $(BIN)/python -m pytest

.PHONY: install figures test test-fast lab demo bench lint format contract freeze clean notebooks docs

install: $(STAMP)

$(STAMP): environment.txt pyproject.toml scripts/system-deps.sh
	bash scripts/system-deps.sh
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip==26.3
	$(BIN)/python -m pip install -q -r environment.txt
	$(BIN)/python -m pip install -q --no-deps --no-build-isolation -e .
	touch $(STAMP)

figures: $(STAMP)
	$(BIN)/litterlab figures

# Types first (seconds), then the unit tests and every notebook under nbval, then the contract.
# The tests run in TEST_WORKERS processes (pytest-xdist), each file (a notebook's cells in order)
# in one of them; `make test TEST_WORKERS=0` runs them in this one.
TEST_WORKERS ?= 2
test: $(STAMP)
	$(BIN)/mypy
	$(PYTEST) tests notebooks --nbval-lax --nbval-current-env -n $(TEST_WORKERS) --dist loadfile
	@if [ -f ../shared/contract_check.py ]; then $(BIN)/python ../shared/contract_check.py; fi

# The quick loop while working: no episode-heavy, training or browser tests, no notebooks.
test-fast: $(STAMP)
	$(PYTEST) tests -m "not slow and not browser"

lab: $(STAMP)
	$(BIN)/jupyter lab --notebook-dir=notebooks $(if $(filter 0,$(shell id -u)),--allow-root,)

# Teaching mode: the explorer as a Voila app (widgets and plots, no code) on http://HOST:8866.
# It listens on this machine only; `make demo HOST=0.0.0.0` lets a classroom's machines reach it.
HOST ?= 127.0.0.1
demo: $(STAMP)
	$(BIN)/voila notebooks/demo.ipynb --port=8866 --Voila.ip=$(HOST) --no-browser

# The documentation site, offline, from what is committed: docs/_build/html/index.html.
docs: $(STAMP)
	$(BIN)/python scripts/build_docs.py

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy
	$(BIN)/python scripts/check_pairing.py

format: $(STAMP)
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

contract: $(STAMP)
	$(BIN)/python ../shared/contract_check.py

freeze: $(STAMP)
	$(BIN)/python -m pip freeze --exclude-editable | sed 's/^torch==\(.*\)+cpu/torch==\1/' > environment.txt.new
	@echo "wrote environment.txt.new; keep the header comments of environment.txt when you move it over"

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache build *.egg-info docs/_build

notebooks: $(STAMP)
	$(BIN)/python scripts/make_notebook.py notebooks/src/*.py
