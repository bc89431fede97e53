# ecofab — `make run` starts the app at http://127.0.0.1:8000, `make test` runs every check.
# Both install what is missing first (`make setup`), so they work on a fresh clone.

SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
PY_STAMP := $(VENV)/.installed
NPM_STAMP := frontend/node_modules/.installed
API_TYPES_STAMP := frontend/tools/api-types/node_modules/.installed
API_TYPES := frontend/src/common/api-types.ts
COMPOSE_STAMP := .venv-compose/.installed
DIST := frontend/dist/index.html
FRONTEND_SOURCES := $(shell find frontend/src -type f 2>/dev/null) frontend/index.html \
	$(foreach t,lca knit hacks scraps,frontend/$(t)/index.html) \
	frontend/vite.config.ts frontend/tsconfig.json $(wildcard frontend/tools/api-docs/*)
CHROMIUM ?= /usr/bin/chromium
HOST ?= 127.0.0.1
PORT ?= 8000
WORKERS ?= 2

.PHONY: api-types setup run test lint test-backend test-frontend test-browser bench build browser-deps compose-validator clean

## setup: install everything (Python venv, npm packages, frontend build); starts nothing
setup: $(PY_STAMP) $(NPM_STAMP) $(DIST)
	@# the strip search's compiled knapsack: built into numba's cache now, not on a user's first request
	$(BIN)/python -m ecofab.scraps.knapsack

$(PY_STAMP): backend/pyproject.toml backend/constraints.txt
	@command -v $(PYTHON) >/dev/null || { echo "Python 3.11 is needed ($(PYTHON) not found)"; exit 1; }
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade "pip==26.3" || $(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -c backend/constraints.txt -e 'backend[dev]'
	@touch $@

$(NPM_STAMP): frontend/package.json frontend/package-lock.json
	@command -v npm >/dev/null || { echo "Node.js 20 with npm is needed (apt-get install nodejs npm)"; exit 1; }
	cd frontend && npm ci --no-audit --no-fund
	@touch $@

$(API_TYPES_STAMP): frontend/tools/api-types/package.json frontend/tools/api-types/package-lock.json
	cd frontend/tools/api-types && npm ci --no-audit --no-fund
	@touch $@

## api-types: regenerate the frontend's API types from the OpenAPI document (after changing a schema)
api-types: $(PY_STAMP) $(API_TYPES_STAMP)
	$(BIN)/ecofab openapi > frontend/tools/api-types/openapi.json
	cd frontend/tools/api-types && npx openapi-typescript openapi.json --default-non-nullable false -o ../../src/common/api-types.ts

## build: build the single-page apps into frontend/dist
build: $(DIST)
$(DIST): $(NPM_STAMP) $(FRONTEND_SOURCES)
	cd frontend && npm run build

## run: migrate the database and serve app + workers (embedded SQLite default); Ctrl-C stops all
run: setup
	@# serve migrates the database itself, and only when it is behind
	exec $(BIN)/ecofab serve --host $(HOST) --port $(PORT) --workers $(WORKERS)

## test: lint, backend tests, frontend tests, browser tests, side by side (most tests wait on real worker,
## server and browser processes, so on two cores they overlap well: 20 → 13–14.5 minutes beside two CPU-bound
## processes); each one's output is printed whole when it ends, and any failure fails the run
test: setup browser-deps compose-validator
	$(MAKE) --no-print-directory -j4 --output-sync=target --keep-going lint test-backend test-frontend test-browser

lint: $(PY_STAMP) $(NPM_STAMP) $(API_TYPES_STAMP)
	$(BIN)/ruff check backend tests bench
	$(BIN)/lint-imports .importlinter
	@# import-linter sees imports, not calls: a Database arrives as an attribute (rt.db), and calling its
	@# auto-committing session() imports nothing. So the calls themselves are looked for: outside store/, use cases
	@# run in a unit of work (rt.uow(owner)), which alone takes sessions from the database
	@if grep -rnE '\.(session|new_session)\(' backend/ecofab --include='*.py' | grep -v '^backend/ecofab/store/'; then \
		echo "a database session opened outside backend/ecofab/store/ (above): use the unit of work"; exit 1; \
	else echo "database sessions: only in backend/ecofab/store/"; fi
	$(BIN)/mypy --config-file mypy.ini
	cd frontend && npx tsc --noEmit && npx eslint src
	@# the checked-in API types must be what the OpenAPI document generates now
	@tmp=$$(mktemp -d) && $(BIN)/ecofab openapi > $$tmp/openapi.json \
		&& (cd frontend/tools/api-types && npx openapi-typescript $$tmp/openapi.json --default-non-nullable false -o $$tmp/api-types.ts >/dev/null) \
		&& if diff -q $$tmp/api-types.ts $(API_TYPES) >/dev/null; then echo "api types: up to date"; rm -rf $$tmp; \
		else diff -u $(API_TYPES) $$tmp/api-types.ts | head -40; rm -rf $$tmp; \
		echo "$(API_TYPES) is out of date with the OpenAPI document: run make api-types"; exit 1; fi

# four processes (pytest-xdist): many tests wait on real worker and server processes. loadgroup: a module whose
# tests share a module-scoped fixture stays on one worker (tests/conftest.py marks it), every other test goes to
# whichever worker is free, the longest first (tests/conftest.py orders them by tests/durations.txt, so
# --no-loadscope-reorder: xdist's own reorder would put the groups with the most tests first, whatever they cost).
# -p no:schemathesis: its pytest plugin (schemathesis and Hypothesis imported at start-up, 1.3 CPU-s in each of the
# five processes) serves no test: the contract test runs schemathesis' command line
test-backend: $(PY_STAMP)
	$(BIN)/pytest --ignore=tests/browser -n 4 --dist loadgroup --no-loadscope-reorder -p no:schemathesis \
		--durations=25 $(PYTEST_ARGS)

test-frontend: $(NPM_STAMP)
	cd frontend && npm test

test-browser: $(PY_STAMP) $(DIST)
	$(BIN)/pytest tests/browser -p no:schemathesis --durations=15 $(PYTEST_ARGS)

## browser-deps: Debian's Chromium for the browser tests (installed when running as root)
browser-deps:
	@if [ -x "$(CHROMIUM)" ]; then exit 0; fi; \
	if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
		echo "installing chromium for the browser tests"; \
		apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; \
	else \
		echo "The browser tests need Chromium at $(CHROMIUM): run 'sudo apt-get install chromium'"; \
		echo "(or set CHROMIUM=/path/to/chromium and ECOFAB_CHROMIUM the same). They are skipped until then."; \
	fi

## compose-validator: docker-compose v1 in its own venv, to check docker-compose.yml where the
## docker client has no compose plugin (v1 needs PyYAML 5.4.1, which must be built with Cython < 3)
compose-validator:
	@if ! command -v docker >/dev/null || docker compose version >/dev/null 2>&1 || [ -f $(COMPOSE_STAMP) ]; then exit 0; fi; \
	echo "installing a docker-compose validator in .venv-compose"; \
	$(PYTHON) -m venv .venv-compose && \
	.venv-compose/bin/pip install -q "cython<3" wheel setuptools && \
	.venv-compose/bin/pip install -q --no-build-isolation "pyyaml==5.4.1" && \
	.venv-compose/bin/pip install -q "docker-compose==1.29.2" && touch $(COMPOSE_STAMP)

## bench: job-system and ScrapPack benchmarks (scale-out rows when PostgreSQL + Redis answer;
## ScrapPack reads ../shared/data/scraps or ECOFAB_SCRAP_DATA)
bench: setup
	ECOFAB_BENCH_DATABASE_URL=$${ECOFAB_BENCH_DATABASE_URL:-postgresql://postgres@127.0.0.1:5432/test} \
	ECOFAB_BENCH_REDIS_URL=$${ECOFAB_BENCH_REDIS_URL:-redis://127.0.0.1:6379/0} \
	$(BIN)/python bench/bench_jobs.py
	$(BIN)/python bench/bench_startup.py
	$(BIN)/python bench/bench_scraps.py
	$(BIN)/python bench/bench_lca.py
	$(BIN)/python bench/bench_hacks.py
	$(BIN)/python bench/bench_knit.py
	$(BIN)/python bench/bench_fuzz.py

clean:
	rm -rf $(VENV) .venv-compose frontend/node_modules frontend/dist
