# sphsand: the two set-up commands are `make study` and `make test` (README.md).
VENV    ?= .venv
PYTHON  ?= python3
PY      := $(VENV)/bin/python
STUDY   ?= quick
CORES   ?= 2
SOURCES := pyproject.toml CMakeLists.txt $(shell find core bindings -type f -not -name '*.pyc' 2>/dev/null)

.PHONY: install dev test test-slow test-unit test-cluster study study-slurm notebook bench bench-whole bench-peer clean

install: $(VENV)/.installed

$(VENV)/.installed: $(SOURCES)
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q ".[test,workflow,vtk]"
	touch $@

# developer install: editable, rebuilt on import after a C++ edit
dev:
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q scikit-build-core pybind11 cmeel-eigen ninja wheel
	$(PY) -m pip install -q --no-build-isolation -Ceditable.rebuild=true -Cbuild-dir=build/dev \
	  -Ccmake.define.CMAKE_INTERPROCEDURAL_OPTIMIZATION=OFF -e ".[test,workflow,vtk]"
	touch $(VENV)/.installed

test: install
	$(PY) -m pytest -q

test-slow: install
	$(PY) -m pytest -q --runslow -m slow

# the unit tier alone (tests/conftest.py): under a minute
test-unit: install
	$(PY) -m pytest -q -m "unit and not physics and not workflow"

# the default study end to end: every grid point, collapse.nc, figures, report.html
# A failed point is data: the report is written whenever collapse.nc is, and the target then
# exits 1 with the summary line (n failed of N) when any point failed. STUDY_FILE and WORKDIR
# (results go to WORKDIR/results/<name>) run a study file from elsewhere.
STUDY_FILE ?= studies/$(STUDY).yaml
# a point reruns when its scene, its engine or its files change, not when a workflow script's
# code does (the scene and the engine identity are the simulate rule's params)
RERUN      := --rerun-triggers mtime params input
WORKDIR    ?= .
study: install
	@name=$$($(PY) -c "import sys, yaml; print(yaml.safe_load(open(sys.argv[1]))['name'])" $(STUDY_FILE)) || exit 2; \
	sm="$(VENV)/bin/snakemake -s $(CURDIR)/Snakefile --directory $(WORKDIR) --configfile $(abspath $(STUDY_FILE)) $(RERUN)"; \
	$$sm --cores $(CORES) --keep-going --rerun-incomplete; rc=$$?; \
	if [ -f $(WORKDIR)/results/$$name/collapse.nc ]; then \
	  $$sm --cores 1 --report results/$$name/report.html || rc=1; fi; \
	$(VENV)/bin/sphsand status $(STUDY_FILE) --results $(WORKDIR)/results/$$name --brief || rc=1; exit $$rc

# the study on a SLURM cluster (profiles/slurm): SLURM's own logs in results/<name>/slurm
SLURM_ARGS ?=
study-slurm: install
	@name=$$($(PY) -c "import sys, yaml; print(yaml.safe_load(open(sys.argv[1]))['name'])" $(STUDY_FILE)) || exit 2; \
	$(VENV)/bin/snakemake --profile profiles/slurm --configfile $(abspath $(STUDY_FILE)) $(RERUN) \
	  --slurm-logdir results/$$name/slurm $(SLURM_ARGS); rc=$$?; \
	$(VENV)/bin/sphsand status $(STUDY_FILE) --results results/$$name --brief || rc=1; exit $$rc

# the study through a real one-node SLURM cluster on this machine (Debian's packages, installed
# when missing; tests/cluster/slurm_one_node.sh): about 6 minutes on 2 idle cores
test-cluster: install
	bash tests/cluster/slurm_one_node.sh $(PY) -m pytest -q --cluster -m cluster tests/test_cluster.py

# the example notebook in JupyterLab, installed into the venv on first use; it opens
# results/$(STUDY)/collapse.nc (make study first)
notebook: install
	$(PY) -c "import jupyterlab" 2>/dev/null || $(PY) -m pip install -q jupyterlab
	cd analysis && SPHSAND_STUDY=$(STUDY) ../$(VENV)/bin/jupyter lab example.ipynb

# REF=<revision> (a tag such as v0.1.0, a branch or a commit): this build against that one, the
# 10k SIMSAND column interleaved round by round in one run (benchmarks/bench_compare.py)
REF ?=
bench: install
ifeq ($(REF),)
	$(PY) benchmarks/bench_engine.py
else
	$(PY) benchmarks/bench_compare.py --ref $(REF)
endif

# whole columns to rest, this build against REF (default v0.1.0) side by side, one thread each,
# interleaved rounds (benchmarks/whole_compare.py; WHOLE_ARGS e.g. --aspect-ratio 7 --spacing 0.005,
# --side-by-side to run a round's two columns at once on two cores)
WHOLE_ARGS ?=
bench-whole: install
	$(PY) benchmarks/whole_compare.py --ref $(or $(REF),v0.1.0) $(WHOLE_ARGS)

# PySPH 1.0b2 from PyPI in its own venv (builds from source, about 10 minutes the first time),
# then the colliding rings timed in both codes in the same run (benchmarks/bench_peer.py)
PYSPH_VENV ?= .venv-pysph
$(PYSPH_VENV)/.installed:
	$(PYTHON) -m venv $(PYSPH_VENV)
	$(PYSPH_VENV)/bin/python -m pip install -q "pysph==1.0b2"
	touch $@

bench-peer: install $(PYSPH_VENV)/.installed
	$(PY) benchmarks/bench_peer.py --pysph $(PYSPH_VENV)/bin/python

clean:
	rm -rf build results .snakemake
