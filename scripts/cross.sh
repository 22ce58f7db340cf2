#!/usr/bin/env bash
# Cross builds of every FMU binary for the platforms besides linux64
# (docs/platforms.md):
#
#   win64          x86_64-pc-windows-gnu      binaries/win64/<id>.dll
#   aarch64-linux  aarch64-unknown-linux-gnu  binaries/aarch64-linux/<id>.so
#
# with Debian 12's rustc-web compiler (/usr/bin/rustc) linked by the mingw-w64
# and aarch64 GNU toolchains (scripts/setup.sh installs them). No rustup
# target is needed: the standard library of each target is built once from
# Debian's rust-web-src with -Zbuild-std into a sysroot kept in
# ${XDG_CACHE_HOME:-~/.cache}/actuator-fmus/ (keyed by the compiler's version),
# like an installed target; after that a build is a plain cross build.
#
#   scripts/cross.sh              build the fmus/* crates for every platform
#                                 whose toolchain is here, into target/cross/;
#                                 prints `--platform=NAME=DIR` for
#                                 `actuator-fmus package` on stdout, one line
#                                 per platform built. A platform that cannot
#                                 be built here is one line on stderr (exit 0);
#                                 a failed compilation exits 1.
#   scripts/cross.sh --check P    exit 0 if platform P can be built here, else
#                                 print why on one line and exit 1.
#
# Environment: CROSS_PLATFORMS (default "win64 aarch64-linux"),
# CROSS_TARGET_DIR (default target/cross), CROSS_RUSTC (default /usr/bin/rustc),
# CROSS_CACHE (default ${XDG_CACHE_HOME:-$HOME/.cache}/actuator-fmus).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

PLATFORMS=${CROSS_PLATFORMS:-win64 aarch64-linux}
TARGET_DIR=${CROSS_TARGET_DIR:-target/cross}
RUSTC_CROSS=${CROSS_RUSTC:-/usr/bin/rustc}
CACHE=${CROSS_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/actuator-fmus}

triple() {
    case $1 in
        win64) echo x86_64-pc-windows-gnu ;;
        aarch64-linux) echo aarch64-unknown-linux-gnu ;;
        *) return 1 ;;
    esac
}

