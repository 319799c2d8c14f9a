#include "CLI/CliModule.h"
#include "Core/Errors.h"
#include "IO/MeshConversion.h"
#include "Parameterization/CylindricalMap.h"
#include "Phantoms/TubePhantoms.h"
#include "Rendering/ParameterizationDisplay.h"
#include "Rendering/SurfaceRenderer.h"
#include "Scene/ArrayNames.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkPNGReader.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unistd.h>

using namespace tubular;

namespace
{

const char* kXml = R"(<?xml version="1.0"?>
<executable>
  <title>Example</title>
  <version>1.2</version>
  <parameters>
    <label>IO</label>
    <geometry><name>input</name><channel>input</channel><index>0</index></geometry>
    <double><name>sigma</name><longflag>sigma</longflag><flag>s</flag><default>1.5</default></double>
    <boolean><name>verbose</name><longflag>verbose</longflag><default>false</default></boolean>
    <string-enumeration><name>mode</name><longflag>mode</longflag><default>fast</default>
      <element>fast</element><element>exact</element></string-enumeration>
    <point multiple="true"><name>seed</name><longflag>seed</longflag></point>
    <double><name>result</name><channel>output</channel><default>0</default></double>
  </parameters>
</executable>)";

bool parse(cli::CliModule& module, std::vector<const char*> args, std::string& out,
           std::string& err, int& code)
{
  args.insert(args.begin(), "example");
  std::ostringstream o, e;
  const bool run = module.parse(static_cast<int>(args.size()), args.data(), o, e, code);
  out = o.str();
  err = e.str();
  return run;
}

} // namespace

TEST(CliModule, ParsesFlagsPositionalsAndDefaultsFromTheXml)
{
  cli::CliModule module(kXml);
  std::string out, err;
  int code = -1;
  ASSERT_TRUE(parse(module,
                    {"in.vtp", "-s", "2.5", "--verbose", "--seed", "1,2,3", "--seed", "4,5,6"}, out,
                    err, code));
  EXPECT_EQ(module.text("input"), "in.vtp");
  EXPECT_DOUBLE_EQ(module.number("sigma"), 2.5);
  EXPECT_TRUE(module.boolean("verbose"));
  EXPECT_EQ(module.text("mode"), "fast");
  ASSERT_EQ(module.points("seed").size(), 2u);
  EXPECT_DOUBLE_EQ(module.points("seed")[1][2], 6.0);
  EXPECT_TRUE(module.parameter("result").isReturnParameter());
}

TEST(CliModule, RefusesWhatTheXmlDoesNotDescribe)
{
  cli::CliModule module(kXml);
  std::string out, err;
  int code = 0;
  EXPECT_FALSE(parse(module, {"in.vtp", "--unknown", "1"}, out, err, code));
  EXPECT_NE(code, 0);
  EXPECT_NE(err.find("unknown option '--unknown'"), std::string::npos);
  EXPECT_FALSE(parse(module, {"in.vtp", "--sigma", "abc"}, out, err, code));
  EXPECT_NE(err.find("expects a number"), std::string::npos);
  EXPECT_FALSE(parse(module, {"in.vtp", "--mode", "slow"}, out, err, code));
  EXPECT_NE(err.find("expects one of fast, exact"), std::string::npos);
  EXPECT_FALSE(parse(module, {}, out, err, code));
  EXPECT_NE(err.find("missing argument <input>"), std::string::npos);
  EXPECT_FALSE(parse(module, {"in.vtp", "--seed", "1,2"}, out, err, code));
}

