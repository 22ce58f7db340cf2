"""Every FMU's binary for every platform in its archive (linux64, win64,
aarch64-linux; docs/platforms.md), run by the project's own C test master
(tests/cross/master.c) built for that platform: natively, under Wine and under
qemu-user. Each run is the same scenario (instantiate, initialise, set inputs,
1000 steps reading every output, FMU state get/set and serialise round trips,
bad calls refused); the win64 and aarch64-linux outputs must equal the linux64
ones within 1e-12 relative, and the test records whether they are bitwise
equal (target/cross-platforms.txt). Also: the DLLs export exactly the fmi2
functions and import only system DLLs, fmpy validates every archive and
lists its platforms, the .ssp files embed the three-platform archives.

A platform is skipped, with the reason, only where its cross toolchain
(scripts/cross.sh --check) or its emulator is missing, or the build was told
not to build it (CROSS=0, CROSS_PLATFORMS). An archive without a platform's binary when
the toolchain is installed fails the test."""

import contextlib
import io
import json
import os
import re
import shutil
import struct
import subprocess
import tomllib
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest
from fmpy import dump, read_model_description
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"
MASTER_C = ROOT / "tests" / "cross" / "master.c"
STAND_IN_C = ROOT / "tests" / "cross" / "processprng.c"
REPORT = ROOT / "target" / "cross-platforms.txt"

STEPS = 1000
STEP_SIZE = 1e-4
SAVE_AT = 400  # FMU state round trips over steps 400..409
CHANGE_AT = 600  # inputs change before this step
RTOL = 1e-12

FMI2_FUNCTIONS = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal", "fmi2GetInteger",
    "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean",
    "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives", "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus",
    "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus", "fmi2GetStringStatus",
}

# DLLs every Windows 10+ has (the API sets included).
WINDOWS_SYSTEM_DLLS = {
    "kernel32.dll", "ntdll.dll", "msvcrt.dll", "advapi32.dll", "bcrypt.dll",
    "bcryptprimitives.dll", "userenv.dll", "ws2_32.dll", "shell32.dll", "user32.dll",
    "ole32.dll", "oleaut32.dll", "secur32.dll", "crypt32.dll",
}
# Shared objects of every glibc Linux system.
LINUX_SYSTEM_LIBS = {
    "libc.so.6", "libm.so.6", "libgcc_s.so.1", "libpthread.so.0", "libdl.so.2", "librt.so.1",
    "ld-linux-aarch64.so.1",
}

CROSS_PLATFORMS = ["win64", "aarch64-linux"]

# The size of an input that starts at 0, by unit: a step a robot actuator
# sees (a 100 N force, a 1 V voltage); other units 0.01.
INPUT_SCALE = {"N": 100.0, "N.m": 1.0, "V": 1.0, "A": 1.0, "rad": 0.05, "rad/s": 0.5,
               "m": 0.005, "m/s": 0.01, "m3/s": 1e-5, "Pa": 1e5, "1": 0.1}


def model_identifiers():
    """The [lib] name of every fmus/* crate: the FMUs the build packages."""
    names = []
    for manifest in sorted((ROOT / "fmus").glob("*/Cargo.toml")):
        names.append(tomllib.loads(manifest.read_text())["lib"]["name"])
    return names


FMUS = model_identifiers()


def archive(name):
    path = DIST / f"{name}.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run scripts/build.sh first")
    return path


def member(platform, name):
    ext = "dll" if platform == "win64" else "so"
    return f"binaries/{platform}/{name}.{ext}"


def cross_binary(name, platform):
    """The bytes of `name`'s `platform` binary in its archive; a failure if
    it is missing although the toolchain is installed, else a skip."""
    with zipfile.ZipFile(archive(name)) as z:
        if member(platform, name) in z.namelist():
            return z.read(member(platform, name))
    why = toolchain_missing(platform)
    if why is None:
        pytest.fail(f"{archive(name)} has no {member(platform, name)} although the {platform} "
                    "toolchain is installed: did scripts/cross.sh fail in scripts/build.sh?")
    pytest.skip(why)


