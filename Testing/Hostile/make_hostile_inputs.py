#!/usr/bin/python3
"""Writes a corpus of hostile (malformed) input files for TubularShape's readers and commands.

    make_hostile_inputs.py FOLDER [TUBULAR_EXECUTABLE]

With the `tubular` executable, populations (input folders of `tubular ssm build`) and model
folders are written too, their seeds made by that executable.

Every case is derived from a small valid seed written here first (surfaces with VTK's own
writers, images, DICOM files and scenes by hand), so that each damaged file differs from a file
the project accepts by one defect. Each case lives in a folder of its own, FOLDER/<kinds>/<id>/
(surfaces, images, markups, tables, scenes), so that a command writing beside its input is
caught on that case alone.
FOLDER/manifest.json lists the cases: {"id", "path" (relative to FOLDER), "format", "defect",
"kind": surface | image | markups | table | scene | population | model} and, where they apply:
  "seed": true          a valid file, the control the damaged ones are measured against
  "volume": ct|labels   images: a CT volume (segmented with the colon preset) or a label map
                        (segmented with --labels 1)
  "scene": "<folder>"   markups and tables: the scene folder that holds the file (the project
                        reads markups and tables only as part of a scene)
  "unless_root": true   a permission case, meaningless for root
  "expect": "<words>"   what the refusal must say (case-insensitive), besides naming the input
  "segmented_only": true  images: a readable file that only segmenting it refuses (the Python
                        loader accepts it)

The corpus is the same on every run (but for the one scene that names a data file by its absolute
path): random bytes come from fixed seeds, compressed data carries no time stamp. Needs
/usr/bin/python3 with vtk and numpy.
"""

import gzip
import json
import os
import random
import re
import struct
import sys
import tempfile
from pathlib import Path

import numpy
import vtk
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray

HUGE_COUNT = 2000000000  # far beyond what 4 GiB of address space holds
BAD_COUNTS = ("abc", "-5", "1e9")
TRUNCATIONS = (10, 50, 99)  # percent of the file kept
UNICODE_NAME = "tube with spaces \u00fc\u00df \u7ba1.vtk"


FOLDERS = {"surface": "surfaces", "image": "images", "markups": "markups", "table": "tables",
           "scene": "scenes", "population": "populations", "model": "models"}


class Corpus:
    """The cases written so far and the folder they go to."""

    def __init__(self, root):
        self.root = Path(root)
        self.entries = []

    def case_folder(self, kind, case_id):
        folder = self.root / FOLDERS[kind] / case_id
        folder.mkdir(parents=True, exist_ok=False)
        return folder

    def add(self, kind, case_id, name, fmt, defect, content=None, **extra):
        """Records a case whose input is <kind folder>/<case_id>/<name>; writes `content` (bytes)
        there when given (otherwise the caller makes the file, folder or link). Returns the
        input's path."""
        folder = self.root / FOLDERS[kind] / case_id
        if not folder.exists():
            folder = self.case_folder(kind, case_id)
        path = folder / name
        if content is not None:
            path.write_bytes(content)
        entry = {"id": case_id, "path": str(path.relative_to(self.root)), "format": fmt,
                 "defect": defect, "kind": kind}
        entry.update(extra)
        self.entries.append(entry)
        return path

    def write_manifest(self):
        ids = [entry["id"] for entry in self.entries]
        assert len(ids) == len(set(ids)), "case ids must be unique"
        text = json.dumps(self.entries, indent=1, ensure_ascii=False)
        (self.root / "manifest.json").write_text(text + "\n", encoding="utf-8")


# Byte edits that insist on finding what they change: a seed written differently by another
# VTK version must stop the generator rather than give a case without its defect.

def substitute(data, pattern, replacement):
    result, count = re.subn(pattern, replacement, data, count=1)
    if count != 1:
        raise RuntimeError("pattern %r not found in the seed" % pattern)
    return result


def overwrite(data, offset, replacement):
    assert 0 <= offset and offset + len(replacement) <= len(data)
    return data[:offset] + replacement + data[offset + len(replacement):]


def offset_after(data, pattern):
    """Where the first match of `pattern` (a regular expression) ends."""
    match = re.search(pattern, data)
    if not match:
        raise RuntimeError("pattern %r not found in the seed" % pattern)
    return match.end()


def damaged(data, start, count, seed):
    """`data` with `count` bytes from `start` changed (each to another value), from a fixed seed."""
    generator = random.Random(seed)
    data = bytearray(data)
    for k in range(start, min(len(data), start + count)):
        data[k] ^= generator.randrange(1, 256)
    return bytes(data)


def random_bytes(seed, count):
    return random.Random(seed).randbytes(count)


