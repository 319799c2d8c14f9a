"""TubularShape from Python: the scene, its nodes and the module logics.

The classes are VTK classes (vtkTubularScene, vtkTubularModelNode, vtkCylParamLogic, ...), used
alongside `vtk` objects as in 3D Slicer's Python console; a vtkPolyData made with `vtk` can be
given to any node. The C++ methods report failure by returning False (or None) and keep the
reason in GetErrorMessage(); the helpers below turn that into a TubularShapeError.

    import tubularshape as ts
    scene = ts.vtkTubularScene()
    colon = ts.load_model(scene, "colon.vtk")
    result = ts.parameterize(scene, colon, method="stretch")
    angle_axial = ts.coordinates(result)      # numpy array, one row per vertex
    ts.save_scene(scene, "colon-scene")

From images (CT volumes, label maps, DICOM series):

    ct = ts.load_volume(scene, "ct.nrrd")
    lumen = ts.segment(scene, ct, preset="colon")   # opened at both ends, ready for CylParam
"""

from .TubularCore import *  # noqa: F401,F403
from .CylParamLogic import *  # noqa: F401,F403
from .VirtualDissectionLogic import *  # noqa: F401,F403

from .TubularCore import vtkTubularModelNode, vtkTubularMarkupsNode, vtkTubularParameterNode
from .TubularCore import vtkTubularSegmentationLogic
from .CylParamLogic import vtkCylParamLogic
from .VirtualDissectionLogic import vtkVirtualDissectionLogic

#: Array and field names a parameterized model carries (see Scene/ArrayNames.h).
CYLINDRICAL_COORDINATES = "CylindricalCoordinates"
CYLINDER_LENGTH = "CylinderLength"
DISTORTIONS = ("DistortionDirichlet", "DistortionStretch", "DistortionArea", "DistortionAngle")


class TubularShapeError(RuntimeError):
    """A refused input or a failed step, with the message the C++ side gave."""


def _check(ok, owner):
    if not ok:
        raise TubularShapeError(owner.GetErrorMessage())


def _path(path, what):
    """A file or folder name given as str or os.PathLike; anything else is refused."""
    import os

    if path is None or not isinstance(path, (str, bytes, os.PathLike)):
        raise TubularShapeError("%s needs a file or folder name, not %r" % (what, path))
    text = os.fsdecode(path)
    if not text:
        raise TubularShapeError("%s needs a file or folder name, not an empty one" % what)
    return text


def _apply_settings(parameters, logic_class, settings, module):
    """Puts keyword settings on a parameter node; a name the module does not know is refused,
    so that a misspelled setting does not silently fall back to its default."""
    known = logic_class.GetParameterNames().split(",")
    for name, value in settings.items():
        if name not in known:
            raise TubularShapeError("%s has no setting %r; its settings are: %s"
                                    % (module, name, ", ".join(known)))
        if isinstance(value, bool):
            value = "true" if value else "false"
        parameters.SetParameter(name, str(value))


def _run(scene, new_nodes, ok, logic):
    """On failure, takes the nodes a helper added back out of the scene and raises."""
    if not ok:
        for node in new_nodes:
            if node is not None:
                scene.RemoveNode(node)
        _check(ok, logic)


def load_model(scene, path):
    """Reads a surface file (.vtk .vtp .stl .ply .obj; LPS unless tagged RAS) into a new model node."""
    node = scene.AddModelFromFile(_path(path, "load_model"))
    if node is None:
        raise TubularShapeError(scene.GetErrorMessage())
    return node


def load_volume(scene, path, label_map=False):
    """Reads an image (.nrrd .nii .nii.gz .mha .mhd .dcm, or a DICOM series folder) into a new
    volume node (a label map node with label_map=True)."""
    node = scene.AddVolumeFromFile(_path(path, "load_volume"), bool(label_map))
    if node is None:
        raise TubularShapeError(scene.GetErrorMessage())
    return node


