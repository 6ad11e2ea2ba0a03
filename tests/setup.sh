#!/usr/bin/env bash
# Test set-up: for tests/mcap.rs the independent MCAP reader (PyPI `mcap`) and the official Foxglove JSON
# schemas with a validator (npm `@foxglove/schemas`, `ajv`). Idempotent: does nothing that is already done.
#
#   bash tests/setup.sh            # installs into target/npm (or $XCHECK_NPM_DIR)
#
# The npm packages are installed with --no-save into their own folder, so nothing in the repository changes.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
npm_dir="${XCHECK_NPM_DIR:-$root/target/npm}"

python="${PYTHON:-python3}"
if "$python" -c "import mcap, mcap.reader" 2>/dev/null; then
    echo "setup: python mcap $("$python" -c 'import importlib.metadata as m; print(m.version("mcap"))') present"
else
    echo "setup: pip install mcap"
    PIP_ROOT_USER_ACTION=ignore "$python" -m pip install --quiet --disable-pip-version-check mcap
fi

# The logs are protobuf: decoded with the file's own schemas (mcap-protobuf-support) and checked against the
# official Foxglove definitions (foxglove-schemas-protobuf).
if "$python" -c "import mcap_protobuf.decoder, foxglove_schemas_protobuf" 2>/dev/null; then
    echo "setup: python mcap-protobuf-support and foxglove-schemas-protobuf present"
else
    echo "setup: pip install mcap-protobuf-support foxglove-schemas-protobuf"
    PIP_ROOT_USER_ACTION=ignore "$python" -m pip install --quiet --disable-pip-version-check \
        mcap-protobuf-support foxglove-schemas-protobuf
fi

# Note: since the logs are protobuf, tests/mcap.rs no longer uses the npm packages below (nor tests/foxglove_schemas.js,
# removed); the block can go once nothing else needs them.
if [ -d "$npm_dir/node_modules/@foxglove/schemas" ] && [ -d "$npm_dir/node_modules/ajv" ]; then
    echo "setup: npm @foxglove/schemas and ajv present in $npm_dir"
else
    echo "setup: npm install @foxglove/schemas ajv into $npm_dir"
    mkdir -p "$npm_dir"
    # A package.json of its own keeps npm from walking up to another project's.
    [ -f "$npm_dir/package.json" ] || echo '{"name": "xcheck-test-npm", "private": true}' > "$npm_dir/package.json"
    (cd "$npm_dir" && npm install --no-save --no-audit --no-fund --loglevel=error @foxglove/schemas ajv)
fi

# tests/report.rs renders the HTML reports in a real browser: Debian's Chromium.
if command -v chromium >/dev/null 2>&1; then
    echo "setup: chromium present"
elif command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
    echo "setup: apt-get install chromium"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
else
    echo "setup: tests/report.rs needs Chromium; install Debian's 'chromium' package (as root: apt-get install chromium)" >&2
    exit 1
fi