def truncated(data, percent):
    return data[: len(data) * percent // 100]


# --------------------------------------------------------------------------------------------
# Surfaces

def tube_arrays(around=16, rings=9, radius=10.0, length=40.0):
    """An open cylinder (two boundary loops, no handles): what every surface command accepts."""
    angles = numpy.linspace(0.0, 2.0 * numpy.pi, around, endpoint=False)
    points = []
    for ring in range(rings):
        twist = 0.5 * (2.0 * numpy.pi / around) * ring  # staggered rings, well-shaped triangles
        z = length * ring / (rings - 1)
        points += [[radius * numpy.cos(a + twist), radius * numpy.sin(a + twist), z] for a in angles]
    triangles = []
    for ring in range(rings - 1):
        for i in range(around):
            a, b = ring * around + i, ring * around + (i + 1) % around
            c, d = a + around, b + around
            triangles += [[a, b, c], [b, d, c]]
    return numpy.array(points, dtype=numpy.float64), numpy.array(triangles, dtype=numpy.int64)


TUBE_POINTS = len(tube_arrays()[0])


def tube_polydata(with_triangles=True):
    points, triangles = tube_arrays()
    polydata = vtk.vtkPolyData()
    vtk_points = vtk.vtkPoints()
    vtk_points.SetData(numpy_to_vtk(points.astype(numpy.float32), deep=True))
    polydata.SetPoints(vtk_points)
    if with_triangles:
        cells = vtk.vtkCellArray()
        flat = numpy.hstack([numpy.full((len(triangles), 1), 3), triangles]).ravel()
        cells.SetCells(len(triangles), numpy_to_vtkIdTypeArray(flat, deep=True))
        polydata.SetPolys(cells)
    return polydata


def written_by(writer, polydata, extension):
    """The bytes a VTK writer produces for `polydata`."""
    with tempfile.TemporaryDirectory() as scratch:
        path = os.path.join(scratch, "surface" + extension)
        writer.SetFileName(path)
        writer.SetInputData(polydata)
        if not writer.Write():
            raise RuntimeError("VTK could not write a %s seed" % extension)
        return Path(path).read_bytes()


def legacy_vtk(polydata, version, binary):
    writer = vtk.vtkPolyDataWriter()
    writer.SetFileVersion(version)
    writer.SetHeader("hostile input seed")
    if binary:
        writer.SetFileTypeToBinary()
    else:
        writer.SetFileTypeToASCII()
    return written_by(writer, polydata, ".vtk")


def xml_polydata(polydata, mode, compressor=None, encode=False):
    writer = vtk.vtkXMLPolyDataWriter()
    {"appended": writer.SetDataModeToAppended, "binary": writer.SetDataModeToBinary,
     "ascii": writer.SetDataModeToAscii}[mode]()
    writer.SetEncodeAppendedData(encode)
    if compressor == "zlib":
        writer.SetCompressorTypeToZLib()
    elif compressor == "lz4":
        writer.SetCompressorTypeToLZ4()
    else:
        writer.SetCompressorTypeToNone()
    return written_by(writer, polydata, ".vtp")


def ply(polydata, binary):
    writer = vtk.vtkPLYWriter()
    if binary:
        writer.SetFileTypeToBinary()
        writer.SetDataByteOrderToLittleEndian()
    else:
        writer.SetFileTypeToASCII()
    return written_by(writer, polydata, ".ply")


def stl(polydata, binary):
    writer = vtk.vtkSTLWriter()
    if binary:
        writer.SetFileTypeToBinary()
    else:
        writer.SetFileTypeToASCII()
    return written_by(writer, polydata, ".stl")


def obj(polydata):
    """Wavefront OBJ by hand: `v x y z` lines, then 1-based `f a b c` lines."""
    lines = ["# hostile input seed"]
    points = polydata.GetPoints()
    for i in range(polydata.GetNumberOfPoints()):
        lines.append("v %.6g %.6g %.6g" % points.GetPoint(i))
    polys = polydata.GetPolys()
    if polys is not None and polys.GetNumberOfCells():
        ids = vtk.vtkIdList()
        polys.InitTraversal()
        while polys.GetNextCell(ids):
            lines.append("f " + " ".join(str(ids.GetId(k) + 1) for k in range(ids.GetNumberOfIds())))
    return ("\n".join(lines) + "\n").encode()


# name -> (extension, writer of a polydata)
SURFACE_FORMATS = {
    "vtk42-ascii": (".vtk", lambda p: legacy_vtk(p, 42, binary=False)),
    "vtk42-binary": (".vtk", lambda p: legacy_vtk(p, 42, binary=True)),
    "vtk51-ascii": (".vtk", lambda p: legacy_vtk(p, 51, binary=False)),
    "vtk51-binary": (".vtk", lambda p: legacy_vtk(p, 51, binary=True)),
    "vtp-appended-raw-zlib": (".vtp", lambda p: xml_polydata(p, "appended", "zlib")),
    "vtp-appended-base64": (".vtp", lambda p: xml_polydata(p, "appended", "zlib", encode=True)),
    "vtp-inline-binary": (".vtp", lambda p: xml_polydata(p, "binary", "zlib")),
    "vtp-ascii": (".vtp", lambda p: xml_polydata(p, "ascii")),
    "vtp-appended-lz4": (".vtp", lambda p: xml_polydata(p, "appended", "lz4")),
    "ply-ascii": (".ply", lambda p: ply(p, binary=False)),
    "ply-binary": (".ply", lambda p: ply(p, binary=True)),
    "stl-ascii": (".stl", lambda p: stl(p, binary=False)),
    "stl-binary": (".stl", lambda p: stl(p, binary=True)),
    "obj": (".obj", obj),
}


def add_surface(corpus, case_id, fmt, defect, content, name=None):
    extension = SURFACE_FORMATS[fmt][0] if fmt in SURFACE_FORMATS else "." + fmt
    return corpus.add("surface", case_id, name or "tube" + extension, fmt, defect, content)


def write_surface_seeds(corpus):
    """The valid seeds, one per format and variant; returns format -> bytes."""
    tube = tube_polydata()
    seeds = {}
    for fmt, (extension, write) in SURFACE_FORMATS.items():
        seeds[fmt] = write(tube)
        corpus.add("surface", "seed-" + fmt, "tube" + extension, fmt,
                   "none: a valid open tube (control)", seeds[fmt], seed=True)
    corpus.add("surface", "seed-unicode-name", UNICODE_NAME, "vtk42-binary",
               "none: a valid open tube whose name has spaces and non-ASCII letters (control)",
               seeds["vtk42-binary"], seed=True)
    return seeds


def write_truncations(corpus, seeds):
    for fmt, data in seeds.items():
        for percent in TRUNCATIONS:
            add_surface(corpus, "%s-truncated-%d" % (fmt, percent), fmt,
                        "cut after %d%% of its %d bytes" % (percent, len(data)),
                        truncated(data, percent))
    add_surface(corpus, "unicode-name-truncated-50", "vtk42-binary",
                "cut after 50%; the name has spaces and non-ASCII letters",
                truncated(seeds["vtk42-binary"], 50), name=UNICODE_NAME)


def ply_header_and_rows(data, rows):
    """An ASCII PLY's header and its first `rows` data lines."""
    end = offset_after(data, b"end_header\n")
    body = data[end:].split(b"\n")
    return data[:end] + b"\n".join(body[:rows]) + b"\n"


def write_huge_claims(corpus, seeds):
    huge = str(HUGE_COUNT).encode()
    small_ply = ply_header_and_rows(seeds["ply-ascii"], 3)
    add_surface(corpus, "ply-ascii-huge-vertex-count", "ply-ascii",
                "header claims element vertex %d in a file of a few hundred bytes" % HUGE_COUNT,
                substitute(small_ply, rb"element vertex \d+", b"element vertex " + huge))
    add_surface(corpus, "ply-binary-huge-face-count", "ply-binary",
                "header claims element face %d" % HUGE_COUNT,
                substitute(seeds["ply-binary"], rb"element face \d+", b"element face " + huge))
    for fmt in ("vtp-ascii", "vtp-appended-raw-zlib"):
        add_surface(corpus, fmt + "-huge-point-count", fmt,
                    'Piece claims NumberOfPoints="%d"' % HUGE_COUNT,
                    substitute(seeds[fmt], rb'NumberOfPoints="\d+"', b'NumberOfPoints="' + huge + b'"'))
    add_surface(corpus, "vtp-ascii-huge-poly-count", "vtp-ascii",
                'Piece claims NumberOfPolys="%d"' % HUGE_COUNT,
                substitute(seeds["vtp-ascii"], rb'NumberOfPolys="\d+"', b'NumberOfPolys="' + huge + b'"'))
    for fmt in ("vtk42-ascii", "vtk42-binary", "vtk51-binary"):
        add_surface(corpus, fmt + "-huge-point-count", fmt,
                    "header claims POINTS %d" % HUGE_COUNT,
                    substitute(seeds[fmt], rb"POINTS \d+ float", b"POINTS " + huge + b" float"))
    add_surface(corpus, "vtk42-ascii-huge-polygon-count", "vtk42-ascii",
                "header claims POLYGONS %d %d" % (HUGE_COUNT, 4 * HUGE_COUNT),
                substitute(seeds["vtk42-ascii"], rb"POLYGONS \d+ \d+",
                           b"POLYGONS %d %d" % (HUGE_COUNT, 4 * HUGE_COUNT)))
    add_surface(corpus, "stl-binary-huge-triangle-count", "stl-binary",
                "the triangle count says 4000000000",
                overwrite(seeds["stl-binary"], 80, struct.pack("<I", 4000000000)))


def first_triangle_offset_binary_ply(data):
    """Offset of the first vertex index of the first face of the binary PLY seed."""
    header = data[: offset_after(data, b"end_header\n")]
    vertices = int(re.search(rb"element vertex (\d+)", header).group(1))
    properties = len(re.findall(rb"property float", header))
    return len(header) + vertices * 4 * properties + 1  # + the face's uchar count


def write_bad_indices(corpus, seeds):
    big, negative = 1000000, -7
    for value, word in ((big, "out-of-range"), (negative, "negative")):
        add_surface(corpus, "vtk42-ascii-%s-index" % word, "vtk42-ascii",
                    "the first triangle refers to point %d of %d" % (value, TUBE_POINTS),
                    substitute(seeds["vtk42-ascii"], rb"(POLYGONS \d+ \d+\n3 \d+ \d+ )\d+",
                               rb"\g<1>%d" % value))
        add_surface(corpus, "vtk42-binary-%s-index" % word, "vtk42-binary",
                    "the first triangle refers to point %d of %d" % (value, TUBE_POINTS),
                    overwrite(seeds["vtk42-binary"], offset_after(seeds["vtk42-binary"], rb"POLYGONS \d+ \d+\n") + 4,
                              struct.pack(">i", value)))
        add_surface(corpus, "vtk51-binary-%s-index" % word, "vtk51-binary",
                    "the first connectivity entry is %d of %d points" % (value, TUBE_POINTS),
                    overwrite(seeds["vtk51-binary"],
                              offset_after(seeds["vtk51-binary"], b"CONNECTIVITY vtktypeint64\n"),
                              struct.pack(">q", value)))
        add_surface(corpus, "vtp-ascii-%s-index" % word, "vtp-ascii",
                    "the first connectivity entry is %d of %d points" % (value, TUBE_POINTS),
                    substitute(seeds["vtp-ascii"], rb'(Name="connectivity" format="ascii"[^>]*>\s*)(?=\d)\d+',
                               rb"\g<1>%d" % value))
        add_surface(corpus, "ply-ascii-%s-index" % word, "ply-ascii",
                    "the first face refers to vertex %d of %d" % (value, TUBE_POINTS),
                    substitute(seeds["ply-ascii"], rb"\n3 \d+ ", b"\n3 %d " % value))
        add_surface(corpus, "ply-binary-%s-index" % word, "ply-binary",
                    "the first face refers to vertex %d of %d" % (value, TUBE_POINTS),
                    overwrite(seeds["ply-binary"], first_triangle_offset_binary_ply(seeds["ply-binary"]),
                              struct.pack("<i", value)))
    add_surface(corpus, "vtk51-ascii-out-of-range-index", "vtk51-ascii",
                "the first connectivity entry is %d of %d points" % (big, TUBE_POINTS),
                substitute(seeds["vtk51-ascii"], rb"(CONNECTIVITY vtktypeint64\n)\d+", rb"\g<1>%d" % big))
    add_surface(corpus, "obj-out-of-range-index", "obj", "the first face refers to vertex 1000000 of %d" % TUBE_POINTS,
                substitute(seeds["obj"], rb"\nf \d+ ", b"\nf 1000000 "))
    add_surface(corpus, "obj-negative-index", "obj",
                "the first face refers to vertex -1000 (relative, before the first vertex)",
                substitute(seeds["obj"], rb"\nf \d+ ", b"\nf -1000 "))
    add_surface(corpus, "obj-zero-index", "obj", "the first face refers to vertex 0 (indices start at 1)",
                substitute(seeds["obj"], rb"\nf \d+ ", b"\nf 0 "))


def write_bad_counts(corpus, seeds):
    for word in BAD_COUNTS:
        tag = word.replace("-", "minus")
        count = word.encode()
        add_surface(corpus, "vtk42-ascii-point-count-" + tag, "vtk42-ascii",
                    "POINTS %s float" % word,
                    substitute(seeds["vtk42-ascii"], rb"POINTS \d+ float", b"POINTS " + count + b" float"))
        add_surface(corpus, "ply-ascii-vertex-count-" + tag, "ply-ascii",
                    "element vertex %s" % word,
                    substitute(seeds["ply-ascii"], rb"element vertex \d+", b"element vertex " + count))
        add_surface(corpus, "vtp-ascii-point-count-" + tag, "vtp-ascii",
                    'NumberOfPoints="%s"' % word,
                    substitute(seeds["vtp-ascii"], rb'NumberOfPoints="\d+"', b'NumberOfPoints="' + count + b'"'))


def write_empty_and_random(corpus):
    for extension in (".vtk", ".vtp", ".ply", ".stl", ".obj"):
        name = extension[1:]
        add_surface(corpus, name + "-empty", name, "an empty file (0 bytes)", b"", name="tube" + extension)
        add_surface(corpus, name + "-random-bytes", name, "4096 random bytes with the right extension",
                    random_bytes("surface" + extension, 4096), name="tube" + extension)


def write_zero_triangles(corpus):
    points_only = tube_polydata(with_triangles=False)
    for fmt in ("vtk42-ascii", "vtk51-binary", "vtp-appended-raw-zlib", "ply-binary"):
        add_surface(corpus, fmt + "-zero-triangles", fmt, "%d points and no triangle" % TUBE_POINTS,
                    SURFACE_FORMATS[fmt][1](points_only))
    add_surface(corpus, "stl-binary-zero-triangles", "stl-binary", "an 84-byte STL of 0 triangles",
                b"hostile input seed".ljust(80, b" ") + struct.pack("<I", 0))
    add_surface(corpus, "stl-ascii-zero-triangles", "stl-ascii", "solid ... endsolid with no facet",
                b"solid empty\nendsolid empty\n")
    add_surface(corpus, "obj-zero-triangles", "obj", "vertices and no face", obj(points_only))


def write_nan_coordinates(corpus, seeds):
    add_surface(corpus, "vtk42-ascii-nan", "vtk42-ascii", "the first point's x is nan",
                substitute(seeds["vtk42-ascii"], rb"(POINTS \d+ float\n)\S+", rb"\g<1>nan"))
    add_surface(corpus, "vtk42-binary-nan", "vtk42-binary", "the first point's x is a NaN float",
                overwrite(seeds["vtk42-binary"], offset_after(seeds["vtk42-binary"], rb"POINTS \d+ float\n"),
                          struct.pack(">f", float("nan"))))
    add_surface(corpus, "vtp-ascii-nan", "vtp-ascii", "the first point's x is NaN",
                substitute(seeds["vtp-ascii"], rb'(Name="Points" NumberOfComponents="3" format="ascii"[^>]*>\s*)\S+',
                           rb"\g<1>NaN"))
    add_surface(corpus, "ply-ascii-nan", "ply-ascii", "the first vertex's x is nan",
                substitute(seeds["ply-ascii"], rb"(end_header\n)\S+", rb"\g<1>nan"))
    add_surface(corpus, "ply-binary-nan", "ply-binary", "the first vertex's x is a NaN float",
                overwrite(seeds["ply-binary"], offset_after(seeds["ply-binary"], b"end_header\n"),
                          struct.pack("<f", float("nan"))))
    add_surface(corpus, "stl-ascii-nan", "stl-ascii", "the first vertex is nan nan nan",
                substitute(seeds["stl-ascii"], rb"vertex [^\n]+", b"vertex nan nan nan"))
    add_surface(corpus, "stl-binary-nan", "stl-binary", "the first vertex's x is a NaN float",
                overwrite(seeds["stl-binary"], 84 + 12, struct.pack("<f", float("nan"))))
    add_surface(corpus, "obj-nan", "obj", "the first vertex is v nan 0 0",
                substitute(seeds["obj"], rb"\nv [^\n]+", b"\nv nan 0 0"))


def write_file_system_oddities(corpus, seeds):
    for extension in (".vtk", ".stl"):
        path = corpus.add("surface", "directory-named-" + extension[1:], "dir" + extension, extension[1:],
                          "a directory named like a surface file")
        path.mkdir()
    loop = corpus.add("surface", "symlink-loop", "loop.vtk", "vtk", "a symbolic link to itself")
    os.symlink("loop.vtk", loop)
    pair = corpus.add("surface", "symlink-cycle", "a.ply", "ply", "two symbolic links to each other")
    os.symlink("b.ply", pair)
    os.symlink("a.ply", pair.parent / "b.ply")
    dangling = corpus.add("surface", "symlink-dangling", "dangling.stl", "stl",
                          "a symbolic link to a file that does not exist")
    os.symlink("no-such-file.stl", dangling)
    fifo = corpus.add("surface", "fifo", "tube.vtp", "vtp", "a named pipe (FIFO) named like a surface",
                      expect="pipe")
    os.mkfifo(fifo)
    unreadable = corpus.add("surface", "no-read-permission", "tube.vtp", "vtp-appended-raw-zlib",
                            "a valid file without read permission", seeds["vtp-appended-raw-zlib"],
                            unless_root=True)
    os.chmod(unreadable, 0)


def write_surfaces(corpus):
    seeds = write_surface_seeds(corpus)
    write_truncations(corpus, seeds)
    write_huge_claims(corpus, seeds)
    write_bad_indices(corpus, seeds)
    write_bad_counts(corpus, seeds)
    write_empty_and_random(corpus)
    write_zero_triangles(corpus)
    write_nan_coordinates(corpus, seeds)
    write_file_system_oddities(corpus, seeds)
    return seeds


# --------------------------------------------------------------------------------------------
# Images. Arrays are indexed [z, y, x] so that their bytes are in file order (x fastest).

SIZE = (24, 24, 20)  # x, y, z voxels
SPACING = (1.5, 1.5, 2.0)  # mm
AIR, TISSUE = -1000, 40


def lumen_mask():
    """A closed tube (a cylinder with flat ends) along z, inside the body, away from every border."""
    z, y, x = numpy.mgrid[0:SIZE[2], 0:SIZE[1], 0:SIZE[0]]
    centre = (SIZE[0] - 1) / 2.0
    radial = numpy.hypot(x - centre, y - centre)
    return (radial <= 3.5) & (z >= 3) & (z <= SIZE[2] - 4)


def ct_volume():
    """int16 HU: air outside, a body cylinder of soft tissue, an air-filled tube inside it."""
    z, y, x = numpy.mgrid[0:SIZE[2], 0:SIZE[1], 0:SIZE[0]]
    centre = (SIZE[0] - 1) / 2.0
    body = numpy.hypot(x - centre, y - centre) <= 10.5
    volume = numpy.full((SIZE[2], SIZE[1], SIZE[0]), AIR, dtype="<i2")
    volume[body] = TISSUE
    volume[lumen_mask()] = AIR
    return volume


def label_volume():
    """int16 label map: 1 in the tube, 0 elsewhere."""
    return lumen_mask().astype("<i2")


def nrrd_header(fields):
    lines = ["NRRD0004", "# hostile input seed"] + ["%s: %s" % item for item in fields.items()]
    return ("\n".join(lines) + "\n\n").encode()


def nrrd_fields(encoding="raw", sizes=None, origin="(0,0,0)", data_file=None):
    fields = {
        "type": "int16", "dimension": "3", "space": "left-posterior-superior",
        "sizes": sizes or "%d %d %d" % SIZE,
        "space directions": "(%g,0,0) (0,%g,0) (0,0,%g)" % SPACING,
        "kinds": "domain domain domain", "endian": "little", "encoding": encoding,
        "space origin": origin,
    }
    if data_file:
        fields["data file"] = data_file
    return fields


def nifti(volume, dims=None, pixdim=None, gzipped=False):
    """A NIfTI-1 single file: the 348-byte header, 4 bytes of (no) extension, the voxels."""
    header = bytearray(348)
    struct.pack_into("<i", header, 0, 348)
    struct.pack_into("<8h", header, 40, 3, *(dims or SIZE), 1, 1, 1, 1)
    struct.pack_into("<hh", header, 70, 4, 16)  # datatype INT16, 16 bits per voxel
    struct.pack_into("<8f", header, 76, 1.0, *(pixdim or SPACING), 1.0, 1.0, 1.0, 1.0)
    struct.pack_into("<f", header, 108, 352.0)  # vox_offset
    struct.pack_into("<f", header, 112, 1.0)  # scl_slope
    header[123] = 2  # xyzt_units: millimetres
    struct.pack_into("<hh", header, 252, 1, 0)  # qform_code scanner, no sform
    header[344:348] = b"n+1\0"
    data = bytes(header) + b"\0\0\0\0" + volume.tobytes()
    return gzip.compress(data, mtime=0) if gzipped else data


def metaimage_header(data_file, dim_size=None):
    lines = [
        "ObjectType = Image", "NDims = 3", "BinaryData = True", "BinaryDataByteOrderMSB = False",
        "CompressedData = False", "TransformMatrix = 1 0 0 0 1 0 0 0 1", "Offset = 0 0 0",
        "ElementSpacing = %g %g %g" % SPACING, "DimSize = " + (dim_size or "%d %d %d" % SIZE),
        "ElementType = MET_SHORT", "ElementDataFile = " + data_file,
    ]
    return ("\n".join(lines) + "\n").encode()


# DICOM, explicit VR little endian, written element by element.

CT_IMAGE_STORAGE = "1.2.840.10008.5.1.4.1.1.2"
EXPLICIT_LITTLE = "1.2.840.10008.1.2.1"
UID_ROOT = "1.2.826.0.1.3680043.2.1125.7777"  # a fixed, made-up root: the corpus is reproducible
LONG_LENGTH_VRS = {"OB", "OW", "OF", "SQ", "UT", "UN"}


def element(group, number, vr, value):
    if isinstance(value, str):
        value = value.encode()
        if len(value) % 2:
            value += b"\0" if vr == "UI" else b" "
    elif len(value) % 2:
        value += b"\0"
    tag = struct.pack("<HH", group, number) + vr.encode()
    if vr in LONG_LENGTH_VRS:
        return tag + b"\0\0" + struct.pack("<I", len(value)) + value
    return tag + struct.pack("<H", len(value)) + value


def us(value):
    return struct.pack("<H", value)


def dicom_file(pixels, series, instance, z_position, rows=None, columns=None, frames=None):
    """One CT file: `pixels` int16 [frames or 1, rows, columns]; rows/columns may lie."""
    sop = "%s.%d.%d" % (UID_ROOT, series, instance)
    meta_body = (element(0x0002, 0x0001, "OB", b"\0\1")
                 + element(0x0002, 0x0002, "UI", CT_IMAGE_STORAGE)
                 + element(0x0002, 0x0003, "UI", sop)
                 + element(0x0002, 0x0010, "UI", EXPLICIT_LITTLE)
                 + element(0x0002, 0x0012, "UI", UID_ROOT + ".1"))
    meta = element(0x0002, 0x0000, "UL", struct.pack("<I", len(meta_body))) + meta_body
    dataset = [
        element(0x0008, 0x0016, "UI", CT_IMAGE_STORAGE),
        element(0x0008, 0x0018, "UI", sop),
        element(0x0008, 0x0060, "CS", "CT"),
        element(0x0010, 0x0020, "LO", "HOSTILE"),
        element(0x0018, 0x0050, "DS", "%g" % SPACING[2]),
        element(0x0018, 0x0088, "DS", "%g" % SPACING[2]),  # the frame spacing of a multi-frame file
        element(0x0020, 0x000D, "UI", UID_ROOT + ".2"),
        element(0x0020, 0x000E, "UI", "%s.3.%d" % (UID_ROOT, series)),
        element(0x0020, 0x0013, "IS", str(instance)),
        element(0x0020, 0x0032, "DS", "0\\0\\%g" % z_position),
        element(0x0020, 0x0037, "DS", "1\\0\\0\\0\\1\\0"),
        element(0x0028, 0x0002, "US", us(1)),
        element(0x0028, 0x0004, "CS", "MONOCHROME2"),
    ]
    if frames:
        dataset.append(element(0x0028, 0x0008, "IS", str(frames)))
    dataset += [
        element(0x0028, 0x0010, "US", us(rows or pixels.shape[1])),
        element(0x0028, 0x0011, "US", us(columns or pixels.shape[2])),
        element(0x0028, 0x0030, "DS", "%g\\%g" % (SPACING[1], SPACING[0])),
        element(0x0028, 0x0100, "US", us(16)),
        element(0x0028, 0x0101, "US", us(16)),
        element(0x0028, 0x0102, "US", us(15)),
        element(0x0028, 0x0103, "US", us(1)),  # signed
        element(0x7FE0, 0x0010, "OW", pixels.astype("<i2").tobytes()),
    ]
    return b"\0" * 128 + b"DICM" + meta + b"".join(dataset)


def write_dicom_series(folder, volume, series, positions=None, odd_slice=None):
    """One file per slice; `positions` overrides the slice positions; `odd_slice` is written
    with its last row and column dropped."""
    folder.mkdir()
    positions = positions or [k * SPACING[2] for k in range(len(volume))]
    for k, (plane, z) in enumerate(zip(volume, positions)):
        if k == odd_slice:
            plane = plane[:-1, :-1]
        (folder / ("slice%03d.dcm" % k)).write_bytes(dicom_file(plane[None], series, k + 1, z))


def write_image_cases(corpus, volume, kind):
    """The seeds of every image format and their defects, for one volume ("ct" or "labels")."""
    def add(case_id, name, fmt, defect, content=None, **extra):
        return corpus.add("image", kind + "-" + case_id, name, fmt, defect, content, volume=kind, **extra)

    raw = volume.tobytes()
    half = raw[: len(raw) // 2]
    seed = "none: a valid %s volume (control)" % ("CT" if kind == "ct" else "label map")
    series = 1 if kind == "ct" else 2

    # The seeds.
    add("seed-nrrd", "volume.nrrd", "nrrd", seed, nrrd_header(nrrd_fields()) + raw, seed=True)
    gz_nrrd = nrrd_header(nrrd_fields("gzip")) + gzip.compress(raw, mtime=0)
    add("seed-nrrd-gzip", "volume.nrrd", "nrrd-gzip", seed, gz_nrrd, seed=True)
    header = add("seed-nhdr", "volume.nhdr", "nhdr", seed,
                 nrrd_header(nrrd_fields(data_file="volume.raw")), seed=True)
    (header.parent / "volume.raw").write_bytes(raw)
    add("seed-nii", "volume.nii", "nii", seed, nifti(volume), seed=True)
    add("seed-nii-gz", "volume.nii.gz", "nii.gz", seed, nifti(volume, gzipped=True), seed=True)
    add("seed-mha", "volume.mha", "mha", seed, metaimage_header("LOCAL") + raw, seed=True)
    header = add("seed-mhd", "volume.mhd", "mhd", seed, metaimage_header("volume.raw"), seed=True)
    (header.parent / "volume.raw").write_bytes(raw)
    add("seed-dicom-file", "volume.dcm", "dicom", seed + ", one multi-frame file",
        dicom_file(volume, series, 1, 0.0, frames=len(volume)), seed=True)
    folder = add("seed-dicom-series", kind + "-seed-dicom-series", "dicom-series", seed + ", one file per slice",
                 seed=True)
    write_dicom_series(folder, volume, series)

    # Damaged headers and data.
    add("nrrd-truncated-data", "volume.nrrd", "nrrd", "the data holds half the voxels",
        nrrd_header(nrrd_fields()) + half)
    add("nii-truncated-data", "volume.nii", "nii", "the data holds half the voxels", nifti(volume)[: 352 + len(half)])
    add("mha-truncated-data", "volume.mha", "mha", "the data holds half the voxels", metaimage_header("LOCAL") + half)
    add("nrrd-huge-sizes", "volume.nrrd", "nrrd", "sizes: 1000 1000 1000 in a file of about 300 bytes",
        nrrd_header(nrrd_fields(sizes="1000 1000 1000")) + raw[:40])
    add("nii-huge-dims", "volume.nii", "nii", "dim 1000 x 1000 x 1000 in a file of about 400 bytes",
        nifti(volume, dims=(1000, 1000, 1000))[:400])
    add("mha-huge-dims", "volume.mha", "mha", "DimSize = 1000 1000 1000 in a file of about 300 bytes",
        metaimage_header("LOCAL", "1000 1000 1000") + raw[:40])
    add("nrrd-sizes-abc", "volume.nrrd", "nrrd", "sizes: abc", nrrd_header(nrrd_fields(sizes="abc")) + raw)
    add("nrrd-sizes-negative", "volume.nrrd", "nrrd", "sizes: 0 -128 -1",
        nrrd_header(nrrd_fields(sizes="0 -128 -1")) + raw)
    add("nrrd-empty-origin", "volume.nrrd", "nrrd", "an empty space origin: field",
        nrrd_header(nrrd_fields(origin="")) + raw)
    add("nii-nan-spacing", "volume.nii", "nii", "pixdim is NaN on every axis",
        nifti(volume, pixdim=(float("nan"),) * 3))
    add("nii-zero-spacing", "volume.nii", "nii", "pixdim is 0 on every axis", nifti(volume, pixdim=(0.0,) * 3))
    add("mhd-missing-data-file", "volume.mhd", "mhd", "ElementDataFile names a file that does not exist",
        metaimage_header("volume.raw"))
    header = add("mhd-short-data-file", "volume.mhd", "mhd", "ElementDataFile holds half the voxels",
                 metaimage_header("volume.raw"))
    (header.parent / "volume.raw").write_bytes(half)
    add("nrrd-gzip-cut", "volume.nrrd", "nrrd-gzip", "the gzip stream is cut in half", truncated(gz_nrrd, 50))
    add("nii-gz-cut", "volume.nii.gz", "nii.gz", "the gzip stream is cut in half",
        truncated(nifti(volume, gzipped=True), 50))
    # Damage a gzip stream survives: bytes changed inside the deflate data still decode (to
    # other voxels, often of the right count); only the CRC-32 at the stream's end tells.
    gz_nii = nifti(volume, gzipped=True)
    nrrd_head = len(nrrd_header(nrrd_fields("gzip")))
    add("nrrd-gzip-damaged", "volume.nrrd", "nrrd-gzip", "60 bytes of the gzip stream changed",
        damaged(gz_nrrd, nrrd_head + (len(gz_nrrd) - nrrd_head) // 3, 60, kind + "nrrd"),
        expect="damaged")
    add("nii-gz-damaged", "volume.nii.gz", "nii.gz", "60 bytes of the gzip stream changed",
        damaged(gz_nii, len(gz_nii) // 2, 60, kind + "nii"), expect="damaged")
    add("nii-gz-checksum", "volume.nii.gz", "nii.gz",
        "the gzip stream's CRC-32 does not match (every voxel decodes)",
        gz_nii[:-8] + bytes(b ^ 0x5A for b in gz_nii[-8:-4]) + gz_nii[-4:], expect="damaged")
    add("nii-huge-spacing", "volume.nii", "nii", "pixdim[1] is -1e30",
        nifti(volume, pixdim=(-1e30,) + SPACING[1:]), expect="voxel size")
    flat = {"type": "int16", "dimension": "2", "sizes": "%d %d" % SIZE[:2], "spacings": "%g %g" % SPACING[:2],
            "kinds": "domain domain", "endian": "little", "encoding": "raw"}
    add("nrrd-2d", "volume.nrrd", "nrrd", "a 2D image (one slice)",
        nrrd_header(flat) + volume[len(volume) // 2].tobytes(), expect="2D", segmented_only=True)
    nan_fields = nrrd_fields()
    nan_fields["type"] = "float"
    add("nrrd-all-nan", "volume.nrrd", "nrrd", "a float image whose every voxel is NaN",
        nrrd_header(nan_fields) + numpy.full(volume.shape, numpy.nan, dtype="<f4").tobytes(),
        expect="not a number", segmented_only=True)
    add("nrrd-empty", "volume.nrrd", "nrrd", "an empty file (0 bytes)", b"")
    add("nii-random-bytes", "volume.nii", "nii", "4096 random bytes", random_bytes("volume.nii", 4096))

    # DICOM.
    add("dicom-rows-exceed-pixels", "volume.dcm", "dicom",
        "rows x columns say 240 x 240 per frame; the pixel data holds 24 x 24",
        dicom_file(volume, series, 1, 0.0, rows=240, columns=240, frames=len(volume)))
    add("dicom-random-bytes", "volume.dcm", "dicom", "4096 random bytes", random_bytes("volume.dcm", 4096))
    z = [k * SPACING[2] for k in range(len(volume))]
    folder = add("dicom-series-gap", kind + "-dicom-series-gap", "dicom-series",
                 "the slice positions skip one slice spacing")
    write_dicom_series(folder, volume, series, positions=z[:10] + [p + SPACING[2] for p in z[10:]])
    folder = add("dicom-series-duplicate-position", kind + "-dicom-series-duplicate-position", "dicom-series",
                 "two slices at the same position (the last slice repeats the one before)")
    write_dicom_series(folder, volume, series, positions=z[:-1] + [z[-2]])
    folder = add("dicom-series-odd-slice-size", kind + "-dicom-series-odd-slice-size", "dicom-series",
                 "one slice is 23 x 23 pixels, the others 24 x 24")
    write_dicom_series(folder, volume, series, odd_slice=10)
    folder = add("dicom-series-cut-slice", kind + "-dicom-series-cut-slice", "dicom-series",
                 "one slice file lost the last half of its pixel data", expect="truncated")
    write_dicom_series(folder, volume, series)
    cut = folder / "slice010.dcm"
    cut.write_bytes(cut.read_bytes()[: -volume[0].nbytes // 2])

    # What a file system holds besides files.
    dangling = add("symlink-dangling", "volume.nrrd", "nrrd", "a symbolic link to a file that does not exist",
                   expect="does not exist")
    os.symlink("no-such-volume.nrrd", dangling)
    loop = add("symlink-loop", "volume.nii", "nii", "a symbolic link to itself", expect="loop")
    os.symlink("volume.nii", loop)
    fifo = add("fifo", "volume.nrrd", "nrrd", "a named pipe (FIFO) named like an image", expect="pipe")
    os.mkfifo(fifo)


def write_images(corpus):
    write_image_cases(corpus, ct_volume(), "ct")
    write_image_cases(corpus, label_volume(), "labels")


# --------------------------------------------------------------------------------------------
# Scenes, markups and tables. Scenes are written by hand in the format of
# Libs/TubularCore/Scene/SceneStorage.cxx: scene.xml and one data file per node.

MODEL_FILE = "vtkTubularModelNode1.vtp"
VOLUME_FILE = "vtkTubularVolumeNode1.nrrd"
MARKUPS_FILE = "vtkTubularMarkupsNode1.mrk.json"
TABLE_FILE = "vtkTubularTableNode1.csv"
MARKUPS_SCHEMA = ("https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/"
                  "Resources/Schema/markups-schema-v1.0.3.json#")


def scene_xml(model_id="vtkTubularModelNode1", model_file=MODEL_FILE, markups_file=MARKUPS_FILE,
              table_file=TABLE_FILE):
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<TubularScene version="1" application="TubularShape">\n'
            '  <Model id="%s" name="tube" file="%s"/>\n'
            '  <Volume id="vtkTubularVolumeNode1" name="ct" file="%s"/>\n'
            '  <Markups id="vtkTubularMarkupsNode1" name="ends" file="%s"/>\n'
            '  <Table id="vtkTubularTableNode1" name="measurements" file="%s" columnTypes="string;double"/>\n'
            '  <Parameter id="vtkTubularParameterNode1" name="settings">\n'
            '    <Setting name="Method" value="stretch"/>\n'
            '    <Reference role="input" node="%s"/>\n'
            '  </Parameter>\n'
            '</TubularScene>\n' % (model_id, model_file, VOLUME_FILE, markups_file, table_file, model_id)).encode()


def markups_document(label="first end", position=(10.0, -5.0, 0.0)):
    return {"@schema": MARKUPS_SCHEMA,
            "markups": [{"type": "Curve", "coordinateSystem": "LPS",
                         "controlPoints": [{"label": label, "position": list(position)},
                                           {"label": "second end", "position": [10.0, -5.0, 40.0]}]}]}


def markups_json(document):
    return (json.dumps(document, indent=2) + "\n").encode()


TABLE_SEED = b"name,value\nlength,40.0\nradius,10.0\n"
FCSV_SEED = (b"# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n"
             b"# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n"
             b"vtkMRMLMarkupsFiducialNode_0,10,-5,0,0,0,0,1,1,1,0,F-1,,\n"
             b"vtkMRMLMarkupsFiducialNode_1,10,-5,40,0,0,0,1,1,1,0,F-2,,\n")


def write_scene(folder, surface, volume, xml=None, replace=None):
    """A scene folder: every node's data file from the seeds, then `replace` (file name ->
    bytes) over them, and scene.xml (`xml` or the seed's)."""
    folder.mkdir()
    files = {MODEL_FILE: surface, VOLUME_FILE: volume, MARKUPS_FILE: markups_json(markups_document()),
             TABLE_FILE: TABLE_SEED}
    files.update(replace or {})
    for name, content in files.items():
        (folder / name).write_bytes(content)
    (folder / "scene.xml").write_bytes(xml if xml is not None else scene_xml())


def write_markups_and_table_cases(corpus, surface, volume):
    """Damaged markups and tables, each in a scene folder of its own, the only way the project
    reads them."""
    def add(kind, case_id, file_name, fmt, defect, content, xml=None):
        folder = corpus.case_folder(kind, case_id) / case_id
        write_scene(folder, surface, volume, xml, {file_name: content})
        corpus.add(kind, case_id, case_id + "/" + file_name, fmt, defect,
                   scene=str(folder.relative_to(corpus.root)))

    document = markups_document()
    add("markups", "markups-label-is-number", MARKUPS_FILE, "mrk.json", "a control point's label is the number 5",
        markups_json(markups_document(label=5)))
    add("markups", "markups-position-is-string", MARKUPS_FILE, "mrk.json",
        'a control point\'s position is ["10", "-5", "0"]', markups_json(markups_document(position=("10", "-5", "0"))))
    add("markups", "markups-position-two-numbers", MARKUPS_FILE, "mrk.json", "a position with two numbers",
        markups_json(markups_document(position=(10.0, -5.0))))
    document["markups"][0]["type"] = 3
    add("markups", "markups-type-is-number", MARKUPS_FILE, "mrk.json", 'the markup\'s "type" is the number 3',
        markups_json(document))
    add("markups", "markups-truncated-json", MARKUPS_FILE, "mrk.json", "the JSON is cut in the middle",
        truncated(markups_json(markups_document()), 50))
    nested = b'{"@schema": "%s", "markups": [{"type": "Curve", "controlPoints": %s%s}]}' % (
        MARKUPS_SCHEMA.encode(), b"[" * 100000, b"]" * 100000)
    add("markups", "markups-deep-nesting", MARKUPS_FILE, "mrk.json", "controlPoints nested 100000 arrays deep", nested)
    add("markups", "markups-not-json", MARKUPS_FILE, "mrk.json", "plain text, not JSON",
        b"this is not a markups file\n")
    add("markups", "fcsv-bad-number", "points.fcsv", "fcsv", "a coordinate is 'ten'",
        FCSV_SEED.replace(b"_0,10,", b"_0,ten,"), xml=scene_xml(markups_file="points.fcsv"))
    add("markups", "fcsv-missing-columns", "points.fcsv", "fcsv", "a row has only id and x",
        FCSV_SEED.replace(b"_1,10,-5,40,0,0,0,1,1,1,0,F-2,,", b"_1,10"), xml=scene_xml(markups_file="points.fcsv"))
    add("markups", "fcsv-huge-number", "points.fcsv", "fcsv", "a coordinate is 1e999 (beyond double)",
        FCSV_SEED.replace(b"_0,10,", b"_0,1e999,"), xml=scene_xml(markups_file="points.fcsv"))
    add("table", "table-ragged-rows", TABLE_FILE, "csv", "the second row has three fields, the header two",
        TABLE_SEED.replace(b"radius,10.0", b"radius,10.0,extra"))
    add("table", "table-binary-junk", TABLE_FILE, "csv", "4096 random bytes",
        random_bytes("table.csv", 4096))
    add("table", "table-number-column-text", TABLE_FILE, "csv", "the double column holds the word 'long'",
        TABLE_SEED.replace(b"40.0", b"long"))


def write_scene_cases(corpus, surface, volume):
    def add(case_id, defect, xml=None, replace=None, seed=False):
        folder = corpus.case_folder("scene", case_id) / case_id
        write_scene(folder, surface, volume, xml, replace)
        corpus.add("scene", case_id, case_id, "scene", defect, **({"seed": True} if seed else {}))
        return folder

    add("seed-scene", "none: a valid scene of a model, a volume, markups, a table and parameters (control)",
        seed=True)
    # A node id is a name: one whose number is beyond INT_MAX loads like any other (it once
    # aborted the interpreter), so it is a control.
    add("scene-id-above-int-max", "none: the model's id is vtkTubularModelNode99999999999 (beyond "
        "INT_MAX), which is only a name (control)",
        xml=scene_xml(model_id="vtkTubularModelNode99999999999"), seed=True)
    folder = add("scene-symlink-outside", "the model's data file is a symbolic link to a file outside the folder",
                 replace={})
    outside = folder.parent / "outside.vtp"
    outside.write_bytes(surface)
    (folder / MODEL_FILE).unlink()
    os.symlink("../outside.vtp", folder / MODEL_FILE)
    add("scene-long-file-name", "the model's data file name is 300 characters long",
        xml=scene_xml(model_file="m" * 296 + ".vtp"))
    folder = add("scene-dotdot-file-name", "the model's data file is ../outside.vtp",
                 xml=scene_xml(model_file="../outside.vtp"))
    (folder.parent / "outside.vtp").write_bytes(surface)
    outside = (corpus.root / FOLDERS["scene"] / "scene-absolute-file-name" / "outside.vtp").resolve()
    folder = add("scene-absolute-file-name", "the model's data file is an absolute path (to a valid file)",
                 xml=scene_xml(model_file=str(outside)))
    outside.write_bytes(surface)
    add("scene-markups-label-is-number", "the markups file has a number where the label string belongs",
        replace={MARKUPS_FILE: markups_json(markups_document(label=7))})
    nrrd = volume.split(b"\n\n", 1)
    add("scene-nrrd-sizes-abc", "the volume's NRRD says sizes: abc",
        replace={VOLUME_FILE: substitute(nrrd[0], rb"sizes: [^\n]+", b"sizes: abc") + b"\n\n" + nrrd[1]})
    add("scene-nrrd-empty-origin", "the volume's NRRD has an empty space origin: field",
        replace={VOLUME_FILE: substitute(nrrd[0], rb"space origin: [^\n]+", b"space origin: ") + b"\n\n" + nrrd[1]})
    add("scene-nrrd-truncated", "the volume's NRRD data holds half the voxels",
        replace={VOLUME_FILE: volume[: len(nrrd[0]) + 2 + len(nrrd[1]) // 2]})
    add("scene-model-truncated", "the model's .vtp is cut in half", replace={MODEL_FILE: truncated(surface, 50)})
    add("scene-xml-truncated", "scene.xml is cut in the middle", xml=truncated(scene_xml(), 50))
    add("scene-xml-not-xml", "scene.xml is plain text", xml=b"not a scene, not even XML\n")
    add("scene-xml-empty", "scene.xml is empty", xml=b"")
    add("scene-xml-random-bytes", "scene.xml is 4096 random bytes", xml=random_bytes("scene.xml", 4096))


def write_scenes(corpus, surface_seeds):
    surface = surface_seeds["vtp-appended-raw-zlib"]
    volume = nrrd_header(nrrd_fields()) + ct_volume().tobytes()
    write_scene_cases(corpus, surface, volume)
    write_markups_and_table_cases(corpus, surface, volume)


# --------------------------------------------------------------------------------------------
# Populations (the input folders of `tubular ssm build`) and model folders (what it writes, the
# input of the analysis, the fit and PlateDesign). The seeds are made by the project's own
# `tubular phantom tubes` and `tubular ssm build`; the cases damage copies of them.

POPULATION_COUNT = 4
POPULATION_VERTICES = 800
FIT_SUBJECT = "populations/population-seed/population-seed/tube-01.vtp"  # for `ssm fit`


def run_tubular(tubular, *arguments):
    import subprocess
    completed = subprocess.run([str(tubular)] + [str(a) for a in arguments], stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, timeout=600)
    if completed.returncode != 0:
        raise RuntimeError("tubular %s failed: %s" % (" ".join(map(str, arguments)),
                                                    completed.stderr.decode(errors="replace")))


def write_population_and_model_cases(corpus, tubular):
    import shutil

    def population(case_id, defect, **extra):
        folder = corpus.add("population", case_id, case_id, "population", defect, **extra)
        shutil.copytree(seed, folder, symlinks=True)
        return folder

    def model(case_id, defect, **extra):
        folder = corpus.add("model", case_id, case_id, "model", defect, **extra)
        shutil.copytree(seed_model, folder, symlinks=True)
        return folder

    seed = corpus.add("population", "population-seed", "population-seed", "population",
                      "none: %d open tubes and their subject table (control)" % POPULATION_COUNT, seed=True)
    run_tubular(tubular, "phantom", "tubes", seed, POPULATION_COUNT, POPULATION_VERTICES)
    (seed / "features.csv").unlink()
    ids = sorted(p.stem for p in seed.glob("*.vtp"))
    table = (seed / "subjects.csv").read_text(encoding="utf-8")
    rows = table.splitlines()

    folder = population("population-table-bom-tsv",
                        "none: the subject table is tab-separated with a UTF-8 byte order mark", seed=True)
    (folder / "subjects.csv").write_bytes(b"\xef\xbb\xbf" + "\n".join(r.replace(",", "\t") for r in rows).encode())
    folder = population("population-table-duplicate-id", "the subject table names one subject twice",
                        expect=ids[1])
    (folder / "subjects.csv").write_text("\n".join(rows + [rows[2]]) + "\n", encoding="utf-8")
    folder = population("population-table-binary", "the subject table is 2048 random bytes")
    (folder / "subjects.csv").write_bytes(random_bytes("subjects.csv", 2048))
    folder = population("population-every-subject-cut", "every subject's surface is cut in half")
    for name in ids:
        path = folder / (name + ".vtp")
        path.write_bytes(truncated(path.read_bytes(), 50))
    folder = population("population-one-subject", "one subject only")
    for name in ids[1:]:
        (folder / (name + ".vtp")).unlink()
    (folder / "subjects.csv").write_text("\n".join(rows[:2]) + "\n", encoding="utf-8")
    folder = corpus.add("population", "population-empty", "population-empty", "population", "an empty folder")
    folder.mkdir()

    seed_model = corpus.add("model", "model-seed", "model-seed", "model",
                            "none: the model of the seed population (control)", seed=True)
    run_tubular(tubular, "ssm", "build", seed, seed_model, "--levels", "1", "--maxIterations", "30",
                "--threads", "1")
    folder = model("model-vtp-random-bytes", "300 random bytes written over the middle of model.vtp",
                   expect="damaged")
    data = (folder / "model.vtp").read_bytes()
    middle = len(data) // 2
    (folder / "model.vtp").write_bytes(data[:middle] + random_bytes("model.vtp", 300) + data[middle + 300:])
    folder = model("model-incomplete", "its marker says the run that wrote it did not finish",
                   expect="incomplete")
    marker = json.loads((folder / ".tubularssm").read_text())
    marker["complete"] = False
    (folder / ".tubularssm").write_text(json.dumps(marker, indent=1))
    folder = model("model-marker-random-bytes", "its marker file is 512 random bytes")
    (folder / ".tubularssm").write_bytes(random_bytes(".tubularssm", 512))
    folder = model("model-no-summary", "summary.json was deleted")
    (folder / "summary.json").unlink()
    folder = model("model-corresponded-missing", "one corresponded subject was deleted",
                   expect="corresponded/" + ids[2])
    (folder / "corresponded" / (ids[2] + ".vtp")).unlink()
    folder = model("model-corresponded-cut", "one corresponded subject is cut in half")
    path = folder / "corresponded" / (ids[1] + ".vtp")
    path.write_bytes(truncated(path.read_bytes(), 50))
    folder = corpus.add("model", "model-empty", "model-empty", "model", "an empty folder")
    folder.mkdir()


def write_corpus(folder, tubular=None):
    """Writes every case and the manifest into `folder` (created; must not hold a corpus). With
    `tubular` (the command's executable), also the populations and model folders."""
    corpus = Corpus(folder)
    corpus.root.mkdir(parents=True, exist_ok=True)
    seeds = write_surfaces(corpus)
    write_images(corpus)
    write_scenes(corpus, seeds)
    if tubular:
        write_population_and_model_cases(corpus, tubular)
    corpus.write_manifest()
    return corpus.entries


def main(argv):
    if len(argv) not in (2, 3):
        print("usage: make_hostile_inputs.py FOLDER [TUBULAR_EXECUTABLE]", file=sys.stderr)
        return 2
    entries = write_corpus(argv[1], argv[2] if len(argv) == 3 else None)
    print("%d cases written to %s" % (len(entries), argv[1]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
