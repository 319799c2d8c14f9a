"""The CLI executables (CylParam, VirtualDissection, PolypCandidates, ColonRegistration, TubularSegment) describe themselves
correctly to 3D Slicer.

Checked with Python's own XML parser, independent of the one the module uses: the --xml output
is a well-formed Slicer Execution Model description, every flag the binary accepts (its --help)
is in it and every flag in it is accepted, and a run speaks the progress protocol.
"""

import os
import re
import subprocess
import sys
import tempfile
import unittest

import skip_aware
import xml.etree.ElementTree as ET

CYLPARAM = os.environ["TUBULAR_CYLPARAM"]
VIRTUALDISSECTION = os.environ["TUBULAR_VIRTUALDISSECTION"]
SEGMENT = os.environ["TUBULAR_SEGMENT"]
POLYPCANDIDATES = os.environ["TUBULAR_POLYPCANDIDATES"]
COLONREGISTRATION = os.environ["TUBULAR_COLONREGISTRATION"]
TUBULAR = os.environ["TUBULAR_COMMAND"]
MODULES = {"CylParam": (CYLPARAM, ["inputModel", "outputModel"], "cylinderLength"),
           "VirtualDissection": (VIRTUALDISSECTION, ["inputModel", "flatModel"], "surfacePointRAS"),
           "PolypCandidates": (POLYPCANDIDATES, ["inputModel", "candidates"], "candidateCount"),
           "ColonRegistration": (COLONREGISTRATION,
                                 ["sourceModel", "targetModel", "sourcePoints", "targetPoints"],
                                 "meanResidual"),
           "TubularSegment": (SEGMENT, ["inputVolume", "outputModel"], "triangles")}

VALUE_TAGS = {
    "integer", "float", "double", "boolean", "string", "integer-vector", "float-vector",
    "double-vector", "string-vector", "integer-enumeration", "float-enumeration",
    "double-enumeration", "string-enumeration", "point", "point-vector", "pointfile",
    "region", "file", "directory", "image", "geometry", "transform", "table", "measurement",
}

SAMPLE_VALUES = {
    "integer": "3", "double": "1.5", "float": "1.5", "string": "x", "point": "1,2,3",
    "integer-vector": "1,2", "double-vector": "0.5,1.0", "geometry": "out.vtp",
    "file": "out.png", "pointfile": "out.mrk.json",
}


def run(*args, executable=CYLPARAM):
    return subprocess.run([executable, *args], capture_output=True, text=True)


def parameters(root):
    for group in root.findall("parameters"):
        for element in group:
            if element.tag in VALUE_TAGS:
                yield element


class CommandHelp(unittest.TestCase):
    """Every `tubular` subcommand answers --help (and -h) with its usage on stdout, exit 0, and
    does no work."""

    def test_every_subcommand_prints_its_help(self):
        expected = {("topology",): "usage: tubular topology <surface>",
                    ("phantom",): "tubular phantom tubes <folder>",
                    ("ssm", "fit"): "usage: tubular ssm fit <model folder> <subject> <output folder>",
                    ("param",): "--method", ("unfold",): "--method", ("segment",): "--labels",
                    ("ssm", "build"): "--subjectTable", ("ssm", "analyze"): "--subjectTable",
                    ("plates",): "--regionBox", ("polyps",): "--sensitivity",
                    ("register",): "--registrationImage",
                    ("phantom", "supine-prone"): "tubular phantom supine-prone"}
        with tempfile.TemporaryDirectory() as folder:
            for words, text in expected.items():
                for flag in ("--help", "-h"):
                    result = subprocess.run([TUBULAR, *words, flag], capture_output=True, text=True,
                                            cwd=folder, timeout=60)
                    name = " ".join(words + (flag,))
                    self.assertEqual(result.returncode, 0, "%s: %s" % (name, result.stderr))
                    self.assertIn(text, result.stdout, name)
                    self.assertEqual(result.stderr, "", name)
            self.assertEqual(os.listdir(folder), [])


