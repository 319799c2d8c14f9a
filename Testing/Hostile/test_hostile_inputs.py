#!/usr/bin/python3
"""Every command of TubularShape on hostile (malformed) inputs.

The corpus of make_hostile_inputs.py is written to a temporary folder. A control test first runs
every command on the valid seeds, which must succeed, so that this test cannot pass by every
command failing. Then every applicable (command, damaged input) pair is run in a process of its
own, with 4 GiB of address space, 30 s and a fresh empty folder as working directory, and must:
  (a) not be killed by a signal nor time out,
  (b) exit non-zero (the Python loaders: exit 1 after a TubularShapeError),
  (c) end stderr with a line that names the input (its path or name) and says what is wrong
      (for a case with "expect", in those words), with no message of VTK's or ITK's own,
  (d) write nothing: the working folder stays empty and nothing beside the input appears or
      changes,
  (e) leave the input byte for byte as it was.
Each failing pair is reported on one line: the command, the case, its defect and what was wrong.

    /usr/bin/python3 test_hostile_inputs.py

Executables come from TUBULAR_COMMAND, TUBULAR_CYLPARAM, TUBULAR_VIRTUALDISSECTION, TUBULAR_SSM and
TUBULAR_SEGMENT, the Python package from TUBULAR_PYTHON_DIR; the defaults are in the build folder
TUBULAR_BUILD_DIR (default: build/ at the top of the source tree). A command whose executable is missing is skipped,
never passed. With TUBULAR_HOSTILE_LOG=FILE, every run (passed or not) is also listed in FILE
with its exit code, time and last line of stderr.
"""

import concurrent.futures
import dataclasses
import hashlib
import json
import os
import re
import resource
import signal
import stat
import subprocess
import sys
import tempfile
import time
import unittest
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import make_hostile_inputs  # noqa: E402

BUILD = Path(os.environ.get("TUBULAR_BUILD_DIR") or Path(__file__).resolve().parents[2] / "build")
MEMORY_LIMIT = 4 << 30  # bytes of address space: a 2e9-element claim must fail, not swap
TIMEOUT = 30  # seconds per process
WORKERS = 2

# Surface cases that go through every surface command; the others go only through
# `tubular topology` and the Python loader, which read the file the same way.
REPRESENTATIVE_SURFACE_CASES = (
    "vtk42-binary-truncated-50", "vtp-appended-raw-zlib-truncated-50", "ply-binary-truncated-99",
    "stl-ascii-truncated-50", "ply-ascii-huge-vertex-count", "vtk42-binary-huge-point-count",
    "vtp-appended-raw-zlib-huge-point-count", "stl-binary-huge-triangle-count",
    "vtk42-ascii-out-of-range-index", "ply-binary-negative-index", "obj-out-of-range-index",
    "vtp-ascii-negative-index", "vtk-empty", "stl-empty", "directory-named-vtk", "stl-binary-nan",
    "vtk42-ascii-zero-triangles",
)

# Run by the Python loaders: a TubularShapeError is the expected refusal (exit 1, its message
# last on stderr); any other exception is a bug of its own (exit 3).
LOADER_SCRIPT = r"""
import sys
import tubularshape as ts
load = getattr(ts, sys.argv[1])
try:
    load(ts.vtkTubularScene(), sys.argv[2])
except ts.TubularShapeError as error:
    print(error, file=sys.stderr)
    sys.exit(1)
except Exception as error:
    print("%s instead of TubularShapeError: %s" % (type(error).__name__, error), file=sys.stderr)
    sys.exit(3)
"""

# Words that say nothing about what is wrong, besides the input's name.
EMPTY_WORDS = {"error", "errors", "failed", "failure", "fatal", "exception", "tubular", "topology",
               "param", "unfold", "segment", "cylparam", "virtualdissection", "tubularsegment"}


def executable(variable, default):
    return Path(os.environ.get(variable) or BUILD / default)


PYTHON_DIR = Path(os.environ.get("TUBULAR_PYTHON_DIR") or BUILD / "python")


