#include "IO/MeshConversion.h"
#include "Phantoms/DefectPhantoms.h"
#include "Phantoms/TubePhantoms.h"
#include "Scene/ArrayNames.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"
#include "vtkCylParamLogic.h"

#include <vtkCallbackCommand.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace tubular;

namespace
{

struct Fixture
{
  vtkNew<vtkTubularScene> scene;
  vtkNew<vtkTubularModelNode> input, output, display;
  vtkNew<vtkTubularParameterNode> parameters;
  vtkNew<vtkCylParamLogic> logic;

  explicit Fixture(const TriangleMesh& mesh)
  {
    input->SetName("phantom");
    input->SetAndObservePolyData(toPolyData(mesh));
    for (vtkTubularNode* node :
         {static_cast<vtkTubularNode*>(input.Get()), static_cast<vtkTubularNode*>(output.Get()),
          static_cast<vtkTubularNode*>(display.Get()),
          static_cast<vtkTubularNode*>(parameters.Get())})
    {
      scene->AddNode(node);
    }
    logic->SetDefaultParameters(parameters);
  }
};

double fieldValue(vtkPolyData* polyData, const char* name)
{
  vtkDataArray* array = polyData->GetFieldData()->GetArray(name);
  return array ? array->GetComponent(0, 0) : std::nan("");
}

} // namespace

TEST(CylParamLogic, WritesCoordinatesLengthAndDistortionsOnTheOutputNode)
{
  const double radius = 2.0, length = 12.0;
  Fixture f(phantoms::openCylinder(radius, length, 48, 60));
  ASSERT_TRUE(f.logic->Parameterize(f.input, f.parameters, f.output, f.display))
      << f.logic->GetErrorMessage();
  vtkPolyData* out = f.output->GetPolyData();
  vtkDataArray* uv = out->GetPointData()->GetArray(arrays::CylindricalCoordinates);
  ASSERT_NE(uv, nullptr);
  EXPECT_EQ(uv->GetNumberOfComponents(), 2);
  EXPECT_EQ(uv->GetNumberOfTuples(), out->GetNumberOfPoints());
  EXPECT_NE(out->GetPointData()->GetArray(arrays::InputVertexId), nullptr);
  for (const char* name : {arrays::DistortionDirichlet, arrays::DistortionStretch,
                           arrays::DistortionArea, arrays::DistortionAngle})
  {
    vtkDataArray* perCell = out->GetCellData()->GetArray(name);
    ASSERT_NE(perCell, nullptr) << name;
    EXPECT_EQ(perCell->GetNumberOfTuples(), out->GetNumberOfPolys());
    EXPECT_NEAR(fieldValue(out, name), 1.0, 0.01) << name;
  }
  // A circular cylinder maps onto a cylinder of length L / r.
  EXPECT_NEAR(fieldValue(out, arrays::CylinderLength), length / radius, 0.01 * length / radius);
  EXPECT_DOUBLE_EQ(f.logic->GetCylinderLength(), fieldValue(out, arrays::CylinderLength));
  auto* method = vtkStringArray::SafeDownCast(
      out->GetFieldData()->GetAbstractArray(arrays::ParameterizationMethod));
  ASSERT_NE(method, nullptr);
  EXPECT_EQ(method->GetValue(0), "stretch"); // the default method
  EXPECT_EQ(f.logic->GetNumberOfFlippedTriangles(), 0);
  EXPECT_STREQ(f.output->GetNodeReferenceID("CylParam.Input"), f.input->GetID());
  EXPECT_NE(f.display->GetPolyData()->GetPointData()->GetTCoords(), nullptr);
}

TEST(CylParamLogic, ReportsProgressFromZeroToOneWithoutGoingBack)
{
  Fixture f(phantoms::curvedVessel(3.0, 30.0, 32, 80));
  std::vector<double> values;
  vtkNew<vtkCallbackCommand> listener;
  listener->SetClientData(&values);
  listener->SetCallback(
      [](vtkObject*, unsigned long, void* client, void* data)
      { static_cast<std::vector<double>*>(client)->push_back(*static_cast<double*>(data)); });
  f.logic->AddObserver(vtkCommand::ProgressEvent, listener);
  ASSERT_TRUE(f.logic->Parameterize(f.input, f.parameters, f.output));
  ASSERT_GE(values.size(), 3u);
  EXPECT_DOUBLE_EQ(values.back(), 1.0);
  for (size_t i = 1; i < values.size(); ++i)
  {
    EXPECT_GE(values[i], values[i - 1]);
    EXPECT_GE(values[i], 0.0);
    EXPECT_LE(values[i], 1.0);
  }
}

