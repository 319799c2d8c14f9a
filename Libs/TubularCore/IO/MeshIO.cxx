#include "IO/MeshIO.h"

#include "Scene/ArrayNames.h"

#include "Core/Errors.h"
#include "IO/AtomicFile.h"
#include "IO/ByteCursor.h"
#include "IO/FileProblem.h"
#include "IO/LegacyVtkFormat.h"
#include "IO/MeshConversion.h"
#include "IO/PlyFormat.h"
#include "IO/SimpleSurfaceFormats.h"
#include "IO/VtkErrorCollector.h"
#include "IO/XmlPolyDataCheck.h"
#include "Mesh/MeshCleaning.h"

#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataWriter.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sys/stat.h>
#include <tuple>

namespace tubular
{

namespace
{

const char* kSpaceArrayName = "SPACE";

using detail::VtkErrorCollector;

// VTK's XML writer into a stream of ours: much faster than its output string for large
// surfaces, and the stream's state tells whether every write reached the file.
class XmlPolyDataStreamWriter : public vtkXMLPolyDataWriter
{
public:
  static XmlPolyDataStreamWriter* New();
  vtkTypeMacro(XmlPolyDataStreamWriter, vtkXMLPolyDataWriter);
  void SetOutputStream(std::ostream* stream) { this->Stream = stream; }
};
vtkStandardNewMacro(XmlPolyDataStreamWriter);

long fileSize(const std::string& path)
{
  struct stat info;
  return ::stat(path.c_str(), &info) == 0 ? static_cast<long>(info.st_size) : -1;
}

// LPS <-> RAS (a rotation by pi about the superior axis, so windings and outward normals are
// kept): negates x and y of the points and of every vector array (floating-point, 3 components:
// normals, modes, surface positions, mean differences), and turns every tensor array
// (floating-point, 9 components: T' = S T S with S = diag(-1, -1, 1)), point and cell data alike,
// so that a file's arrays follow its SPACE as its points do.
void flipLeftRight(vtkPolyData* polyData)
{
  vtkPoints* points = polyData->GetPoints();
  if (points)
  {
    for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
    {
      double x[3];
      points->GetPoint(i, x);
      points->SetPoint(i, -x[0], -x[1], x[2]);
    }
    points->Modified();
  }
  constexpr double sign[3] = {-1.0, -1.0, 1.0};
  for (vtkDataSetAttributes* data : {static_cast<vtkDataSetAttributes*>(polyData->GetPointData()),
                                     static_cast<vtkDataSetAttributes*>(polyData->GetCellData())})
  {
    for (int a = 0; a < data->GetNumberOfArrays(); ++a)
    {
      vtkDataArray* array = data->GetArray(a);
      if (!array || !(array->GetDataType() == VTK_FLOAT || array->GetDataType() == VTK_DOUBLE))
      {
        continue;
      }
      const int components = array->GetNumberOfComponents();
      if (components != 3 && components != 9)
      {
        continue;
      }
      for (vtkIdType i = 0; i < array->GetNumberOfTuples(); ++i)
      {
        for (int c = 0; c < components; ++c)
        {
          // Component c of a tensor is its entry (c / 3, c % 3).
          const double s = components == 3 ? sign[c] : sign[c / 3] * sign[c % 3];
          if (s < 0.0)
          {
            array->SetComponent(i, c, -array->GetComponent(i, c));
          }
        }
      }
      array->Modified();
    }
  }
}

vtkSmartPointer<vtkPolyData> fromRaw(const detail::RawSurface& raw, bool mergeDuplicates,
                                     int& merged)
{
  if (mergeDuplicates)
  {
    const DerivedMesh cleaned = mergeDuplicateVertices(raw.mesh);
    merged = raw.mesh.vertexCount() - cleaned.mesh.vertexCount();
    return toPolyData(cleaned.mesh);
  }
  merged = 0;
  return toPolyData(raw.mesh);
}

// The cells of a surface read from a file refer to existing points, their offsets are
// consistent, and every point and cell array has one tuple per point or cell: checked before
// anything walks the cells.
void checkConsistency(vtkPolyData* surface)
{
  const vtkIdType points = surface->GetNumberOfPoints();
  const std::pair<const char*, vtkCellArray*> sections[] = {
      {"vertices", surface->GetVerts()},
      {"lines", surface->GetLines()},
      {"polygons", surface->GetPolys()},
      {"triangle strips", surface->GetStrips()}};
  for (const auto& [name, cells] : sections)
  {
    if (!cells)
    {
      continue;
    }
    vtkDataArray* offsets = cells->GetOffsetsArray();
    vtkDataArray* connectivity = cells->GetConnectivityArray();
    const vtkIdType size = connectivity->GetNumberOfValues();
    double previous = 0.0;
    for (vtkIdType i = 0; i < offsets->GetNumberOfValues(); ++i)
    {
      const double offset = offsets->GetComponent(i, 0);
      if ((i == 0 && offset != 0.0) || offset < previous || offset > static_cast<double>(size))
      {
        throw InvalidInputError(std::string("the ") + name + " have inconsistent offsets");
      }
      previous = offset;
    }
    if (offsets->GetNumberOfValues() > 0 && previous != static_cast<double>(size))
    {
      throw InvalidInputError(std::string("the ") + name + " have inconsistent offsets");
    }
    for (vtkIdType i = 0; i < size; ++i)
    {
      const double id = connectivity->GetComponent(i, 0);
      if (!(id >= 0.0 && id < static_cast<double>(points)))
      {
        throw InvalidInputError(std::string("the ") + name + " refer to point " +
                                std::to_string(static_cast<long long>(id)) + " of " +
                                std::to_string(points));
      }
    }
  }
  const vtkIdType cells = surface->GetNumberOfCells();
  for (const auto& [data, count, kind] :
       {std::tuple<vtkFieldData*, vtkIdType, const char*>{surface->GetPointData(), points, "point"},
        std::tuple<vtkFieldData*, vtkIdType, const char*>{surface->GetCellData(), cells, "cell"}})
  {
    for (int a = 0; a < data->GetNumberOfArrays(); ++a)
    {
      vtkAbstractArray* array = data->GetAbstractArray(a);
      if (array->GetNumberOfTuples() != count)
      {
        throw InvalidInputError(std::string("the ") + kind + " array '" +
                                (array->GetName() ? array->GetName() : "") + "' has " +
                                std::to_string(array->GetNumberOfTuples()) + " values for " +
                                std::to_string(count) + " " + kind + "s");
      }
    }
  }
}

vtkSmartPointer<vtkPolyData> readXmlPolyData(const std::string& path, const std::string& bytes,
                                             std::string& header)
{
  detail::checkXmlPolyData(bytes);
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  VtkErrorCollector errors(reader);
  reader->Update();
  if (errors.failed())
  {
    throw InvalidInputError("cannot be read as VTK XML polydata: " + errors.message());
  }
  vtkPolyData* output = reader->GetOutput();
  auto* space =
      vtkStringArray::SafeDownCast(output->GetFieldData()->GetAbstractArray(kSpaceArrayName));
  if (space && space->GetNumberOfValues() > 0)
  {
    header = "SPACE=" + space->GetValue(0);
  }
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->ShallowCopy(output);
  return copy;
}

// A surface file read by the project's checked readers (VTK's legacy and PLY readers crash on
// damaged files) or, for .vtp, by VTK's reader after the file's structure was checked.
vtkSmartPointer<vtkPolyData> readPolyDataFile(const std::string& path, const std::string& extension,
                                              std::string& header)
{
  const std::string bytes = detail::readFileBytes(path);
  vtkSmartPointer<vtkPolyData> surface;
  if (extension == ".vtk")
  {
    detail::LegacyVtkHeader legacy;
    surface = detail::parseLegacyVtk(bytes, &legacy);
    header = legacy.title;
  }
  else if (extension == ".vtp")
  {
    surface = readXmlPolyData(path, bytes, header);
  }
  else
  {
    surface = detail::parsePly(bytes, &header);
  }
  checkConsistency(surface);
  auto fields = vtkSmartPointer<vtkFieldData>::New();
  fields->ShallowCopy(surface->GetFieldData());
  fields->RemoveArray(kSpaceArrayName);
  surface->SetFieldData(fields);
  return surface;
}

// Writes a .vtp file (appended, LZ4-compressed data) to `path` with the SPACE tag in its field
// data; every write is checked. Throws InvalidInputError naming `shownAs`.
void writeXmlPolyData(vtkPolyData* fileData, const std::string& path, CoordinateSystem space,
                      const std::string& shownAs)
{
  auto tagged = vtkSmartPointer<vtkPolyData>::New();
  tagged->ShallowCopy(fileData);
  auto fields = vtkSmartPointer<vtkFieldData>::New();
  fields->DeepCopy(fileData->GetFieldData());
  vtkNew<vtkStringArray> spaceArray;
  spaceArray->SetName(kSpaceArrayName);
  spaceArray->InsertNextValue(coordinateSystemName(space));
  fields->AddArray(spaceArray);
  tagged->SetFieldData(fields);
  CheckedFileBuffer file(path);
  std::ostream out(&file);
  vtkNew<XmlPolyDataStreamWriter> writer;
  writer->SetOutputStream(&out);
  writer->SetInputData(tagged);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff(); // raw bytes, as Slicer writes them: no base64 to encode
  writer->SetCompressorTypeToLZ4();
  VtkErrorCollector errors(writer);
  VtkErrorCollector pipelineErrors(writer->GetExecutive());
  const bool written = writer->Write() && !errors.failed() && !pipelineErrors.failed();
  writer->SetOutputStream(nullptr);
  out.flush();
  const bool closed = file.close();
  if (!written || !closed || !out)
  {
    throw InvalidInputError("'" + shownAs + "': could not be written (" +
                            (file.error() ? std::strerror(file.error()) : errors.message()) + ")");
  }
}

// The bytes of a surface file in the format of `extension`, tagged with its coordinate system.
std::string encodeSurface(vtkPolyData* fileData, const std::string& extension,
                          CoordinateSystem space)
{
  const std::string tag = std::string("3D Slicer output. SPACE=") + coordinateSystemName(space);
  if (extension == ".stl" || extension == ".obj")
  {
    const TriangleMesh mesh = toTriangleMesh(trianglesOnly(fileData));
    return extension == ".stl" ? detail::encodeStl(mesh, tag) : detail::encodeObj(mesh, tag);
  }
  std::string bytes;
  bool ok = false;
  if (extension == ".vtk")
  {
    vtkNew<vtkPolyDataWriter> writer;
    writer->WriteToOutputStringOn();
    writer->SetInputData(fileData);
    writer->SetHeader(tag.c_str());
    writer->SetFileVersion(vtkDataWriter::VTK_LEGACY_READER_VERSION_4_2);
    writer->SetFileTypeToBinary();
    VtkErrorCollector errors(writer);
    ok = writer->Write() && !errors.failed();
    bytes.assign(writer->GetOutputString(), static_cast<size_t>(writer->GetOutputStringLength()));
  }
  else
  {
    bytes = detail::encodePly(trianglesOnly(fileData), tag);
    ok = true;
  }
  if (!ok || bytes.empty())
  {
    throw InvalidInputError("could not be encoded as " + extension);
  }
  return bytes;
}

void checkExtension(const std::string& path, const std::string& extension)
{
  const auto known = surfaceFileExtensions();
  if (std::find(known.begin(), known.end(), extension) == known.end())
  {
    std::string list;
    for (const auto& e : known)
    {
      list += (list.empty() ? "" : " ") + e;
    }
    throw InvalidInputError("'" + path + "': unknown surface file extension '" + extension +
                            "' (use one of " + list + ")");
  }
}

} // namespace

std::string fileExtension(const std::string& path)
{
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
  {
    return "";
  }
  std::string extension = path.substr(dot);
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

std::vector<std::string> surfaceFileExtensions()
{
  return {".vtk", ".vtp", ".stl", ".ply", ".obj"};
}

vtkSmartPointer<vtkPolyData> readSurface(const std::string& path, SurfaceFileInfo* info)
{
  const std::string extension = fileExtension(path);
  checkExtension(path, extension);
  requireReadable(path);
  if (fileSize(path) == 0)
  {
    throw InvalidInputError("'" + path + "': the file is empty");
  }
  SurfaceFileInfo found;
  vtkSmartPointer<vtkPolyData> surface;
  std::string header;
  try
  {
    if (extension == ".stl" || extension == ".obj")
    {
      const detail::RawSurface raw =
          extension == ".stl" ? detail::readStl(path) : detail::readObj(path);
      header = raw.header;
      surface = fromRaw(raw, extension == ".stl", found.mergedVertexCount);
    }
    else
    {
      surface = trianglesOnly(readPolyDataFile(path, extension, header));
    }
  }
  catch (const InvalidInputError& error)
  {
    throw InvalidInputError("'" + path + "': " + error.what());
  }
  catch (const std::bad_alloc&)
  {
    throw InvalidInputError("'" + path + "': there is not enough memory to read it");
  }
  if (surface->GetNumberOfPolys() == 0)
  {
    throw InvalidInputError("'" + path + "': the file holds no triangles");
  }
  for (vtkIdType i = 0; i < surface->GetNumberOfPoints(); ++i)
  {
    double x[3];
    surface->GetPoint(i, x);
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
    {
      throw InvalidInputError("'" + path + "': vertex " + std::to_string(i) +
                              " has a NaN or infinite coordinate (the file is damaged)");
    }
  }
  found.spaceTagFound = findSpaceTag(header, found.space);
  if (found.space == CoordinateSystem::LPS)
  {
    flipLeftRight(surface);
  }
  if (info)
  {
    *info = found;
  }
  return surface;
}

void writeSurface(vtkPolyData* surface, const std::string& path, CoordinateSystem space)
{
  const std::string extension = fileExtension(path);
  checkExtension(path, extension);
  auto fileData = vtkSmartPointer<vtkPolyData>::New();
  fileData->DeepCopy(surface);
  if (space == CoordinateSystem::LPS)
  {
    flipLeftRight(fileData);
  }
  if (extension == ".vtp")
  {
    AtomicFile file(path);
    writeXmlPolyData(fileData, file.temporaryPath(), space, path);
    file.commit();
    return;
  }
  std::string bytes;
  try
  {
    bytes = encodeSurface(fileData, extension, space);
  }
  catch (const InvalidInputError& error)
  {
    throw InvalidInputError("'" + path + "': " + error.what());
  }
  writeFileAtomically(path, {bytes});
}

} // namespace tubular