@dataclasses.dataclass(frozen=True)
class Command:
    name: str
    program: Path  # the executable, or the Python interpreter for a loader
    arguments: tuple  # "{input}" stands for the input path
    kinds: tuple  # the manifest kinds it reads
    outputs: tuple = ()  # the files a successful run writes in its working folder
    volume: str = ""  # images: "ct" or "labels" (empty: any)
    every_case: bool = True  # False: surfaces only from REPRESENTATIVE_SURFACE_CASES
    loader: bool = False

    def argv(self, path, root):
        given = {"{input}": str(path), "{subject}": str(root / make_hostile_inputs.FIT_SUBJECT)}
        return [str(self.program)] + [given.get(a, a) for a in self.arguments]

    def applies_to(self, entry):
        if entry["kind"] not in self.kinds or (self.volume and entry.get("volume") != self.volume):
            return False
        if entry.get("segmented_only") and self.loader:
            return False
        return self.every_case or entry.get("seed") or entry["id"] in REPRESENTATIVE_SURFACE_CASES

    def missing(self):
        """Why the command cannot run here, or None."""
        if self.loader:
            package = PYTHON_DIR / "tubularshape" / "__init__.py"
            return None if package.is_file() else "no tubularshape package in %s" % PYTHON_DIR
        if not (self.program.is_file() and os.access(self.program, os.X_OK)):
            return "no executable %s" % self.program
        return None


def make_commands():
    tubular = executable("TUBULAR_COMMAND", "bin/tubular")
    modules = BUILD / "lib/TubularShape/cli-modules"
    cylparam = executable("TUBULAR_CYLPARAM", modules / "CylParam")
    dissection = executable("TUBULAR_VIRTUALDISSECTION", modules / "VirtualDissection")
    segment = executable("TUBULAR_SEGMENT", modules / "TubularSegment")
    python = Path(sys.executable)
    ret = ("--returnparameterfile", "ret.txt")
    ssm = executable("TUBULAR_SSM", modules / "TubularSSM")
    surface, image, scene = ("surface",), ("image",), ("scene", "markups", "table")
    population, model = ("population",), ("model",)
    quick = ("--levels", "1", "--maxIterations", "30", "--threads", "1")
    return [
        Command("tubular topology", tubular, ("topology", "{input}"), surface),
        Command("tubular param", tubular, ("param", "{input}", "out.vtp"), surface, ("out.vtp",),
                every_case=False),
        Command("tubular param --method conformal", tubular,
                ("param", "{input}", "out.vtp", "--method", "conformal"), surface, ("out.vtp",),
                every_case=False),
        Command("tubular unfold", tubular, ("unfold", "{input}", "flat.vtp"), surface, ("flat.vtp",),
                every_case=False),
        Command("CylParam", cylparam, ("{input}", "out.vtp") + ret, surface, ("out.vtp", "ret.txt"),
                every_case=False),
        Command("VirtualDissection", dissection, ("{input}", "flat.vtp") + ret, surface,
                ("flat.vtp", "ret.txt"), every_case=False),
        Command("python load_model", python, ("-c", LOADER_SCRIPT, "load_model", "{input}"), surface,
                loader=True),
        Command("tubular segment", tubular, ("segment", "{input}", "out.vtp"), image, ("out.vtp",),
                volume="ct"),
        Command("tubular segment --labels 1", tubular, ("segment", "{input}", "out.vtp", "--labels", "1"),
                image, ("out.vtp",), volume="labels"),
        Command("TubularSegment", segment, ("{input}", "out.vtp") + ret, image, ("out.vtp", "ret.txt"),
                volume="ct"),
        Command("python load_volume", python, ("-c", LOADER_SCRIPT, "load_volume", "{input}"), image,
                loader=True),
        Command("python load_scene", python, ("-c", LOADER_SCRIPT, "load_scene", "{input}"), scene,
                loader=True),
        Command("tubular ssm build", tubular, ("ssm", "build", "{input}", "model") + quick, population,
                ("model",)),
        Command("TubularSSM", ssm, ("{input}", "model") + quick + ret, population, ("model", "ret.txt")),
        Command("tubular ssm analyze", tubular,
                ("ssm", "analyze", "{input}", "report", "--noPictures", "--noQuality"), model, ("report",)),
        Command("tubular ssm fit", tubular, ("ssm", "fit", "{input}", "{subject}", "fit"), model, ("fit",)),
        Command("tubular plates", tubular,
                ("plates", "{input}", "plates", "--regionBox", "0,3,0.3,0.6", "--noPictures"), model,
                ("plates",)),
    ]


COMMANDS = make_commands()


# --------------------------------------------------------------------------------------------
# Running one pair and looking at what it left.

