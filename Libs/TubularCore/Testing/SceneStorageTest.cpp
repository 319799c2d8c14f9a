#include "Scene/SceneStorage.h"
#include "Core/Errors.h"
#include "IO/ImageIO.h"
#include "IO/MarkupsIO.h"
#include "IO/MeshConversion.h"
#include "Phantoms/TubePhantoms.h"
#include "Scene/vtkTubularLabelMapNode.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularPlateSetNode.h"
#include "Scene/vtkTubularScene.h"
#include "Scene/vtkTubularShapeModelNode.h"
#include "Scene/vtkTubularTableNode.h"
#include "Scene/vtkTubularVolumeNode.h"
#include "ScratchFiles.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkMatrix4x4.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTable.h>

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

using namespace tubular;
namespace fs = std::filesystem;

namespace
{

std::string scratch(const std::string& name)
{
  return ::testing::TempDir() + "scene-" + std::to_string(::getpid()) + "-" + name;
}

std::string slurp(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

vtkSmartPointer<vtkPolyData> surfaceWithArrays(double shift)
{
  vtkSmartPointer<vtkPolyData> surface = toPolyData(phantoms::curvedVessel(3.0, 20.0, 12, 10));
  vtkNew<vtkDoubleArray> values;
  values->SetName("Values");
  vtkNew<vtkIntArray> labels;
  labels->SetName("Labels");
  for (vtkIdType i = 0; i < surface->GetNumberOfPoints(); ++i)
  {
    values->InsertNextValue(std::sqrt(2.0) * i + shift);
  }
  for (vtkIdType f = 0; f < surface->GetNumberOfPolys(); ++f)
  {
    labels->InsertNextValue(static_cast<int>(f % 7));
  }
  surface->GetPointData()->AddArray(values);
  surface->GetCellData()->AddArray(labels);
  vtkNew<vtkDoubleArray> field;
  field->SetName("Length");
  field->InsertNextValue(M_PI);
  surface->GetFieldData()->AddArray(field);
  return surface;
}

vtkSmartPointer<vtkImageData> image(int type, double scale)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(5, 4, 3);
  image->AllocateScalars(type, 1);
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < scalars->GetNumberOfTuples(); ++i)
  {
    scalars->SetComponent(i, 0, std::fmod(i * scale, 200.0) - (type == VTK_SHORT ? 100.0 : 0.0));
  }
  return image;
}

// One node of every type, with attributes and references.
void fillScene(vtkTubularScene* scene)
{
  vtkNew<vtkTubularModelNode> model;
  model->SetName("vessel & <branch>");
  model->SetAndObservePolyData(surfaceWithArrays(0.25));
  model->SetAttribute("CylParam.Method", "stretch \"quoted\"");
  scene->AddNode(model);

  vtkNew<vtkTubularVolumeNode> volume;
  volume->SetName("ct");
  volume->SetAndObserveImageData(image(VTK_SHORT, 7.0));
  vtkNew<vtkMatrix4x4> ijkToRas;
  ijkToRas->SetElement(0, 0, -0.78);
  ijkToRas->SetElement(1, 1, 0.78);
  ijkToRas->SetElement(2, 2, 0.8);
  ijkToRas->SetElement(0, 1, 0.01);
  ijkToRas->SetElement(0, 3, 12.5);
  ijkToRas->SetElement(1, 3, -40.25);
  ijkToRas->SetElement(2, 3, 100.125);
  volume->SetIJKToRASMatrix(ijkToRas);
  scene->AddNode(volume);

  vtkNew<vtkTubularLabelMapNode> labels;
  labels->SetName("labels");
  labels->SetAndObserveImageData(image(VTK_UNSIGNED_CHAR, 3.0));
  labels->SetNodeReferenceID("source", volume->GetID());
  scene->AddNode(labels);

  vtkNew<vtkTubularMarkupsNode> curve;
  curve->SetName("centreline");
  curve->SetMarkupType("Curve");
  curve->AddControlPoint(1.5, -2.25, 3.0);
  curve->AddControlPoint(0.1, 0.2, 0.3, "second point");
  scene->AddNode(curve);

  vtkNew<vtkTubularTableNode> table;
  table->SetName("results");
  vtkNew<vtkStringArray> names;
  names->SetName("file");
  names->InsertNextValue("a, b.stl");
  names->InsertNextValue("c \"d\".vtk");
  vtkNew<vtkDoubleArray> h;
  h->SetName("h");
  h->InsertNextValue(1.0 / 3.0);
  h->InsertNextValue(2.0e-17);
  vtkNew<vtkIntArray> flips;
  flips->SetName("flipped");
  flips->InsertNextValue(0);
  flips->InsertNextValue(12);
  vtkNew<vtkTable> content;
  content->AddColumn(names);
  content->AddColumn(h);
  content->AddColumn(flips);
  table->SetAndObserveTable(content);
  scene->AddNode(table);

  vtkNew<vtkTubularParameterNode> parameters;
  parameters->SetName("CylParam settings");
  parameters->SetModuleName("CylParam");
  parameters->SetParameter("Method", "conformal");
  parameters->SetParameter("Pins", "1,0.5,2;7,1.5,3");
  parameters->SetNodeReferenceID("input", model->GetID());
  scene->AddNode(parameters);

  vtkNew<vtkTubularShapeModelNode> shapeModel;
  shapeModel->SetName("model");
  shapeModel->SetAndObservePolyData(surfaceWithArrays(1.0));
  scene->AddNode(shapeModel);

  vtkNew<vtkTubularPlateSetNode> plates;
  plates->SetName("plates");
  plates->SetAndObservePolyData(surfaceWithArrays(2.0));
  plates->SetNodeReferenceID("model", shapeModel->GetID());
  scene->AddNode(plates);
}

