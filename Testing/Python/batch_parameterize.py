#!/usr/bin/env python3
"""Parameterize every surface of a folder and write a CSV of h and the distortions.

    PYTHONPATH=build/python /usr/bin/python3 Testing/Python/batch_parameterize.py FOLDER OUT.csv [METHOD]

One progress line per file on standard error; a file that cannot be read or is not a tube is
reported and skipped. The exit status is 0 when every file was parameterized, 1 otherwise.
"""

import csv
import pathlib
import sys

import tubularshape as ts

SURFACES = {".vtk", ".vtp", ".stl", ".ply", ".obj"}


def main(folder, output, method="stretch"):
    files = sorted(p for p in pathlib.Path(folder).iterdir() if p.suffix.lower() in SURFACES)
    rows, failures = [], 0
    for number, path in enumerate(files, 1):
        scene = ts.vtkTubularScene()
        try:
            model = ts.load_model(scene, path)
            result = ts.parameterize(scene, model, method=method)
        except ts.TubularShapeError as error:
            failures += 1
            print("[%d/%d] %s: skipped: %s" % (number, len(files), path.name, error), file=sys.stderr)
            continue
        row = {"file": path.name, "method": method, "h": ts.field_value(result, ts.CYLINDER_LENGTH)}
        for name in ts.DISTORTIONS:
            row[name] = ts.field_value(result, name)
        row["flipped"] = int(ts.field_value(result, "FlippedTriangleCount"))
        rows.append(row)
        print("[%d/%d] %s: h = %.4f, area %.4f, angle %.4f" % (
            number, len(files), path.name, row["h"], row["DistortionArea"], row["DistortionAngle"]),
            file=sys.stderr)
    with open(output, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=["file", "method", "h", *ts.DISTORTIONS, "flipped"])
        writer.writeheader()
        writer.writerows(rows)
    print("%d of %d files parameterized; results in %s" % (len(rows), len(files), output), file=sys.stderr)
    return 0 if failures == 0 else 1


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