def limit_memory():
    # Runs in the child between fork and exec: only a system call on an imported module, so
    # that the pool's other thread cannot hold anything this needs.
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


NOBODY = 65534


def limit_memory_as_nobody():
    # A permission case run by root: the command runs as the user nobody, for whom a file
    # without read permission is unreadable, as it is for any user but root.
    limit_memory()
    os.setgroups([])
    os.setgid(NOBODY)
    os.setuid(NOBODY)


def tree_state(path):
    """Everything at and under `path`, without following links: relative name -> what it is
    (kind, permissions, and the content's hash or the link's target)."""
    state = {}

    def visit(current, name):
        try:
            info = os.lstat(current)
        except FileNotFoundError:
            return
        mode = stat.S_IMODE(info.st_mode)
        if stat.S_ISLNK(info.st_mode):
            state[name] = ("link", os.readlink(current))
        elif stat.S_ISDIR(info.st_mode):
            state[name] = ("folder", mode)
            for child in sorted(os.listdir(current)):
                visit(os.path.join(current, child), os.path.join(name, child) if name else child)
        elif not stat.S_ISREG(info.st_mode):
            state[name] = ("special", stat.S_IFMT(info.st_mode), mode)  # a FIFO: never opened
        else:
            try:
                digest = hashlib.sha256(Path(current).read_bytes()).hexdigest()
            except PermissionError:  # the unreadable case, when not root
                digest = "unreadable %d %d" % (info.st_size, info.st_mtime_ns)
            state[name] = ("file", mode, digest)

    visit(str(path), "")
    return state


def changed_names(before, after):
    return sorted(name for name in set(before) | set(after) if before.get(name) != after.get(name))


@dataclasses.dataclass
class Outcome:
    returncode: int  # None after a timeout
    stderr: str
    written: list  # names left in the working folder
    input_changed: list  # names under the input that changed
    beside_changed: list  # names beside the input that changed or appeared
    seconds: float
    start_error: str = ""  # why the process could not be started (an executable being relinked)

    @property
    def last_line(self):
        lines = [line.strip() for line in self.stderr.splitlines() if line.strip()]
        return lines[-1] if lines else ""


@dataclasses.dataclass(frozen=True)
class Case:
    entry: dict
    root: Path

    @property
    def id(self):
        return self.entry["id"]

    @property
    def input(self):
        """What the command is given: the file or folder, or for markups and tables the scene
        folder that holds them."""
        return self.root / self.entry.get("scene", self.entry["path"])

    @property
    def folder(self):
        """The case's own folder: the input and whatever it needs beside it."""
        kind_folder, case_folder = Path(self.entry["path"]).parts[:2]
        return self.root / kind_folder / case_folder

    def names(self):
        """The names by which a message may refer to the input."""
        names = {str(self.input), self.input.name, os.path.relpath(self.input, self.folder)}
        if "scene" in self.entry:
            names.add(Path(self.entry["path"]).name)  # the damaged file inside the scene
        return names


def runs_as_nobody(case):
    """A permission case means nothing to root, who reads any file: run by root, it runs as
    nobody."""
    return bool(case.entry.get("unless_root")) and os.geteuid() == 0


def run_pair(command, case, scratch):
    relative_input = os.path.relpath(case.input, case.folder)
    with tempfile.TemporaryDirectory(dir=scratch) as cwd:
        before = tree_state(case.folder)
        started = time.monotonic()
        environment = dict(os.environ)
        as_nobody = runs_as_nobody(case)
        if as_nobody:
            os.chmod(cwd, 0o777)
            environment["HOME"] = cwd
        if command.loader:
            environment["PYTHONPATH"] = os.pathsep.join(
                filter(None, [str(PYTHON_DIR), os.environ.get("PYTHONPATH")]))
        try:
            completed = subprocess.run(command.argv(case.input, case.root), cwd=cwd, env=environment,
                                       stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                       stderr=subprocess.PIPE, timeout=TIMEOUT,
                                       preexec_fn=limit_memory_as_nobody if as_nobody else limit_memory)
            returncode, stderr = completed.returncode, completed.stderr
        except subprocess.TimeoutExpired as timeout:
            returncode, stderr = None, timeout.stderr or b""
        except OSError as error:
            return Outcome(None, "", [], [], [], 0.0, "could not start: %s" % error)
        seconds = time.monotonic() - started
        changed = changed_names(before, tree_state(case.folder))
        under_input = [n for n in changed if n == relative_input or n.startswith(relative_input + os.sep)]
        return Outcome(returncode, stderr.decode("utf-8", "replace"), sorted(os.listdir(cwd)), under_input,
                       [n for n in changed if n not in under_input], seconds)