void expectSameArray(vtkDataArray* a, vtkDataArray* b, const std::string& what)
{
  ASSERT_NE(a, nullptr) << what;
  ASSERT_NE(b, nullptr) << what;
  EXPECT_EQ(a->GetDataType(), b->GetDataType()) << what;
  ASSERT_EQ(a->GetNumberOfTuples(), b->GetNumberOfTuples()) << what;
  ASSERT_EQ(a->GetNumberOfComponents(), b->GetNumberOfComponents()) << what;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
    {
      ASSERT_EQ(a->GetComponent(i, c), b->GetComponent(i, c)) << what << " " << i;
    }
  }
}

void expectSameNode(vtkTubularNode* a, vtkTubularNode* b)
{
  const std::string id = a->GetID();
  EXPECT_STREQ(a->GetClassName(), b->GetClassName()) << id;
  EXPECT_STREQ(a->GetName(), b->GetName()) << id;
  EXPECT_EQ(a->GetAttributeNames(), b->GetAttributeNames()) << id;
  for (const auto& name : a->GetAttributeNames())
  {
    EXPECT_STREQ(a->GetAttribute(name.c_str()), b->GetAttribute(name.c_str())) << id;
  }
  EXPECT_EQ(a->GetNodeReferenceRoles(), b->GetNodeReferenceRoles()) << id;
  for (const auto& role : a->GetNodeReferenceRoles())
  {
    EXPECT_STREQ(a->GetNodeReferenceID(role.c_str()), b->GetNodeReferenceID(role.c_str())) << id;
  }
  if (auto* ma = vtkTubularModelNode::SafeDownCast(a))
  {
    vtkPolyData* pa = ma->GetPolyData();
    vtkPolyData* pb = vtkTubularModelNode::SafeDownCast(b)->GetPolyData();
    expectSameArray(pa->GetPoints()->GetData(), pb->GetPoints()->GetData(), id + " points");
    ASSERT_EQ(pa->GetNumberOfPolys(), pb->GetNumberOfPolys());
    vtkNew<vtkIdList> ca, cb;
    for (vtkIdType c = 0; c < pa->GetNumberOfPolys(); ++c)
    {
      pa->GetPolys()->GetCellAtId(c, ca);
      pb->GetPolys()->GetCellAtId(c, cb);
      ASSERT_EQ(ca->GetNumberOfIds(), cb->GetNumberOfIds()) << id << " cell " << c;
      for (vtkIdType k = 0; k < ca->GetNumberOfIds(); ++k)
      {
        ASSERT_EQ(ca->GetId(k), cb->GetId(k)) << id << " cell " << c;
      }
    }
    expectSameArray(pa->GetPointData()->GetArray("Values"), pb->GetPointData()->GetArray("Values"),
                    id);
    expectSameArray(pa->GetCellData()->GetArray("Labels"), pb->GetCellData()->GetArray("Labels"),
                    id);
    expectSameArray(pa->GetFieldData()->GetArray("Length"), pb->GetFieldData()->GetArray("Length"),
                    id);
  }
  if (auto* va = vtkTubularVolumeNode::SafeDownCast(a))
  {
    auto* vb = vtkTubularVolumeNode::SafeDownCast(b);
    int da[3], db[3];
    va->GetImageData()->GetDimensions(da);
    vb->GetImageData()->GetDimensions(db);
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_EQ(da[k], db[k]) << id << " dimension " << k;
    }
    expectSameArray(va->GetImageData()->GetPointData()->GetScalars(),
                    vb->GetImageData()->GetPointData()->GetScalars(), id);
    vtkNew<vtkMatrix4x4> ma, mb;
    va->GetIJKToRASMatrix(ma);
    vb->GetIJKToRASMatrix(mb);
    for (int r = 0; r < 4; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        EXPECT_EQ(ma->GetElement(r, c), mb->GetElement(r, c)) << id;
      }
    }
  }
  if (auto* ka = vtkTubularMarkupsNode::SafeDownCast(a))
  {
    auto* kb = vtkTubularMarkupsNode::SafeDownCast(b);
    EXPECT_STREQ(ka->GetMarkupType(), kb->GetMarkupType());
    ASSERT_EQ(ka->GetNumberOfControlPoints(), kb->GetNumberOfControlPoints());
    for (int i = 0; i < ka->GetNumberOfControlPoints(); ++i)
    {
      double p[3], q[3];
      ka->GetNthControlPointPosition(i, p);
      kb->GetNthControlPointPosition(i, q);
      for (int k = 0; k < 3; ++k)
      {
        EXPECT_EQ(p[k], q[k]);
      }
      EXPECT_STREQ(ka->GetNthControlPointLabel(i), kb->GetNthControlPointLabel(i));
    }
  }
  if (auto* ta = vtkTubularTableNode::SafeDownCast(a))
  {
    vtkTable* x = ta->GetTable();
    vtkTable* y = vtkTubularTableNode::SafeDownCast(b)->GetTable();
    ASSERT_EQ(x->GetNumberOfColumns(), y->GetNumberOfColumns());
    ASSERT_EQ(x->GetNumberOfRows(), y->GetNumberOfRows());
    for (vtkIdType c = 0; c < x->GetNumberOfColumns(); ++c)
    {
      EXPECT_STREQ(x->GetColumnName(c), y->GetColumnName(c));
      EXPECT_EQ(x->GetColumn(c)->GetDataType(), y->GetColumn(c)->GetDataType());
      for (vtkIdType r = 0; r < x->GetNumberOfRows(); ++r)
      {
        EXPECT_EQ(x->GetValue(r, c).ToString(), y->GetValue(r, c).ToString());
        if (x->GetColumn(c)->GetDataType() == VTK_DOUBLE)
        {
          EXPECT_EQ(x->GetValue(r, c).ToDouble(), y->GetValue(r, c).ToDouble());
        }
      }
    }
  }
  if (auto* pa = vtkTubularParameterNode::SafeDownCast(a))
  {
    auto* pb = vtkTubularParameterNode::SafeDownCast(b);
    EXPECT_EQ(pa->GetParameterNames(), pb->GetParameterNames());
    for (const auto& name : pa->GetParameterNames())
    {
      EXPECT_STREQ(pa->GetParameter(name.c_str()), pb->GetParameter(name.c_str()));
    }
  }
}

