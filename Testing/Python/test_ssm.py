"""TubularSSM from Python: build_shape_model in-process and on a local Dask cluster of two worker
processes (the models must be equal), prepare_subject as a plain task, and refusals."""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(__file__))
import skip_aware  # noqa: E402

try:
    import tubularshape as ts
except ImportError as error:  # the package is not built
    ts = None
    IMPORT_ERROR = str(error)

QUICK = {"Levels": 1, "MaxIterations": 60, "Threads": 2}


def read_surface_arrays(path):
    """A surface file's points, faces and point arrays as stored."""
    import vtk
    from vtkmodules.util.numpy_support import vtk_to_numpy

    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    data = reader.GetOutput()
    arrays = {"points": vtk_to_numpy(data.GetPoints().GetData()),
              "faces": vtk_to_numpy(data.GetPolys().GetConnectivityArray())}
    for i in range(data.GetPointData().GetNumberOfArrays()):
        array = data.GetPointData().GetArray(i)
        arrays[array.GetName()] = vtk_to_numpy(array)
    return arrays


def read_model(path):
    import vtk
    from vtkmodules.util.numpy_support import vtk_to_numpy

    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    data = reader.GetOutput()
    arrays = {"points": vtk_to_numpy(data.GetPoints().GetData())}
    for i in range(data.GetPointData().GetNumberOfArrays()):
        array = data.GetPointData().GetArray(i)
        arrays[array.GetName()] = vtk_to_numpy(array)
    for name in ("Variances", "SubjectCoefficients"):
        arrays[name] = vtk_to_numpy(data.GetFieldData().GetArray(name))
    return arrays


