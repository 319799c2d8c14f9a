"""The scene, the nodes and the module logics from /usr/bin/python3, as in Slicer's console."""

import csv
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

import skip_aware

import numpy
import vtk
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray

import tubularshape as ts

TUBULAR = os.environ["TUBULAR_COMMAND"]
BATCH = pathlib.Path(__file__).with_name("batch_parameterize.py")


def cylinder_made_in_python(radius=2.0, length=12.0, around=32, rings=24):
    """An open cylinder built with numpy and plain vtk, no TubularShape code."""
    angle = numpy.linspace(0.0, 2.0 * numpy.pi, around, endpoint=False)
    z = numpy.linspace(0.0, length, rings)
    points = numpy.array([[radius * numpy.cos(a + 0.5 * (2 * numpy.pi / around) * j), radius * numpy.sin(a + 0.5 * (2 * numpy.pi / around) * j), zj]
                          for j, zj in enumerate(z) for a in angle])
    faces = []
    for j in range(rings - 1):
        for i in range(around):
            a, b = j * around + i, j * around + (i + 1) % around
            c, d = (j + 1) * around + (i + 1) % around, (j + 1) * around + i
            faces += [[3, a, b, d], [3, b, c, d]]
    polydata = vtk.vtkPolyData()
    vtk_points = vtk.vtkPoints()
    vtk_points.SetData(numpy_to_vtk(points, deep=True))
    polydata.SetPoints(vtk_points)
    cells = vtk.vtkCellArray()
    cells.SetCells(len(faces), numpy_to_vtkIdTypeArray(numpy.array(faces, dtype=numpy.int64).ravel(), deep=True))
    polydata.SetPolys(cells)
    return polydata