def toolchain_missing(platform):
    """Why scripts/cross.sh cannot build `platform` here, or None."""
    if os.environ.get("CROSS") == "0":
        return f"{platform}: CROSS=0, the build was told not to cross-compile"
    chosen = os.environ.get("CROSS_PLATFORMS")
    if chosen is not None and platform not in chosen.split():
        return f"{platform}: not in CROSS_PLATFORMS={chosen!r}"
    r = subprocess.run([str(ROOT / "scripts" / "cross.sh"), "--check", platform],
                       capture_output=True, text=True)
    return None if r.returncode == 0 else (r.stdout + r.stderr).strip()


@pytest.fixture(scope="session")
def expected_platforms():
    """linux64 and every cross platform whose toolchain is installed."""
    return ["linux64"] + [p for p in CROSS_PLATFORMS if toolchain_missing(p) is None]


@dataclass
class Runner:
    platform: str
    command: list  # the master, with its emulator
    env: dict = field(default_factory=dict)
    stand_in: Path | None = None  # bcryptprimitives.dll for Wine, beside master.exe

    def path(self, p: Path) -> str:
        return "Z:" + str(p).replace("/", "\\") if self.platform == "win64" else str(p)


def compile_master(compiler, out, *extra):
    subprocess.run([compiler, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-o", str(out),
                    str(MASTER_C), *extra], check=True, capture_output=True, text=True)


@pytest.fixture(scope="session")
def runners(tmp_path_factory):
    """Per platform, a Runner or the reason it cannot run here."""
    d = tmp_path_factory.mktemp("masters")
    out = {}
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc:
        compile_master(cc, d / "master-linux64", "-ldl")
        out["linux64"] = Runner("linux64", [str(d / "master-linux64")])
    else:
        out["linux64"] = "no C compiler (cc)"

    if not shutil.which("x86_64-w64-mingw32-gcc"):
        out["win64"] = "x86_64-w64-mingw32-gcc is not installed (scripts/setup.sh)"
    elif not (shutil.which("wine") or shutil.which("wine64")):
        out["win64"] = "wine is not installed (scripts/setup.sh)"
    else:
        w = d / "win64"
        w.mkdir()
        compile_master("x86_64-w64-mingw32-gcc", w / "master.exe")
        subprocess.run(["x86_64-w64-mingw32-gcc", "-shared", "-O2", "-Wall", "-Werror", "-o",
                        str(d / "bcryptprimitives.dll"), str(STAND_IN_C), "-ladvapi32"],
                       check=True, capture_output=True, text=True)
        cache = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
        env = {
            "WINEPREFIX": str(cache / "actuator-fmus" / "wine"),
            "WINEDEBUG": "-all",
            # No Mono or Gecko installer when the prefix is created.
            "WINEDLLOVERRIDES": "mscoree=;mshtml=",
        }
        Path(env["WINEPREFIX"]).parent.mkdir(parents=True, exist_ok=True)
        wine = shutil.which("wine") or shutil.which("wine64")
        out["win64"] = Runner("win64", [wine, str(w / "master.exe")], env,
                              stand_in=d / "bcryptprimitives.dll")

    sysroot = Path("/usr/aarch64-linux-gnu")
    if not shutil.which("aarch64-linux-gnu-gcc"):
        out["aarch64-linux"] = "aarch64-linux-gnu-gcc is not installed (scripts/setup.sh)"
    elif not shutil.which("qemu-aarch64"):
        out["aarch64-linux"] = "qemu-aarch64 is not installed (qemu-user, scripts/setup.sh)"
    elif not (sysroot / "lib" / "ld-linux-aarch64.so.1").exists():
        out["aarch64-linux"] = f"no aarch64 libc in {sysroot} (libc6-arm64-cross)"
    else:
        compile_master("aarch64-linux-gnu-gcc", d / "master-aarch64", "-ldl")
        out["aarch64-linux"] = Runner("aarch64-linux", [shutil.which("qemu-aarch64"), "-L",
                                                        str(sysroot), str(d / "master-aarch64")])
    return out


def hex_bits(x):
    return f"{struct.unpack('<Q', struct.pack('<d', x))[0]:016x}"


