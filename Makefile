# Shortcuts for the README's commands (make is optional: the README's lines work without it).
VENV ?= .venv

.PHONY: setup run test
setup:
	python3 -m venv $(VENV) && $(VENV)/bin/pip install -q -e '.[dev]'

run: setup
	$(VENV)/bin/whitecap serve

test:
	bash .ci/run