# The clang builtin headers (stddef.h, ...) for bindgen in fmi-sys, which
# does not find them by itself for the mingw target.
clang_include() {
    local d
    d=$(ls -d /usr/lib/llvm-*/lib/clang/*/include 2>/dev/null | sort -V | tail -n 1)
    [ -n "$d" ] && echo "$d"
}

# Why platform $1 cannot be built here (one line), or nothing.
missing() {
    local p=$1 why=()
    triple "$p" >/dev/null || { echo "unknown platform $p"; return; }
    if [ ! -x "$RUSTC_CROSS" ]; then
        why+=("$RUSTC_CROSS (Debian rustc-web)")
    else
        local v src
        v=$("$RUSTC_CROSS" --version | awk '{print $2}')
        src=$(readlink -f /usr/lib/rustlib/src/rust 2>/dev/null || true)
        if [ ! -f "$src/library/std/Cargo.toml" ]; then
            why+=("std sources (Debian rust-web-src)")
        elif [ "$(basename "$src")" != "rustc-$v" ]; then
            why+=("std sources for rustc $v (rust-web-src is $(basename "$src"))")
        fi
    fi
    command -v cargo >/dev/null || why+=("cargo")
    case $p in
        win64)
            command -v x86_64-w64-mingw32-gcc >/dev/null || why+=("x86_64-w64-mingw32-gcc (gcc-mingw-w64-x86-64)")
            clang_include >/dev/null || why+=("clang builtin headers (libclang-dev)")
            ;;
        aarch64-linux)
            command -v aarch64-linux-gnu-gcc >/dev/null || why+=("aarch64-linux-gnu-gcc (gcc-aarch64-linux-gnu)")
            [ -e /usr/aarch64-linux-gnu/lib/libc.so ] || why+=("aarch64 libc (libc6-dev-arm64-cross)")
            ;;
    esac
    if [ ${#why[@]} -gt 0 ]; then
        local IFS=,
        echo "missing ${why[*]}"
    fi
}

if [ "${1:-}" = "--check" ]; then
    why=$(missing "${2:?usage: scripts/cross.sh --check PLATFORM}")
    [ -z "$why" ] && exit 0
    echo "$2: $why (scripts/setup.sh installs it)"
    exit 1
fi

build=() skipped=""
for p in $PLATFORMS; do
    why=$(missing "$p")
    if [ -z "$why" ]; then build+=("$p"); else skipped+="${skipped:+, }$p ($why)"; fi
done
if [ -n "$skipped" ]; then
    echo "cross: skipping $skipped: the archives get no such binaries (scripts/setup.sh installs the toolchain)" >&2
fi
[ ${#build[@]} -gt 0 ] || exit 0

# The crates to build: every fmus/* package (the FMU cdylibs), nothing else.
packages=() count=0
for manifest in fmus/*/Cargo.toml; do
    name=$(awk '/^\[/{s=$0} s=="[package]" && /^name *=/{gsub(/.*= *"|".*/, ""); print; exit}' "$manifest")
    packages+=(-p "$name")
    count=$((count + 1))
done

# cargo's RUSTFLAGS would replace the per-target flags below.
unset RUSTFLAGS CARGO_ENCODED_RUSTFLAGS CARGO_BUILD_RUSTFLAGS CARGO_BUILD_TARGET
export RUSTC=$RUSTC_CROSS
version=$("$RUSTC" --version)

# The std of every target, built once per compiler version (with bitcode,
# for the LTO below) into $CACHE/sysroot-<key>/lib/rustlib/<target>/lib; a
# target's directory is renamed into place when complete, so a half-built
# one is never used, and the lock keeps two builds from racing.
key=$( ("$RUSTC" -vV; echo "embed-bitcode panic_abort panic_unwind v1") | sha256sum | cut -c1-16)
SYSROOT=$CACHE/sysroot-$key
need=()
for p in "${build[@]}"; do
    t=$(triple "$p")
    [ -d "$SYSROOT/lib/rustlib/$t/lib" ] || need+=("$t")
done
if [ ${#need[@]} -gt 0 ]; then
    mkdir -p "$CACHE"
    (
        flock 9
        work=$CACHE/std-build-$key
        rm -rf "$work"
        mkdir -p "$work/src"
        printf '[package]\nname = "std-for-target"\nversion = "0.0.0"\nedition = "2021"\n[lib]\npath = "src/lib.rs"\n[profile.release]\nopt-level = 3\ndebug = false\n[workspace]\n' >"$work/Cargo.toml"
        echo '#![no_std]' >"$work/src/lib.rs"
        args=()
        for t in "${need[@]}"; do
            [ -d "$SYSROOT/lib/rustlib/$t/lib" ] || args+=(--target "$t")
        done
        [ ${#args[@]} -gt 0 ] || exit 0
        echo "cross: building the standard library for ${need[*]} with $version (once per compiler version, into $SYSROOT)" >&2
        RUSTC_BOOTSTRAP=1 RUSTFLAGS="-Cembed-bitcode=yes" \
            CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc \
            CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc \
            cargo build --quiet --release --manifest-path "$work/Cargo.toml" "${args[@]}" \
            -Zbuild-std=std,panic_abort,panic_unwind --target-dir "$work/target" >&2
        for t in "${need[@]}"; do
            [ -d "$SYSROOT/lib/rustlib/$t/lib" ] && continue
            mkdir -p "$work/lib/$t" "$SYSROOT/lib/rustlib/$t"
            cp "$work/target/$t/release/deps/"*.rlib "$work/lib/$t/"
            rm -f "$work/lib/$t/"libstd_for_target-*.rlib
            mv "$work/lib/$t" "$SYSROOT/lib/rustlib/$t/lib"
        done
        rm -rf "$work"
    ) 9>"$CACHE/.lock"
fi

targets=()
for p in "${build[@]}"; do
    t=$(triple "$p")
    targets+=(--target "$t")
    T=$(echo "$t" | tr 'a-z-' 'A-Z_')
    export "CARGO_TARGET_${T}_RUSTFLAGS=--sysroot=$SYSROOT"
    case $p in
        win64)
            # The mingw gcc, with the export list cut to the fmi2 functions.
            export CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=$ROOT/scripts/cross-link-win64.sh
            export BINDGEN_EXTRA_CLANG_ARGS_x86_64_pc_windows_gnu="-isystem $(clang_include)"
            ;;
        aarch64-linux)
            export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc
            ;;
    esac
done

# Thin LTO: without it GNU ld keeps every function of every crate in a DLL
# (the .pdata/.xdata unwind tables hold them), 2.4 MB instead of 0.5 MB.
export CARGO_PROFILE_RELEASE_LTO=thin
export CARGO_PROFILE_RELEASE_STRIP=symbols

start=$(date +%s)
echo "cross: building $count FMUs for ${build[*]} with $version into $TARGET_DIR" >&2
cargo build --release "${packages[@]}" "${targets[@]}" --target-dir "$TARGET_DIR" >&2
echo "cross: built ${build[*]} in $(($(date +%s) - start)) s" >&2
for p in "${build[@]}"; do
    echo "--platform=$p=$TARGET_DIR/$(triple "$p")/release"
done