def scenario(md):
    """The scenario file's text and the output names, from the model description."""
    lines = [f"step {hex_bits(STEP_SIZE)}", f"steps {STEPS}", f"save {SAVE_AT}"]
    outputs, inputs = [], 0
    for v in md.modelVariables:
        if v.causality == "output":
            assert v.type == "Real", f"{v.name}: master.c reads Real outputs only"
            lines.append(f"out {v.valueReference}")
            outputs.append(v.name)
        elif v.causality == "input":
            assert v.type == "Real", f"{v.name}: master.c sets Real inputs only"
            start = float(v.start) if v.start is not None else 0.0
            lo = float(v.min) if v.min is not None else -np.inf
            hi = float(v.max) if v.max is not None else np.inf
            # A different value for every input (a controller's reference
            # and measurement must not cancel), changed once during the run.
            inputs += 1
            if start != 0:
                first, later = start * (1 + 0.01 * inputs), start * (1 - 0.005 * inputs)
            else:
                unit = v.unit or (v.declaredType.unit if v.declaredType else None)
                first = INPUT_SCALE.get(unit or "", 0.01) * (1 + 0.25 * (inputs - 1))
                later = -0.5 * first
            for step, x in ((0, first), (CHANGE_AT, later)):
                lines.append(f"set {step} {v.valueReference} {hex_bits(float(np.clip(x, lo, hi)))}")
    return "\n".join(lines) + "\n", outputs


@dataclass
class Run:
    rows: np.ndarray  # (STEPS, outputs) float64
    checks: dict
    state: tuple  # (size, FNV-1a hash) of the serialised state at SAVE_AT
    version: str
    state_file: Path
    foreign: np.ndarray  # the replay from another platform's state


def as_doubles(rows):
    bits = np.array(rows, dtype=np.uint64).reshape(len(rows), len(rows[0]) if rows else 0)
    return bits.view(np.float64)


def parse(text, state_file):
    rows, foreign, checks, state, version = [], [], {}, None, None
    lines = text.splitlines()
    for line in lines:
        word, *rest = line.split()
        if word == "row":
            rows.append([int(b, 16) for b in rest[1:]])
        elif word == "foreign":
            foreign.append([int(b, 16) for b in rest[1:]])
        elif word == "check":
            checks[rest[0]] = " ".join(rest[1:])
        elif word == "state":
            state = (int(rest[0]), rest[1])
        elif word == "version":
            version = " ".join(rest)
    assert lines and lines[-1] == "end", f"the master did not finish: {lines[-1:]}"
    return Run(as_doubles(rows), checks, state, version, state_file, as_doubles(foreign))


def run_master(runner, name, platform, tmp, state_from=None):
    """Unpack the archive's binary for `platform`, run the master on it."""
    with zipfile.ZipFile(archive(name)) as z:
        lib = tmp / Path(member(platform, name)).name
        lib.write_bytes(z.read(member(platform, name)))
        md = read_model_description(str(archive(name)))
    text, outputs = scenario(md)
    scen, out = tmp / "scenario.txt", tmp / "output.txt"
    scen.write_text(text)
    if runner.stand_in and b"bcryptprimitives.dll" in lib.read_bytes().lower():
        # Wine 8.0 has no bcryptprimitives.dll (docs/platforms.md).
        shutil.copy(runner.stand_in, Path(runner.command[-1]).parent / "bcryptprimitives.dll")
    args = [runner.path(lib), md.guid, runner.path(scen), runner.path(out)]
    if state_from is not None:
        args.append(runner.path(state_from))
    r = subprocess.run([*runner.command, *args], capture_output=True, text=True, timeout=300,
                       env={**os.environ, **runner.env})
    assert r.returncode == 0, (f"{name} on {platform}: master exited {r.returncode}\n"
                               f"{out.read_text() if out.exists() else ''}\n{r.stderr[-3000:]}")
    run = parse(out.read_text(), Path(f"{out}.state"))
    assert run.rows.shape == (STEPS, len(outputs))
    return run, outputs