def run_all(pairs, scratch):
    """Runs (command, case) pairs, WORKERS at a time; a case's commands run one after the other
    so that a command writing beside an input is not blamed on another. Returns outcomes in
    the order of `pairs`."""
    by_case = {}
    for index, (command, case) in enumerate(pairs):
        by_case.setdefault(case.id, []).append((index, command, case))

    def run_case(items):
        return [(index, run_pair(command, case, scratch)) for index, command, case in items]

    outcomes = [None] * len(pairs)
    with concurrent.futures.ThreadPoolExecutor(max_workers=WORKERS) as pool:
        for results in pool.map(run_case, by_case.values()):
            for index, outcome in results:
                outcomes[index] = outcome
    return outcomes


# --------------------------------------------------------------------------------------------
# Judging an outcome.

def signal_of(returncode):
    """The signal that ended the process (directly, or as a shell's 128 + n), or None."""
    if returncode < 0:
        return -returncode
    if 128 < returncode < 128 + 65:
        return returncode - 128
    return None


def signal_name(number):
    try:
        return signal.Signals(number).name
    except ValueError:
        return "signal %d" % number


def names_input(line, case):
    return any(name and name in line for name in case.names())


def says_what_is_wrong(line, case):
    """More than "error": at least two words besides the input's name and the program's."""
    for name in sorted(case.names(), key=len, reverse=True):
        line = line.replace(name, " ")
    words = [w for w in re.findall(r"[^\W\d_]{2,}", line.lower()) if w not in EMPTY_WORDS]
    return len(words) >= 2


def shortened(text, limit=200):
    return text if len(text) <= limit else text[: limit - 3] + "..."


def refusal_problems(command, case, outcome):
    """What is wrong with how a command treated a damaged input; empty when all is well."""
    if outcome.start_error:
        return [outcome.start_error]
    if outcome.returncode is None:
        return ["timed out after %d s" % TIMEOUT]
    problems = []
    killed = signal_of(outcome.returncode)
    if killed:
        problems.append("killed by %s (stderr: %r)" % (signal_name(killed), shortened(outcome.last_line)))
    elif outcome.returncode == 0:
        problems.append("exit 0")
    else:
        if command.loader and outcome.returncode != 1:
            problems.append("exit %d" % outcome.returncode)
        line = outcome.last_line
        if not names_input(line, case) or not says_what_is_wrong(line, case):
            problems.append("stderr's last line: %r" % shortened(line))
        elif case.entry.get("expect") and case.entry["expect"].lower() not in line.lower():
            problems.append("stderr's last line does not say %r: %r" % (case.entry["expect"], shortened(line)))
    # VTK's logger ("... vtkXMLParser.cxx:379  ERR| ...") and its older output window.
    library_lines = re.findall(r"^.*(?:\b(?:ERR|WARN)\| |^(?:ERROR|Warning|Generic Warning): In .*, line \d+$).*$",
                               outcome.stderr, re.M)
    if library_lines:
        problems.append("a library's own message on stderr: %r" % shortened(library_lines[0]))
    if outcome.written:
        problems.append("files written: " + ", ".join(outcome.written))
    if outcome.beside_changed:
        problems.append("beside the input: " + ", ".join(outcome.beside_changed))
    if outcome.input_changed:
        problems.append("input changed: " + ", ".join(outcome.input_changed))
    return problems


def acceptance_problems(command, outcome):
    """What is wrong with a run on a valid seed; empty when it succeeded."""
    if outcome.start_error:
        return [outcome.start_error]
    if outcome.returncode is None:
        return ["timed out after %d s" % TIMEOUT]
    problems = []
    if outcome.returncode != 0:
        problems.append("exit %d: %s" % (outcome.returncode, shortened(outcome.last_line)))
    missing = [name for name in command.outputs if name not in outcome.written]
    if missing:
        problems.append("not written: " + ", ".join(missing))
    if outcome.input_changed:
        problems.append("input changed: " + ", ".join(outcome.input_changed))
    return problems


