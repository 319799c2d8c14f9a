"""The design's dependency rules, checked on the sources.

1. The algorithms zone includes no VTK, ITK or Qt header.
2. No header of the project includes ITK: ITK stays inside the translation units that need it.
3. No translation unit sees both ITK and Eigen (ITK bundles its own Eigen; the two do not
   compile together): the project headers a file includes, followed transitively, never bring
   Eigen into a file that includes ITK.
4. TubularCore, the module logics, their CLIs and the Workbench's scripting bridge include no Qt
   header: Qt lives in Libs/Workbench and the modules' Widget/ folders only.
"""

import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1])
SOURCES = {".h", ".hpp", ".cpp", ".cxx", ".txx"}
# vtkPolyData.h, itkImage.h, QWidget, QtCore/..., qSlicer...: the libraries' own prefixes.
forbidden = re.compile(r'#\s*include\s*[<"](vtk[A-Z0-9]|itk[A-Z0-9]|Q[A-Z]\w*[>"]|Qt[A-Z]|q[A-Z])')
include = re.compile(r'#\s*include\s*([<"])([^>"]+)[>"]')
offenders = []


def files(*folders):
    for folder in folders:
        base = root / folder
        if base.exists():
            for path in sorted(base.rglob("*")):
                if path.suffix in SOURCES and "build" not in path.relative_to(root).parts[:1]:
                    yield path


for path in files("Libs/TubularCore/Algorithms"):
    for number, line in enumerate(path.read_text().splitlines(), 1):
        if forbidden.search(line):
            offenders.append(f"{path.relative_to(root)}:{number}: algorithms include {line.strip()}")

qt = re.compile(r'#\s*include\s*[<"](Q[A-Z]\w*|Qt[A-Z]\w*/|QVTK)')
qt_free = ["Libs/TubularCore", "Libs/Workbench/Bridge", "Applications"]
qt_free += [str(p.relative_to(root)) for p in (root / "Modules").glob("*/*")
            if p.is_dir() and p.name != "Widget"]
for path in files(*qt_free):
    for number, line in enumerate(path.read_text().splitlines(), 1):
        if qt.search(line):
            offenders.append(f"{path.relative_to(root)}:{number}: Qt outside the Workbench: {line.strip()}")

# Project headers by the names they are included with.
search_dirs = [root / "Libs/TubularCore", root / "Libs/TubularCore/Algorithms",
               root / "Libs/TubularCore/Scene", root / "Libs/TubularCore/Segmentation"]
search_dirs += [p for p in (root / "Modules").glob("*/*") if p.is_dir()]
search_dirs += [p for p in (root / "Applications").glob("*") if p.is_dir()]


def resolve(name, here):
    for folder in [here] + search_dirs:
        candidate = folder / name
        if candidate.is_file():
            return candidate
    return None


libraries = {}


def libraries_seen(path, visiting=()):
    """The ITK and Eigen includes a file brings in, directly or through project headers."""
    if path in libraries:
        return libraries[path]
    seen = set()
    for line in path.read_text().splitlines():
        match = include.search(line)
        if not match:
            continue
        name = match.group(2)
        if name.startswith("itk") or name.startswith("gdcm"):
            seen.add("ITK")
        elif name.startswith("Eigen/") or name.startswith("unsupported/Eigen"):
            seen.add("Eigen")
        elif match.group(1) == '"':
            header = resolve(name, path.parent)
            if header is not None and header not in visiting:
                seen |= libraries_seen(header, visiting + (path,))
    libraries[path] = seen
    return seen


for path in files("Libs", "Modules", "Applications", "Testing"):
    seen = libraries_seen(path)
    if path.suffix in {".h", ".hpp"} and any(
            include.search(line) and include.search(line).group(2).startswith("itk")
            for line in path.read_text().splitlines()):
        offenders.append(f"{path.relative_to(root)}: a header includes ITK")
    if {"ITK", "Eigen"} <= seen:
        offenders.append(f"{path.relative_to(root)}: sees both ITK and Eigen")

if offenders:
    print("Dependency rules broken:")
    print("\n".join(offenders))
    sys.exit(1)
print("dependency rules hold")
