# The two commands of the README:
#   make run    set up .venv and rebuild the whole pipeline (dvc repro, default params.yaml)
#   make test   set up .venv, then lint, check formatting and run the test suite
# and `make kvlcc2` for the KVLCC2 tank trials (README "Your own vessel"),
# `make ui` to browse the project's MLflow store on http://127.0.0.1:5000.
PYTHON ?= python3
VENV := .venv
BIN := $(CURDIR)/$(VENV)/bin
# dvc runs each stage's `python` from PATH: make it the project's interpreter.
export PATH := $(BIN):$(PATH)
MLFLOW_STORE := $(CURDIR)/.mlflow

.PHONY: setup run test kvlcc2 ui clean

setup: $(VENV)/.installed

$(VENV)/.installed: requirements.lock pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -r requirements.lock
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --no-deps -e .
	touch $@

run: setup
	dvc repro

kvlcc2: setup
	dvc repro vessels/kvlcc2/dvc.yaml

test: setup
	ruff check .
	ruff format --check .
	pytest -q -n 2 --durations=15  # two workers: one per core of the 2-core machine it targets

ui: setup
	mkdir -p $(MLFLOW_STORE)/artifacts
# A project folder that was moved or copied: point the store's runs at its own artifacts.
	MLFLOW_TRACKING_URI=sqlite:///$(MLFLOW_STORE)/mlflow.db $(BIN)/python -m auvid.tracking
	@echo "open http://127.0.0.1:5000/#/experiments?workflowType=machine_learning (the runs, not GenAI)"
	MLFLOW_SERVER_ENABLE_JOB_EXECUTION=false mlflow ui --host 127.0.0.1 --port 5000 \
		--backend-store-uri sqlite:///$(MLFLOW_STORE)/mlflow.db \
		--default-artifact-root $(MLFLOW_STORE)/artifacts

clean:
	rm -rf $(VENV)