std::string refusal(const std::string& folder)
{
  vtkNew<vtkTubularScene> scene;
  fillScene(scene);
  const int before = scene->GetNumberOfNodes();
  const std::string first = scene->GetNthNode(0)->GetID();
  const bool loaded = scene->Load(folder.c_str());
  EXPECT_FALSE(loaded);
  EXPECT_EQ(scene->GetNumberOfNodes(), before); // the scene is unchanged
  EXPECT_EQ(first, scene->GetNthNode(0)->GetID());
  return scene->GetErrorMessage();
}

void replaceInFile(const fs::path& path, const std::string& from, const std::string& to)
{
  std::string text = slurp(path);
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  std::ofstream(path, std::ios::binary) << text;
}

} // namespace

TEST(SceneStorage, EveryNodeTypeRoundTripsBitForBit)
{
  vtkNew<vtkTubularScene> original;
  fillScene(original);
  const std::string folder = scratch("roundtrip");
  ASSERT_TRUE(original->Save(folder.c_str())) << original->GetErrorMessage();
  EXPECT_TRUE(fs::is_regular_file(fs::path(folder) / kSceneFileName));
  vtkNew<vtkTubularScene> loaded;
  ASSERT_TRUE(loaded->Load(folder.c_str())) << loaded->GetErrorMessage();
  ASSERT_EQ(loaded->GetNumberOfNodes(), original->GetNumberOfNodes());
  for (int i = 0; i < original->GetNumberOfNodes(); ++i)
  {
    vtkTubularNode* a = original->GetNthNode(i);
    vtkTubularNode* b = loaded->GetNodeByID(a->GetID());
    ASSERT_NE(b, nullptr) << a->GetID();
    expectSameNode(a, b);
  }
  // New nodes get IDs that do not collide with loaded ones.
  vtkNew<vtkTubularModelNode> extra;
  loaded->AddNode(extra);
  EXPECT_EQ(loaded->GetNodeByID(extra->GetID()), extra.Get());
  int same = 0;
  for (int i = 0; i < loaded->GetNumberOfNodes(); ++i)
  {
    same += std::string(loaded->GetNthNode(i)->GetID()) == extra->GetID();
  }
  EXPECT_EQ(same, 1);
  fs::remove_all(folder);
}

