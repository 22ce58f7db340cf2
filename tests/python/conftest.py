"""Shared fixtures: the packaged FMUs and a master that records log messages."""

import ctypes
import shutil
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"


def fmu_path(name: str) -> Path:
    path = DIST / f"{name}.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run scripts/build.sh first")
    return path


class Master:
    """An FMU2Slave with a logger that keeps every message."""

    def __init__(self, name: str, tmp_path: Path):
        self.path = fmu_path(name)
        self.md = read_model_description(str(self.path))
        self.dir = extract(str(self.path), unzipdir=str(tmp_path / name))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.messages = []
        self._libc = ctypes.CDLL(None)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(self._log)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(self._libc.calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(self._libc.free)
        addLoggerProxy(ctypes.byref(self.callbacks))

    def _log(self, env, instance, status, category, message):
        self.messages.append((status, category.decode(), message.decode()))

    def slave(self, instance_name="test", guid=None):
        s = FMU2Slave(
            guid=guid or self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        return s

    def instantiate(self, **kw):
        s = self.slave(**kw)
        s.instantiate(callbacks=self.callbacks)
        return s

    def errors(self):
        return [m for (status, _, m) in self.messages if status >= 3]


@pytest.fixture
def master(tmp_path):
    created = []

    def make(name):
        m = Master(name, tmp_path)
        created.append(m)
        return m

    yield make
    for m in created:
        shutil.rmtree(m.dir, ignore_errors=True)