def segment(scene, volume, preset=None, **settings):
    """Segments a volume or label map node into a new model node. `preset` is "colon", "bone"
    or "labels" (default: "labels" for a label map node, else "colon"); other settings go to the
    parameter node by name, e.g. Labels="20", SeedPoint="10,-40,25", Opening="none"."""
    logic = vtkTubularSegmentationLogic()
    parameters = vtkTubularParameterNode()
    if preset is not None:
        parameters.SetParameter("Preset", preset)
    _apply_settings(parameters, vtkTubularSegmentationLogic, settings, "Segmentation")
    output = vtkTubularModelNode()
    output.SetName(volume.GetName() + " surface")
    scene.AddNode(parameters)
    scene.AddNode(output)
    _run(scene, (parameters, output), logic.Segment(volume, parameters, output), logic)
    return output


def save_model(scene, node, path):
    """Writes a node's data to `path` (surfaces in LPS with the SPACE tag, like Slicer; volumes
    as .nrrd, markups as .mrk.json, tables as .csv)."""
    _check(scene.WriteNodeData(node, _path(path, "save_model")), scene)


def save_scene(scene, folder):
    """Saves the scene to a folder (new, empty, or a scene saved before; any other folder is
    refused); the previous content stays intact if this fails."""
    _check(scene.Save(_path(folder, "save_scene")), scene)


def load_scene(scene, folder):
    """Replaces the scene's nodes by those saved in `folder`."""
    _check(scene.Load(_path(folder, "load_scene")), scene)


def parameterize(scene, model, method="stretch", display=False, **settings):
    """Maps `model` onto a cylinder with CylParam; returns the parameterized model node (and the
    textured display node when display=True). Extra settings go to the parameter node by name,
    e.g. OpenEnds="true", FirstEndPoint="0,0,-100"."""
    logic = vtkCylParamLogic()
    parameters = vtkTubularParameterNode()
    logic.SetDefaultParameters(parameters)
    parameters.SetParameter("Method", method)
    _apply_settings(parameters, vtkCylParamLogic, settings, "CylParam")
    output = vtkTubularModelNode()
    output.SetName(model.GetName() + " (" + method + ")")
    scene.AddNode(parameters)
    scene.AddNode(output)
    display_node = None
    if display:
        display_node = vtkTubularModelNode()
        scene.AddNode(display_node)
    ok = logic.Parameterize(model, parameters, output, display_node)
    _run(scene, (parameters, output, display_node), ok, logic)
    return (output, display_node) if display else output


def unfold(scene, model, method="stretch", millimetres=False):
    """Unfolds `model` with VirtualDissection; returns (flat model node, centreline node) and
    the logic, whose QueryPixel/QueryPoint navigate between the flat view and 3D."""
    logic = vtkVirtualDissectionLogic()
    parameters = vtkTubularParameterNode()
    logic.SetDefaultParameters(parameters)
    parameters.SetParameter("Method", method)
    parameters.SetParameter("Millimetres", "true" if millimetres else "false")
    flat = vtkTubularModelNode()
    centreline = vtkTubularMarkupsNode()
    for node in (parameters, flat, centreline):
        scene.AddNode(node)
    _run(scene, (parameters, flat, centreline), logic.Unfold(model, parameters, flat, centreline), logic)
    return flat, centreline, logic


def coordinates(model):
    """The (angle, axial) coordinates of a parameterized model as a numpy array (#V x 2)."""
    from vtkmodules.util.numpy_support import vtk_to_numpy

    array = model.GetPolyData().GetPointData().GetArray(CYLINDRICAL_COORDINATES)
    if array is None:
        raise TubularShapeError("the model '%s' has no %s" % (model.GetName(), CYLINDRICAL_COORDINATES))
    return vtk_to_numpy(array)


def field_value(model, name):
    """A one-value field of a model (CylinderLength, the distortion totals, ...)."""
    array = model.GetPolyData().GetFieldData().GetArray(name)
    if array is None:
        raise TubularShapeError("the model '%s' has no field %s" % (model.GetName(), name))
    return array.GetValue(0)
