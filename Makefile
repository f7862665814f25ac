# Set-up is part of every target: a fresh clone needs only `make reproduce` or `make test`.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

# Debian's Chromium and its driver, for the browser test of the reproduction page
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
APT := DEBIAN_FRONTEND=noninteractive apt-get -y -q -o Dpkg::Use-Pty=0

.PHONY: reproduce test browser docs lint bench clean

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test]'
	$(BIN)/gyrodyn compile  # the Numba kernels, once (cached on disk): first analyses answer at once
	touch $(STAMP)

reproduce: $(STAMP)
	$(BIN)/gyrodyn reproduce all --out reproduction

browser:
	@if command -v chromium >/dev/null && command -v chromedriver >/dev/null; then :; else \
	  echo "installing Debian's chromium and chromium-driver"; \
	  $(SUDO) $(APT) install chromium chromium-driver >/dev/null 2>&1 || \
	  { $(SUDO) $(APT) update >/dev/null && $(SUDO) $(APT) install chromium chromium-driver >/dev/null; }; \
	fi

test: $(STAMP) browser
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/ruff format --check src tests benchmarks
	GYRODYN_REQUIRE_BROWSER=1 $(BIN)/python -m pytest

# regenerate the CLI reference and the README's chart after changing the CLI or the model
docs: $(STAMP)
	$(BIN)/gyrodyn reference --out docs/cli.md --guide docs/guide
	tmp=$$(mktemp -d) && $(BIN)/gyrodyn chart two-rotor --x speed=0kn:40kn:300 \
	  --y circulation-period=1min:60min:300 --latitude 80deg --out $$tmp/chart.nc \
	  --png docs/images/chart.png && \
	$(BIN)/gyrodyn chart system --file examples/systems/mathieu.toml --x q=0:10:201 \
	  --y a=-2:20:221 --out $$tmp/mathieu.nc --png docs/images/mathieu_chart.png && \
	$(BIN)/gyrodyn chart gyroframe --out $$tmp/gyroframe.nc --png docs/images/gyroframe_chart.png && \
	rm -rf $$tmp

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_monodromy.py
	$(BIN)/python benchmarks/bench_chart.py
	$(BIN)/python benchmarks/bench_memory.py
	$(BIN)/python benchmarks/bench_validated.py
	$(BIN)/python benchmarks/bench_adaptive.py

clean:
	rm -rf $(VENV) reproduction test-artifacts