TEST(CliModule, PrintsItsXmlAndWritesReturnParameters)
{
  cli::CliModule module(kXml);
  std::string out, err;
  int code = -1;
  EXPECT_FALSE(parse(module, {"--xml"}, out, err, code));
  EXPECT_EQ(code, 0);
  EXPECT_EQ(out, kXml);
  const std::string file = ::testing::TempDir() + "tubular-return-" + std::to_string(::getpid());
  ASSERT_TRUE(parse(module, {"in.vtp", "--returnparameterfile", file.c_str()}, out, err, code));
  EXPECT_EQ(module.returnParameterFile(), file);
  cli::CliModule::writeReturnParameters({{"result", "3.25"}}, module.returnParameterFile());
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "result = 3.25");
  std::remove(file.c_str());
}

TEST(SlicerProgress, ReportsNonDecreasingFractionsBetweenStartAndEnd)
{
  std::ostringstream out;
  {
    cli::SlicerProgress progress(out, "Example", "working");
    progress.report(0.2, "one");
    progress.report(0.1, "two"); // never goes back
    progress.report(0.7);
  }
  const std::string text = out.str();
  EXPECT_EQ(text.find("<filter-start>"), 0u);
  EXPECT_NE(text.find("<filter-progress>0.2000</filter-progress>"), std::string::npos);
  EXPECT_EQ(text.find("<filter-progress>0.1000</filter-progress>"), std::string::npos);
  EXPECT_NE(text.find("<filter-end>"), std::string::npos);
}

TEST(Scene, GivesUniqueIdsAndTellsObserversOncePerChange)
{
  vtkNew<vtkTubularScene> scene;
  int added = 0, removed = 0;
  vtkNew<vtkCallbackCommand> counter;
  counter->SetClientData(&added);
  counter->SetCallback(
      [](vtkObject*, unsigned long event, void* client, void*)
      {
        if (event == vtkTubularScene::NodeAddedEvent)
        {
          ++*static_cast<int*>(client);
        }
      });
  vtkNew<vtkCallbackCommand> remover;
  remover->SetClientData(&removed);
  remover->SetCallback([](vtkObject*, unsigned long, void* client, void*)
                       { ++*static_cast<int*>(client); });
  scene->AddObserver(vtkTubularScene::NodeAddedEvent, counter);
  scene->AddObserver(vtkTubularScene::NodeRemovedEvent, remover);
  vtkNew<vtkTubularModelNode> a, b;
  vtkNew<vtkTubularParameterNode> p;
  scene->AddNode(a);
  scene->AddNode(b);
  scene->AddNode(p);
  EXPECT_EQ(added, 3);
  EXPECT_STRNE(a->GetID(), b->GetID());
  EXPECT_EQ(scene->GetNodeByID(b->GetID()), b.Get());
  b->SetNodeReferenceID("source", a->GetID());
  EXPECT_EQ(b->GetNodeReference("source"), a.Get());

  int modified = 0;
  vtkNew<vtkCallbackCommand> modifiedCounter;
  modifiedCounter->SetClientData(&modified);
  modifiedCounter->SetCallback([](vtkObject*, unsigned long, void* client, void*)
                               { ++*static_cast<int*>(client); });
  p->AddObserver(vtkCommand::ModifiedEvent, modifiedCounter);
  p->SetParameter("Method", "conformal");
  p->SetParameter("Method", "conformal"); // no change, no event
  EXPECT_EQ(modified, 1);

  scene->RemoveNode(a);
  EXPECT_EQ(removed, 1);
  EXPECT_EQ(b->GetNodeReferenceID("source"), nullptr);
  EXPECT_EQ(scene->GetNumberOfNodes(), 2);
}

