"""Runs TubularWorkbench as a user does, for the tests that need a process of their own: a
module library removed, script exit statuses, no display, start-up."""

import os
import shutil
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from wbtest import check, finish  # noqa: E402


def run(binary, args, env=None, timeout=600):
    result = subprocess.run([binary] + args, capture_output=True, text=True, env=env,
                            timeout=timeout)
    return result.returncode, result.stdout, result.stderr


def module_removed(binary, modules, out):
    folder = os.path.join(out, "modules")
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    copied = []
    for name in sorted(os.listdir(modules)):
        if name.endswith(".so") and "CylParam" not in name:
            shutil.copy(os.path.join(modules, name), folder)
            copied.append(name)
    check(len(copied) >= 3, "the other module libraries: %s" % copied)
    # And a library that is not a module at all.
    with open(os.path.join(folder, "libqTubularBrokenModule.so"), "wb") as f:
        f.write(b"\x7fELF but not really a shared library")
    empty = os.path.join(out, "no-cli-modules")
    os.makedirs(empty, exist_ok=True)
    code, stdout, stderr = run(binary, ["--testing", "--modules-path", folder,
                                        "--cli-modules-path", empty, "--python-script",
                                        os.path.join(here, "module_removed.py"),
                                        "--exit-after-script"])
    print(stdout)
    print(stderr[-3000:])
    check(code == 0, "the application starts and the others work (exit %d)" % code)
    check("libqTubularBrokenModule.so: not loaded" in stderr,
          "the broken library is named as not loaded")


def script_exit(binary, out):
    scripts = {
        "fails.py": ("import sys\nprint('before')\nraise ValueError('on purpose')\n", 1,
                     "ValueError: on purpose"),
        "exits.py": ("import sys\nsys.exit(7)\n", 7, ""),
        "passes.py": ("print('fine')\n", 0, ""),
        "syntax.py": ("def broken(:\n", 1, "SyntaxError"),
        "message.py": ("import sys\nsys.exit('stopped: no data')\n", 1, "stopped: no data"),
    }
    for name, (text, status, expected) in scripts.items():
        path = os.path.join(out, name)
        with open(path, "w") as f:
            f.write(text)
        code, stdout, stderr = run(binary, ["--testing", "--python-script", path,
                                            "--exit-after-script"], timeout=120)
        check(code == status, "%s exits %d (expected %d)" % (name, code, status))
        if expected:
            check(expected in stderr, "%s: stderr says %r" % (name, expected))
    # A file Python would refuse (NUL bytes: binary garbage, or text with one) is refused whole,
    # not run up to its first NUL.
    for name, data in (("nul.py", b"print('ran before the NUL')\n\x00print('after')\n"),
                       ("garbage.py", bytes(range(256)) * 4)):
        path = os.path.join(out, name)
        with open(path, "wb") as f:
            f.write(data)
        code, stdout, stderr = run(binary, ["--testing", "--python-script", path,
                                            "--exit-after-script"], timeout=120)
        check(code == 1, "%s exits 1 (got %d)" % (name, code))
        check("null bytes" in stderr and name in stderr,
              "%s: stderr names it and the null bytes: %s" % (name, stderr.strip()[-300:]))
        check("ran before the NUL" not in stdout, "%s: nothing of it ran" % name)
    code, _, stderr = run(binary, ["--testing", "--python-script", os.path.join(out, "missing.py"),
                                   "--exit-after-script"], timeout=120)
    check(code == 1 and "missing.py" in stderr, "a missing script exits 1 naming it")
    # A named pipe given as data on the command line: named as such, never opened (which would
    # wait for a writer for ever).
    fifo = os.path.join(out, "volume.nrrd")
    if os.path.exists(fifo):
        os.remove(fifo)
    os.mkfifo(fifo)
    code, _, stderr = run(binary, ["--testing", fifo, "--exit-after-startup"], timeout=120)
    check("'%s': is a named pipe (FIFO), not a file" % fifo in stderr,
          "a FIFO on the command line is named as one: %s" % stderr.strip()[-300:])
    os.remove(fifo)
    code, _, stderr = run(binary, ["--bogus"], timeout=60)
    check(code == 2 and "--bogus" in stderr, "an unknown option exits 2 naming it")


def no_display(binary, out):
    env = dict(os.environ)
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    code, stdout, stderr = run(binary, ["--testing"], env=env, timeout=60)
    check(code == 1, "without a display the application exits 1, not by a signal (%d)" % code)
    check("xvfb-run" in stderr, "and says how to run it: %s" % stderr.strip()[:200])


def startup(binary, out):
    code, stdout, stderr = run(binary, ["--testing", "--exit-after-startup"], timeout=120)
    check(code == 0, "--exit-after-startup exits 0")
    check("first frame after" in stdout, "and reports the time to the first frame")


def main():
    mode, binary, out = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(out, exist_ok=True)
    if mode == "module-removed":
        module_removed(binary, sys.argv[4], out)
    elif mode == "script-exit":
        script_exit(binary, out)
    elif mode == "no-display":
        no_display(binary, out)
    elif mode == "startup":
        startup(binary, out)
    finish()


main()