TEST(SceneStorage, ASavedVolumeReadsTheSameThroughItk)
{
  // The scene's own NRRD writer and reader against ITK's reader: dimensions, values and
  // placement agree, so the files are what other NRRD readers (Slicer's) see too.
  vtkNew<vtkTubularScene> scene;
  fillScene(scene);
  const std::string folder = scratch("itk");
  fs::remove_all(folder);
  ASSERT_TRUE(scene->Save(folder.c_str())) << scene->GetErrorMessage();
  int volumes = 0;
  for (int n = 0; n < scene->GetNumberOfNodes(); ++n)
  {
    auto* volume = vtkTubularVolumeNode::SafeDownCast(scene->GetNthNode(n));
    if (!volume)
    {
      continue;
    }
    ++volumes;
    vtkNew<vtkMatrix4x4> saved, read;
    volume->GetIJKToRASMatrix(saved);
    vtkSmartPointer<vtkImageData> image =
        readImage((fs::path(folder) / (std::string(volume->GetID()) + ".nrrd")).string(), read);
    int a[3], b[3];
    volume->GetImageData()->GetDimensions(a);
    image->GetDimensions(b);
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_EQ(a[k], b[k]) << volume->GetID();
    }
    expectSameArray(volume->GetImageData()->GetPointData()->GetScalars(),
                    image->GetPointData()->GetScalars(), volume->GetID());
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        EXPECT_NEAR(saved->GetElement(r, c), read->GetElement(r, c), 1e-9) << volume->GetID();
      }
    }
  }
  EXPECT_EQ(volumes, 2);
  fs::remove_all(folder);
}

