#!/usr/bin/env bash
# Memory check, for leaks and invalid memory use inside the FMUs: a full fmpy
# co-simulation of every packaged FMU under valgrind memcheck. Python and
# numpy produce their own reports, so only errors and definite leaks whose
# stack passes through the FMU's shared library (binaries/linux64/<Name>.so)
# count. Prints one line per FMU and exits 1 if any FMU has an error or a
# definite leak.
# Usage: scripts/valgrind_fmus.sh [Name ...]   (default: every dist/*.fmu)
set -euo pipefail
cd "$(dirname "$0")/.."
command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 2; }
names=("$@")
if [ ${#names[@]} -eq 0 ]; then
    for f in dist/*.fmu; do names+=("$(basename "$f" .fmu)"); done
fi
logdir=target/valgrind
mkdir -p "$logdir"
status=0
for name in "${names[@]}"; do
    log="$logdir/$name.log"
    start=$(date +%s)
    PYTHONMALLOC=malloc valgrind --tool=memcheck --leak-check=full \
        --errors-for-leak-kinds=definite --error-exitcode=0 --num-callers=40 \
        --log-file="$log" .venv/bin/python scripts/valgrind_fmus.py "dist/$name.fmu" >"$log.out"
    grep -q "run 1" "$log.out" || { echo "$name: the co-simulation did not run" >&2; status=1; }
    .venv/bin/python - "$log" "$name" "$(($(date +%s) - start))" <<'PY' || status=1
import re, sys
log, name, secs = sys.argv[1], sys.argv[2], sys.argv[3]
# A frame in the FMU: its exported fmi2 functions, the crate, Rust's
# runtime (only the FMU brings Rust into the process), or the .so itself.
ours = re.compile(rf"actuator_fmus|\bfmi2[A-Z]\w*|\b(core|alloc|std)::|{re.escape(name)}\.so")
blocks, cur = [], []
for line in open(log):
    body = re.sub(r"^==\d+== ?", "", line.rstrip("\n"))
    if body == "":
        if cur:
            blocks.append(cur)
        cur = []
    else:
        cur.append(body)
if cur:
    blocks.append(cur)
errors = leaks = 0
for b in blocks:
    text = "\n".join(b)
    if not ours.search(text):
        continue
    if "definitely lost" in b[0]:
        leaks += 1
    elif "lost in loss record" in b[0] or b[0].startswith(("HEAP", "LEAK", "Memcheck", "Copyright", "Using", "Command")):
        continue
    elif b[0].startswith(("Invalid", "Conditional", "Use of uninitialised", "Syscall", "Mismatched", "Source and destination", "Argument")):
        errors += 1
        print(f"{name}: {text}\n", file=sys.stderr)
    if "definitely lost" in b[0]:
        print(f"{name}: {text}\n", file=sys.stderr)
total = re.findall(r"ERROR SUMMARY: (\d+) errors", open(log).read())
print(f"{name}: {errors} memory errors and {leaks} definite leaks in the FMU "
      f"(valgrind total including Python: {total[-1] if total else '?'}), {secs} s")
sys.exit(1 if errors or leaks else 0)
PY
done
exit $status
