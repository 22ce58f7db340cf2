"""Driven by scripts/valgrind_fmus.sh under valgrind memcheck: a full fmpy
co-simulation of one packaged FMU (instantiate, initialise, its default
experiment's steps with a driven input, FMU state get/set/serialise/
deserialise, terminate, free), then a second instance freed without
terminating. Usage: valgrind_fmus.py dist/<Name>.fmu"""

import shutil
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

path = sys.argv[1]
md = read_model_description(path)
unzipdir = extract(path)
reals = [v for v in md.modelVariables if v.type == "Real"]
inputs = [v.valueReference for v in reals if v.causality == "input"]
outputs = [v.valueReference for v in reals if v.causality == "output"]
h = float(md.defaultExperiment.stepSize or 1e-4)
stop = float(md.defaultExperiment.stopTime or 0.1)
steps = min(int(round(stop / h)), 3000)

for run in range(2):
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                    modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName=f"vg{run}")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    t = 0.0
    for k in range(steps):
        if inputs:
            fmu.setReal(inputs[:1], [0.1 if (k // 500) % 2 == 0 else -0.1])
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
        y = fmu.getReal(outputs)
        if k == steps // 2:
            state = fmu.getFMUstate()
            blob = fmu.serializeFMUstate(state)
            fmu.freeFMUstate(state)
            state = fmu.deSerializeFMUstate(blob)
            fmu.setFMUstate(state)
            fmu.freeFMUstate(state)
            kept = fmu.getFMUstate()  # left for fmi2FreeInstance to free
    if run == 0:
        fmu.terminate()
    fmu.freeInstance()
    print(f"{md.modelName}: run {run}: {steps} steps, last outputs {y[:3]}")

shutil.rmtree(unzipdir, ignore_errors=True)
