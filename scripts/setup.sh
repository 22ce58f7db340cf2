#!/usr/bin/env bash
# Install what building and testing need on a fresh Debian 12 machine.
# Safe to run repeatedly: it only installs what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
updated=""
# Install the missing ones of the given Debian packages; fails if apt-get does.
install_missing() {
    local missing=() p
    for p in "$@"; do
        dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    echo "setup: installing Debian packages: ${missing[*]}"
    if [ -z "$updated" ]; then
        $SUDO apt-get update -qq && updated=1
    fi
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
}

# chromium: the headless browser tests/python/test_report.py renders the report in.
install_missing libclang-dev pkg-config chromium

# The win64 and aarch64-linux FMU binaries (scripts/cross.sh, docs/platforms.md):
# Debian's rustc-web compiler (/usr/bin/rustc, 1.96 on Debian 12) and its std
# sources, the mingw-w64 and aarch64 GNU toolchains with the aarch64 libc;
# and what runs them in tests/python/test_cross_platforms.py: Wine, qemu-user.
# Without them the build makes linux64-only archives; CROSS=0 skips them.
if [ "${CROSS:-1}" != 0 ]; then
    install_missing rustc-web rust-web-src gcc-mingw-w64-x86-64 gcc-aarch64-linux-gnu \
        libc6-dev-arm64-cross wine wine64 qemu-user ||
        echo "setup: could not install the cross toolchain (apt-get failed); the archives will hold linux64 binaries only"
fi

if [ ! -x .venv/bin/python ]; then
    echo "setup: creating Python venv in .venv"
    python3 -m venv .venv
fi
stamp=.venv/.requirements.sha
want=$(sha256sum tests/python/requirements.txt | cut -d' ' -f1)
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
    echo "setup: installing pinned Python packages"
    .venv/bin/pip install -q --disable-pip-version-check -r tests/python/requirements.txt
    echo "$want" > "$stamp"
fi
