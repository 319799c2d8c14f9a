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

A statistical shape model from a folder of segmentations, in-process or on a Dask cluster:

    model = ts.build_shape_model("clavicles", "clavicle-model", Levels=3)
    from distributed import Client
    with Client("tcp://scheduler:8786") as client:
        model = ts.build_shape_model("clavicles", "clavicle-model", client=client)
"""

import json
import sys

from .TubularCore import *  # noqa: F401,F403
from .CylParamLogic import *  # noqa: F401,F403
from .VirtualDissectionLogic import *  # noqa: F401,F403
from .TubularSSMLogic import *  # noqa: F401,F403
from .PlateDesignLogic import *  # noqa: F401,F403

from .TubularCore import vtkTubularModelNode, vtkTubularMarkupsNode, vtkTubularParameterNode
from .TubularCore import vtkTubularSegmentationLogic
from .CylParamLogic import vtkCylParamLogic
from .VirtualDissectionLogic import vtkVirtualDissectionLogic, vtkPolypCandidatesLogic
from .VirtualDissectionLogic import vtkColonRegistrationLogic
from .TubularSSMLogic import vtkTubularSSMLogic, vtkTubularSSMAnalysisLogic
from .PlateDesignLogic import vtkPlateDesignLogic
from .TubularCore import vtkTubularShapeModelNode, vtkTubularPlateSetNode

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


def _node(node, kind, what, with_data=True):
    """A node of the scene's `kind` (a class), with its data when `with_data`; anything else is
    refused naming the argument, instead of failing inside with an AttributeError."""
    if not isinstance(node, kind):
        raise TubularShapeError("%s needs a %s, not %r" % (what, kind.__name__, node))
    if with_data and hasattr(node, "GetPolyData") and node.GetPolyData() is None:
        raise TubularShapeError("%s: the node '%s' holds no surface" % (what, node.GetName()))
    return node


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


def load_markups(scene, path):
    """Reads a markups file (.mrk.json, as Slicer writes it, or a legacy .fcsv) into a new
    markups node (its points in RAS, whatever the file's coordinate system)."""
    node = scene.AddMarkupsFromFile(_path(path, "load_markups"))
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
    _node(volume, vtkTubularVolumeNode, "segment", with_data=False)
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
    _node(model, vtkTubularModelNode, "parameterize")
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


def unfold(scene, model, method="stretch", millimetres=False, **settings):
    """Unfolds `model` with VirtualDissection; returns (flat model node, centreline node) and
    the logic, whose QueryPixel/QueryPoint navigate between the flat view and 3D. Extra settings
    go to the parameter node by name, e.g. Segment=2 (one segment of a collapsed colon),
    Repair=False, OpenEnds=True with OpeningPoints="x1,y1,z1,x2,y2,z2" (RAS)."""
    _node(model, vtkTubularModelNode, "unfold")
    logic = vtkVirtualDissectionLogic()
    parameters = vtkTubularParameterNode()
    logic.SetDefaultParameters(parameters)
    parameters.SetParameter("Method", method)
    parameters.SetParameter("Millimetres", "true" if millimetres else "false")
    _apply_settings(parameters, vtkVirtualDissectionLogic, settings, "VirtualDissection")
    flat = vtkTubularModelNode()
    centreline = vtkTubularMarkupsNode()
    for node in (parameters, flat, centreline):
        scene.AddNode(node)
    _run(scene, (parameters, flat, centreline), logic.Unfold(model, parameters, flat, centreline), logic)
    return flat, centreline, logic


def polyp_candidates(scene, model, minimum_size=6.0, sensitivity="medium", features=False,
                     **settings):
    """Polyp candidates on a colon surface (PolypCandidates): returns (candidates markups node,
    model node with the ShapeIndex, Curvedness and PolypLikelihood point arrays or None, logic).
    The candidates are labelled in rank order; each point's description gives its size (mm, the
    diameter at its base), height and score. Extra settings by name, e.g. Segment=2."""
    _node(model, vtkTubularModelNode, "polyp_candidates")
    logic = vtkPolypCandidatesLogic()
    parameters = vtkTubularParameterNode()
    logic.SetDefaultParameters(parameters)
    parameters.SetParameter("MinimumSize", str(float(minimum_size)))
    parameters.SetParameter("Sensitivity", str(sensitivity))
    _apply_settings(parameters, vtkPolypCandidatesLogic, settings, "PolypCandidates")
    candidates = vtkTubularMarkupsNode()
    candidates.SetName("Polyp candidates")
    featured = vtkTubularModelNode() if features else None
    for node in (parameters, candidates, featured):
        if node is not None:
            scene.AddNode(node)
    _run(scene, (parameters, candidates, featured),
         logic.Detect(model, parameters, candidates, featured), logic)
    return candidates, featured, logic


def register_colons(scene, source, target, points=None, method="stretch", flat=False, image=None,
                    **settings):
    """Prone-supine registration (ColonRegistration): maps the source colon's wall onto the
    target's. Returns (target points node or None, source flat model or None, target flat model
    or None, logic). `points` (a markups node on the source) are found again on the target, same
    order and labels, "uncertain: ..." in the description where the map cannot know. With
    flat=True the flat models are made, the source's with the point arrays TargetFlatCoordinates,
    TargetSurfacePosition and RegistrationInside. `image`: a PNG of both walls side by side with
    the matched folds and points. The logic answers GetAxialOffset() (mm), GetAngularOffset()
    (degrees), GetMeanResidual() (mm), GetPoorMatch(), GetNumberOfUncertainPoints(), GetReport().
    Either model may be a plain surface (parameterized with `method`) or CylParam's output.
    Extra settings by name: Levels=2, SourceSegment=1, TargetSegment=2."""
    _node(source, vtkTubularModelNode, "register_colons (source)")
    _node(target, vtkTubularModelNode, "register_colons (target)")
    if points is not None:
        _node(points, vtkTubularMarkupsNode, "register_colons (points)", with_data=False)
    logic = vtkColonRegistrationLogic()
    parameters = vtkTubularParameterNode()
    logic.SetDefaultParameters(parameters)
    parameters.SetParameter("Method", str(method))
    _apply_settings(parameters, vtkColonRegistrationLogic, settings, "ColonRegistration")
    found = vtkTubularMarkupsNode() if points is not None else None
    if found is not None:
        found.SetName((points.GetName() or "points") + " (on " + (target.GetName() or "target") + ")")
    source_flat = vtkTubularModelNode() if flat else None
    target_flat = vtkTubularModelNode() if flat else None
    new_nodes = (parameters, found, source_flat, target_flat)
    for node in new_nodes:
        if node is not None:
            scene.AddNode(node)
    ok = logic.RegisterColons(source, target, parameters, points, found, source_flat, target_flat)
    _run(scene, new_nodes, ok, logic)
    if image is not None:
        path = _path(image, "register_colons (image)")
        if not logic.WriteImage(path):
            raise TubularShapeError(logic.GetErrorMessage())
    return found, source_flat, target_flat, logic


def coordinates(model):
    """The (angle, axial) coordinates of a parameterized model as a numpy array (#V x 2)."""
    from vtkmodules.util.numpy_support import vtk_to_numpy

    _node(model, vtkTubularModelNode, "coordinates")
    array = model.GetPolyData().GetPointData().GetArray(CYLINDRICAL_COORDINATES)
    if array is None:
        raise TubularShapeError("the model '%s' has no %s" % (model.GetName(), CYLINDRICAL_COORDINATES))
    return vtk_to_numpy(array)


def field_value(model, name):
    """A one-value field of a model (CylinderLength, the distortion totals, ...)."""
    _node(model, vtkTubularModelNode, "field_value")
    array = model.GetPolyData().GetFieldData().GetArray(name)
    if array is None:
        raise TubularShapeError("the model '%s' has no field %s" % (model.GetName(), name))
    return array.GetValue(0)


class ShapeModelResult:
    """What build_shape_model made: the ShapeModel node, the output folder and the run's figures."""

    def __init__(self, node, folder, logic):
        self.node = node
        self.folder = folder
        self.modelled = logic.GetNumberOfModelledSubjects()
        self.skipped = [tuple(line.split(": ", 1)) for line in logic.GetSkippedSubjects().splitlines() if line]
        self.description_length = logic.GetDescriptionLength()
        self.mean_length = logic.GetMeanLength()
        self.mean_length_mm = logic.GetMeanLengthMm()
        self.repaired = logic.GetNumberOfRepairedSubjects()
        self.converged = logic.GetConverged()
        self.summary = logic.GetSummaryLine()
        self.from_cache = logic.GetNumberOfCachedSubjects()
        self.report = logic.GetReport()

    def __repr__(self):
        return "ShapeModelResult(%d subjects, %d skipped, description length %.3f, %s)" % (
            self.modelled, len(self.skipped), self.description_length, self.folder)


def _ssm_parameters(settings):
    parameters = vtkTubularParameterNode()
    logic = vtkTubularSSMLogic()
    logic.SetDefaultParameters(parameters)
    _apply_settings(parameters, vtkTubularSSMLogic, settings, "TubularSSM")
    return parameters


def list_subjects(input_folder, subject_table=None, output_folder=None):
    """The subjects of a folder as a list of (id, path), sorted by id."""
    logic = vtkTubularSSMLogic()
    text = logic.ListSubjects(_path(input_folder, "list_subjects"),
                              "" if subject_table is None else _path(subject_table, "list_subjects"),
                              "" if output_folder is None else _path(output_folder, "list_subjects"))
    if logic.GetErrorMessage():
        raise TubularShapeError(logic.GetErrorMessage())
    return [tuple(line.split("\t", 1)) for line in text.splitlines() if line]


def prepare_subject(input_folder, subject_id, output_folder, settings=None, subject_table=None):
    """The per-subject stage of build_shape_model for one subject: reads, segments, repairs,
    opens and parameterizes it, and caches the result in output_folder. Takes and returns only
    plain values (it runs as a Dask task): {"id", "ok", "problem", "cached"}."""
    import time
    logic = vtkTubularSSMLogic()
    parameters = _ssm_parameters(settings or {})
    start = time.perf_counter()
    ok = logic.PrepareSubject(_path(input_folder, "prepare_subject"),
                              "" if subject_table is None else _path(subject_table, "prepare_subject"),
                              str(subject_id), parameters, _path(output_folder, "prepare_subject"))
    worker = ""
    try:
        from distributed import get_worker
        worker = get_worker().address
    except (ImportError, ValueError):
        pass
    return {"id": str(subject_id), "ok": bool(ok), "problem": "" if ok else logic.GetErrorMessage(),
            "cached": bool(logic.GetNumberOfCachedSubjects()),
            "seconds": time.perf_counter() - start, "worker": worker}


def _stderr_progress(fraction, text):
    sys.stderr.write("TubularSSM: %3.0f %% %s\n" % (100.0 * fraction, text))
    sys.stderr.flush()


def build_shape_model(input_folder, output_folder, subject_table=None, client=None, scene=None,
                      progress=None, **settings):
    """A statistical shape model of the subjects in input_folder (TubularSSM), written to
    output_folder (new, empty, or written by TubularSSM before: its cache is reused). Settings
    by name: Levels, Landmarks, Regularization, Cutoff, Method, ...

    client=None runs every stage in this process (threads). With a dask.distributed Client the
    per-subject stage is mapped over the subjects on the cluster's workers (they must see the
    same folders; tasks exchange file names and plain values only), and the groupwise stage
    runs here from their cached results: the model is the one an in-process run makes.

    progress (with a client): a callable (fraction, text) told of each subject the workers
    finish (its time, whether it came from the cache, its worker); None prints those lines on
    stderr (a distributed run is long and otherwise silent), False says nothing. The workers'
    times and cache hits are what summary.json's preparationSeconds, preparedFromCache and
    distributedPreparation report.

    Returns a ShapeModelResult (its .node is a ShapeModel node, added to `scene` when given);
    raises TubularShapeError when no model was written. Subjects that could not be prepared
    are listed in .skipped."""
    input_folder = _path(input_folder, "build_shape_model")
    output_folder = _path(output_folder, "build_shape_model")
    table = "" if subject_table is None else _path(subject_table, "build_shape_model")
    parameters = _ssm_parameters(settings)
    logic = vtkTubularSSMLogic()
    if client is not None:
        _check(logic.PrepareOutputFolder(output_folder, input_folder), logic)
        subjects = list_subjects(input_folder, subject_table, output_folder)
        ids = [subject_id for subject_id, _ in subjects]
        plain = {name: parameters.GetParameter(name)
                 for name in vtkTubularSSMLogic.GetParameterNames().split(",")}
        tell = _stderr_progress if progress is None else (progress or None)
        import time
        from distributed import as_completed
        start = time.perf_counter()
        futures = client.map(prepare_subject, [input_folder] * len(ids), ids,
                             [output_folder] * len(ids), [plain] * len(ids),
                             [None if not table else table] * len(ids), pure=False)
        workers = len(client.scheduler_info().get("workers", {}))
        done = {}
        for future in as_completed(futures):
            result = future.result()
            done[result["id"]] = {"seconds": round(result["seconds"], 3),
                                  "cached": result["cached"], "worker": result["worker"],
                                  "ok": result["ok"]}
            if tell:
                tell(0.5 * len(done) / max(1, len(ids)),
                     "preparing subjects: %s %s (%d of %d, %.1f s%s%s)" % (
                         result["id"], "done" if result["ok"] else "could not be prepared",
                         len(done), len(ids), result["seconds"],
                         ", from the cache" if result["cached"] else "",
                         " on " + result["worker"] if result["worker"] else ""))
        logic.SetDistributedPreparation(json.dumps({
            "wallSeconds": round(time.perf_counter() - start, 3), "workers": workers,
            "subjects": done}))
        if tell:
            tell(0.5, "groupwise stage (correspondence and model) in this process")
    node = vtkTubularShapeModelNode()
    node.SetName("ShapeModel")
    if scene is not None:
        scene.AddNode(parameters)
        scene.AddNode(node)
    ok = logic.BuildModel(input_folder, table, parameters, output_folder, node)
    if not ok and scene is not None:
        scene.RemoveNode(node)
        scene.RemoveNode(parameters)
    _check(ok, logic)
    return ShapeModelResult(node, output_folder, logic)


class PlateDesignResult:
    """What design_plates made: the PlateSet node, the output folder and the chosen count's errors."""

    def __init__(self, node, folder, logic, plates):
        self.node = node
        self.folder = folder
        self.plates = plates
        self.subjects = logic.GetNumberOfSubjects()
        self.region_landmarks = logic.GetNumberOfRegionLandmarks()
        self.e50, self.e90, self.e100 = logic.GetE50(), logic.GetE90(), logic.GetE100()
        self.report = logic.GetReport()

    def __repr__(self):
        return "PlateDesignResult(%d plates for %d subjects, E90 %.3f mm, %s)" % (
            self.plates, self.subjects, self.e90, self.folder)


def design_plates(model_folder, output_folder, region_box=None, region_mask=None,
                  region_curve=None, scene=None, **settings):
    """Fixation-plate shapes for the population of a TubularSSM model (PlateDesign), written to
    output_folder. The region of contact on the mean is one of region_box (angle0, angle1,
    axial0, axial1: radians and fractions of h), region_mask (a point array of model.vtp) or
    region_curve (a closed .mrk.json curve). Settings by name: Plates (4), MaxPlates (20),
    Restarts, Seed, Thickness, Gap, Pictures.

    Returns a PlateDesignResult (its .node is a PlateSet node, added to `scene` when given);
    raises TubularShapeError naming the input when nothing was written."""
    parameters = vtkTubularParameterNode()
    logic = vtkPlateDesignLogic()
    logic.SetDefaultParameters(parameters)
    _apply_settings(parameters, vtkPlateDesignLogic, settings, "PlateDesign")
    if region_box is not None:
        parameters.SetParameter("RegionBox",
                                ",".join(repr(float(v)) for v in region_box))
    if region_mask is not None:
        parameters.SetParameter("RegionMask", str(region_mask))
    if region_curve is not None:
        parameters.SetParameter("RegionCurve",
                                _path(region_curve, "design_plates"))
    node = vtkTubularPlateSetNode()
    node.SetName("Plates")
    if scene is not None:
        scene.AddNode(parameters)
        scene.AddNode(node)
    ok = logic.DesignPlates(_path(model_folder, "design_plates"), parameters,
                            _path(output_folder, "design_plates"), node)
    if not ok and scene is not None:
        scene.RemoveNode(node)
        scene.RemoveNode(parameters)
    _check(ok, logic)
    return PlateDesignResult(node, output_folder, logic,
                             int(parameters.GetParameter("Plates")))


def analyze_shape_model(model_folder, output_folder, subject_table=None, **settings):
    """A report on a TubularSSM model (TubularSSMAnalysis) written to output_folder: model quality
    (quality.csv), the shape space, and group differences per landmark (groups.vtp and
    groups-<A>-vs-<B>.vtp with HotellingT2, PValue, PValueCorrected, Significant,
    MeanDifference), with index.html. Settings by name: GroupA, GroupB, Test (auto, unpaired,
    paired), Permutations (10000), Alpha (0.05), Seed, Modes, Samples, ShapeModes, Quality,
    Pictures, Threads. Groups and pairs come from subject_table (id, group, pair) or the model.

    Returns a dict with "comparisons", "discoveries" (of the first comparison) and "report";
    raises TubularShapeError naming the input when nothing was written."""
    parameters = vtkTubularParameterNode()
    logic = vtkTubularSSMAnalysisLogic()
    logic.SetDefaultParameters(parameters)
    _apply_settings(parameters, vtkTubularSSMAnalysisLogic, settings, "TubularSSMAnalysis")
    ok = logic.Analyze(_path(model_folder, "analyze_shape_model"),
                       "" if subject_table is None else _path(subject_table, "analyze_shape_model"),
                       parameters, _path(output_folder, "analyze_shape_model"))
    _check(ok, logic)
    return {"comparisons": logic.GetNumberOfComparisons(),
            "discoveries": logic.GetNumberOfDiscoveries(), "report": logic.GetReport()}


def fit_subject(model_folder, subject, output_folder, side=None, threads=0):
    """Is this bone unusual? Fits a new subject (surface, label map, CT volume or DICOM folder)
    to a TubularSSM model with the model's subjects fixed, and writes output_folder (fit.vtp with
    the Residual of each landmark in the subject's coordinates, fit.json, coefficients.csv).
    side "L" or "R"; None tries both and keeps the one the model describes better. Returns a
    dict with the "mahalanobis" distance, the mean "residual" (mm), the "side" fitted and the
    "report"."""
    if side not in (None, "L", "R"):
        raise TubularShapeError("fit_subject: side must be 'L', 'R' or None (both tried), not %r"
                                % (side,))
    logic = vtkTubularSSMAnalysisLogic()
    ok = logic.FitSubject(_path(model_folder, "fit_subject"), _path(subject, "fit_subject"),
                          side or "", _path(output_folder, "fit_subject"), int(threads))
    _check(ok, logic)
    return {"mahalanobis": logic.GetMahalanobis(), "residual": logic.GetResidualMean(),
            "side": logic.GetFittedSide(), "report": logic.GetReport()}
