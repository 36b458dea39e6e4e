# `make run` and `make test` work on a fresh machine with only Python and pip:
# each creates .venv when missing and installs specdesc with its test extras first.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.specdesc-installed

.PHONY: run test install bench clean-cache wheel wheel-check docs

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV) || \
	  { $(PYTHON) -m pip install --quiet virtualenv && $(PYTHON) -m virtualenv $(VENV); }
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	@touch $(STAMP)

install: $(STAMP)

# The main job: LESI retrieval on the embedded synthetic dataset (python run.py).
run: $(STAMP)
	$(BIN)/python run.py

test: $(STAMP)
	$(BIN)/python -m pytest -ra $(PYTEST_ARGS)

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_michael.py

# Everything specdesc cached: spectra, features, transformed meshes and point clouds, unpacked benchmark
# archives; CACHE=DIR for a tree a run was given by paths.cache=DIR (default: $SPECDESC_CACHE, ~/.cache/specdesc).
clean-cache: $(STAMP)
	@root=$${CACHE:-$$($(BIN)/python -c "from specdesc.store import cache_root; print(cache_root())")}; \
	  for d in spectra features meshes data; do \
	    if [ -d "$$root/$$d" ]; then echo "removing $$root/$$d ($$(du -sh "$$root/$$d" | cut -f1))"; rm -rf "$$root/$$d"; fi; \
	  done

# The wheel, and the application installed from it into a fresh virtual environment outside the checkout:
# `specdesc run` from another folder, the default job and a quick preset (CI runs this after the tests).
# WHEEL_TMP=DIR keeps the fresh environment there (default: a new temporary folder, removed afterwards).
wheel: $(STAMP)
	rm -rf dist && $(BIN)/python -m pip wheel --quiet --no-deps -w dist . && rm -rf build

wheel-check: wheel
	@set -e; whl=$$(ls $$PWD/dist/specdesc-*.whl); tmp=$${WHEEL_TMP:-$$(mktemp -d)}; \
	  echo "wheel-check in $$tmp"; \
	  $(PYTHON) -m venv $$tmp/venv || { $(PYTHON) -m pip install --quiet virtualenv && $(PYTHON) -m virtualenv $$tmp/venv; }; \
	  $$tmp/venv/bin/python -m pip install --quiet $$whl; \
	  cd $$tmp; \
	  $$tmp/venv/bin/specdesc run paths.output=$$tmp/out paths.cache=$$tmp/cache; \
	  $$tmp/venv/bin/specdesc run experiment=paper_quick paths.output=$$tmp/out paths.cache=$$tmp/cache; \
	  test -s "$$(ls $$tmp/out/runs/*/*_paper_quick/report.md | head -1)"; \
	  $$tmp/venv/bin/specdesc list > /dev/null; \
	  $$tmp/venv/bin/specdesc cache --root $$tmp/cache > /dev/null; \
	  cd /; if [ -z "$${WHEEL_TMP:-}" ]; then rm -rf $$tmp; fi; echo "wheel-check passed"

# The documentation site: the API reference, the configuration reference from the registries and the
# gallery (its examples executed; on TOSCA when SPECDESC_DATA is set), warnings as errors -> docs/_build/html
DOCS_STAMP := $(VENV)/.specdesc-docs-installed
$(DOCS_STAMP): $(STAMP)
	$(BIN)/python -m pip install --quiet -e '.[docs]'
	@touch $(DOCS_STAMP)

docs: $(DOCS_STAMP)
	@start=$$(date +%s); MPLBACKEND=Agg $(BIN)/python -m sphinx -W --keep-going -b html docs docs/_build/html && \
	  echo "docs built in $$(( $$(date +%s) - start )) s -> docs/_build/html/index.html"
