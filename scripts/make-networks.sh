#!/usr/bin/env bash
# Regenerates the bundled random network from its command. The two small hand-written
# networks (single_filament.json, two_filaments_linker.json) are edited directly.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${CYTOQUAKE:-build/apps/cytoquake}
"$BIN" generate --out data/networks/network50.json --seed 2026 --force
