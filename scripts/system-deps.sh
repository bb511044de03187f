#!/usr/bin/env bash
# Installs the Debian packages the build and the tests need, if any is missing: libclang-dev for
# the bindgen of the `fmi` crate (rust-fmi, the Rust master and its tests), binutils for `nm`, a C
# compiler for the misuse suite's test logger, python3-venv for the Python tools. Needs root (as
# on the project's machines and in CI); prints what is missing otherwise.
set -euo pipefail
missing=()
dpkg -s libclang-dev >/dev/null 2>&1 || missing+=(libclang-dev)
command -v nm >/dev/null 2>&1 || missing+=(binutils)
command -v cc >/dev/null 2>&1 || missing+=(gcc)
python3 -c 'import venv, ensurepip' >/dev/null 2>&1 || missing+=(python3-venv)
if [ ${#missing[@]} -gt 0 ]; then
    if [ "$(id -u)" -ne 0 ]; then
        echo "missing Debian packages: ${missing[*]} (install them as root: apt-get install ${missing[*]})" >&2
        exit 1
    fi
    export DEBIAN_FRONTEND=noninteractive
    apt-get update
    apt-get install -y --no-install-recommends "${missing[@]}"
fi
