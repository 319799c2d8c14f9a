"""Helpers of the Workbench's scripted tests (they run inside TubularWorkbench)."""

import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

failures = []


def check(condition, message):
    print(("ok   " if condition else "FAIL ") + message)
    sys.stdout.flush()
    if not condition:
        failures.append(message)


def finish():
    print("%d failures" % len(failures))
    sys.exit(1 if failures else 0)


def image(path):
    """A PNG as an array of rows from the top (as the window's pixels)."""
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    data = reader.GetOutput()
    w, h, _ = data.GetDimensions()
    pixels = vtk_to_numpy(data.GetPointData().GetScalars()).reshape(h, w, -1)
    return pixels[::-1]


def output_folder():
    """The folder given to the script (made when missing)."""
    import os

    folder = sys.argv[1] if len(sys.argv) > 1 else "."
    os.makedirs(folder, exist_ok=True)
    return folder


def lps(ras):
    return [-ras[0], -ras[1], ras[2]]