class CliDescription(unittest.TestCase):
    """Each module's --xml is a valid description of exactly what it accepts."""

    def descriptions(self):
        for title, (executable, positional, returned) in MODULES.items():
            result = run("--xml", executable=executable)
            self.assertEqual(result.returncode, 0, result.stderr)
            yield title, executable, positional, returned, ET.fromstring(result.stdout)

    def test_root_and_metadata(self):
        for title, _, _, _, root in self.descriptions():
            self.assertEqual(root.tag, "executable")
            for child in ("category", "title", "description", "version", "contributor"):
                self.assertTrue((root.findtext(child) or "").strip(), child)
            self.assertEqual(root.findtext("title"), title)

    def test_parameters_are_well_formed(self):
        for title, _, _, returned, root in self.descriptions():
            names = set()
            for element in parameters(root):
                name = element.findtext("name")
                self.assertTrue(name, ET.tostring(element))
                self.assertNotIn(name, names)
                names.add(name)
                index = element.findtext("index")
                flagged = element.findtext("flag") or element.findtext("longflag")
                self.assertFalse(index is not None and flagged, name)
                channel = element.findtext("channel")
                if element.tag in ("geometry", "image", "file", "pointfile"):
                    self.assertIn(channel, ("input", "output"), name)
                if element.tag.endswith("-enumeration"):
                    choices = [e.text for e in element.findall("element")]
                    self.assertIn(element.findtext("default"), choices, name)
            self.assertIn(returned, names, title)

    def test_every_flag_accepted_is_described_and_every_described_flag_is_accepted(self):
        for title, executable, _, _, root in self.descriptions():
            described = set()
            for element in parameters(root):
                for tag, prefix in (("flag", "-"), ("longflag", "--")):
                    value = element.findtext(tag)
                    if value:
                        described.add(prefix + value.strip().lstrip("-"))
            helptext = run("--help", executable=executable).stdout
            offered = set(re.findall(r"(?<![\w-])(--?[A-Za-z][\w-]*)", helptext))
            offered -= {"--xml", "--returnparameterfile", "--echo", "--help", "-h"}
            self.assertEqual(offered, described, title)
            for element in parameters(root):
                flag = element.findtext("longflag")
                if not flag:
                    continue
                args = ["in.vtp", "out.vtp", "--echo", "--" + flag]
                if element.tag != "boolean":
                    value = element.findtext("default") or SAMPLE_VALUES.get(element.tag, "1")
                    if element.tag.endswith("-enumeration"):
                        value = element.find("element").text
                    args.append(value)
                result = run(*args, executable=executable)
                self.assertNotIn("unknown option", result.stderr, flag)

    def test_positional_geometry_in_index_order(self):
        for title, _, positional, _, root in self.descriptions():
            indexed = sorted(
                (int(e.findtext("index")), e.findtext("name"))
                for e in parameters(root) if e.findtext("index") is not None)
            self.assertEqual([name for _, name in indexed], positional, title)


class ColonRegistrationInterface(unittest.TestCase):
    """ColonRegistration's inputs are the source model, the target model and the source points,
    in this order, and its one output point file is the target points."""

    def test_inputs_and_the_output_points(self):
        result = run("--xml", executable=COLONREGISTRATION)
        self.assertEqual(result.returncode, 0, result.stderr)
        elements = list(parameters(ET.fromstring(result.stdout)))
        files = ("geometry", "image", "file", "directory", "pointfile", "table", "transform")
        inputs = [(e.tag, e.findtext("name")) for e in elements
                  if e.tag in files and e.findtext("channel") == "input"]
        self.assertEqual(inputs, [("geometry", "sourceModel"), ("geometry", "targetModel"),
                                  ("pointfile", "sourcePoints")])
        points = [e.findtext("name") for e in elements
                  if e.tag == "pointfile" and e.findtext("channel") == "output"]
        self.assertEqual(points, ["targetPoints"])
        source = [e for e in elements if e.findtext("name") == "sourcePoints"][0]
        self.assertEqual(source.get("fileExtensions"), ".mrk.json")


class ProgressProtocol(unittest.TestCase):
    def test_progress_and_return_parameters(self):
        with tempfile.TemporaryDirectory() as folder:
            surface = os.path.join(folder, "cylinder.vtp")
            made = subprocess.run([TUBULAR, "phantom", "cylinder", surface, "4000"],
                                  capture_output=True, text=True)
            self.assertEqual(made.returncode, 0, made.stderr)
            returns = os.path.join(folder, "returns.txt")
            result = run(surface, os.path.join(folder, "out.vtp"), "--returnparameterfile", returns)
            self.assertEqual(result.returncode, 0, result.stderr)
            values = [float(v) for v in re.findall(r"<filter-progress>([^<]+)</filter-progress>",
                                                   result.stdout)]
            self.assertGreaterEqual(len(values), 3)
            self.assertTrue(all(0.0 <= v <= 1.0 for v in values))
            self.assertEqual(values, sorted(values))
            self.assertLess(result.stdout.index("<filter-start>"), result.stdout.index("<filter-end>"))
            with open(returns) as handle:
                pairs = dict(line.split("=", 1) for line in handle if "=" in line)
            pairs = {k.strip(): v.strip() for k, v in pairs.items()}
            # The phantom cylinder has radius 10 and length 60: h = L / r = 6.
            self.assertAlmostEqual(float(pairs["cylinderLength"]), 6.0, delta=0.06)


