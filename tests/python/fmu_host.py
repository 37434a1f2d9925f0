"""Helpers for driving the FMU by hand through fmpy's FMU2Model / FMU2Slave, with a logger
that records the FMU's messages."""

from ctypes import byref

from fmpy import calloc, free
from fmpy.fmi2 import (
    FMU2Model,
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy


class RecordingCallbacks:
    """fmi2CallbackFunctions whose logger stores (status, category, message)."""

    def __init__(self):
        self.messages = []
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self.struct = fmi2CallbackFunctions()
        self.struct.logger = self._logger
        self.struct.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.struct.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        # fmpy's C proxy formats the variadic message before calling back into Python.
        addLoggerProxy(byref(self.struct))

    def _log(self, env, name, status, category, message):
        self.messages.append((status, category.decode(), message.decode()))

    def last(self):
        return self.messages[-1][2] if self.messages else ""


def open_fmu(md, unzipped, kind, name="inst"):
    cls = FMU2Model if kind == "ME" else FMU2Slave
    ident = (md.modelExchange if kind == "ME" else md.coSimulation).modelIdentifier
    fmu = cls(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=ident, instanceName=name)
    cb = RecordingCallbacks()
    return fmu, cb


def initialize(fmu, cb, start_values=None, vr=None):
    fmu.instantiate(callbacks=cb.struct)
    fmu.setupExperiment(startTime=0.0)
    for k, v in (start_values or {}).items():
        fmu.setReal([vr[k]], [v])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