class PythonApi(unittest.TestCase):
    def test_scene_mesh_logic_numpy_and_save(self):
        with tempfile.TemporaryDirectory() as folder:
            surface = os.path.join(folder, "vessel.stl")
            subprocess.run([TUBULAR, "phantom", "vessel", surface, "6000"], check=True)
            scene = ts.vtkTubularScene()
            vessel = ts.load_model(scene, surface)
            result = ts.parameterize(scene, vessel, method="conformal")
            uv = ts.coordinates(result)
            self.assertEqual(uv.shape, (result.GetPolyData().GetNumberOfPoints(), 2))
            self.assertTrue(numpy.all(uv[:, 0] >= 0.0) and numpy.all(uv[:, 0] < 2 * numpy.pi))
            h = ts.field_value(result, ts.CYLINDER_LENGTH)
            self.assertAlmostEqual(uv[:, 1].max(), h, places=9)
            ts.save_scene(scene, os.path.join(folder, "scene"))
            again = ts.vtkTubularScene()
            ts.load_scene(again, os.path.join(folder, "scene"))
            self.assertEqual(again.GetNumberOfNodes(), scene.GetNumberOfNodes())
            loaded = again.GetNodeByID(result.GetID())
            numpy.testing.assert_array_equal(ts.coordinates(loaded), uv)

    def test_polydata_made_in_python_is_accepted(self):
        scene = ts.vtkTubularScene()
        model = ts.vtkTubularModelNode()
        model.SetName("python cylinder")
        model.SetAndObservePolyData(cylinder_made_in_python())
        scene.AddNode(model)
        result = ts.parameterize(scene, model, method="stretch")
        # A circular cylinder of radius 2 and length 12 maps onto h = L / r = 6.
        self.assertAlmostEqual(ts.field_value(result, ts.CYLINDER_LENGTH), 6.0, delta=0.06)
        self.assertEqual(ts.field_value(result, "FlippedTriangleCount"), 0)

    def test_logic_errors_reach_python_as_exceptions(self):
        scene = ts.vtkTubularScene()
        model = ts.vtkTubularModelNode()
        model.SetName("sphere")
        sphere = vtk.vtkSphereSource()
        sphere.Update()
        model.SetAndObservePolyData(sphere.GetOutput())
        scene.AddNode(model)
        with self.assertRaises(ts.TubularShapeError) as caught:
            ts.parameterize(scene, model)
        self.assertIn("closed surface", str(caught.exception))
        self.assertIn("'sphere'", str(caught.exception))
        with self.assertRaises(ts.TubularShapeError) as missing:
            ts.load_model(scene, "/nonexistent/file.stl")
        self.assertIn("no such file", str(missing.exception))
        # The raw API says False and keeps the message.
        logic = ts.vtkCylParamLogic()
        self.assertFalse(logic.Parameterize(model, None, ts.vtkTubularModelNode()))
        self.assertIn("closed surface", logic.GetErrorMessage())

    def test_label_map_made_in_numpy_is_segmented_into_a_tube(self):
        import numpy
        from vtkmodules.util.numpy_support import numpy_to_vtk

        # A straight tube of label 4 along k (radius 6 voxels), 2 mm voxels.
        k, j, i = numpy.mgrid[0:40, 0:24, 0:24]
        labels = numpy.where((i - 11.5) ** 2 + (j - 11.5) ** 2 < 36.0, 4, 0).astype(numpy.uint8)
        labels[:3] = 0
        labels[-3:] = 0
        image = vtk.vtkImageData()
        image.SetDimensions(24, 24, 40)
        image.GetPointData().SetScalars(numpy_to_vtk(labels.ravel(), deep=True))
        matrix = vtk.vtkMatrix4x4()
        for axis in range(3):
            matrix.SetElement(axis, axis, 2.0)
        scene = ts.vtkTubularScene()
        volume = ts.vtkTubularLabelMapNode()
        volume.SetName("tube labels")
        volume.SetAndObserveImageData(image)
        volume.SetIJKToRASMatrix(matrix)
        scene.AddNode(volume)

        closed = ts.segment(scene, volume, Labels="4")
        self.assertEqual(closed.GetPolyData().GetNumberOfPoints() > 0, True)
        # Opened at its ends with discs nearly as wide as the flat caps.
        tube = ts.segment(scene, volume, Labels="4", Opening="ends", OpeningRadius="11")
        mapped = ts.parameterize(scene, tube, method="conformal")
        h = ts.field_value(mapped, ts.CYLINDER_LENGTH)
        # 34 slices of 2 mm and a radius of about 12 mm: h near L / r = 5.6 (the rims of the caps
        # add a little, the voxel staircase takes a little).
        self.assertGreater(h, 5.0)
        self.assertLess(h, 6.2)

        with self.assertRaises(ts.TubularShapeError) as caught:
            ts.segment(scene, volume, Labels="9")
        self.assertIn("no voxel has label 9", str(caught.exception))
        self.assertIn("tube labels", str(caught.exception))
        with self.assertRaises(ts.TubularShapeError) as caught:
            ts.load_volume(scene, "/nonexistent/ct.nrrd")
        self.assertIn("no such file", str(caught.exception))

    def test_unfold_and_navigate(self):
        scene = ts.vtkTubularScene()
        model = ts.vtkTubularModelNode()
        model.SetName("cylinder")
        model.SetAndObservePolyData(cylinder_made_in_python())
        scene.AddNode(model)
        flat, centreline, logic = ts.unfold(scene, model)
        self.assertGreater(centreline.GetNumberOfControlPoints(), 10)
        # h = L / r = 6: a 64-pixel-wide view is 61 pixels high.
        self.assertTrue(logic.QueryPixel(flat, centreline, 64, 0, 32, 30), logic.GetErrorMessage())
        self.assertFalse(logic.QueryPixel(flat, centreline, 64, 0, 32, 100))
        self.assertIn("outside", logic.GetErrorMessage())
        point = [0.0, 0.0, 0.0]
        logic.GetSurfacePoint(point)
        self.assertAlmostEqual(numpy.hypot(point[0], point[1]), 2.0, delta=0.05)

    def test_a_wrong_argument_is_named_not_an_attribute_error(self):
        scene = ts.vtkTubularScene()
        empty = ts.vtkTubularModelNode()
        empty.SetName("nothing yet")
        scene.AddNode(empty)
        cases = [(lambda: ts.parameterize(scene, None), "parameterize needs a vtkTubularModelNode, not None"),
                 (lambda: ts.parameterize(scene, "colon.vtp"), "parameterize needs a vtkTubularModelNode"),
                 (lambda: ts.unfold(scene, None), "needs a vtkTubularModelNode, not None"),
                 (lambda: ts.coordinates(empty), "the node 'nothing yet' holds no surface"),
                 (lambda: ts.field_value(None, "CylinderLength"), "needs a vtkTubularModelNode"),
                 (lambda: ts.segment(scene, empty), "segment needs a")]
        for call, message in cases:
            with self.assertRaises(ts.TubularShapeError) as caught:
                call()
            self.assertIn(message, str(caught.exception))

    def test_navigation_refuses_another_models_centreline_and_far_points(self):
        scene = ts.vtkTubularScene()
        flats = []
        for name, radius in (("first", 2.0), ("second", 3.0)):
            model = ts.vtkTubularModelNode()
            model.SetName(name)
            model.SetAndObservePolyData(cylinder_made_in_python(radius=radius))
            scene.AddNode(model)
            flats.append(ts.unfold(scene, model))
        (flat, centreline, logic), (_, other_centreline, _) = flats
        self.assertTrue(logic.QueryPixel(flat, centreline, 64, 0, 32, 30), logic.GetErrorMessage())
        self.assertFalse(logic.QueryPixel(flat, other_centreline, 64, 0, 32, 30))
        self.assertIn("centreline", logic.GetErrorMessage())
        # The cylinder is 12 mm long and 4 mm across (its size: the diagonal of its box,
        # sqrt(4^2 + 4^2 + 12^2) = 13.3 mm): a point 1.7 km away is no point of it, one 1 mm
        # off its wall is.
        self.assertTrue(logic.QueryPoint(flat, centreline, 64, 61, [3.0, 0.0, 6.0]), logic.GetErrorMessage())
        self.assertFalse(logic.QueryPoint(flat, centreline, 64, 61, [1700000.0, 0.0, 6.0]))
        self.assertIn("farther than the surface's size", logic.GetErrorMessage())

    def test_batch_example_reports_and_skips_a_bad_file(self):
        with tempfile.TemporaryDirectory() as folder:
            for name, size in (("cylinder", "3000"), ("cone", "3000"), ("vessel", "4000"), ("colon", "6000")):
                subprocess.run([TUBULAR, "phantom", name, os.path.join(folder, name + ".vtp"), size], check=True)
            with open(os.path.join(folder, "broken.stl"), "wb") as handle:
                handle.write(b"\0" * 80 + (1000).to_bytes(4, "little") + b"\1" * 200)
            output = os.path.join(folder, "results.csv")
            result = subprocess.run([sys.executable, str(BATCH), folder, output, "conformal"],
                                    capture_output=True, text=True, env=dict(os.environ))
            self.assertEqual(result.returncode, 1, result.stderr)
            self.assertIn("broken.stl: skipped:", result.stderr)
            self.assertIn("truncated", result.stderr)
            self.assertEqual(result.stderr.count("[") - result.stderr.count("skipped"), 4)
            with open(output) as handle:
                rows = list(csv.DictReader(handle))
            self.assertEqual(sorted(r["file"] for r in rows),
                             ["colon.vtp", "cone.vtp", "cylinder.vtp", "vessel.vtp"])
            for row in rows:
                self.assertGreater(float(row["h"]), 0.0)
                self.assertEqual(row["flipped"], "0")


