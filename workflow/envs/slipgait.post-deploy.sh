#!/usr/bin/env bash
# Runs once inside the new conda environment: installs the slipgait package of the
# checkout that holds this workflow (SLIPGAIT_SOURCE is set by workflow/rules/common.smk),
# editable, so that the environment follows the checkout's code.
set -euo pipefail
pip install --no-deps --no-build-isolation -e "${SLIPGAIT_SOURCE:?SLIPGAIT_SOURCE is not set}"