TEST(ParameterizationDisplay, DuplicatesSeamVerticesSoTextureCoordinatesAreContinuous)
{
  const TriangleMesh mesh = phantoms::openCylinder(1.0, 3.0, 16, 6);
  vtkSmartPointer<vtkPolyData> surface = toPolyData(mesh);
  vtkNew<vtkDoubleArray> uv;
  uv->SetName(arrays::CylindricalCoordinates);
  uv->SetNumberOfComponents(2);
  for (int v = 0; v < mesh.vertexCount(); ++v)
  {
    uv->InsertNextTuple2(wrapAngle(std::atan2(mesh.V(v, 1), mesh.V(v, 0))), mesh.V(v, 2));
  }
  surface->GetPointData()->AddArray(uv);
  vtkSmartPointer<vtkPolyData> display = texturedDisplayCopy(surface);
  EXPECT_GT(display->GetNumberOfPoints(), surface->GetNumberOfPoints());
  EXPECT_LE(display->GetNumberOfPoints(), surface->GetNumberOfPoints() + 6);
  vtkDataArray* tcoords = display->GetPointData()->GetTCoords();
  ASSERT_NE(tcoords, nullptr);
  const vtkIdType* ids = nullptr;
  vtkIdType size = 0;
  vtkCellArray* polys = display->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(size, ids);)
  {
    double low = 10.0, high = -10.0;
    for (int k = 0; k < 3; ++k)
    {
      low = std::min(low, tcoords->GetComponent(ids[k], 0));
      high = std::max(high, tcoords->GetComponent(ids[k], 0));
    }
    EXPECT_LT(high - low, 0.25); // no triangle spans the whole texture
  }
  EXPECT_THROW(texturedDisplayCopy(toPolyData(mesh)), InvalidInputError);
}

TEST(ParameterizationDisplay, TextureHasLinesOfBothColours)
{
  vtkSmartPointer<vtkImageData> texture = isoLineTexture(8, 256);
  const auto* p = static_cast<unsigned char*>(texture->GetScalarPointer(0, 100, 0));
  EXPECT_GT(p[2], p[0]); // a blue line at x = 0
  const auto* q = static_cast<unsigned char*>(texture->GetScalarPointer(100, 0, 0));
  EXPECT_GT(q[0], q[2]); // a red line at y = 0
  const auto* r = static_cast<unsigned char*>(texture->GetScalarPointer(16, 16, 0));
  EXPECT_GT(r[0] + r[1] + r[2], 600); // background between lines
}

TEST(SurfaceRenderer, RendersANonBlankFigureWithIsoLines)
{
  if (!std::getenv("DISPLAY"))
  {
    GTEST_SKIP() << "no X display (run under xvfb-run)";
  }
  const TriangleMesh mesh = phantoms::openCylinder(5.0, 20.0, 48, 40);
  vtkSmartPointer<vtkPolyData> surface = toPolyData(mesh);
  vtkNew<vtkDoubleArray> uv;
  uv->SetName(arrays::CylindricalCoordinates);
  uv->SetNumberOfComponents(2);
  for (int v = 0; v < mesh.vertexCount(); ++v)
  {
    uv->InsertNextTuple2(wrapAngle(std::atan2(mesh.V(v, 1), mesh.V(v, 0))), mesh.V(v, 2) / 5.0);
  }
  surface->GetPointData()->AddArray(uv);
  SurfacePanel panel;
  panel.surface = texturedDisplayCopy(surface);
  panel.isoLines = true;
  panel.title = "cylinder";
  const std::string path =
      ::testing::TempDir() + "tubular-render-" + std::to_string(::getpid()) + ".png";
  renderSurfacePanels({panel}, 400, 300, path);
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  EXPECT_EQ(dims[0], 400);
  EXPECT_EQ(dims[1], 300);
  int surfacePixels = 0, bluish = 0, reddish = 0;
  for (int y = 0; y < dims[1]; ++y)
  {
    for (int x = 0; x < dims[0]; ++x)
    {
      const auto* p = static_cast<unsigned char*>(image->GetScalarPointer(x, y, 0));
      if (p[0] < 250 || p[1] < 250 || p[2] < 250)
      {
        ++surfacePixels;
      }
      bluish += p[2] > p[0] + 40;
      reddish += p[0] > p[2] + 40;
    }
  }
  EXPECT_GT(surfacePixels, 400 * 300 / 10);
  EXPECT_GT(bluish, 100);
  EXPECT_GT(reddish, 100);
  std::remove(path.c_str());
}
