#!/usr/bin/env bash
# Robustness probe, not part of CI (README, "Robustness probes"): runs
# schemathesis over a release server's own /openapi.json with every check,
# then stops the server. Exits non-zero when schemathesis reports failures.
#
#   scripts/schemathesis.sh                 # 100 examples per operation
#   EXAMPLES=500 scripts/schemathesis.sh    # more
#   scripts/schemathesis.sh --include-path /v1/drives/evaluate   # extra schemathesis flags
#
# The venv lives in target/schemathesis-venv (created once, reused while
# the pinned version is installed); reports, the server log and a pytest
# file reproducing each failure go to target/schemathesis/.
set -euo pipefail
cd "$(dirname "$0")/.."

VERSION=4.32.5
VENV=target/schemathesis-venv
OUT=target/schemathesis
EXAMPLES=${EXAMPLES:-100}
SEED=${SEED:-1}

log() { printf '\033[1m==> %s\033[0m\n' "$*" >&2; }

if [ "$("$VENV/bin/schemathesis" --version 2>/dev/null | awk '{print $NF}')" != "$VERSION" ]; then
  log "installing schemathesis $VERSION in $VENV"
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install --quiet --disable-pip-version-check "schemathesis==$VERSION"
fi

log "building the server"
cargo build --release -p gaitlab-server

mkdir -p "$OUT"
PORT=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
BASE="http://127.0.0.1:$PORT"
# Two solves at a time (schemathesis runs two workers); a generous solve
# time so that slow but valid requests are answered rather than 503.
target/release/gaitlab-server --bind "127.0.0.1:$PORT" --max-concurrent-solves 2 --solve-timeout-ms 30000 \
  >"$OUT/server.log" 2>&1 &
SERVER=$!
trap 'kill "$SERVER" 2>/dev/null || true; wait "$SERVER" 2>/dev/null || true' EXIT

for _ in $(seq 1 100); do
  curl -sf "$BASE/healthz" >/dev/null && break
  kill -0 "$SERVER" 2>/dev/null || { log "the server did not start:"; cat "$OUT/server.log" >&2; exit 1; }
  sleep 0.1
done
curl -sf "$BASE/healthz" >/dev/null || { log "no answer from $BASE/healthz"; exit 1; }

log "schemathesis $VERSION against $BASE ($EXAMPLES examples per operation, seed $SEED)"
status=0
"$VENV/bin/schemathesis" --config-file scripts/schemathesis.toml run "$BASE/openapi.json" \
  --checks all \
  --max-examples "$EXAMPLES" \
  --phases examples,coverage,fuzzing \
  --workers 2 \
  --request-timeout 60 \
  --max-response-time 30 \
  --seed "$SEED" \
  --generation-database none \
  --suppress-health-check too_slow,filter_too_much \
  --no-color \
  --report junit,pytest \
  --report-dir "$OUT" \
  "$@" || status=$?

# The server must have survived the run.
if ! curl -sf "$BASE/healthz" >/dev/null; then
  log "the server no longer answers /healthz; see $OUT/server.log"
  status=1
fi
exit "$status"