TEST(SceneStorage, RefusesBrokenScenesAndLeavesTheSceneAsItWas)
{
  vtkNew<vtkTubularScene> scene;
  fillScene(scene);
  const std::string folder = scratch("broken");
  ASSERT_TRUE(scene->Save(folder.c_str()));
  const fs::path sceneFile = fs::path(folder) / kSceneFileName;
  const std::string good = slurp(sceneFile);

  std::ofstream(sceneFile) << "<TubularScene version=\"1\"><Model id=";
  EXPECT_NE(refusal(folder).find("not a TubularShape scene file"), std::string::npos);

  std::ofstream(sceneFile) << good;
  replaceInFile(sceneFile, "version=\"1\"", "version=\"7\"");
  EXPECT_NE(refusal(folder).find("saved by a newer TubularShape (scene format 7)"),
            std::string::npos);

  std::ofstream(sceneFile) << good;
  const std::string modelFile = std::string(scene->GetNthNode(0)->GetID()) + ".vtp";
  fs::rename(fs::path(folder) / modelFile, fs::path(folder) / "moved.vtp");
  EXPECT_NE(refusal(folder).find("the data file '" + modelFile + "'"), std::string::npos);
  fs::rename(fs::path(folder) / "moved.vtp", fs::path(folder) / modelFile);

  std::ofstream(sceneFile) << good;
  replaceInFile(sceneFile, std::string("node=\"") + scene->GetNthNode(0)->GetID() + "\"",
                "node=\"vtkTubularModelNode99\"");
  EXPECT_NE(refusal(folder).find("refers to a missing node 'vtkTubularModelNode99'"),
            std::string::npos);

  for (const std::string& outside : {"../outside.vtp", "/etc/passwd", "sub/inner.vtp"})
  {
    std::ofstream(sceneFile) << good;
    replaceInFile(sceneFile, "file=\"" + modelFile + "\"", "file=\"" + outside + "\"");
    EXPECT_NE(refusal(folder).find("not inside the scene folder; refused"), std::string::npos)
        << outside;
  }
  // Loading never writes: the folder's data files are as saved.
  std::ofstream(sceneFile) << good;
  vtkNew<vtkTubularScene> again;
  EXPECT_TRUE(again->Load(folder.c_str())) << again->GetErrorMessage();
  fs::remove_all(folder);
}

TEST(SceneStorage, AFailedSaveLeavesThePreviousSceneIntact)
{
  vtkNew<vtkTubularScene> scene;
  fillScene(scene);
  const std::string folder = scratch("atomic");
  ASSERT_TRUE(scene->Save(folder.c_str()));
  const std::string before = slurp(fs::path(folder) / kSceneFileName);
  vtkNew<vtkTubularModelNode> empty; // a model without a surface cannot be saved
  empty->SetName("empty");
  scene->AddNode(empty);
  EXPECT_FALSE(scene->Save(folder.c_str()));
  EXPECT_NE(std::string(scene->GetErrorMessage()).find("has no surface to save"),
            std::string::npos);
  EXPECT_EQ(slurp(fs::path(folder) / kSceneFileName), before);
  for (const auto& entry : fs::directory_iterator(fs::path(folder).parent_path()))
  {
    EXPECT_EQ(entry.path().string().find(folder + ".partial"), std::string::npos) << entry.path();
  }
  fs::remove_all(folder);
}

TEST(SceneStorage, ASaveNeverReplacesAFolderOrFileOfTheUsers)
{
  vtkNew<vtkTubularScene> scene;
  fillScene(scene);
  const fs::path work = scratch("mydata");
  fs::remove_all(work);
  fs::create_directories(work / "sub");
  std::ofstream(work / "thesis.tex") << "work";
  EXPECT_FALSE(scene->Save(work.c_str()));
  EXPECT_NE(std::string(scene->GetErrorMessage()).find("is not a scene folder"), std::string::npos)
      << scene->GetErrorMessage();
  EXPECT_EQ(slurp(work / "thesis.tex"), "work");
  EXPECT_TRUE(fs::is_directory(work / "sub"));
  EXPECT_FALSE(fs::exists(work / kSceneFileName));

  const fs::path file = scratch("notes.txt");
  std::ofstream(file) << "notes";
  EXPECT_FALSE(scene->Save(file.c_str()));
  EXPECT_NE(std::string(scene->GetErrorMessage()).find("is not a folder"), std::string::npos)
      << scene->GetErrorMessage();
  EXPECT_EQ(slurp(file), "notes");

  // An empty folder and a scene folder are fair game.
  const fs::path empty = scratch("empty-folder");
  fs::remove_all(empty);
  fs::create_directories(empty);
  EXPECT_TRUE(scene->Save(empty.c_str())) << scene->GetErrorMessage();
  EXPECT_TRUE(scene->Save(empty.c_str())) << scene->GetErrorMessage();
  fs::remove_all(work);
  fs::remove_all(empty);
  fs::remove(file);
}