@pytest.fixture(scope="session")
def linux64_runs(runners, tmp_path_factory):
    cache = {}

    def get(name):
        if name not in cache:
            if isinstance(runners["linux64"], str):
                pytest.skip(runners["linux64"])
            cache[name] = run_master(runners["linux64"], name, "linux64",
                                     tmp_path_factory.mktemp(f"linux64-{name}"))
        return cache[name]
    return get


def record(entry):
    REPORT.parent.mkdir(exist_ok=True)
    with REPORT.open("a") as f:
        f.write(json.dumps(entry) + "\n")


@pytest.fixture(scope="session", autouse=True)
def fresh_report():
    REPORT.unlink(missing_ok=True)


@pytest.mark.parametrize("name", FMUS)
def test_linux64_scenario(name, linux64_runs):
    run, outputs = linux64_runs(name)
    failed = {k: v for k, v in run.checks.items() if not v.startswith("ok")}
    assert not failed, failed
    assert run.version == "2.0 default"
    assert np.all(np.isfinite(run.rows))
    # The scenario moves something: not every output constant over the run.
    assert np.any(run.rows.max(axis=0) != run.rows.min(axis=0)), outputs


@pytest.mark.parametrize("platform", CROSS_PLATFORMS)
@pytest.mark.parametrize("name", FMUS)
def test_cross_binary_matches_linux64(name, platform, runners, linux64_runs, tmp_path):
    cross_binary(name, platform)
    runner = runners[platform]
    if isinstance(runner, str):
        pytest.skip(f"{platform}: {runner}")
    reference, outputs = linux64_runs(name)
    # Given the state linux64 serialised, it also replays the 10 steps after it.
    run, _ = run_master(runner, name, platform, tmp_path, state_from=reference.state_file)
    failed = {k: v for k, v in run.checks.items() if not v.startswith("ok")}
    assert not failed, failed
    assert run.version == "2.0 default"

    a, b = run.rows, reference.rows
    bitwise = a.tobytes() == b.tobytes()
    worst, (step, column) = relative_difference(a, b)
    differing = [outputs[j] for j in range(len(outputs)) if np.any(a[:, j] != b[:, j])]
    replay = reference.rows[SAVE_AT:SAVE_AT + len(run.foreign)]
    foreign_worst, _ = relative_difference(run.foreign, replay)
    state_diff = differing_bytes(run.state_file.read_bytes(), reference.state_file.read_bytes())
    record({"fmu": name, "platform": platform, "bitwise": bitwise, "max_rel": worst,
            "outputs_differing": differing, "values_differing": int(np.sum(a != b)),
            "values": int(a.size), "state_bytes_equal": run.state == reference.state,
            "state_bytes_differing": state_diff, "state_size": run.state[0],
            "linux64_state_replay_bitwise": run.foreign.tobytes() == replay.tobytes(),
            "linux64_state_replay_max_rel": foreign_worst})
    print(f"{name} {platform}: {'bitwise equal' if bitwise else f'max rel {worst:.2e}'}"
          f" to linux64 ({STEPS} steps x {len(outputs)} outputs)")
    assert worst <= RTOL, (f"{name} {platform}: {outputs[column]} after step {step} differs from "
                           f"linux64 by {worst:.3e} relative ({a[step, column]!r} vs "
                           f"{b[step, column]!r})")
    # The serialised state has the same layout everywhere, and linux64's
    # bytes restore on this platform to the same trajectory.
    assert run.state[0] == reference.state[0]
    assert run.foreign.shape == (10, len(outputs))
    assert foreign_worst <= RTOL, foreign_worst


def relative_difference(a, b):
    """Largest |a - b| / max(|a|, |b|) (0 where equal) and where it is."""
    scale = np.maximum(np.abs(a), np.abs(b))
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.where(a == b, 0.0, np.abs(a - b) / scale)
    at = np.unravel_index(int(rel.argmax()), rel.shape) if rel.size else (0, 0)
    return float(rel.max(initial=0.0)), at


def differing_bytes(x, y):
    """How many bytes differ between two serialised states of equal size,
    the 4-byte CRC at the end left out; None if the sizes differ."""
    if len(x) != len(y):
        return None
    return sum(1 for i in range(len(x) - 4) if x[i] != y[i])


