#!/usr/bin/env bash
# Linker of the win64 cross build (scripts/cross.sh): the mingw-w64 gcc, after
# cutting the export list rustc writes (a .def file) to the fmi2 functions.
# rustc exports every #[no_mangle] function of every crate from a cdylib,
# which would add fmi-sys's `callback_log` to the FMI 2.0 symbols.
set -euo pipefail
for arg in "$@"; do
    case $arg in
        *.def)
            def=${arg#-Wl,}
            if [ -f "$def" ]; then
                awk 'NR == 1 || /^[[:space:]]*"?fmi2[A-Za-z]+"?[[:space:]]*$/' "$def" >"$def.fmi2"
                mv "$def.fmi2" "$def"
            fi
            ;;
    esac
done
exec "${CROSS_MINGW_GCC:-x86_64-w64-mingw32-gcc}" "$@"