TEST(SceneStorage, ASaveKilledBetweenItsRenamesIsRepairedByTheNextLoadOrSave)
{
  for (const bool repairByLoading : {true, false})
  {
    vtkNew<vtkTubularScene> scene;
    fillScene(scene);
    const fs::path folder = scratch(repairByLoading ? "killed-load" : "killed-save");
    fs::remove_all(folder);
    ASSERT_TRUE(scene->Save(folder.c_str()));
    const std::string saved = slurp(folder / kSceneFileName);
    // A second save, killed where the old folder has been moved aside and the new one is not
    // yet in place.
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0)
    {
      tubular::detail::setAfterFirstSceneRenameHook([] { ::raise(SIGKILL); });
      scene->Save(folder.c_str());
      _exit(0);
    }
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
    ASSERT_FALSE(fs::exists(folder)) << "the kill did not come between the renames";
    vtkNew<vtkTubularScene> again;
    if (repairByLoading)
    {
      EXPECT_TRUE(again->Load(folder.c_str())) << again->GetErrorMessage();
      EXPECT_EQ(again->GetNumberOfNodes(), scene->GetNumberOfNodes());
    }
    else
    {
      EXPECT_TRUE(scene->Save(folder.c_str())) << scene->GetErrorMessage();
    }
    EXPECT_EQ(slurp(folder / kSceneFileName), saved);
    for (const auto& entry : fs::directory_iterator(folder.parent_path()))
    {
      const std::string name = entry.path().filename().string();
      EXPECT_NE(name.rfind(folder.filename().string() + ".", 0), 0u) << "left behind: " << name;
    }
    fs::remove_all(folder);
  }
}

TEST(SceneStorage, LoadingRefusesALinkOutOfTheFolderAndMalformedDataWithoutAborting)
{
  vtkNew<vtkTubularScene> scene;
  fillScene(scene);
  const std::string folder = scratch("hostile");
  fs::remove_all(folder);
  ASSERT_TRUE(scene->Save(folder.c_str()));
  const std::string modelFile = std::string(scene->GetNthNode(0)->GetID()) + ".vtp";
  const fs::path outside = scratch("outside.vtp");
  fs::copy_file(fs::path(folder) / modelFile, outside, fs::copy_options::overwrite_existing);
  fs::remove(fs::path(folder) / modelFile);
  fs::create_symlink(outside, fs::path(folder) / modelFile);
  EXPECT_NE(refusal(folder).find("a link to a file outside the scene folder"), std::string::npos)
      << refusal(folder);
  fs::remove(fs::path(folder) / modelFile);
  fs::copy_file(outside, fs::path(folder) / modelFile);

  const fs::path sceneFile = fs::path(folder) / kSceneFileName;
  const std::string good = slurp(sceneFile);
  const std::string longName(300, 'm');
  replaceInFile(sceneFile, "file=\"" + modelFile + "\"", "file=\"" + longName + ".vtp\"");
  EXPECT_NE(refusal(folder).find("is missing"), std::string::npos) << refusal(folder);
  std::ofstream(sceneFile) << good;
  EXPECT_FALSE(refusal(std::string(300, 'x')).empty());
  fs::remove_all(folder);
  fs::remove(outside);
}

TEST(SceneStorage, EveryNodeWriterThatFailsHalfWayKeepsThePreviousFile)
{
  vtkNew<vtkTubularScene> scene;
  fillScene(scene);
  const fs::path folder = scratch("halfway-writers");
  fs::remove_all(folder);
  fs::create_directories(folder);
  // Grown so that a 64-byte size limit cuts each of them short.
  auto* curve = vtkTubularMarkupsNode::SafeDownCast(scene->GetNodeByID("vtkTubularMarkupsNode1"));
  ASSERT_NE(curve, nullptr);
  for (int i = 0; i < 50; ++i)
  {
    curve->AddControlPoint(i, 2.0 * i, 3.0 * i);
  }
  size_t files = 0;
  for (int n = 0; n < scene->GetNumberOfNodes(); ++n)
  {
    vtkTubularNode* node = scene->GetNthNode(n);
    const std::string extension = storageExtension(node);
    if (extension.empty())
    {
      continue;
    }
    ++files;
    const std::string path = (folder / (std::string(node->GetID()) + extension)).string();
    test::writeFileBytes(path, "the previous content");
    EXPECT_EQ(test::writeUnderSizeLimit(64, [&] { writeNodeData(node, path); }),
              test::LimitedWrite::FailedWithCause)
        << node->GetID();
    EXPECT_EQ(slurp(path), "the previous content") << node->GetID();
  }
  EXPECT_EQ(test::folderEntries(folder.string()).size(), files) << "a temporary file was left";
  fs::remove_all(folder);
}