def log_outcomes(outcomes, title):
    """Appends every run to the file named by TUBULAR_HOSTILE_LOG, to see what passed and how."""
    log = os.environ.get("TUBULAR_HOSTILE_LOG")
    if not log:
        return
    with open(log, "a", encoding="utf-8") as out:
        out.write("# %s: command | case | exit | seconds | last line of stderr\n" % title)
        for (command, case_id), outcome in outcomes.items():
            out.write("%s | %s | %s | %.2f | %s\n" % (command, case_id, outcome.start_error or outcome.returncode,
                                                     outcome.seconds, outcome.last_line))


# --------------------------------------------------------------------------------------------

class PairFailure(AssertionError):
    """One (command, input) pair that did not behave; reported on one line."""


class CompactResult(unittest.TextTestResult):
    """Prints a failing pair as one line instead of a traceback."""

    def _exc_info_to_string(self, err, test):
        if err[0] is PairFailure:
            return str(err[1])
        return super()._exc_info_to_string(err, test)

    def printErrorList(self, flavour, errors):
        # A pair's report is one line; anything else (a traceback) is printed as unittest does.
        pairs = [text for test, text in errors if "\n" not in text]
        for text in pairs:
            self.stream.writeln("%s %s" % (flavour, text))
        super().printErrorList(flavour, [(test, text) for test, text in errors if "\n" in text])


class HostileInputs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = tempfile.TemporaryDirectory(prefix="tubular-hostile-")
        os.chmod(cls.work.name, 0o755)  # the permission cases run as nobody when root runs them
        cls.root = Path(cls.work.name) / "corpus"
        cls.scratch = Path(cls.work.name) / "runs"
        cls.scratch.mkdir()
        tubular = executable("TUBULAR_COMMAND", "bin/tubular")
        # Populations and model folders need the project's own command to make their seeds.
        make_hostile_inputs.write_corpus(cls.root, tubular if os.access(tubular, os.X_OK) else None)
        entries = json.loads((cls.root / "manifest.json").read_text(encoding="utf-8"))
        cls.cases = [Case(entry, cls.root) for entry in entries]

    @classmethod
    def tearDownClass(cls):
        cls.work.cleanup()

    def pairs(self, seeds):
        return [(command, case) for case in self.cases if bool(case.entry.get("seed")) == seeds
                for command in COMMANDS if command.applies_to(case.entry)]

    def run_and_judge(self, seeds, judge):
        pairs = self.pairs(seeds)
        runnable = [(c, k) for c, k in pairs if not c.missing()]
        started = time.monotonic()
        outcomes = {(c.name, k.id): outcome for (c, k), outcome in zip(runnable, run_all(runnable, self.scratch))}
        log_outcomes(outcomes, "valid seeds" if seeds else "hostile inputs")
        failed = 0
        for command, case in pairs:
            with self.subTest("%s | %s" % (command.name, case.id)):
                if command.missing():
                    self.skipTest(command.missing())
                problems = judge(command, case, outcomes[(command.name, case.id)])
                if problems:
                    failed += 1
                    report = "%s | %s | %s | %s" % (command.name, case.id, case.entry["defect"], "; ".join(problems))
                    raise PairFailure(report.replace("\n", " "))
        slowest = max(outcomes.items(), key=lambda item: item[1].seconds, default=None)
        print("\n%s: %d pairs, %d run, %d failed, %.0f s%s" % (
            "valid seeds" if seeds else "hostile inputs", len(pairs), len(runnable), failed,
            time.monotonic() - started,
            "; slowest %s on %s, %.1f s" % (*slowest[0], slowest[1].seconds) if slowest else ""),
            file=sys.stderr)

    def test_1_every_command_accepts_the_valid_seeds(self):
        self.assertTrue(self.pairs(seeds=True))
        self.run_and_judge(True, lambda command, case, outcome: acceptance_problems(command, outcome))

    def test_2_every_command_refuses_hostile_inputs_cleanly(self):
        for case_id in REPRESENTATIVE_SURFACE_CASES:
            self.assertIn(case_id, [case.id for case in self.cases])
        self.run_and_judge(False, refusal_problems)


if __name__ == "__main__":
    sys.path.insert(0, str(HERE.parent / "Python"))
    import skip_aware  # noqa: E402

    skip_aware.main(testRunner=unittest.TextTestRunner(resultclass=CompactResult))