def objdump_pe(path):
    text = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(path)], check=True,
                          capture_output=True, text=True).stdout
    imports = {m.lower() for m in re.findall(r"DLL Name: (\S+)", text)}
    table = text.split("[Ordinal/Name Pointer] Table", 1)
    exports = set(re.findall(r"^\s+\[\s*\d+\]\s+(\S+)$", table[1].split("\n\n", 1)[0],
                             re.M)) if len(table) == 2 else set()
    return exports, imports


@pytest.mark.parametrize("name", FMUS)
def test_dll_exports_and_imports(name, tmp_path):
    dll = tmp_path / f"{name}.dll"
    dll.write_bytes(cross_binary(name, "win64"))
    if not shutil.which("x86_64-w64-mingw32-objdump"):
        pytest.skip("x86_64-w64-mingw32-objdump is not installed (scripts/setup.sh)")
    exports, imports = objdump_pe(dll)
    assert "pei-x86-64" in subprocess.run(["x86_64-w64-mingw32-objdump", "-f", str(dll)],
                                          capture_output=True, text=True).stdout
    assert exports == FMI2_FUNCTIONS, (sorted(exports - FMI2_FUNCTIONS),
                                       sorted(FMI2_FUNCTIONS - exports))
    others = {i for i in imports if not (i in WINDOWS_SYSTEM_DLLS or i.startswith("api-ms-win-"))}
    assert not others, f"{name}.dll needs non-system DLLs {sorted(others)}"


@pytest.mark.parametrize("name", FMUS)
def test_aarch64_needs_only_system_libraries(name, tmp_path):
    so = tmp_path / f"{name}.so"
    so.write_bytes(cross_binary(name, "aarch64-linux"))
    readelf = shutil.which("aarch64-linux-gnu-readelf") or shutil.which("readelf")
    if not readelf:
        pytest.skip("no readelf")
    header = subprocess.run([readelf, "-h", str(so)], capture_output=True, text=True).stdout
    assert "AArch64" in header
    dynamic = subprocess.run([readelf, "-d", str(so)], capture_output=True, text=True).stdout
    needed = set(re.findall(r"\(NEEDED\)\s+Shared library: \[(\S+)\]", dynamic))
    assert needed <= LINUX_SYSTEM_LIBS, needed - LINUX_SYSTEM_LIBS


@pytest.mark.parametrize("name", FMUS)
def test_archive_members(name, expected_platforms):
    with zipfile.ZipFile(archive(name)) as z:
        names = set(z.namelist())
    want = {"modelDescription.xml", "documentation/index.html"}
    want |= {member(p, name) for p in expected_platforms}
    assert names == want
    # The Wine stand-in is a test file only.
    assert not any("bcryptprimitives" in n.lower() for n in names)


@pytest.mark.parametrize("name", FMUS)
def test_fmpy_validates_and_lists_platforms(name, expected_platforms):
    path = str(archive(name))
    assert validate_fmu(path) == []
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        dump(path)
    listed = re.search(r"Platforms\s+(.*)", text.getvalue()).group(1)
    platforms = {p.strip() for p in listed.split(",")}
    # fmpy 0.3.32 knows win64 and linux64 (and x86_64-linux); it has no name
    # for any ARM Linux folder, so aarch64-linux is checked in the listing.
    want = {p for p in expected_platforms if p != "aarch64-linux"}
    assert platforms == want, listed
    if "aarch64-linux" in expected_platforms:
        with zipfile.ZipFile(path) as z:
            assert member("aarch64-linux", name) in z.namelist()


def test_ssp_files_embed_the_archives():
    systems = sorted(DIST.glob("*.ssp"))
    assert systems, "no .ssp in dist/: run scripts/build.sh"
    for ssp in systems:
        with zipfile.ZipFile(ssp) as z:
            for n in z.namelist():
                if n.startswith("resources/") and n.endswith(".fmu"):
                    assert z.read(n) == archive(Path(n).stem).read_bytes(), f"{ssp.name}: {n}"
