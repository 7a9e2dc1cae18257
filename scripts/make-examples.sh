#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Regenerates examples/data from examples/make_examples.cpp (a test checks they agree).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
./build/bin/make_examples examples/data