TEST(Markups, ReadsSlicerStyleFilesInBothCoordinateSystems)
{
  const std::string json = scratch("slicer.mrk.json");
  std::ofstream(json) << R"({
    "@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#",
    "markups": [{"type": "Fiducial", "coordinateSystem": "LPS", "coordinateUnits": "mm", "locked": false,
      "labelFormat": "%N-%d",
      "controlPoints": [
        {"id": "1", "label": "F-1", "description": "", "associatedNodeID": "", "position": [10.0, -5.0, 20.0],
         "orientation": [-1.0, -0.0, -0.0, -0.0, -1.0, -0.0, 0.0, 0.0, 1.0], "selected": true, "locked": false,
         "visibility": true, "positionStatus": "defined"},
        {"id": "2", "label": "F-2", "position": [12.5, 3.0, 18.0], "positionStatus": "defined"}],
      "measurements": [], "display": {"visibility": true, "opacity": 1.0, "color": [0.4, 1.0, 1.0]}}]})";
  vtkSmartPointer<vtkTubularMarkupsNode> lps = readMarkups(json);
  ASSERT_EQ(lps->GetNumberOfControlPoints(), 2);
  double p[3];
  lps->GetNthControlPointPosition(0, p);
  EXPECT_DOUBLE_EQ(p[0], -10.0);
  EXPECT_DOUBLE_EQ(p[1], 5.0);
  EXPECT_DOUBLE_EQ(p[2], 20.0);
  EXPECT_STREQ(lps->GetNthControlPointLabel(1), "F-2");

  const std::string ras = scratch("ras.mrk.json");
  std::ofstream(ras)
      << R"({"@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.0.json#",
    "markups": [{"type": "Curve", "coordinateSystem": "RAS", "controlPoints": [{"position": [1, 2, 3]}]}]})";
  vtkSmartPointer<vtkTubularMarkupsNode> curve = readMarkups(ras);
  curve->GetNthControlPointPosition(0, p);
  EXPECT_EQ(std::string(curve->GetMarkupType()), "Curve");
  EXPECT_DOUBLE_EQ(p[0], 1.0);
  EXPECT_DOUBLE_EQ(p[1], 2.0);

  const std::string fcsv = scratch("legacy.fcsv");
  std::ofstream(fcsv)
      << "# Markups fiducial file version = 4.13\n# CoordinateSystem = LPS\n"
         "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n"
         "0,1.5,-2,30,0,0,0,1,1,1,0,F-1,,\n1,-3,4,5,0,0,0,1,1,1,0,F-2,,\n";
  vtkSmartPointer<vtkTubularMarkupsNode> legacy = readMarkups(fcsv);
  ASSERT_EQ(legacy->GetNumberOfControlPoints(), 2);
  legacy->GetNthControlPointPosition(0, p);
  EXPECT_DOUBLE_EQ(p[0], -1.5);
  EXPECT_DOUBLE_EQ(p[1], 2.0);
  EXPECT_DOUBLE_EQ(p[2], 30.0);
  EXPECT_STREQ(legacy->GetNthControlPointLabel(1), "F-2");
  const std::string oldRas = scratch("old.fcsv");
  std::ofstream(oldRas) << "# Markups fiducial file version = 4.6\n# CoordinateSystem = "
                           "0\n0,1.5,-2,30,0,0,0,1,1,1,0,F-1,,\n";
  readMarkups(oldRas)->GetNthControlPointPosition(0, p);
  EXPECT_DOUBLE_EQ(p[0], 1.5);

  const std::string bad = scratch("bad.mrk.json");
  std::ofstream(bad) << R"({"markups": []})";
  EXPECT_THROW(readMarkups(bad), InvalidInputError);
  for (const auto& path : {json, ras, fcsv, oldRas, bad})
  {
    std::remove(path.c_str());
  }
}