@unittest.skipIf(ts is None, "tubularshape is not built")
class ShapeModelFromPython(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.mkdtemp(prefix="tubularssm-python-")
        cls.population = os.path.join(cls.folder, "clavicles")
        command = os.environ.get("TUBULAR_COMMAND")
        if not command:
            raise unittest.SkipTest("TUBULAR_COMMAND is not set")
        subprocess.run([command, "phantom", "clavicles", cls.population, "4", "1.5"], check=True,
                       stdout=subprocess.DEVNULL)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.folder, ignore_errors=True)

    def test_builds_a_model_in_process(self):
        scene = ts.vtkTubularScene()
        out = os.path.join(self.folder, "in-process")
        result = ts.build_shape_model(self.population, out, scene=scene, **QUICK)
        self.assertEqual(result.modelled, 4)
        self.assertEqual(result.skipped, [])
        self.assertGreater(result.description_length, 0.0)
        self.assertIsNotNone(result.node.GetPolyData().GetPointData().GetArray("Mode1"))
        self.assertEqual(scene.GetNodeByID(result.node.GetID()), result.node)
        for name in ("model.vtp", "scores.csv", "summary.json"):
            self.assertTrue(os.path.exists(os.path.join(out, name)), name)
        # Run again: every subject comes from the cache.
        again = ts.build_shape_model(self.population, out, **QUICK)
        self.assertEqual(again.from_cache, 4)

    def test_prepare_subject_is_a_plain_task(self):
        out = os.path.join(self.folder, "one-subject")
        first = ts.prepare_subject(self.population, "clavicle-02", out, {"Method": "stretch"})
        self.assertGreater(first.pop("seconds"), 0.0)
        self.assertEqual(first, {"id": "clavicle-02", "ok": True, "problem": "", "cached": False,
                                 "worker": ""})
        again = ts.prepare_subject(self.population, "clavicle-02", out, {"Method": "stretch"})
        self.assertTrue(again["cached"])
        missing = ts.prepare_subject(self.population, "nobody", out)
        self.assertFalse(missing["ok"])
        self.assertIn("no subject 'nobody'", missing["problem"])

    def test_refusals_name_the_problem(self):
        with self.assertRaises(ts.TubularShapeError) as raised:
            ts.build_shape_model(self.population, os.path.join(self.folder, "x"), Levls=2)
        self.assertIn("no setting 'Levls'", str(raised.exception))
        with self.assertRaises(ts.TubularShapeError) as raised:
            ts.build_shape_model(os.path.join(self.folder, "nowhere"), os.path.join(self.folder, "y"))
        self.assertIn("no such folder", str(raised.exception))
        other = os.path.join(self.folder, "someone-else")
        os.makedirs(other)
        with open(os.path.join(other, "keep.txt"), "w") as f:
            f.write("mine\n")
        with self.assertRaises(ts.TubularShapeError) as raised:
            ts.build_shape_model(self.population, other, **QUICK)
        self.assertIn("did not write", str(raised.exception))
        self.assertEqual(os.listdir(other), ["keep.txt"])
        with self.assertRaises(ts.TubularShapeError):
            ts.build_shape_model(None, other)

    def test_dask_cluster_gives_the_in_process_model(self):
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            self.skipTest("python3-distributed is not installed")
        local = os.path.join(self.folder, "reference")
        ts.build_shape_model(self.population, local, **QUICK)
        distributed = os.path.join(self.folder, "distributed")
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None, silence_logs=40)
        try:
            with Client(cluster) as client:
                self.assertEqual(len(client.scheduler_info()["workers"]), 2)
                told = []
                result = ts.build_shape_model(self.population, distributed, client=client,
                                              progress=lambda f, text: told.append((f, text)),
                                              **QUICK)
        finally:
            cluster.close()
        # Progress per subject as the workers finish, and the workers' own times and cache hits
        # in summary.json (the groupwise stage only read their cache).
        ids = [subject_id for subject_id, _ in ts.list_subjects(self.population)]
        per_subject = [text for _, text in told if text.startswith("preparing subjects: ")]
        self.assertEqual(len(per_subject), 4, told)
        self.assertEqual(sorted(text.split()[2] for text in per_subject), sorted(ids))
        self.assertTrue(all("of 4" in text and " on tcp://127.0.0.1" in text
                            for text in per_subject), per_subject)
        fractions = [f for f, _ in told]
        self.assertEqual(fractions, sorted(fractions))
        self.assertEqual(result.from_cache, 0)
        with open(os.path.join(distributed, "summary.json")) as handle:
            summary = json.load(handle)
        workers = summary["distributedPreparation"]
        self.assertEqual(workers["workers"], 2)
        self.assertEqual(sorted(workers["subjects"]), sorted(ids))
        slowest = max(s["seconds"] for s in workers["subjects"].values())
        self.assertGreater(slowest, 0.0)
        self.assertFalse(any(s["cached"] for s in workers["subjects"].values()))
        self.assertGreaterEqual(summary["preparationSeconds"], slowest)
        self.assertEqual(summary["preparedFromCache"], 0)
        self.assertIn("cacheReadSeconds", summary)
        self.assertIn("on 2 workers", result.report)
        a = read_model(os.path.join(local, "model.vtp"))
        b = read_model(os.path.join(distributed, "model.vtp"))
        self.assertEqual(sorted(a), sorted(b))
        for name in a:
            self.assertTrue((a[name] == b[name]).all(), name)
        # What each worker prepared is, value by value, what the process prepared itself: the
        # cached surfaces with their maps, and every subject's corresponded landmarks.
        for folder in ("cache", "corresponded"):
            names = sorted(n for n in os.listdir(os.path.join(local, folder)) if n.endswith(".vtp"))
            self.assertEqual(len(names), 4, folder)
            self.assertEqual(names, sorted(n for n in os.listdir(os.path.join(distributed, folder))
                                           if n.endswith(".vtp")))
            for name in names:
                x = read_surface_arrays(os.path.join(local, folder, name))
                y = read_surface_arrays(os.path.join(distributed, folder, name))
                self.assertEqual(sorted(x), sorted(y), name)
                for array in x:
                    self.assertTrue((x[array] == y[array]).all(), "%s/%s %s" % (folder, name, array))


    def test_plates_for_the_model(self):
        model = os.path.join(self.folder, "for-plates")
        ts.build_shape_model(self.population, model, **QUICK)
        scene = ts.vtkTubularScene()
        out = os.path.join(self.folder, "plates")
        # An anterior strip over the middle half of the bone.
        result = ts.design_plates(model, out, region_box=(0.5, 2.0, 0.25, 0.75), scene=scene,
                                  Plates=2, MaxPlates=4, Pictures=False)
        self.assertEqual(result.subjects, 4)
        self.assertGreaterEqual(result.region_landmarks, 10)
        self.assertGreater(result.e100, 0.0)
        self.assertLessEqual(result.e50, result.e90)
        self.assertLessEqual(result.e90, result.e100)
        self.assertIsNotNone(scene.GetFirstNodeByName("Plates"))
        with open(os.path.join(out, "fit.csv")) as table:
            rows = table.read().splitlines()
        self.assertEqual(rows[0], "plates,objective_mm2,E50,E90,E100,LOO_E50,LOO_E90,LOO_E100")
        self.assertEqual(len(rows), 1 + 4)
        objectives = [float(row.split(",")[1]) for row in rows[1:]]
        self.assertEqual(objectives, sorted(objectives, reverse=True))
        self.assertAlmostEqual(objectives[-1], 0.0, places=12)  # one plate per subject
        for k in (1, 2):
            self.assertTrue(os.path.exists(os.path.join(out, "solid-%d.stl" % k)))
        # More plates than subjects: refused by name, nothing written.
        refused = os.path.join(self.folder, "plates-refused")
        with self.assertRaises(ts.TubularShapeError) as caught:
            ts.design_plates(model, refused, region_box=(0.5, 2.0, 0.25, 0.75), Plates=5,
                             Pictures=False)
        self.assertIn("more than the 4 subjects", str(caught.exception))
        self.assertFalse(os.path.exists(refused))
        with self.assertRaises(ts.TubularShapeError):
            ts.design_plates(model, refused, region_box=(0.5, 2.0, 0.25, 0.75), Platez=2)

    def test_analysis_report(self):
        model = os.path.join(self.folder, "for-analysis")
        ts.build_shape_model(self.population, model, **QUICK)
        out = os.path.join(self.folder, "analysis")
        # Two groups of two: too few for the test; the report then has the quality alone.
        with self.assertRaises(ts.TubularShapeError) as caught:
            ts.analyze_shape_model(model, out, Permutations=99, Pictures=False, Samples=10)
        self.assertIn("needs at least 2 in each group and 5 in all", str(caught.exception))
        self.assertFalse(os.path.exists(out))
        table = os.path.join(self.folder, "one-group.csv")
        with open(table, "w") as handle:
            handle.write("id,group\n")
            for subject_id, _ in ts.list_subjects(self.population):
                handle.write("%s,all\n" % subject_id)
        result = ts.analyze_shape_model(model, out, subject_table=table, Permutations=99,
                                        Pictures=False, Samples=10, Modes=2)
        self.assertEqual(result["comparisons"], 0)
        with open(os.path.join(out, "quality.csv")) as handle:
            rows = handle.read().splitlines()
        self.assertEqual(len(rows), 3)
        self.assertTrue(rows[0].startswith("modes,compactness,compactness_se,"))
        with self.assertRaises(ts.TubularShapeError):
            ts.analyze_shape_model(model, out, Permutation=10)
        # One of the model's own subjects fitted back: an ordinary bone.
        subject_id, subject_path = ts.list_subjects(self.population)[0]  # clavicle-01, a right one
        fit = ts.fit_subject(model, subject_path, os.path.join(self.folder, "fit"), side="R")
        self.assertLess(fit["residual"], 0.5)
        self.assertTrue(os.path.exists(os.path.join(self.folder, "fit", "fit.json")))

if __name__ == "__main__":
    skip_aware.main()
