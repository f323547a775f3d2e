# Two commands from a fresh clone:  `make run` (the main job)  and  `make test` (the test suite).
PY ?= python3
VENV ?= .venv
BIN := $(VENV)/bin

.PHONY: run test test-all bench lint clean

$(BIN)/tgpso: pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $@

run: $(BIN)/tgpso
	$(BIN)/tgpso reproduce --quick --out out/reproduce --resume

test: $(BIN)/tgpso
	$(BIN)/python -m pytest -q

test-all: $(BIN)/tgpso
	$(BIN)/python -m pytest -q -m ''

bench: $(BIN)/tgpso
	$(BIN)/tgpso bench

lint: $(BIN)/tgpso
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/mypy src/tgpso

clean:
	rm -rf $(VENV) build *.egg-info src/*.egg-info
