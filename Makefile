# certify — one entry point for setting up and running.
PY ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: setup example test lint proofs bench clean reports

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -e '.[dev]'
	touch $(STAMP)

setup: $(STAMP)

## Set up and run the main job: certify the bundled paper example (as printed: exits 1, not certified).
example: $(STAMP)
	$(BIN)/certify check examples/paper_as_printed.json; test $$? -le 1

## Set up and run the whole test suite (what CI runs).
test: $(STAMP)
	$(BIN)/python -m pytest -n 2 -q

## Regenerate reports/<example>/ (Markdown, LaTeX, PDF, certificate) for every bundled example;
## the certified ones also with the simulation and validation figures.
SIMULATED_REPORTS := paper_theorem1_holds input_theorem2_holds
reports: $(STAMP)
	@for f in examples/*.json; do s=$$(basename $$f .json); \
	  sim=""; case " $(SIMULATED_REPORTS) " in *" $$s "*) sim="--simulate";; esac; \
	  $(BIN)/certify report $$f --format md $$sim --out reports/$$s || exit 1; \
	  $(BIN)/certify report $$f --format tex --pdf $$sim --out reports/$$s || exit 1; \
	done

lint: $(STAMP)
	$(BIN)/ruff check certify tests
	$(BIN)/mypy certify

proofs: $(STAMP)
	$(BIN)/certify proofs

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .hypothesis