class PythonRefusals(unittest.TestCase):
    """What the sweep of bad inputs found the Python helpers doing wrong, each as it was found."""

    def setUp(self):
        self.scene = ts.vtkTubularScene()
        self.model = ts.vtkTubularModelNode()
        self.model.SetName("python cylinder")
        self.model.SetAndObservePolyData(cylinder_made_in_python())
        self.scene.AddNode(self.model)

    def test_a_misspelled_setting_is_refused_and_leaves_no_nodes(self):
        before = self.scene.GetNumberOfNodes()
        with self.assertRaises(ts.TubularShapeError) as caught:
            ts.parameterize(self.scene, self.model, method="conformal", OpenEnd="true")
        self.assertIn("CylParam has no setting 'OpenEnd'", str(caught.exception))
        self.assertIn("OpenEnds", str(caught.exception))
        self.assertEqual(self.scene.GetNumberOfNodes(), before)

    def test_unfold_takes_the_modules_settings_by_name(self):
        before = self.scene.GetNumberOfNodes()
        with self.assertRaises(ts.TubularShapeError) as caught:
            ts.unfold(self.scene, self.model, Segmnet=2)
        self.assertIn("VirtualDissection has no setting 'Segmnet'", str(caught.exception))
        self.assertIn("Segment", str(caught.exception))
        with self.assertRaises(ts.TubularShapeError) as caught:
            ts.unfold(self.scene, self.model, Segment=2)
        self.assertIn("the surface has no segments", str(caught.exception))
        self.assertEqual(self.scene.GetNumberOfNodes(), before)
        flat, centreline, logic = ts.unfold(self.scene, self.model, Repair=False)
        self.assertFalse(logic.GetRepaired())
        self.assertGreater(centreline.GetNumberOfControlPoints(), 10)

    def test_polyp_candidates_on_a_plain_tube_finds_none_and_checks_its_settings(self):
        # A smooth cylinder has no cap anywhere: no candidate; the features are written per vertex
        # (a rut inside a tube: shape index -0.5).
        before = self.scene.GetNumberOfNodes()
        with self.assertRaises(ts.TubularShapeError) as caught:
            ts.polyp_candidates(self.scene, self.model, MinimumSise=4)
        self.assertIn("PolypCandidates has no setting 'MinimumSise'", str(caught.exception))
        with self.assertRaises(ts.TubularShapeError) as caught:
            ts.polyp_candidates(self.scene, self.model, sensitivity="extreme")
        self.assertIn("Sensitivity must be low, medium or high", str(caught.exception))
        self.assertEqual(self.scene.GetNumberOfNodes(), before)
        candidates, features, logic = ts.polyp_candidates(self.scene, self.model, features=True)
        self.assertEqual(candidates.GetNumberOfControlPoints(), 0)
        self.assertEqual(logic.GetNumberOfCandidates(), 0)
        index = features.GetPolyData().GetPointData().GetArray("ShapeIndex")
        self.assertEqual(index.GetNumberOfTuples(), self.model.GetPolyData().GetNumberOfPoints())

    def test_register_colons_finds_the_prone_polyps_on_the_supine(self):
        # The supine-prone phantom (its known answer: the same polyps, same labels, in each scan);
        # the supine parameterized first (a model CylParam made keeps its map), the prone plain.
        with tempfile.TemporaryDirectory() as folder:
            made = subprocess.run([TUBULAR, "phantom", "supine-prone", folder, "24000"],
                                  capture_output=True, text=True)
            self.assertEqual(made.returncode, 0, made.stderr)
            scene = ts.vtkTubularScene()
            supine = ts.parameterize(scene, ts.load_model(scene, os.path.join(folder, "supine.vtk")))
            prone = ts.load_model(scene, os.path.join(folder, "prone.vtk"))
            polyps = ts.load_markups(scene, os.path.join(folder, "prone-polyps.mrk.json"))
            truth = ts.load_markups(scene, os.path.join(folder, "supine-polyps.mrk.json"))
            before = scene.GetNumberOfNodes()
            with self.assertRaises(ts.TubularShapeError) as caught:
                ts.register_colons(scene, prone, supine, polyps, Level=2)
            self.assertIn("ColonRegistration has no setting 'Level'", str(caught.exception))
            with self.assertRaises(ts.TubularShapeError) as caught:
                ts.register_colons(scene, prone, supine, polyps, Levels=9)
            self.assertIn("Levels must be a whole number from 0 to 5", str(caught.exception))
            with self.assertRaises(ts.TubularShapeError) as caught:
                ts.load_markups(scene, os.path.join(folder, "prone.vtk"))
            self.assertIn("prone.vtk", str(caught.exception))
            self.assertEqual(scene.GetNumberOfNodes(), before)
            image = os.path.join(folder, "pair.png")
            found, prone_flat, supine_flat, logic = ts.register_colons(
                scene, prone, supine, polyps, flat=True, image=image)
            self.assertEqual(found.GetNumberOfControlPoints(), truth.GetNumberOfControlPoints())
            errors = []
            for k in range(found.GetNumberOfControlPoints()):
                self.assertEqual(found.GetNthControlPointLabel(k), truth.GetNthControlPointLabel(k))
                p, q = [0.0] * 3, [0.0] * 3
                found.GetNthControlPointPosition(k, p)
                truth.GetNthControlPointPosition(k, q)
                errors.append(numpy.linalg.norm(numpy.subtract(p, q)))
            self.assertLessEqual(numpy.median(errors), 6.0, errors)
            self.assertFalse(logic.GetPoorMatch())
            self.assertEqual(logic.GetNumberOfUncertainPoints(), 0)
            correspondence = prone_flat.GetPolyData().GetPointData().GetArray("TargetFlatCoordinates")
            self.assertEqual(correspondence.GetNumberOfTuples(),
                             prone_flat.GetPolyData().GetNumberOfPoints())
            self.assertIsNotNone(supine_flat.GetPolyData())
            self.assertTrue(os.path.getsize(image) > 1000)
            self.assertIn("points mapped", logic.GetReport())

    def test_a_failed_unfold_leaves_the_scene_as_it_was(self):
        before = self.scene.GetNumberOfNodes()
        with self.assertRaises(ts.TubularShapeError) as caught:
            ts.unfold(self.scene, self.model, method="none")
        self.assertIn("no cylindrical coordinates", str(caught.exception))
        self.assertEqual(self.scene.GetNumberOfNodes(), before)

    def test_save_model_writes_or_refuses_never_pretends(self):
        with tempfile.TemporaryDirectory() as folder:
            parameters = ts.vtkTubularParameterNode()
            parameters.SetName("settings")
            self.scene.AddNode(parameters)
            target = os.path.join(folder, "settings.vtp")
            with self.assertRaises(ts.TubularShapeError) as caught:
                ts.save_model(self.scene, parameters, target)
            self.assertIn("has no data of its own", str(caught.exception))
            self.assertFalse(os.path.exists(target))
            volume = ts.vtkTubularVolumeNode()
            image = vtk.vtkImageData()
            image.SetDimensions(4, 4, 4)
            image.AllocateScalars(vtk.VTK_SHORT, 1)
            volume.SetAndObserveImageData(image)
            self.scene.AddNode(volume)
            with self.assertRaises(ts.TubularShapeError) as caught:
                ts.save_model(self.scene, volume, os.path.join(folder, "volume.vtp"))
            self.assertIn("is written as .nrrd", str(caught.exception))
            self.assertEqual(os.listdir(folder), [])
            ts.save_model(self.scene, volume, os.path.join(folder, "volume.nrrd"))
            self.assertEqual(os.listdir(folder), ["volume.nrrd"])

    def test_save_scene_keeps_the_users_files(self):
        with tempfile.TemporaryDirectory() as folder:
            work = os.path.join(folder, "mydata")
            os.makedirs(os.path.join(work, "sub"))
            with open(os.path.join(work, "thesis.tex"), "w") as handle:
                handle.write("work")
            with self.assertRaises(ts.TubularShapeError) as caught:
                ts.save_scene(self.scene, work)
            self.assertIn("is not a scene folder", str(caught.exception))
            self.assertEqual(sorted(os.listdir(work)), ["sub", "thesis.tex"])
            for bad in (None, "", 3):
                with self.assertRaises(ts.TubularShapeError):
                    ts.save_scene(self.scene, bad)
            self.assertFalse(os.path.exists("None"))
            ts.save_scene(self.scene, pathlib.Path(folder) / "scene")
            self.assertTrue(os.path.exists(os.path.join(folder, "scene", "scene.xml")))

    def test_load_scene_refuses_damaged_scenes_without_aborting(self):
        with tempfile.TemporaryDirectory() as folder:
            scene_folder = os.path.join(folder, "scene")
            centreline = ts.vtkTubularMarkupsNode()
            centreline.SetName("points")
            centreline.AddControlPoint(1.0, 2.0, 3.0, "P-1")
            self.scene.AddNode(centreline)
            ts.save_scene(self.scene, scene_folder)
            markups = os.path.join(scene_folder, centreline.GetID() + ".mrk.json")
            with open(markups) as handle:
                text = handle.read()
            with open(markups, "w") as handle:
                handle.write(text.replace('"label": "P-1"', '"label": 7'))
            again = ts.vtkTubularScene()
            with self.assertRaises(ts.TubularShapeError) as caught:
                ts.load_scene(again, scene_folder)
            self.assertIn("'label' is a number where text belongs", str(caught.exception))
            self.assertEqual(again.GetNumberOfNodes(), 0)
            with self.assertRaises(ts.TubularShapeError):
                ts.load_scene(again, os.path.join(folder, "x" * 300))

    def test_rendering_without_a_display_is_an_error_not_an_abort(self):
        script = ("import tubularshape as ts, sys\n"
                  "from test_python_api import cylinder_made_in_python\n"
                  "s = ts.vtkTubularScene(); m = ts.vtkTubularModelNode(); m.SetName('c')\n"
                  "m.SetAndObservePolyData(cylinder_made_in_python()); s.AddNode(m)\n"
                  "flat, line, logic = ts.unfold(s, m)\n"
                  "ok = logic.RenderFlatView(flat, 64, 0, '', sys.argv[1])\n"
                  "print(ok); print(logic.GetErrorMessage())\n")
        with tempfile.TemporaryDirectory() as folder:
            environment = dict(os.environ)
            environment.pop("DISPLAY", None)
            environment["PYTHONPATH"] = os.pathsep.join(
                [environment.get("PYTHONPATH", ""), str(pathlib.Path(__file__).parent)])
            image = os.path.join(folder, "flat.png")
            result = subprocess.run([sys.executable, "-c", script, image], capture_output=True,
                                    text=True, env=environment, timeout=120)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertIn("False", result.stdout)
            self.assertIn("xvfb-run -a", result.stdout)
            self.assertFalse(os.path.exists(image))


if __name__ == "__main__":
    skip_aware.main(verbosity=2)
