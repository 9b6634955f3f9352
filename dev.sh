#!/usr/bin/env bash
# gaitlab's two set-up commands (see README.md):
#
#   ./dev.sh serve   build everything and run the server with the page
#   ./dev.sh test    run the whole test suite
#
# Both install what is missing (the wasm32 target, the pinned wasm-bindgen
# CLI, npm packages; for tests also Debian's chromium and, in a venv under
# target/, openapi-python-client) and skip what is
# already there, so a second run is fast. `./dev.sh build` builds without
# serving. Flags after `serve` go to the server (`./dev.sh serve --bind
# 0.0.0.0:8080`).
set -euo pipefail
cd "$(dirname "$0")"

# Must equal the `wasm-bindgen = "=X"` pin in Cargo.toml.
WASM_BINDGEN_VERSION=0.2.130
PKG=web/src/pkg

log() { printf '\033[1m==> %s\033[0m\n' "$*" >&2; }

ensure_wasm_toolchain() {
  if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
    log "installing the wasm32-unknown-unknown target"
    rustup target add wasm32-unknown-unknown
  fi
  if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$WASM_BINDGEN_VERSION" ]; then
    log "installing wasm-bindgen-cli $WASM_BINDGEN_VERSION (about 6 minutes, once)"
    cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION"
  fi
}

# npm ci when node_modules is missing or older than the lock file.
ensure_npm() {
  local dir=$1
  if [ ! -d "$dir/node_modules" ] || [ "$dir/package-lock.json" -nt "$dir/node_modules/.package-lock.json" ]; then
    log "installing npm packages in $dir"
    (cd "$dir" && npm ci --no-audit --no-fund)
  fi
}

# openapi-python-client (tests/generated-clients/python/requirements.txt)
# in a venv under target/, reinstalled when the requirements change.
PYTHON_CLIENT_VENV=target/openapi-python-client
ensure_python_client() {
  local req=tests/generated-clients/python/requirements.txt
  if [ ! -x "$PYTHON_CLIENT_VENV/bin/openapi-python-client" ] || [ "$req" -nt "$PYTHON_CLIENT_VENV/.installed" ]; then
    log "installing openapi-python-client in $PYTHON_CLIENT_VENV"
    python3 -m venv "$PYTHON_CLIENT_VENV"
    "$PYTHON_CLIENT_VENV/bin/pip" install --quiet --disable-pip-version-check -r "$req"
    touch "$PYTHON_CLIENT_VENV/.installed"
  fi
}

ensure_chromium() {
  if [ ! -x /usr/bin/chromium ]; then
    log "installing Debian's chromium (for the browser test)"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo=sudo
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq chromium >/dev/null
  fi
}

build_wasm() {
  log "building the WASM bundle"
  cargo build --release -p gaitlab-wasm --target wasm32-unknown-unknown
  wasm-bindgen --target web --out-dir "$PKG" target/wasm32-unknown-unknown/release/gaitlab_wasm.wasm
  (cd web && npm run --silent wasm-opt)
}

build_web() {
  log "building the page"
  (cd web && npm run --silent build)
}

# The WASM bundle and the page: what both commands need first.
build_assets() {
  ensure_wasm_toolchain
  ensure_npm web
  build_wasm
  build_web
}

build_server() {
  log "building the server"
  cargo build --release -p gaitlab-server
}

cmd=${1:-}
[ $# -gt 0 ] && shift
case "$cmd" in
  serve)
    build_assets
    build_server
    log "serving http://127.0.0.1:8080 (API docs at /docs); Ctrl-C stops"
    exec target/release/gaitlab-server --web-dir web/dist "$@"
    ;;
  build)
    build_assets
    build_server
    ;;
  test)
    build_assets
    ensure_chromium
    ensure_npm tests/browser
    ensure_npm tests/openapi-lint
    ensure_npm tests/generated-clients/typescript
    ensure_python_client
    # The hardening suite runs the release binary as its own process.
    build_server
    log "checking formatting and lints"
    cargo fmt --all -- --check
    cargo clippy --workspace --all-targets --quiet -- -D warnings
    cargo clippy -p gaitlab-wasm --target wasm32-unknown-unknown --quiet -- -D warnings
    log "running the tests"
    mkdir -p target
    status=0
    cargo test --workspace --no-fail-fast "$@" 2>&1 | tee target/test-output.txt || status=$?
    # One closing line summing every test binary's counts.
    awk '/^test result:/ { p += $4; f += $6; s += $8 }
         END { printf "%d passed, %d failed, %d skipped\n", p, f, s }' target/test-output.txt
    exit "$status"
    ;;
  *)
    echo "usage: ./dev.sh serve [server flags] | ./dev.sh test [cargo test args] | ./dev.sh build" >&2
    exit 2
    ;;
esac
