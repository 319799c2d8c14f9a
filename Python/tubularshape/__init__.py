"""TubularShape from Python: the scene, its nodes and the module logics.

The classes are VTK classes (vtkTubularScene, vtkTubularModelNode, vtkCylParamLogic, ...), used
alongside `vtk` objects as in 3D Slicer's Python console. The helpers below raise
`TubularShapeError` with the logic's message where the C++ API returns False.
"""

from .TubularCore import *  # noqa: F401,F403
from .CylParamLogic import *  # noqa: F401,F403
from .VirtualDissectionLogic import *  # noqa: F401,F403
