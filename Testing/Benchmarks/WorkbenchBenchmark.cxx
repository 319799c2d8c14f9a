// TubularWorkbench's interactive speed: start to first frame (the executable as a user starts
// it), rotation of a 1.3 M-triangle colon through its level-of-detail proxy against the full mesh
// in the same process, and a flat-view click to the moved 3D camera against the navigation query
// alone. Targets: first frame <= 2 s, rotation >= 20 frames/s, click -> camera <= 100 ms (the
// frame not counted). Needs a display (xvfb-run).

#include "MainWindow.h"
#include "Views.h"

#include "IO/MeshConversion.h"
#include "Phantoms/TubePhantoms.h"
#include "Rendering/DisplayCheck.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QProcess>
#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkCamera.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

namespace wb = tubular::workbench;

namespace
{
double seconds(const QElapsedTimer& clock)
{
  return clock.nsecsElapsed() * 1e-9;
}

double median(std::vector<double> values)
{
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[values.size() / 2];
}

double framesPerSecond(wb::ThreeDView* view, int frames)
{
  vtkCamera* camera = view->camera();
  view->renderWindow()->Render();
  QElapsedTimer clock;
  clock.start();
  for (int i = 0; i < frames; ++i)
  {
    camera->Azimuth(360.0 / frames);
    view->renderer()->ResetCameraClippingRange();
    view->renderWindow()->Render();
  }
  return frames / seconds(clock);
}
} // namespace

int main(int argc, char** argv)
{
  const std::string reason = tubular::renderingUnavailableReason();
  if (!reason.empty())
  {
    std::fprintf(stderr, "WorkbenchBenchmark: %s\n",
                 tubular::renderingHint(reason, tubular::currentCommandLine()).c_str());
    return 1;
  }
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication application(argc, argv);
  const QString bin = QCoreApplication::applicationDirPath();

  // 1. Start to first frame, as a user starts the application (with its Python console).
  std::vector<double> starts, internal;
  for (int run = 0; run < 3; ++run)
  {
    QProcess process;
    QElapsedTimer clock;
    clock.start();
    process.start(bin + "/TubularWorkbench", {"--testing", "--exit-after-startup"});
    double seen = -1.0;
    QByteArray output;
    while (process.state() != QProcess::NotRunning || process.bytesAvailable())
    {
      process.waitForReadyRead(20);
      output += process.readAllStandardOutput();
      if (seen < 0 && output.contains("first frame after"))
      {
        seen = seconds(clock);
      }
      if (process.state() == QProcess::NotRunning && !process.bytesAvailable())
      {
        break;
      }
    }
    process.waitForFinished();
    const int at = output.indexOf("first frame after ");
    internal.push_back(at >= 0 ? output.mid(at + 18).split(' ').value(0).toDouble() : -1.0);
    starts.push_back(seen);
  }
  std::printf("Start to first frame: %.2f s median of 3 (process start to the frame; the "
              "application's own clock says %.2f s); target 2 s\n",
              median(starts), median(internal));

  // 2. A 1.3 M-triangle colon in the 3D view.
  wb::Options options;
  options.modulesPath = QDir(bin + "/../lib/TubularShape/qt-loadable-modules").absolutePath();
  options.cliPath = QDir(bin + "/../lib/TubularShape/no-cli-modules").absolutePath();
  options.testing = true;
  options.noPython = true;
  wb::MainWindow window(options);
  window.resize(1600, 1000);
  window.show();
  QApplication::processEvents();
  QElapsedTimer clock;
  clock.start();
  tubular::phantoms::ColonSpec spec;
  spec.vertexCount = 650000;
  const tubular::phantoms::ColonPhantom colon = tubular::phantoms::colonPhantom(spec);
  vtkNew<vtkTubularModelNode> node;
  node->SetName("colon");
  node->SetAndObservePolyData(tubular::toPolyData(colon.mesh));
  const double makeSeconds = seconds(clock);
  clock.restart();
  window.scene()->AddNode(node);
  QApplication::processEvents();
  window.frameModel(node);
  const double displaySeconds = seconds(clock);
  const long long triangles = node->GetPolyData()->GetNumberOfPolys();
  std::printf("Colon: %lld triangles (phantom %.2f s); shown with its proxy built in %.2f s\n",
              triangles, makeSeconds, displaySeconds);

  wb::ThreeDView* view = window.threeDView();
  std::printf("3D view: %d multisamples, default surface format %d samples\n",
              view->renderWindow()->GetMultiSamples(), QSurfaceFormat::defaultFormat().samples());
  const double still = framesPerSecond(view, 10);
  view->startInteraction();
  const double moving = framesPerSecond(view, 60);
  view->endInteraction();
  std::printf("Rotation while interacting (proxy of %lld triangles): %.1f frames/s; the full "
              "mesh: %.1f frames/s; ratio %.1f; target 20 frames/s; view %d x %d\n",
              view->proxyTriangles(), moving, still, moving / still, view->vtkWidget()->width(),
              view->vtkWidget()->height());

  // 3. Flat-view clicks to the moved camera.
  clock.restart();
  vtkNew<vtkTubularParameterNode> settings;
  settings->SetParameter("Method", "conformal");
  std::vector<vtkTubularNode*> results;
  std::string error;
  if (!window.runModule("VirtualDissection", settings, {node}, {}, results, error))
  {
    std::fprintf(stderr, "VirtualDissection failed: %s\n", error.c_str());
    return 1;
  }
  const double unfoldSeconds = seconds(clock);
  QApplication::processEvents();
  int size[2];
  window.viewSize("flat", size, error);
  std::mt19937 random(5);
  std::vector<double> clicks, withFrames;
  for (int i = 0; i < 25; ++i)
  {
    const int x = size[0] / 2 + static_cast<int>(random() % 21) - 10;
    const int y = size[1] / 10 + static_cast<int>(random() % (size[1] * 8 / 10));
    QElapsedTimer whole;
    whole.start();
    if (window.click("flat", x, y, error) && window.lastNavigationSeconds() > 0)
    {
      withFrames.push_back(seconds(whole));
      clicks.push_back(window.lastNavigationSeconds());
    }
  }
  std::printf("Unfolding the 1.3 M-triangle colon (conformal, in the worker thread): %.1f s\n",
              unfoldSeconds);
  std::printf("Flat-view click to moved 3D camera: %.1f ms median, %.1f ms worst of %zu clicks "
              "(the frame not counted); target 100 ms\n",
              1e3 * median(clicks),
              1e3 * (clicks.empty() ? 0.0 : *std::max_element(clicks.begin(), clicks.end())),
              clicks.size());
  std::printf("The same clicks with their frames (all five views redrawn): %.1f ms median; ratio "
              "of the navigation to the whole click %.2f\n",
              1e3 * median(withFrames), median(clicks) / std::max(1e-9, median(withFrames)));
  const bool ok = median(starts) <= 2.0 && moving >= 20.0 && !clicks.empty() &&
                  *std::max_element(clicks.begin(), clicks.end()) <= 0.1;
  std::printf("%s\n", ok ? "All targets met." : "A target was missed.");
  return ok ? 0 : 1;
}