TEST(CylParamLogic, RefusesBadInputAndLeavesTheOutputUntouched)
{
  Fixture f(phantoms::cylinderWithSideHole());
  // The outputs hold an earlier result, which the refused run must leave as it is.
  vtkSmartPointer<vtkPolyData> earlier = toPolyData(phantoms::openCylinder(1.0, 1.0, 8, 3));
  vtkSmartPointer<vtkPolyData> earlierDisplay = toPolyData(phantoms::openCylinder(2.0, 1.0, 8, 3));
  f.output->SetAndObservePolyData(earlier);
  f.output->SetAttribute("CylParam.Method", "conformal");
  f.display->SetAndObservePolyData(earlierDisplay);
  const vtkMTimeType outputTime = f.output->GetMTime(), dataTime = earlier->GetMTime(),
                     displayTime = earlierDisplay->GetMTime();
  EXPECT_FALSE(f.logic->Parameterize(f.input, f.parameters, f.output, f.display));
  EXPECT_EQ(f.output->GetPolyData(), earlier.Get());
  EXPECT_EQ(f.display->GetPolyData(), earlierDisplay.Get());
  EXPECT_EQ(f.output->GetMTime(), outputTime);
  EXPECT_EQ(earlier->GetMTime(), dataTime);
  EXPECT_EQ(earlierDisplay->GetMTime(), displayTime);
  EXPECT_STREQ(f.output->GetAttribute("CylParam.Method"), "conformal");
  EXPECT_STREQ(
      f.logic->GetErrorMessage(),
      "CylParam: input 'phantom': 3 boundary loops (16, 16, 6 edges); a tube has exactly 2");

  Fixture closed(phantoms::boneLikeSurface(100.0, 3000));
  EXPECT_FALSE(closed.logic->Parameterize(closed.input, closed.parameters, closed.output));
  EXPECT_NE(std::string(closed.logic->GetErrorMessage()).find("--openEnds"), std::string::npos);
  closed.parameters->SetParameter(vtkCylParamLogic::OpenEndsParameter, "true");
  EXPECT_TRUE(closed.logic->Parameterize(closed.input, closed.parameters, closed.output))
      << closed.logic->GetErrorMessage();

  Fixture badMethod(phantoms::openCylinder(1.0, 3.0, 12, 6));
  badMethod.parameters->SetParameter(vtkCylParamLogic::MethodParameter, "magic");
  EXPECT_FALSE(
      badMethod.logic->Parameterize(badMethod.input, badMethod.parameters, badMethod.output));
  EXPECT_NE(std::string(badMethod.logic->GetErrorMessage())
                .find("unknown parameterization method 'magic'"),
            std::string::npos);
}

TEST(CylParamLogic, PinsFromTheParameterNodeLandWhereAsked)
{
  Fixture f(phantoms::curvedVessel(3.0, 30.0, 32, 80));
  f.parameters->SetParameter(vtkCylParamLogic::MethodParameter, "conformal");
  f.parameters->SetParameter(vtkCylParamLogic::PinsParameter, "1000,1.5,4.0;1500,4.0,6.5");
  // Pins held far from where the free map puts them fold the map around them (15 triangles
  // here); this test is about where the pins land, so the folds are allowed.
  f.parameters->SetParameter(vtkCylParamLogic::AllowFlippedTrianglesParameter, "true");
  ASSERT_TRUE(f.logic->Parameterize(f.input, f.parameters, f.output)) << f.logic->GetErrorMessage();
  vtkPolyData* out = f.output->GetPolyData();
  vtkDataArray* uv = out->GetPointData()->GetArray(arrays::CylindricalCoordinates);
  vtkDataArray* ids = out->GetPointData()->GetArray(arrays::InputVertexId);
  int found = 0;
  for (vtkIdType v = 0; v < out->GetNumberOfPoints(); ++v)
  {
    const auto id = static_cast<int>(ids->GetComponent(v, 0));
    if (id == 1000 || id == 1500)
    {
      EXPECT_NEAR(uv->GetComponent(v, 0), id == 1000 ? 1.5 : 4.0, 1e-9);
      EXPECT_NEAR(uv->GetComponent(v, 1), id == 1000 ? 4.0 : 6.5, 1e-9);
      ++found;
    }
  }
  EXPECT_EQ(found, 2);
}

TEST(CylParamLogic, AMapThatReversesTrianglesIsAFailureUnlessAllowed)
{
  Fixture f(phantoms::curvedVessel(3.0, 30.0, 32, 80));
  f.parameters->SetParameter(vtkCylParamLogic::MethodParameter, "conformal");
  f.parameters->SetParameter(vtkCylParamLogic::PinsParameter, "1000,1.5,4.0;1500,4.0,6.5");
  EXPECT_FALSE(f.logic->Parameterize(f.input, f.parameters, f.output));
  EXPECT_NE(std::string(f.logic->GetErrorMessage()).find("the conformal map reverses 15 triangles"),
            std::string::npos)
      << f.logic->GetErrorMessage();
  EXPECT_EQ(f.output->GetPolyData(), nullptr);
  f.parameters->SetParameter(vtkCylParamLogic::AllowFlippedTrianglesParameter, "true");
  ASSERT_TRUE(f.logic->Parameterize(f.input, f.parameters, f.output));
  EXPECT_EQ(f.logic->GetNumberOfFlippedTriangles(), 15);
}

TEST(CylParamLogic, PinsNeedTheConformalMethod)
{
  Fixture f(phantoms::curvedVessel(3.0, 30.0, 32, 80));
  f.parameters->SetParameter(vtkCylParamLogic::PinsParameter, "1000,1.5,4.0");
  EXPECT_FALSE(f.logic->Parameterize(f.input, f.parameters, f.output));
  EXPECT_NE(std::string(f.logic->GetErrorMessage()).find("conformal method only"),
            std::string::npos);
}

TEST(CylParamLogic, HakerMethodIsOffered)
{
  Fixture f(phantoms::curvedVessel(3.0, 30.0, 32, 80));
  f.parameters->SetParameter(vtkCylParamLogic::MethodParameter, "haker");
  ASSERT_TRUE(f.logic->Parameterize(f.input, f.parameters, f.output)) << f.logic->GetErrorMessage();
  EXPECT_EQ(f.logic->GetNumberOfFlippedTriangles(), 0);
  EXPECT_STREQ(f.output->GetAttribute("CylParam.Method"), "haker");
}
