# Two entry points for a fresh machine: `make reproduce` and `make test`.
# reproduce and quick check the config files first (plugcal.config): Snakemake's own reader
# names neither the file nor the line of malformed YAML.
# Both create .venv from pyproject.toml when it is missing or older than it.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
CORES   ?= all
CONFIG  ?= config/config.yaml
export PLUGCAL_NUMBA_CACHE ?= $(CURDIR)/.numba_cache

.PHONY: reproduce quick test test-fast lint venv clean help publish

help:
	@echo "make reproduce   end-to-end calibration on $(CONFIG) -> reports/calibration_report.html"
	@echo "make quick       the same on config/quick.yaml (small block, minutes)"
	@echo "make test        install what is missing, then run the whole test suite"
	@echo "make test-fast   the suite without the slow, workflow and SLURM tests (the edit loop)"

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test,slurm]'
	touch $(STAMP)

venv: $(STAMP)

reproduce: $(STAMP)
	$(BIN)/python -m plugcal.config config/config.yaml $(CONFIG)
	$(BIN)/snakemake --workflow-profile workflow/profiles/default --cores $(CORES) --configfile $(CONFIG)

quick: $(STAMP)
	$(BIN)/python -m plugcal.config config/config.yaml config/quick.yaml
	$(BIN)/snakemake --workflow-profile workflow/profiles/default --cores $(CORES) --configfile config/quick.yaml

lint: $(STAMP)
	$(BIN)/snakemake --lint --configfile config/quick.yaml

test: $(STAMP)
	$(BIN)/python -m pytest -q

# The edit loop (under 2 minutes): the markers are declared in pyproject.toml.
test-fast: $(STAMP)
	$(BIN)/python -m pytest -q -m "not slow and not workflow and not slurm"

# Copy the small result tables of a finished run next to the report, with provenance.
PUBLISH := reports/results
publish:
	mkdir -p $(PUBLISH)
	for s in screening ascent bbd verify; do cp results/$$s/design.csv $(PUBLISH)/$${s}_design.csv; \
	  cp results/$$s/responses.csv $(PUBLISH)/$${s}_responses.csv; done
	cp results/screening/anova.json results/ascent/path.json results/ascent/best.json \
	  results/bbd/model.json results/optimum/optimum.json results/verify/ttest.json $(PUBLISH)/
	cp results/blocks/*.json $(PUBLISH)/
	cp results/paper_optimum/runs/001/result.json $(PUBLISH)/paper_optimum.json
	{ echo "commit: $$(git rev-parse HEAD)"; echo "engine sources (DEM jobs): $$(ls results/.kernels | sed 's/\.ok$$//')"; echo "config: $(CONFIG)"; echo "machine: $$(uname -srm), $$(nproc) cores, $$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)"; \
	  echo "date: $$(date -u +%Y-%m-%dT%H:%M:%SZ)"; } > $(PUBLISH)/PROVENANCE.txt

clean:
	rm -rf results logs .snakemake .numba_cache
