"""The algorithms zone includes no VTK, ITK or Qt header (the design's dependency rule)."""

import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1])
# vtkPolyData.h, itkImage.h, QWidget, QtCore/..., qSlicer...: the libraries' own prefixes.
forbidden = re.compile(r'#\s*include\s*[<"](vtk[A-Z0-9]|itk[A-Z0-9]|Q[A-Z]\w*[>"]|Qt[A-Z]|q[A-Z])')
offenders = []
for path in sorted((root / "Libs" / "TubularCore" / "Algorithms").rglob("*")):
    if path.suffix in {".h", ".hpp", ".cpp", ".cxx", ".txx"}:
        for number, line in enumerate(path.read_text().splitlines(), 1):
            if forbidden.search(line):
                offenders.append(f"{path.relative_to(root)}:{number}: {line.strip()}")
if offenders:
    print("The algorithms must not include VTK, ITK or Qt headers:")
    print("\n".join(offenders))
    sys.exit(1)
print("dependency rule holds")
