#!/usr/bin/env bash
# Test set-up (also taplo, below): for tests/it/mcap.rs the independent MCAP reader (PyPI `mcap`, `mcap-protobuf-support`, with
# `zstandard` and `lz4` for compressed chunks) and the official Foxglove protobuf definitions (PyPI
# `foxglove-schemas-protobuf`); for tests/it/init.rs PyYAML; for tests/it/browser.rs Debian's Chromium. Idempotent: does nothing that is
# already done.
#
#   bash tests/setup.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

python="${PYTHON:-python3}"
if "$python" -c "import mcap, mcap.reader" 2>/dev/null; then
    echo "setup: python mcap $("$python" -c 'import importlib.metadata as m; print(m.version("mcap"))') present"
else
    echo "setup: pip install mcap"
    PIP_ROOT_USER_ACTION=ignore "$python" -m pip install --quiet --disable-pip-version-check mcap
fi

# Compressed logs (--log-compression zstd or lz4): the Python reader decompresses their chunks with the
# `zstandard` and `lz4` packages (dependencies of `mcap`, checked here all the same).
if "$python" -c "import zstandard, lz4.frame" 2>/dev/null; then
    echo "setup: python zstandard and lz4 present"
else
    echo "setup: pip install zstandard lz4"
    PIP_ROOT_USER_ACTION=ignore "$python" -m pip install --quiet --disable-pip-version-check zstandard lz4
fi

# tests/it/init.rs reads the workflow `xcheck init` writes with an independent YAML parser (PyPI `PyYAML`).
if "$python" -c "import yaml" 2>/dev/null; then
    echo "setup: python yaml present"
else
    echo "setup: pip install pyyaml"
    PIP_ROOT_USER_ACTION=ignore "$python" -m pip install --quiet --disable-pip-version-check pyyaml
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

# tests/it/browser.rs renders the HTML reports in a real browser: Debian's Chromium.
if command -v chromium >/dev/null 2>&1; then
    echo "setup: chromium present"
elif command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
    echo "setup: apt-get install chromium"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
else
    echo "setup: tests/it/browser.rs needs Chromium; install Debian's 'chromium' package (as root: apt-get install chromium)" >&2
    exit 1
fi

# tests/it/schema.rs checks every reference and test scene against reference/scene.schema.json with taplo, the
# TOML toolkit behind editors' completion (npm `@taplo/cli`, pinned; installed under target/, not globally).
taplo="$root/target/taplo/node_modules/.bin/taplo"
if [ -x "$taplo" ]; then
    echo "setup: taplo $("$taplo" --version | cut -d' ' -f2) present"
elif command -v npm >/dev/null 2>&1; then
    echo "setup: npm install @taplo/cli@0.7.0"
    npm install --silent --no-audit --no-fund --prefix "$root/target/taplo" @taplo/cli@0.7.0 >/dev/null
else
    echo "setup: tests/it/schema.rs needs taplo: install Node.js and npm (Debian: apt-get install npm)" >&2
    exit 1
fi