def digest(path):
    import hashlib
    with open(path, "rb") as handle:
        return hashlib.sha256(handle.read()).hexdigest()


class SegmentCommand(unittest.TestCase):
    """TubularSegment on a CT bone phantom: a tube out, clear refusals, nothing written on failure."""

    @classmethod
    def setUpClass(cls):
        cls.folder = tempfile.TemporaryDirectory()
        cls.volume = os.path.join(cls.folder.name, "bone.nrrd")
        made = subprocess.run([TUBULAR, "phantom", "ct-bone", cls.volume], capture_output=True, text=True)
        assert made.returncode == 0, made.stderr
        cls.digest = digest(cls.volume)

    @classmethod
    def tearDownClass(cls):
        cls.folder.cleanup()

    def test_bone_preset_gives_an_opened_tube_with_progress(self):
        out = os.path.join(self.folder.name, "bone.vtp")
        returns = os.path.join(self.folder.name, "returns.txt")
        result = run(self.volume, out, "--preset", "bone", "--returnparameterfile", returns,
                     executable=SEGMENT)
        self.assertEqual(result.returncode, 0, result.stderr)
        values = [float(v) for v in re.findall(r"<filter-progress>([^<]+)</filter-progress>",
                                               result.stdout)]
        self.assertGreaterEqual(len(values), 5)
        self.assertEqual(values, sorted(values))
        with open(returns) as handle:
            pairs = {k.strip(): v.strip() for k, v in (line.split("=", 1) for line in handle if "=" in line)}
        self.assertEqual(pairs["boundaries"], "2")
        self.assertEqual(pairs["genus"], "0")
        self.assertGreater(int(pairs["triangles"]), 1000)
        self.assertTrue(os.path.exists(out))
        # The shell command runs the same code and prints the report.
        shell = subprocess.run([TUBULAR, "segment", self.volume, out, "--preset", "bone"],
                               capture_output=True, text=True)
        self.assertEqual(shell.returncode, 0, shell.stderr)
        self.assertIn("closing", shell.stdout)
        self.assertIn("opened at", shell.stdout)

    def test_candidate_thresholds_write_a_table_and_one_surface_each(self):
        out = os.path.join(self.folder.name, "clavicle.vtp")
        result = subprocess.run([TUBULAR, "segment", self.volume, out, "--preset", "bone",
                                 "--candidates", "700,1000,1300"], capture_output=True, text=True)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(os.path.join(self.folder.name, "clavicle-candidates.csv")) as handle:
            import csv
            rows = list(csv.DictReader(handle))
        self.assertEqual([float(r["threshold"]) for r in rows], [700.0, 1000.0, 1300.0])
        self.assertEqual([r["valid tube"] for r in rows[:2]], ["1", "1"])
        self.assertEqual(rows[2]["valid tube"], "0")  # above the cortex: only noise is left
        self.assertTrue(rows[2]["problem"])
        for threshold in ("700", "1000"):
            self.assertTrue(os.path.exists(os.path.join(self.folder.name, "clavicle-%s.vtp" % threshold)))
        self.assertIn("threshold", result.stdout)

    def test_refusals_name_the_problem_and_write_nothing(self):
        cases = [
            ([self.volume, "high.vtp", "--lowerThreshold", "5000", "--preset", "bone"],
             "no voxel has values >= 5000"),
            ([os.path.join(self.folder.name, "missing.nrrd"), "missing.vtp"], "no such file"),
            ([self.volume, "seed.vtp", "--seed", "900,900,900"], "lies outside the image"),
            ([self.volume, "labels.vtp", "--labels", "9999"], "no voxel has label 9999"),
            ([self.volume, self.volume + ".png"], "unknown surface file extension"),
            ([self.volume, "same.vtp", "--preset", "labels"], "needs --labels"),
        ]
        for args, message in cases:
            outputs = [os.path.join(self.folder.name, a) if a.endswith((".vtp", ".png")) and not os.path.isabs(a)
                       else a for a in args]
            result = run(*outputs, executable=SEGMENT)
            self.assertNotEqual(result.returncode, 0, args)
            self.assertIn(message, result.stderr, args)
            self.assertFalse(os.path.exists(outputs[1]), args)
        self.assertEqual(digest(self.volume), self.digest)


if __name__ == "__main__":
    skip_aware.main(verbosity=2)
