#!/usr/bin/env bash
# Runs a command (default: ./run-tests) in a fresh clone of this repository's committed HEAD, in a
# temporary folder, with every folder named `shared` beside the checkout or its ancestors, and
# within two levels of /, hidden behind an empty tmpfs. This proves that the repository needs
# nothing beside it: a test that read data from outside the clone fails here. CI runs the tests
# this way (.ci/run).
#
#   scripts/isolated-clone.sh [COMMAND ARGS...]
#
# Needs root (a private mount namespace, `unshare -m`), as on the project's machines and in CI.
# Set ISOLATED_KEEP=1 to keep the clone (its path is printed).
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
[ $# -gt 0 ] || set -- ./run-tests

if [ "${ISOLATED_INSIDE:-}" != 1 ]; then
    work=$(mktemp -d)
    if [ "${ISOLATED_KEEP:-}" != 1 ]; then
        trap 'rm -rf "$work"' EXIT
    fi
    git clone --quiet --no-local "$src" "$work/animalopter"
    echo "isolated-clone: $(git -C "$work/animalopter" rev-parse --short HEAD) cloned into $work/animalopter"
    # The folders to hide: `shared` beside the source checkout and beside each of its ancestors,
    # and any `shared` at most two levels below /.
    hide=()
    dir=$src
    while [ "$dir" != / ]; do
        dir=$(dirname "$dir")
        [ -d "$dir/shared" ] && hide+=("$dir/shared")
    done
    while IFS= read -r d; do hide+=("$d"); done < <(find / -mindepth 1 -maxdepth 2 -type d -name shared 2>/dev/null)
    if [ "$(id -u)" -ne 0 ]; then
        echo "isolated-clone: needs root for a private mount namespace" >&2
        exit 1
    fi
    # `unshare -m` makes the mounts private to the command: nothing changes outside it.
    status=0
    unshare -m env ISOLATED_INSIDE=1 ISOLATED_HIDE="$(printf '%s\n' "${hide[@]}" | sort -u)" \
        bash "$work/animalopter/scripts/isolated-clone.sh" "$@" || status=$?
    exit "$status"
fi

# Inside the namespace, in the clone.
cd "$src"
while IFS= read -r d; do
    [ -n "$d" ] || continue
    mount -t tmpfs -o ro,size=4k isolated-clone "$d"
    echo "isolated-clone: hidden $d"
done <<< "${ISOLATED_HIDE:-}"
exec "$@"
