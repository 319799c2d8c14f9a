"""The demo runs on built-in data and writes what the README promises."""

import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

import skip_aware

TUBULAR = os.environ["TUBULAR_COMMAND"]


class Demo(unittest.TestCase):
    def test_demo_writes_models_figures_and_summary(self):
        if not os.environ.get("DISPLAY"):
            raise unittest.SkipTest("no X display (run under xvfb-run)")
        import numpy
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy

        with tempfile.TemporaryDirectory() as folder:
            result = subprocess.run([TUBULAR, "demo", folder], capture_output=True, text=True)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertIn("flipped", result.stdout)
            with open(os.path.join(folder, "summary.txt")) as handle:
                rows = list(csv.DictReader(handle))
            methods = {(r["shape"], r["method"]): r for r in rows}
            self.assertEqual(set(methods), {("vessel", "stretch"), ("vessel", "conformal"),
                                            ("colon", "stretch"), ("colon", "conformal"),
                                            ("colon", "haker"), ("ct-colon", "stretch")})
            for row in rows:
                self.assertEqual(row["flipped"], "0")
            self.assertLess(float(methods[("colon", "conformal")]["angle"]), 1.01)
            self.assertLess(float(methods[("colon", "stretch")]["area"]), 1.15)
            self.assertLess(float(methods[("colon", "stretch")]["area"]),
                            float(methods[("colon", "conformal")]["area"]))
            # The colon segmented from the CT phantom is a tube mapped with little distortion.
            self.assertLess(float(methods[("ct-colon", "stretch")]["area"]), 1.15)
            for stem in ("vessel-stretch", "colon-stretch", "colon-conformal", "colon-haker",
                         "ct-colon-stretch"):
                for suffix in (".vtp", "-display.vtp", ".png"):
                    self.assertTrue(os.path.exists(os.path.join(folder, stem + suffix)), stem + suffix)
                reader = vtk.vtkPNGReader()
                reader.SetFileName(os.path.join(folder, stem + ".png"))
                reader.Update()
                pixels = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())
                drawn = numpy.count_nonzero(pixels[:, :3].min(axis=1) < 250)
                self.assertGreater(drawn, 0.05 * len(pixels), stem)
            for name in ("colon-dissection.png", "colon-polyp-view.png",
                         "colon-centreline.mrk.json", "colon-stretch-flat.vtp", "ct-colon.nrrd",
                         "ct-colon-surface.vtp", "ct-colon-slices.png", "ct-colon-surface.png",
                         "registration.png", "supine-prone/supine-polyps-on-prone.mrk.json"):
                self.assertTrue(os.path.exists(os.path.join(folder, name)), name)
            with open(os.path.join(folder, "index.html")) as handle:
                page = handle.read()
            self.assertIn("colon-conformal.png", page)
            self.assertIn("ct-colon-slices.png", page)
            self.assertIn("registration.png", page)
            # The slice figure shows the CT (grey tissue) and the wall outline (red).
            reader = vtk.vtkPNGReader()
            reader.SetFileName(os.path.join(folder, "ct-colon-slices.png"))
            reader.Update()
            rgb = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(int)
            grey = numpy.count_nonzero((abs(rgb[:, 0] - rgb[:, 1]) < 8) & (rgb[:, 0] > 120))
            red = numpy.count_nonzero((rgb[:, 0] > 200) & (rgb[:, 1] < 120) & (rgb[:, 2] < 120))
            self.assertGreater(grey, 0.2 * len(rgb))
            self.assertGreater(red, 500)
            # The researcher's section: 12 label maps, a model with the three known modes of the
            # population holding nearly all of its variance, and mean +- 3 SD pictures.
            population = os.path.join(folder, "clavicles")
            self.assertEqual(len([f for f in os.listdir(population) if f.endswith(".nrrd")]), 12)
            with open(os.path.join(folder, "clavicle-model", "summary.json")) as handle:
                summary = json.load(handle)
            self.assertEqual(summary["subjectsModelled"], 12)
            variances = summary["variances"]
            self.assertGreater(sum(variances[:3]) / sum(variances), 0.97)
            self.assertLess(variances[3] / sum(variances), 0.01)
            for mode in (1, 2, 3):
                name = "clavicle-mode-%d.png" % mode
                self.assertIn(name, page)
                reader = vtk.vtkPNGReader()
                reader.SetFileName(os.path.join(folder, name))
                reader.Update()
                pixels = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(int)
                self.assertGreater(numpy.count_nonzero(pixels.sum(axis=1) < 600), 0.03 * len(pixels), name)
            # ... its report: quality for every mode kept, female vs male.
            analysis = os.path.join(folder, "clavicle-analysis")
            with open(os.path.join(analysis, "quality.csv")) as table:
                quality = table.read().splitlines()
            self.assertTrue(quality[0].startswith("modes,compactness,compactness_se,"))
            self.assertGreaterEqual(len(quality), 3)
            self.assertTrue(os.path.exists(os.path.join(analysis, "groups-female-vs-male.vtp")))
            self.assertIn("clavicle-analysis/pvalues-female-vs-male.png", page)
            # ... ending with fixation plates: 4 plates, the fit for 1 .. 12 plates, printable solids.
            plates = os.path.join(folder, "clavicle-plates")
            with open(os.path.join(plates, "fit.csv")) as table:
                rows = table.read().splitlines()
            self.assertEqual(rows[0], "plates,objective_mm2,E50,E90,E100,LOO_E50,LOO_E90,LOO_E100")
            self.assertEqual(len(rows), 13)
            objectives = [float(row.split(",")[1]) for row in rows[1:]]
            self.assertEqual(objectives, sorted(objectives, reverse=True))
            with open(os.path.join(plates, "clusters.csv")) as table:
                clusters = table.read().splitlines()[1:]
            self.assertEqual(len(clusters), 12)
            self.assertEqual(sorted({line.split(",")[1] for line in clusters}), ["1", "2", "3", "4"])
            for k in (1, 2, 3, 4):
                self.assertGreater(os.path.getsize(os.path.join(plates, "solid-%d.stl" % k)), 1000)
            self.assertIn("clavicle-plates/plates-facing.png", page)


if __name__ == "__main__":
    skip_aware.main(verbosity=2)
