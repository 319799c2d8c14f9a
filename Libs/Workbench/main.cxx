// TubularWorkbench: the host viewer. Options as Slicer's where Slicer has them.

#include "MainWindow.h"
#include "Views.h"

#include "Rendering/DisplayCheck.h"

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkRenderWindow.h>

#include <cstdio>
#include <iostream>

namespace
{
const char* const kUsage =
    "Usage: TubularWorkbench [options] [files or scene folders...]\n"
    "  --python-script FILE [args...]  run FILE in the Python console after the window is shown\n"
    "                                  (arguments after FILE go to sys.argv)\n"
    "  --exit-after-script             quit after the script with its exit status\n"
    "  --exit-after-startup            quit once the window is shown (prints the start-up time)\n"
    "  --testing                       no questions on close, no settings written\n"
    "  --modules-path DIR              the loadable modules folder (default: the build's)\n"
    "  --cli-modules-path DIR          the CLI modules folder (default: the build's)\n"
    "  --no-python                     start without the Python console\n"
    "  --help                          this text\n";
}

int main(int argc, char** argv)
{
  QElapsedTimer clock;
  clock.start();
  // Qt's X11 platform aborts the process without a display: refuse first, with the fix.
  const std::string reason = tubular::renderingUnavailableReason();
  for (int i = 1; i < argc; ++i)
  {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h")
    {
      std::cout << kUsage;
      return 0;
    }
  }
  if (!reason.empty())
  {
    std::cerr << "TubularWorkbench: "
              << tubular::renderingHint(reason, tubular::currentCommandLine()) << "\n";
    return 1;
  }
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication::setApplicationName("TubularWorkbench");
  QApplication::setOrganizationName("TubularShape");
  QApplication application(argc, argv);

  const QString bin = QCoreApplication::applicationDirPath();
  tubular::workbench::Options options;
  options.modulesPath = QDir(bin + "/../lib/TubularShape/qt-loadable-modules").absolutePath();
  options.cliPath = QDir(bin + "/../lib/TubularShape/cli-modules").absolutePath();
  options.pythonPath = QDir(bin + "/../python").absolutePath();
  const QStringList args = QCoreApplication::arguments();
  for (int i = 1; i < args.size(); ++i)
  {
    const QString& arg = args[i];
    const auto value = [&](const char* option) -> QString
    {
      if (i + 1 >= args.size())
      {
        std::cerr << "TubularWorkbench: " << option
                  << " needs a value; see 'TubularWorkbench --help'\n";
        std::exit(2);
      }
      return args[++i];
    };
    if (arg == "--python-script")
    {
      options.script = value("--python-script");
      options.scriptArguments = args.mid(i + 1);
      // Slicer's own options may still follow the script's.
      for (const QString& own :
           {QStringLiteral("--exit-after-script"), QStringLiteral("--testing")})
      {
        if (options.scriptArguments.removeAll(own) > 0)
        {
          (own == "--testing" ? options.testing : options.exitAfterScript) = true;
        }
      }
      break;
    }
    if (arg == "--exit-after-script")
    {
      options.exitAfterScript = true;
    }
    else if (arg == "--exit-after-startup")
    {
      options.exitAfterStartup = true;
    }
    else if (arg == "--testing")
    {
      options.testing = true;
    }
    else if (arg == "--no-python")
    {
      options.noPython = true;
    }
    else if (arg == "--modules-path")
    {
      options.modulesPath = value("--modules-path");
    }
    else if (arg == "--cli-modules-path")
    {
      options.cliPath = value("--cli-modules-path");
    }
    else if (arg.startsWith("--"))
    {
      std::cerr << "TubularWorkbench: unknown option '" << arg.toStdString()
                << "'; see 'TubularWorkbench --help'\n";
      return 2;
    }
    else
    {
      options.files << arg;
    }
  }

  tubular::workbench::MainWindow window(options);
  window.show();
  QTimer::singleShot(0, &window,
                     [&]
                     {
                       window.renderAll();
                       std::printf("TubularWorkbench: first frame after %.2f s\n",
                                   clock.nsecsElapsed() * 1e-9);
                       std::fflush(stdout);
                       window.startUp();
                     });
  const int status = QApplication::exec();
  return status != 0 ? status : window.exitStatus();
}
