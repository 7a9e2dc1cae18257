#!/usr/bin/env bash
# Regenerates examples/data from examples/make_examples.cpp (a test checks they agree).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
./build/bin/make_examples examples/data
