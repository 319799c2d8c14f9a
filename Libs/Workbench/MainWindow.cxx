#include "MainWindow.h"

#include "CliModules.h"
#include "Panels.h"
#include "PythonConsole.h"
#include "ViewLayout.h"
#include "Views.h"
#include "vtkTubularWorkbenchBridge.h"

#include "IO/FileProblem.h"
#include "IO/ImageConversion.h"
#include "IO/ImageIO.h"
#include "IO/MarkupsIO.h"
#include "IO/MeshConversion.h"
#include "Phantoms/CTPhantoms.h"
#include "Phantoms/TubePhantoms.h"
#include "Scene/SceneStorage.h"
#include "Scene/vtkTubularLabelMapNode.h"
#include "Scene/vtkTubularMarkupsNode.h"
#include "Scene/vtkTubularModelNode.h"
#include "Scene/vtkTubularParameterNode.h"
#include "Scene/vtkTubularScene.h"
#include "Scene/vtkTubularVolumeNode.h"

#include <Eigen/Geometry>

#include <QAbstractButton>
#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QColorDialog>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPluginLoader>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QSettings>
#include <QShortcut>
#include <QSplitter>
#include <QStackedWidget>
#include <QStatusBar>
#include <QTableWidget>
#include <QTest>
#include <QTimer>
#include <QToolBar>
#include <QToolButton>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>
#include <QWheelEvent>

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace tubular::workbench
{

namespace
{
const char* const kFindingsName = "Findings";

QString rasText(const double ras[3])
{
  return QStringLiteral("(%1 %2, %3 %4, %5 %6)")
      .arg(ras[0] >= 0 ? 'R' : 'L')
      .arg(std::abs(ras[0]), 0, 'f', 1)
      .arg(ras[1] >= 0 ? 'A' : 'P')
      .arg(std::abs(ras[1]), 0, 'f', 1)
      .arg(ras[2] >= 0 ? 'S' : 'I')
      .arg(std::abs(ras[2]), 0, 'f', 1);
}

void lpsToRas(const double lps[3], double ras[3])
{
  ras[0] = -lps[0];
  ras[1] = -lps[1];
  ras[2] = lps[2];
}

QString typeOf(vtkTubularNode* node)
{
  const QString tag = QString::fromUtf8(node->GetNodeTagName());
  if (tag == "Model" && display::isFlatModel(node))
  {
    return QObject::tr("Flat model");
  }
  if (tag == "Markups")
  {
    return QString::fromUtf8(vtkTubularMarkupsNode::SafeDownCast(node)->GetMarkupType());
  }
  return tag;
}

struct Preset
{
  const char* name;
  double window, level;
};
// Slicer's names and values (VolumeDisplayPresets.json).
constexpr Preset kPresets[] = {{"CT-Abdomen", 350, 40},
                               {"CT-Bone", 1000, 400},
                               {"CT-Lung", 1400, -500},
                               {"CT-Brain", 100, 50}};
} // namespace

struct MainWindow::Observers
{
  vtkNew<vtkCallbackCommand> scene;
  vtkNew<vtkCallbackCommand> node;
  std::map<vtkTubularNode*, unsigned long> tags;
};

MainWindow::MainWindow(const Options& options)
    : options_(options), scene_(vtkSmartPointer<vtkTubularScene>::New()),
      bridge_(vtkSmartPointer<vtkTubularWorkbenchBridge>::New()),
      observers_(std::make_unique<Observers>())
{
  setWindowTitle(tr("TubularWorkbench[*]"));
  setObjectName("TubularWorkbenchMainWindow");
  setAcceptDrops(true);
  bridge_->SetHost(this);
  runner_ = new JobRunner(this);
  buildViews();
  buildDocks();
  buildMenus();
  loadModules();
  observeScene();
  applyLayout(QStringLiteral("3D only"));
  connect(runner_, &JobRunner::started, this,
          [this](const QString& module)
          { statusBar()->showMessage(tr("%1 running").arg(module)); });
  connect(runner_, &JobRunner::progress, this,
          [this](double fraction, const QString& text)
          { statusBar()->showMessage(tr("%1% %2").arg(int(100 * fraction)).arg(text)); });
  connect(runner_, &JobRunner::finished, this,
          [this](const QString& module, bool ok, bool cancelled, const QString&,
                 const std::vector<vtkTubularNode*>&, double seconds)
          {
            statusBar()->showMessage(
                ok          ? tr("%1 completed (%2 s)").arg(module).arg(seconds, 0, 'f', 1)
                : cancelled ? tr("%1 cancelled").arg(module)
                            : tr("%1 completed with errors").arg(module),
                10000);
          });
  resize(1500, 950);
}

MainWindow::~MainWindow()
{
  for (auto& [node, tag] : observers_->tags)
  {
    node->RemoveObserver(tag);
  }
  scene_->RemoveObserver(observers_->scene);
  display_->setScene(nullptr);
  bridge_->SetHost(nullptr);
  for (LoadedModule& loaded : modules_)
  {
    delete loaded.area; // panels before their modules
  }
  modules_.clear();
}

// ---------------------------------------------------------------------------------------------
// Construction

void MainWindow::buildViews()
{
  threeD_ = new ThreeDView(this);
  flat_ = new FlatView(this);
  slices_ = {new SliceView("Red", SliceView::Orientation::Axial, this),
             new SliceView("Yellow", SliceView::Orientation::Sagittal, this),
             new SliceView("Green", SliceView::Orientation::Coronal, this)};
  display_ = new DisplayManager(threeD_, flat_, slices_, this);
  display_->setScene(scene_);
  display_->setSurfaceToFlat([this](const double ras[3], double flat[2])
                             { return flatFromSurface(ras, flat); });
  viewLayout_ = new ViewLayout(threeD_, flat_, slices_, this);
  setCentralWidget(viewLayout_);
  connect(flat_, &RenderView::clicked, this, &MainWindow::onFlatClicked);
  for (RenderView* v : {static_cast<RenderView*>(threeD_), static_cast<RenderView*>(flat_),
                        static_cast<RenderView*>(slices_[0]), static_cast<RenderView*>(slices_[1]),
                        static_cast<RenderView*>(slices_[2])})
  {
    connect(v, &RenderView::doubleClicked, this, [this, v] { toggleMaximized(v); });
    connect(v, &RenderView::findingStepRequested, this,
            [this](int step)
            {
              const int count = findings_->rowCount();
              if (count == 0)
              {
                statusBar()->showMessage(tr("No findings yet"), 4000);
                return;
              }
              const int row = findings_->currentRow();
              const int next = row < 0 ? (step > 0 ? 0 : count - 1) : (row + step + count) % count;
              if (next == row)
              {
                goToFinding(row);
              }
              else
              {
                findings_->setCurrentCell(next, 0); // goes there (currentCellChanged)
              }
            });
  }
  connect(threeD_, &RenderView::clicked, this, &MainWindow::on3DClicked);
  for (SliceView* slice : slices_)
  {
    connect(slice, &RenderView::clicked, this,
            [this, slice](int x, int y) { onSliceClicked(slice, x, y); });
    // One key between the two windows a CT colonography is read in: the wall and soft tissue
    // (abdomen) and the lumen against air (lung).
    connect(slice, &SliceView::windowToggleRequested, this,
            [this]
            {
              std::string ignored;
              setWindowLevelPreset(
                  windowLevel_->currentText() == "CT-Abdomen" ? "CT-Lung" : "CT-Abdomen", ignored);
              renderAll();
            });
  }
}

void MainWindow::buildDocks()
{
  // Module panel (left).
  auto* moduleDock = new QDockWidget(tr("Module Panel"), this);
  moduleDock->setObjectName("ModulePanelDock");
  auto* moduleWidget = new QWidget(moduleDock);
  auto* moduleLayout = new QVBoxLayout(moduleWidget);
  moduleLayout->setContentsMargins(2, 2, 2, 2);
  auto* selectorRow = new QHBoxLayout();
  selectorRow->addWidget(new QLabel(tr("Module:"), moduleWidget));
  moduleSelector_ = new QComboBox(moduleWidget);
  moduleSelector_->setObjectName("ModuleSelector");
  selectorRow->addWidget(moduleSelector_, 1);
  moduleLayout->addLayout(selectorRow);
  panels_ = new QStackedWidget(moduleWidget);
  moduleLayout->addWidget(panels_, 1);
  probe_ = new QLabel(tr("Data Probe: click in a view"), moduleWidget);
  probe_->setObjectName("DataProbe");
  probe_->setWordWrap(true);
  moduleLayout->addWidget(probe_);
  moduleDock->setWidget(moduleWidget);
  moduleDock->setMinimumWidth(360);
  addDockWidget(Qt::LeftDockWidgetArea, moduleDock);
  connect(moduleSelector_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          [this](int index)
          {
            const QString name = moduleSelector_->itemData(index).toString();
            if (LoadedModule* m = findModule(name))
            {
              panels_->setCurrentWidget(m->area);
              m->panel->setScene(scene_);
            }
          });

  // Data panel (right).
  auto* dataDock = new QDockWidget(tr("Data"), this);
  dataDock->setObjectName("DataDock");
  auto* dataWidget = new QWidget(dataDock);
  auto* dataLayout = new QVBoxLayout(dataWidget);
  dataLayout->setContentsMargins(2, 2, 2, 2);
  data_ = new QTreeWidget(dataWidget);
  data_->setObjectName("DataPanel");
  data_->setColumnCount(5);
  data_->setHeaderLabels({tr("Node"), tr("Type"), tr("Visible"), tr("Colour"), tr("Opacity")});
  data_->setRootIsDecorated(false);
  data_->header()->setSectionResizeMode(0, QHeaderView::Stretch);
  data_->header()->setStretchLastSection(false);
  data_->setColumnWidth(1, 80);
  data_->setColumnWidth(2, 52);
  data_->setColumnWidth(3, 56);
  data_->setColumnWidth(4, 64);
  data_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  dataLayout->addWidget(data_, 1);
  auto* remove = new QPushButton(tr("Delete"), dataWidget);
  remove->setObjectName("DeleteNode");
  remove->setToolTip(tr("Delete the selected nodes from the scene (Del in this list)"));
  dataLayout->addWidget(remove);
  // Del acts in the data panel only: typed in a view (or anywhere else) it deletes nothing.
  auto* deleteKey = new QShortcut(QKeySequence::Delete, data_);
  deleteKey->setContext(Qt::WidgetShortcut);
  connect(deleteKey, &QShortcut::activated, remove, &QPushButton::click);
  connect(remove, &QPushButton::clicked, this,
          [this]
          {
            if (runner_->busy())
            {
              showError(tr("Delete"), tr("A module is running: cancel it or wait for it before "
                                         "deleting nodes."));
              return;
            }
            const QList<QTreeWidgetItem*> selected = data_->selectedItems();
            if (selected.isEmpty())
            {
              return;
            }
            // Deleting asks (a scene's data is not undone), but not in a test or a script.
            if (!options_.testing && options_.script.isEmpty())
            {
              QStringList names;
              for (QTreeWidgetItem* item : selected)
              {
                names << item->text(0);
              }
              const auto answer = QMessageBox::question(
                  this, tr("Delete"),
                  tr("Delete %1 from the scene? This cannot be undone.").arg(names.join(", ")),
                  QMessageBox::Yes | QMessageBox::Cancel, QMessageBox::Cancel);
              if (answer != QMessageBox::Yes)
              {
                return;
              }
            }
            for (QTreeWidgetItem* item : selected)
            {
              if (vtkTubularNode* node = scene_->GetNodeByID(
                      item->data(0, Qt::UserRole).toString().toUtf8().constData()))
              {
                scene_->RemoveNode(node);
              }
            }
          });
  connect(data_, &QTreeWidget::itemChanged, this,
          [this](QTreeWidgetItem* item, int column)
          {
            if (refreshing_)
            {
              return;
            }
            vtkTubularNode* node =
                scene_->GetNodeByID(item->data(0, Qt::UserRole).toString().toUtf8().constData());
            if (!node)
            {
              return;
            }
            if (column == 2)
            {
              node->SetAttribute(display::Visible, item->checkState(2) == Qt::Checked ? "1" : "0");
            }
            else if (column == 0 && item->text(0) != QString::fromUtf8(node->GetName()))
            {
              node->SetName(item->text(0).toUtf8().constData());
            }
          });
  dataDock->setWidget(dataWidget);
  dataDock->setMinimumWidth(380);
  addDockWidget(Qt::RightDockWidgetArea, dataDock);

  // Findings (right, below the data).
  auto* findingsDock = new QDockWidget(tr("Findings"), this);
  findingsDock->setObjectName("FindingsDock");
  auto* findingsWidget = new QWidget(findingsDock);
  auto* findingsLayout = new QVBoxLayout(findingsWidget);
  findingsLayout->setContentsMargins(2, 2, 2, 2);
  findings_ = new QTableWidget(0, 3, findingsWidget);
  findings_->setObjectName("FindingsList");
  findings_->setHorizontalHeaderLabels({tr("Name"), tr("Note"), tr("Position")});
  findings_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
  findingsLayout->addWidget(findings_, 1);
  auto* findingButtons = new QHBoxLayout();
  auto* addFindingButton = new QPushButton(tr("Add at marker"), findingsWidget);
  addFindingButton->setToolTip(tr("A finding at the spot last clicked in the flat or 3D view"));
  auto* removeFinding = new QPushButton(tr("Remove finding"), findingsWidget);
  auto* exportButton = new QPushButton(tr("Export..."), findingsWidget);
  exportButton->setToolTip(tr("Save the findings as a Slicer markups file (.mrk.json)"));
  findingButtons->addWidget(addFindingButton);
  findingButtons->addWidget(removeFinding);
  findingButtons->addWidget(exportButton);
  findingsLayout->addLayout(findingButtons);
  findingsDock->setWidget(findingsWidget);
  addDockWidget(Qt::RightDockWidgetArea, findingsDock);
  connect(addFindingButton, &QPushButton::clicked, this,
          [this]
          {
            double ras[3];
            if (!display_->marker(ras))
            {
              showError(tr("Findings"), tr("Click the spot in the flat or 3D view first."));
              return;
            }
            const double lps[3] = {-ras[0], -ras[1], ras[2]};
            std::string error;
            addFinding(lps, "", "", error);
          });
  connect(removeFinding, &QPushButton::clicked, this,
          [this]
          {
            vtkTubularMarkupsNode* node = findingsNode(false);
            const int row = findings_->currentRow();
            if (node && row >= 0)
            {
              node->RemoveNthControlPoint(row);
            }
          });
  connect(exportButton, &QPushButton::clicked, this,
          [this]
          {
            const QString path = QFileDialog::getSaveFileName(
                this, tr("Export findings"), "findings.mrk.json", tr("Markups (*.mrk.json)"));
            std::string error;
            if (!path.isEmpty() && !exportFindings(path.toStdString(), error))
            {
              showError(tr("Export findings"), QString::fromStdString(error));
            }
          });
  connect(findings_, &QTableWidget::currentCellChanged, this,
          [this](int row, int, int previous, int)
          {
            // A list being rebuilt (a finding added or removed) does not move the views.
            if (!refreshing_ && row >= 0 && row != previous)
            {
              goToFinding(row);
            }
          });
  connect(findings_, &QTableWidget::cellChanged, this,
          [this](int row, int column)
          {
            vtkTubularMarkupsNode* node = findingsNode(false);
            if (refreshing_ || !node || row >= node->GetNumberOfControlPoints())
            {
              return;
            }
            const QByteArray text = findings_->item(row, column)->text().toUtf8();
            if (column == 0)
            {
              node->SetNthControlPointLabel(row, text.constData());
            }
            else if (column == 1)
            {
              node->SetNthControlPointDescription(row, text.constData());
            }
          });

  // Python console (bottom, hidden as in Slicer: Ctrl+3).
  consoleDock_ = new QDockWidget(tr("Python Console"), this);
  consoleDock_->setObjectName("PythonConsoleDock");
  console_ = new PythonConsole(consoleDock_);
  consoleDock_->setWidget(console_);
  addDockWidget(Qt::BottomDockWidgetArea, consoleDock_);
  consoleDock_->hide();
}

void MainWindow::buildMenus()
{
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* addData = file->addAction(
      tr("&Add Data..."), this,
      [this]
      {
        openFiles(QFileDialog::getOpenFileNames(
            this, tr("Choose File(s) to Add"), QString(),
            tr("Data (*.vtp *.vtk *.stl *.ply *.obj *.nrrd *.nhdr *.nii *.nii.gz "
               "*.mha *.mhd *.dcm *.mrk.json *.fcsv);;All files (*)")));
      },
      QKeySequence(Qt::CTRL | Qt::Key_O));
  file->addAction(tr("Add &DICOM Folder..."), this,
                  [this]
                  {
                    const QString folder =
                        QFileDialog::getExistingDirectory(this, tr("Choose Directory to Add"));
                    if (!folder.isEmpty())
                    {
                      openFiles({folder});
                    }
                  });
  QMenu* demo = file->addMenu(tr("Load Demo &Data"));
  for (const auto& [name, title] : {std::pair{"colon", "Colon phantom (surface with polyps)"},
                                    std::pair{"ct-colon", "CT colonography phantom (volume)"}})
  {
    const std::string key = name;
    demo->addAction(tr(title), this,
                    [this, key]
                    {
                      std::string error;
                      if (!loadDemo(key, error))
                      {
                        showError(tr("Load demo data"), QString::fromStdString(error));
                      }
                    });
  }
  recentMenu_ = file->addMenu(tr("&Recent Files"));
  rebuildRecentMenu();
  file->addSeparator();
  file->addAction(tr("&Load Scene..."), this,
                  [this]
                  {
                    if (!askToSave())
                    {
                      return;
                    }
                    const QString folder =
                        QFileDialog::getExistingDirectory(this, tr("Choose a scene folder"));
                    std::string error;
                    if (!folder.isEmpty() && !loadScene(folder.toStdString(), error))
                    {
                      showError(tr("Load scene"), QString::fromStdString(error));
                    }
                  });
  QAction* save = file->addAction(
      tr("&Save Scene..."), this,
      [this]
      {
        const QString folder =
            QFileDialog::getSaveFileName(this, tr("Save the scene into a folder"), "scene");
        std::string error;
        if (!folder.isEmpty() && !saveScene(folder.toStdString(), error))
        {
          showError(tr("Save scene"), QString::fromStdString(error));
        }
      },
      QKeySequence(Qt::CTRL | Qt::Key_S));
  file->addAction(
      tr("&Close Scene"), this,
      [this]
      {
        if (runner_->busy())
        {
          showError(tr("Close scene"), tr("A module is running: cancel it or wait for it first."));
          return;
        }
        if (askToSave())
        {
          scene_->Clear();
          setModified(false);
        }
      },
      QKeySequence(Qt::CTRL | Qt::Key_W));
  file->addSeparator();
  file->addAction(tr("E&xit"), this, &QWidget::close, QKeySequence(Qt::CTRL | Qt::Key_Q));

  QMenu* viewMenu = menuBar()->addMenu(tr("&View"));
  QMenu* layoutMenu = viewMenu->addMenu(tr("&Layout"));
  auto* layoutGroup = new QActionGroup(this);
  QToolBar* tools = addToolBar(tr("Tools"));
  tools->setObjectName("ToolBar");
  auto* layoutBox = new QComboBox(tools);
  layoutBox->setObjectName("LayoutSelector");
  for (const QString& name : ViewLayout::names())
  {
    QAction* action = layoutMenu->addAction(name);
    action->setCheckable(true);
    action->setData(name);
    layoutGroup->addAction(action);
    connect(action, &QAction::triggered, this, [this, name] { applyLayout(name); });
    layoutBox->addItem(name);
  }
  connect(layoutBox, &QComboBox::textActivated, this,
          [this](const QString& name) { applyLayout(name); });
  viewMenu->addSeparator();
  // Frames what the 3D view shows; the key C does it in the 3D view only (shortcuts act in the
  // widget that has the focus).
  QAction* centre = viewMenu->addAction(tr("Centre 3D View (C in the 3D view)"));
  centre->setObjectName("CentreView");
  connect(centre, &QAction::triggered, this, [this] { centreView(); });
  auto* centreKey = new QShortcut(QKeySequence(Qt::Key_C), threeD_->vtkWidget());
  centreKey->setContext(Qt::WidgetShortcut);
  connect(centreKey, &QShortcut::activated, this, [this] { centreView(); });
  QAction* forward = viewMenu->addAction(tr("Fly Forward (Up in the 3D view, Shift: faster)"));
  forward->setObjectName("FlyForward");
  connect(forward, &QAction::triggered, this, [this] { fly(5.0); });
  QAction* backward = viewMenu->addAction(tr("Fly Back (Down in the 3D view, Shift: faster)"));
  backward->setObjectName("FlyBack");
  connect(backward, &QAction::triggered, this, [this] { fly(-5.0); });
  // Fly-through in the 3D view: Up and Down step 5 mm along the colon, with Shift 20 mm.
  connect(threeD_, &RenderView::flyRequested, this, [this](double mm) { fly(mm); });
  viewMenu->addSeparator();
  for (QDockWidget* dock : findChildren<QDockWidget*>())
  {
    QAction* toggle = dock->toggleViewAction();
    if (dock == consoleDock_)
    {
      toggle->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_3));
    }
    else if (dock->objectName() == "ModulePanelDock")
    {
      toggle->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_5));
    }
    viewMenu->addAction(toggle);
  }

  tools->addAction(tr("Add Data"), addData, &QAction::trigger);
  tools->addAction(tr("Save"), save, &QAction::trigger);
  tools->addAction(tr("Centre View"), centre, &QAction::trigger);
  tools->addSeparator();
  tools->addWidget(new QLabel(tr(" Layout: "), tools));
  tools->addWidget(layoutBox);
  tools->addSeparator();
  tools->addWidget(new QLabel(tr(" Window/level: "), tools));
  windowLevel_ = new QComboBox(tools);
  windowLevel_->setObjectName("WindowLevelPresets");
  windowLevel_->addItem(tr("(auto)"));
  for (const Preset& preset : kPresets)
  {
    windowLevel_->addItem(preset.name);
  }
  tools->addWidget(windowLevel_);
  connect(windowLevel_, &QComboBox::textActivated, this,
          [this](const QString& name)
          {
            std::string error;
            setWindowLevelPreset(name.toStdString(), error);
          });
  tools->addSeparator();
  ruler_ = tools->addAction(tr("Ruler"));
  ruler_->setObjectName("Ruler");
  ruler_->setCheckable(true);
  ruler_->setToolTip(tr("Measure: click two points on the 3D surface or the flat view (mm)"));
  connect(ruler_, &QAction::toggled, this, [this] { rulerPoints_.clear(); });
  connect(layoutGroup, &QActionGroup::triggered, layoutBox,
          [layoutBox](QAction* action) { layoutBox->setCurrentText(action->data().toString()); });

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About TubularWorkbench"), this,
                  [this]
                  {
                    QMessageBox::about(this, tr("About TubularWorkbench"),
                                       tr("<b>TubularWorkbench</b><p>Cylindrical parameterization, "
                                          "virtual colon dissection, statistical shape models and "
                                          "fixation-plate design.</p>"));
                  });
}

void MainWindow::loadModules()
{
  // Loadable modules: Qt plugins implementing the one interface.
  QDir folder(options_.modulesPath);
  const QStringList libraries =
      folder.exists() ? folder.entryList({"libqTubular*Module.so"}, QDir::Files, QDir::Name)
                      : QStringList();
  for (const QString& library : libraries)
  {
    auto* loader = new QPluginLoader(folder.absoluteFilePath(library), this);
    QObject* instance = loader->instance();
    Module* module = instance ? qobject_cast<Module*>(instance) : nullptr;
    if (!module)
    {
      problems_ << tr("%1: not loaded (%2)").arg(library, loader->errorString());
      continue;
    }
    LoadedModule loaded;
    loaded.module = module;
    loaded.loader = loader;
    addModule(std::move(loaded));
  }
  // CLI modules: executables with an XML description; their panels come from the XML.
  QStringList taken;
  for (const LoadedModule& m : modules_)
  {
    taken << m.module->name();
  }
  for (std::unique_ptr<Module>& cli : discoverCliModules(options_.cliPath, taken, problems_))
  {
    LoadedModule loaded;
    loaded.module = cli.get();
    loaded.owned = std::move(cli);
    loaded.cli = true;
    addModule(std::move(loaded));
  }
  for (const QString& problem : problems_)
  {
    qWarning("%s", problem.toUtf8().constData());
  }
  if (!modules_.empty())
  {
    moduleSelector_->setCurrentIndex(0);
  }
}

void MainWindow::addModule(LoadedModule loaded)
{
  loaded.module->setup(this);
  loaded.panel = new ModulePanel(loaded.module, runner_, nullptr);
  loaded.panel->setObjectName(loaded.module->name() + "Panel");
  loaded.panel->showError = [this](const QString& title, const QString& text)
  { showError(title, text); };
  loaded.panel->requestPoint = [this](std::function<void(const double[3])> deliver)
  {
    pendingPoint_ = std::move(deliver);
    statusBar()->showMessage(tr("Click in a slice view or on the 3D surface to place the point"));
  };
  loaded.panel->setScene(scene_);
  loaded.area = new QScrollArea(panels_);
  loaded.area->setWidgetResizable(true);
  loaded.area->setWidget(loaded.panel);
  panels_->addWidget(loaded.area);
  const QString name = loaded.module->name();
  moduleSelector_->addItem(name, name);
  moduleSelector_->setItemData(moduleSelector_->count() - 1, loaded.module->category(),
                               Qt::ToolTipRole);
  modules_.push_back(std::move(loaded));
}

MainWindow::LoadedModule* MainWindow::findModule(const QString& name)
{
  for (LoadedModule& m : modules_)
  {
    if (m.module->name() == name)
    {
      return &m;
    }
  }
  return nullptr;
}

ModulePanel* MainWindow::currentPanel() const
{
  for (const LoadedModule& m : modules_)
  {
    if (m.area == panels_->currentWidget())
    {
      return m.panel;
    }
  }
  return nullptr;
}

void MainWindow::startUp()
{
  renderAll();
  QApplication::processEvents();
  if (!options_.noPython)
  {
    std::string error;
    if (!console_->initialize(bridge_, options_.pythonPath, error))
    {
      problems_ << QString::fromStdString(error);
      qWarning("Python console: %s", error.c_str());
    }
  }
  if (!options_.files.isEmpty())
  {
    openFiles(options_.files);
  }
  if (!options_.script.isEmpty())
  {
    bool exited = false;
    if (!console_->initialized())
    {
      exitStatus_ = 1;
      qCritical("--python-script: Python is not available");
      exited = true;
    }
    else
    {
      exitStatus_ = console_->runScript(options_.script, options_.scriptArguments, exited);
    }
    if (options_.exitAfterScript || exited)
    {
      emit startupDone();
      QApplication::exit(exitStatus_);
      return;
    }
  }
  emit startupDone();
  if (options_.exitAfterStartup)
  {
    QApplication::exit(exitStatus_);
  }
}

// ---------------------------------------------------------------------------------------------
// Scene observation, data panel, findings

void MainWindow::observeScene()
{
  observers_->scene->SetClientData(this);
  observers_->scene->SetCallback(
      [](vtkObject*, unsigned long event, void* client, void* data)
      {
        auto* self = static_cast<MainWindow*>(client);
        auto* node = static_cast<vtkTubularNode*>(data);
        if (event == vtkTubularScene::NodeAddedEvent)
        {
          self->observers_->tags[node] =
              node->AddObserver(vtkCommand::ModifiedEvent, self->observers_->node);
          if (!self->framed3D_ && vtkTubularModelNode::SafeDownCast(node) &&
              !display::isFlatModel(node))
          {
            self->framed3D_ = true;
            QTimer::singleShot(0, self,
                               [self]
                               {
                                 self->threeD_->renderer()->ResetCamera();
                                 self->threeD_->render();
                               });
          }
        }
        else
        {
          const auto found = self->observers_->tags.find(node);
          if (found != self->observers_->tags.end())
          {
            node->RemoveObserver(found->second);
            self->observers_->tags.erase(found);
          }
          if (node == self->navigationFlat_ || node == self->navigationSurface_)
          {
            self->navigator_ = nullptr;
            self->navigationFlat_ = nullptr;
            self->navigationSurface_ = nullptr;
          }
        }
        self->sceneChanged();
      });
  observers_->node->SetClientData(this);
  observers_->node->SetCallback([](vtkObject*, unsigned long, void* client, void*)
                                { static_cast<MainWindow*>(client)->sceneChanged(); });
  scene_->AddObserver(vtkTubularScene::NodeAddedEvent, observers_->scene);
  scene_->AddObserver(vtkTubularScene::NodeRemovedEvent, observers_->scene);
}

void MainWindow::sceneChanged()
{
  setModified(true);
  if (!refreshPending_)
  {
    refreshPending_ = true;
    QTimer::singleShot(0, this,
                       [this]
                       {
                         refreshPending_ = false;
                         refreshDataPanel();
                         refreshFindings();
                         for (LoadedModule& m : modules_)
                         {
                           m.panel->refreshNodes();
                         }
                       });
  }
}

void MainWindow::setModified(bool modified)
{
  modified_ = modified;
  setWindowModified(modified);
  setWindowTitle(tr("TubularWorkbench[*]"));
}

void MainWindow::refreshDataPanel()
{
  refreshing_ = true;
  data_->clear();
  for (int i = 0; i < scene_->GetNumberOfNodes(); ++i)
  {
    vtkTubularNode* node = scene_->GetNthNode(i);
    if (!display::isListed(node))
    {
      continue;
    }
    auto* item = new QTreeWidgetItem(data_);
    item->setText(0, QString::fromUtf8(node->GetName()));
    item->setData(0, Qt::UserRole, QString::fromUtf8(node->GetID()));
    item->setFlags(item->flags() | Qt::ItemIsEditable | Qt::ItemIsUserCheckable);
    item->setText(1, typeOf(node));
    item->setCheckState(2, display::visible(node) ? Qt::Checked : Qt::Unchecked);
    // Rows that can be told apart: the whole name (the column may cut it), its kind and file.
    {
      const char* source = node->GetAttribute("Workbench.SourceFile");
      const QString tip = QString::fromUtf8(node->GetName()) + "\n" + typeOf(node) +
                          (source && *source ? ", from " + QString::fromUtf8(source)
                                             : tr(", made in this session"));
      item->setToolTip(0, tip);
      item->setToolTip(1, tip);
    }
    const std::string id = node->GetID();
    const bool drawn =
        vtkTubularModelNode::SafeDownCast(node) || vtkTubularMarkupsNode::SafeDownCast(node);
    if (drawn)
    {
      const std::array<double, 3> rgb = display::colour(node);
      auto* swatch = new QToolButton(data_);
      const QColor colour = QColor::fromRgbF(rgb[0], rgb[1], rgb[2]);
      swatch->setStyleSheet(
          QStringLiteral("background-color: %1; min-width: 28px;").arg(colour.name()));
      swatch->setToolTip(tr("Change the colour"));
      connect(swatch, &QToolButton::clicked, this,
              [this, id, colour]
              {
                const QColor chosen = QColorDialog::getColor(colour, this, tr("Colour"));
                vtkTubularNode* n = scene_->GetNodeByID(id.c_str());
                if (chosen.isValid() && n)
                {
                  n->SetAttribute(display::Color, QStringLiteral("%1,%2,%3")
                                                      .arg(chosen.redF(), 0, 'f', 4)
                                                      .arg(chosen.greenF(), 0, 'f', 4)
                                                      .arg(chosen.blueF(), 0, 'f', 4)
                                                      .toUtf8()
                                                      .constData());
                }
              });
      data_->setItemWidget(item, 3, swatch);
      auto* opacity = new QDoubleSpinBox(data_);
      opacity->setRange(0.0, 1.0);
      opacity->setSingleStep(0.1);
      opacity->setDecimals(2);
      opacity->setValue(display::opacity(node));
      connect(opacity, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
              [this, id](double value)
              {
                if (vtkTubularNode* n = scene_->GetNodeByID(id.c_str()))
                {
                  n->SetAttribute(display::Opacity,
                                  QString::number(value, 'f', 2).toUtf8().constData());
                }
              });
      data_->setItemWidget(item, 4, opacity);
    }
  }
  refreshing_ = false;
}

vtkTubularMarkupsNode* MainWindow::findingsNode(bool create)
{
  for (int i = 0; i < scene_->GetNumberOfNodes(); ++i)
  {
    auto* node = vtkTubularMarkupsNode::SafeDownCast(scene_->GetNthNode(i));
    if (node && node->GetAttribute("Workbench.Findings"))
    {
      return node;
    }
  }
  if (!create)
  {
    return nullptr;
  }
  vtkNew<vtkTubularMarkupsNode> node;
  node->SetName(kFindingsName);
  node->SetMarkupType("Fiducial");
  node->SetAttribute("Workbench.Findings", "1");
  node->SetAttribute(display::Color, "1.0,0.85,0.1");
  scene_->AddNode(node);
  return node;
}

void MainWindow::refreshFindings()
{
  refreshing_ = true;
  vtkTubularMarkupsNode* node = findingsNode(false);
  const int n = node ? node->GetNumberOfControlPoints() : 0;
  findings_->setRowCount(n);
  for (int i = 0; i < n; ++i)
  {
    double ras[3];
    node->GetNthControlPointPosition(i, ras);
    findings_->setItem(i, 0,
                       new QTableWidgetItem(QString::fromUtf8(node->GetNthControlPointLabel(i))));
    findings_->setItem(
        i, 1, new QTableWidgetItem(QString::fromUtf8(node->GetNthControlPointDescription(i))));
    auto* position = new QTableWidgetItem(rasText(ras));
    position->setFlags(position->flags() & ~Qt::ItemIsEditable);
    findings_->setItem(i, 2, position);
  }
  refreshing_ = false;
}

// ---------------------------------------------------------------------------------------------
// Views and layouts

RenderView* MainWindow::view(const std::string& name) const
{
  if (name == "3D" || name == "threeD")
  {
    return threeD_;
  }
  if (name == "flat")
  {
    return flat_;
  }
  for (SliceView* slice : slices_)
  {
    if (slice->name().toStdString() == name)
    {
      return slice;
    }
  }
  return nullptr;
}

RenderView* MainWindow::shownView(const std::string& name, bool onScreen, std::string& error) const
{
  RenderView* v = view(name);
  if (!v)
  {
    error = "no view named '" + name + "' (3D, flat, Red, Yellow, Green)";
  }
  else if (onScreen && !v->isVisible())
  {
    error = "the " + name + " view is not in the layout '" + layout_.toStdString() + "'";
    v = nullptr;
  }
  return v;
}

void MainWindow::applyLayout(const QString& name)
{
  layout_ = viewLayout_->apply(name);
  for (QAction* action : findChildren<QAction*>())
  {
    if (action->isCheckable() && action->data().toString() == layout_)
    {
      action->setChecked(true);
    }
  }
  if (auto* box = findChild<QComboBox*>("LayoutSelector"))
  {
    box->setCurrentText(layout_);
  }
  if (display_->flatModel() && flat_->isVisible())
  {
    flat_->frame(display_->flatModel()->GetPolyData());
  }
  for (SliceView* slice : slices_)
  {
    if (slice->isVisible() && display_->backgroundVolume())
    {
      slice->resetView();
    }
  }
  renderAll();
}

void MainWindow::renderAll()
{
  threeD_->renderer()->ResetCameraClippingRange();
  for (RenderView* v : {static_cast<RenderView*>(threeD_), static_cast<RenderView*>(flat_),
                        static_cast<RenderView*>(slices_[0]), static_cast<RenderView*>(slices_[1]),
                        static_cast<RenderView*>(slices_[2])})
  {
    v->render();
  }
}

void MainWindow::requestRender()
{
  QTimer::singleShot(0, this, [this] { renderAll(); });
}

void MainWindow::frameModel(vtkTubularModelNode* model)
{
  if (model && model->GetPolyData())
  {
    double b[6];
    model->GetPolyData()->GetBounds(b);
    threeD_->renderer()->ResetCamera(b);
    threeD_->render();
  }
}

void MainWindow::showDissection(vtkTubularModelNode* flat, vtkTubularModelNode* surface,
                                Navigator* navigator)
{
  navigator_ = navigator;
  navigationFlat_ = flat;
  navigationSurface_ = surface;
  display_->setFlatModel(flat);
  display_->setSurfaceToFlat([this](const double ras[3], double f[2])
                             { return flatFromSurface(ras, f); });
  if (layout_ == "3D only" || layout_ == "Four-Up" || layout_ == "Conventional")
  {
    applyLayout(QStringLiteral("3D + flat"));
  }
  else if (flat)
  {
    flat_->frame(flat->GetPolyData());
    renderAll();
  }
}

bool MainWindow::flatFromSurface(const double ras[3], double flat[2])
{
  if (!navigator_)
  {
    return false;
  }
  NavigationResult result;
  std::string error;
  if (!navigator_->fromSurface(ras, result, error))
  {
    return false;
  }
  flat[0] = result.flat[0];
  flat[1] = result.flat[1];
  return true;
}

// ---------------------------------------------------------------------------------------------
// Clicks

void MainWindow::setCrosshairRas(const double ras[3])
{
  std::copy(ras, ras + 3, crosshair_);
  for (SliceView* slice : slices_)
  {
    slice->setCrosshair(ras);
  }
  QString text = tr("Data Probe: %1").arg(rasText(ras));
  if (vtkTubularVolumeNode* volume = display_->backgroundVolume())
  {
    vtkNew<vtkMatrix4x4> ijkToRas, rasToIjk;
    volume->GetIJKToRASMatrix(ijkToRas);
    vtkMatrix4x4::Invert(ijkToRas, rasToIjk);
    const double point[4] = {ras[0], ras[1], ras[2], 1.0};
    double ijk[4];
    rasToIjk->MultiplyPoint(point, ijk);
    int dims[3];
    volume->GetImageData()->GetDimensions(dims);
    int index[3];
    bool inside = true;
    for (int k = 0; k < 3; ++k)
    {
      index[k] = static_cast<int>(std::lround(ijk[k]));
      inside = inside && index[k] >= 0 && index[k] < dims[k];
    }
    if (inside)
    {
      const double value =
          volume->GetImageData()->GetScalarComponentAsDouble(index[0], index[1], index[2], 0);
      text += tr("  %1 (%2, %3, %4) = %5")
                  .arg(QString::fromUtf8(volume->GetName()))
                  .arg(index[0])
                  .arg(index[1])
                  .arg(index[2])
                  .arg(value);
    }
  }
  probe_->setText(text);
}

void MainWindow::surfacePointChosen(const double ras[3], bool fromFlat,
                                    const NavigationResult* result)
{
  if (pendingPoint_)
  {
    auto deliver = std::move(pendingPoint_);
    pendingPoint_ = nullptr;
    deliver(ras);
    statusBar()->showMessage(tr("Point taken: %1").arg(rasText(ras)), 5000);
    return;
  }
  if (ruler_->isChecked())
  {
    rulerPoints_.push_back({ras[0], ras[1], ras[2]});
    if (rulerPoints_.size() == 2)
    {
      const double a[3] = {-rulerPoints_[0][0], -rulerPoints_[0][1], rulerPoints_[0][2]};
      const double b[3] = {-rulerPoints_[1][0], -rulerPoints_[1][1], rulerPoints_[1][2]};
      rulerPoints_.clear();
      std::string error;
      const double length = measure(a, b, error);
      statusBar()->showMessage(tr("Ruler: %1 mm").arg(length, 0, 'f', 1), 15000);
    }
    else
    {
      statusBar()->showMessage(tr("Ruler: click the second point"));
    }
    (void)fromFlat;
    return;
  }
  display_->setMarkerScale(result ? result->localScale : 0.0);
  display_->setMarker(ras, result ? result->flat : nullptr);
  slicesTo(ras);
  if (result)
  {
    haveFlyPoint_ = true;
    flyPoint_[0] = result->flat[0];
    flyPoint_[1] = result->flat[1];
    if (result->localScale > 0.0)
    {
      flyScale_ = result->localScale;
    }
  }
}

bool MainWindow::fly(double millimetres)
{
  if (!navigator_ || !haveFlyPoint_)
  {
    statusBar()->showMessage(tr("Fly-through: click a spot in the flat view first"), 6000);
    return false;
  }
  // Along the colon is up the flat view (its axial coordinate); a step of `millimetres` of wall
  // at the local scale, the angle kept.
  NavigationResult result;
  std::string error;
  const double y = flyPoint_[1] + millimetres / std::max(1e-9, flyScale_);
  if (!navigator_->fromFlat(flyPoint_[0], y, result, error))
  {
    statusBar()->showMessage(tr("Fly-through: the %1 end of the colon")
                                 .arg(millimetres > 0.0 ? tr("second") : tr("first")),
                             6000);
    return false;
  }
  // A fly-through looks the way it flies (ahead going forward, back going back), as readers
  // do: the whole circumference ahead is seen, not only the wall at the spot's angle.
  Eigen::Vector3d position(result.position), spot(result.focalPoint);
  Eigen::Vector3d direction = position - Eigen::Vector3d(threeD_->camera()->GetPosition());
  if (direction.norm() < 0.5)
  {
    direction = (spot - position) * (millimetres < 0.0 ? -1.0 : 1.0);
  }
  direction.normalize();
  const Eigen::Vector3d focal = position + 20.0 * direction;
  Eigen::Vector3d up = spot - position;
  up -= up.dot(direction) * direction;
  if (up.norm() < 1e-6)
  {
    up = direction.unitOrthogonal();
  }
  up.normalize();
  for (int k = 0; k < 3; ++k)
  {
    result.focalPoint[k] = focal[k];
    result.viewUp[k] = up[k];
  }
  lookAt(result);
  countSeen(result);
  surfacePointChosen(result.surface, true, &result);
  renderAll();
  return true;
}

void MainWindow::countSeen(const NavigationResult& result)
{
  if (!navigator_)
  {
    return;
  }
  const int width = std::max(1, threeD_->vtkWidget()->width());
  const int height = std::max(1, threeD_->vtkWidget()->height());
  const double share = navigator_->markSeen(result, static_cast<double>(width) / height);
  if (share >= 0.0)
  {
    coverage_ = share;
    statusBar()->showMessage(tr("Wall seen so far: %1 %").arg(100.0 * share, 0, 'f', 1), 4000);
  }
}

void MainWindow::onFlatClicked(int x, int y)
{
  QElapsedTimer clock;
  clock.start();
  double world[3];
  flat_->worldOfPixel(x, y, world);
  if (!navigator_)
  {
    statusBar()->showMessage(tr("The flat view is not linked to a surface (run VirtualDissection)"),
                             8000);
    return;
  }
  NavigationResult result;
  std::string error;
  if (!navigator_->fromFlat(world[0], world[1], result, error))
  {
    statusBar()->showMessage(QString::fromStdString(error), 8000);
    return;
  }
  if (!ruler_->isChecked() && !pendingPoint_)
  {
    lookAt(result);
    lastNavigation_ = clock.nsecsElapsed() * 1e-9;
    countSeen(result);
    if (result.fallback)
    {
      statusBar()->showMessage(tr("The centreline does not see this spot: the camera looks along "
                                  "the wall's normal instead"),
                               8000);
    }
  }
  surfacePointChosen(result.surface, true, &result);
}

void MainWindow::on3DClicked(int x, int y)
{
  double ras[3];
  if (!threeD_->pick(x, y, ras))
  {
    return;
  }
  NavigationResult result;
  std::string error;
  if (navigator_ && navigator_->fromSurface(ras, result, error))
  {
    surfacePointChosen(ras, false, &result);
  }
  else
  {
    surfacePointChosen(ras, false, nullptr);
  }
}

void MainWindow::onSliceClicked(SliceView* slice, int x, int y)
{
  double ras[3];
  slice->rasOfPixel(x, y, ras);
  if (pendingPoint_)
  {
    surfacePointChosen(ras, false, nullptr);
    return;
  }
  setCrosshairRas(ras);
}

// ---------------------------------------------------------------------------------------------
// Files

void MainWindow::openFiles(const QStringList& paths)
{
  for (const QString& path : paths)
  {
    std::string error;
    const QFileInfo info(path);
    if (info.isDir() && QFileInfo::exists(path + "/" + QString::fromUtf8(tubular::kSceneFileName)))
    {
      if (!loadScene(path.toStdString(), error))
      {
        showError(tr("Load scene"), QString::fromStdString(error));
      }
      continue;
    }
    if (!loadData(path.toStdString(), "auto", "", error))
    {
      showError(tr("Add data"), QString::fromStdString(error));
    }
  }
  // What was opened is framed in 3D (once its display exists), as Slicer centres new data.
  QTimer::singleShot(0, this, [this] { centreView(); });
}

void MainWindow::openFile(const std::string& path)
{
  openFiles({QString::fromStdString(path)});
  QApplication::processEvents();
  QApplication::processEvents();
}

void MainWindow::centreView()
{
  QApplication::processEvents();
  threeD_->renderer()->ResetCamera();
  threeD_->render();
}

vtkTubularNode* MainWindow::loadData(const std::string& path, const std::string& kind,
                                     const std::string& series, std::string& error)
{
  namespace fs = std::filesystem;
  std::error_code code;
  const std::string problem = tubular::fileProblem(path, tubular::PathKind::FileOrFolder);
  if (!problem.empty())
  {
    error = "'" + path + "': " + problem;
    return nullptr;
  }
  const QString lower = QString::fromStdString(path).toLower();
  std::string what = kind;
  if (what == "auto")
  {
    if (fs::is_directory(path, code) || tubular::isImagePath(path))
    {
      // Slicer pre-ticks "LabelMap" for names with label/labels/seg as a word.
      const QString base = QFileInfo(QString::fromStdString(path)).completeBaseName().toLower();
      const QStringList words = base.split(QRegularExpression("[^a-z0-9]+"), Qt::SkipEmptyParts);
      what = words.contains("label") || words.contains("labels") || words.contains("seg")
                 ? "labelmap"
                 : "volume";
    }
    else if (lower.endsWith(".mrk.json") || lower.endsWith(".fcsv"))
    {
      what = "markups";
    }
    else
    {
      what = "model";
    }
  }
  vtkTubularNode* node = nullptr;
  if (what == "model")
  {
    node = scene_->AddModelFromFile(path.c_str());
  }
  else if (what == "volume" || what == "labelmap")
  {
    std::string uid = series;
    if (uid.empty() && fs::is_directory(path, code))
    {
      try
      {
        const std::vector<DicomSeriesInfo> found = listDicomSeries(path);
        if (found.size() > 1 && !options_.testing && options_.script.isEmpty())
        {
          QStringList items;
          for (const DicomSeriesInfo& s : found)
          {
            items << tr("%1 (%2 files)").arg(QString::fromStdString(s.uid)).arg(s.files);
          }
          bool ok = false;
          const QString chosen = QInputDialog::getItem(
              this, tr("Choose a series"),
              tr("The folder holds %1 DICOM series:").arg(found.size()), items, 0, false, &ok);
          if (!ok)
          {
            error = "'" + path + "': no series chosen";
            return nullptr;
          }
          uid = found[items.indexOf(chosen)].uid;
        }
      }
      catch (const std::exception& e)
      {
        error = e.what();
        return nullptr;
      }
    }
    node = scene_->AddVolumeFromFile(path.c_str(), what == "labelmap",
                                     uid.empty() ? nullptr : uid.c_str());
  }
  else if (what == "markups")
  {
    // Named after its file, as models and volumes are.
    node = scene_->AddMarkupsFromFile(path.c_str());
  }
  else
  {
    error = "unknown kind '" + kind + "' (auto, model, volume, labelmap, markups)";
    return nullptr;
  }
  if (!node)
  {
    error = scene_->GetErrorMessage();
    return nullptr;
  }
  // Where it came from, for the data panel's tooltip (and kept with a saved scene).
  std::error_code absoluteError;
  const fs::path absolute = fs::absolute(path, absoluteError);
  node->SetAttribute("Workbench.SourceFile", absoluteError ? path.c_str() : absolute.c_str());
  addRecent(QString::fromStdString(path));
  return node;
}

bool MainWindow::loadScene(const std::string& folder, std::string& error)
{
  if (runner_->busy())
  {
    error = "a module is running; wait for it or cancel it";
    return false;
  }
  navigator_ = nullptr;
  navigationFlat_ = nullptr;
  navigationSurface_ = nullptr;
  if (!scene_->Load(folder.c_str()))
  {
    error = scene_->GetErrorMessage();
    return false;
  }
  framed3D_ = false;
  for (int i = 0; i < scene_->GetNumberOfNodes(); ++i)
  {
    if (auto* model = vtkTubularModelNode::SafeDownCast(scene_->GetNthNode(i));
        model && !display::isFlatModel(model))
    {
      frameModel(model);
      framed3D_ = true;
      break;
    }
  }
  for (LoadedModule& m : modules_)
  {
    m.panel->setScene(scene_);
  }
  // The modules link again what they linked (a dissection to the views), then the reading comes
  // back as it was saved: layout, cameras, window/level.
  for (LoadedModule& m : modules_)
  {
    m.module->sceneLoaded();
  }
  restoreViewState();
  QApplication::processEvents();
  setModified(false);
  addRecent(QString::fromStdString(folder));
  return true;
}

namespace
{

// The parameter node that keeps how the scene was being read (ModuleName "Workbench").
constexpr const char* kViewStateModule = "Workbench";

vtkTubularParameterNode* viewStateNode(vtkTubularScene* scene, bool create)
{
  for (int i = 0; i < scene->GetNumberOfNodes(); ++i)
  {
    auto* node = vtkTubularParameterNode::SafeDownCast(scene->GetNthNode(i));
    if (node && node->GetModuleName() && std::string(node->GetModuleName()) == kViewStateModule)
    {
      return node;
    }
  }
  if (!create)
  {
    return nullptr;
  }
  vtkNew<vtkTubularParameterNode> node;
  node->SetName("Workbench view");
  node->SetModuleName(kViewStateModule);
  scene->AddNode(node);
  return node;
}

std::string cameraText(vtkCamera* camera)
{
  std::ostringstream out;
  out.precision(17);
  const double* values[3] = {camera->GetPosition(), camera->GetFocalPoint(), camera->GetViewUp()};
  for (const double* v : values)
  {
    out << v[0] << "," << v[1] << "," << v[2] << ",";
  }
  out << camera->GetViewAngle() << "," << camera->GetParallelScale() << ","
      << camera->GetParallelProjection();
  return out.str();
}

bool applyCameraText(vtkCamera* camera, const char* text)
{
  if (!text)
  {
    return false;
  }
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
  {
    char* end = nullptr;
    v.push_back(std::strtod(item.c_str(), &end));
    if (*end || !std::isfinite(v.back()))
    {
      return false;
    }
  }
  if (v.size() != 12)
  {
    return false;
  }
  camera->SetPosition(v[0], v[1], v[2]);
  camera->SetFocalPoint(v[3], v[4], v[5]);
  camera->SetViewUp(v[6], v[7], v[8]);
  camera->SetViewAngle(v[9]);
  camera->SetParallelScale(v[10]);
  camera->SetParallelProjection(v[11] != 0.0);
  return true;
}

} // namespace

std::string MainWindow::currentWindowLevel()
{
  return windowLevel_->currentText().toStdString();
}

void MainWindow::storeViewState()
{
  vtkTubularParameterNode* state = viewStateNode(scene_, true);
  state->SetParameter("Layout", layout_.toStdString().c_str());
  state->SetParameter("Camera3D", cameraText(threeD_->renderer()->GetActiveCamera()).c_str());
  state->SetParameter("CameraFlat", cameraText(flat_->renderer()->GetActiveCamera()).c_str());
  state->SetParameter("WindowLevel", windowLevel_->currentText().toStdString().c_str());
  std::ostringstream crosshair;
  crosshair.precision(17);
  crosshair << crosshair_[0] << "," << crosshair_[1] << "," << crosshair_[2];
  state->SetParameter("Crosshair", crosshair.str().c_str());
}

void MainWindow::restoreViewState()
{
  vtkTubularParameterNode* state = viewStateNode(scene_, false);
  if (!state)
  {
    return;
  }
  if (const char* layout = state->GetParameter("Layout"); layout && *layout)
  {
    applyLayout(QString::fromUtf8(layout));
  }
  if (const char* preset = state->GetParameter("WindowLevel"); preset && *preset)
  {
    std::string ignored;
    setWindowLevelPreset(preset, ignored);
  }
  if (const char* crosshair = state->GetParameter("Crosshair"))
  {
    double ras[3];
    if (std::sscanf(crosshair, "%lf,%lf,%lf", &ras[0], &ras[1], &ras[2]) == 3)
    {
      setCrosshairRas(ras);
    }
  }
  QApplication::processEvents(); // the views take their sizes before their cameras
  if (applyCameraText(threeD_->renderer()->GetActiveCamera(), state->GetParameter("Camera3D")))
  {
    threeD_->renderer()->ResetCameraClippingRange();
    framed3D_ = true;
  }
  if (applyCameraText(flat_->renderer()->GetActiveCamera(), state->GetParameter("CameraFlat")))
  {
    flat_->renderer()->ResetCameraClippingRange();
  }
  renderAll();
}

bool MainWindow::saveScene(const std::string& folder, std::string& error)
{
  storeViewState();
  if (!scene_->Save(folder.c_str()))
  {
    error = scene_->GetErrorMessage();
    return false;
  }
  setModified(false);
  addRecent(QString::fromStdString(folder));
  return true;
}

bool MainWindow::loadDemo(const std::string& name, std::string& error)
{
  try
  {
    if (name == "colon")
    {
      phantoms::ColonSpec spec;
      spec.vertexCount = 60000;
      const phantoms::ColonPhantom colon = phantoms::colonPhantom(spec);
      vtkSmartPointer<vtkPolyData> surface = toPolyData(colon.mesh);
      vtkNew<vtkIntArray> labels;
      labels->SetName("PolypLabel");
      for (int label : colon.polypLabel)
      {
        labels->InsertNextValue(label);
      }
      surface->GetCellData()->AddArray(labels);
      vtkNew<vtkTubularModelNode> node;
      node->SetName("Colon phantom");
      node->SetAndObservePolyData(surface);
      scene_->AddNode(node);
      frameModel(node);
      return true;
    }
    if (name == "ct-colon")
    {
      phantoms::CTColonSpec spec;
      spec.size = {320, 320, 332};
      spec.colonLength = 600.0;
      spec.radius = 14.0;
      spec.gasPockets = 4;
      QApplication::setOverrideCursor(Qt::WaitCursor);
      const phantoms::CTColonPhantom phantom = phantoms::ctColonPhantom(spec);
      QApplication::restoreOverrideCursor();
      vtkNew<vtkTubularVolumeNode> volume;
      volume->SetName("CT colon phantom");
      vtkNew<vtkMatrix4x4> ijkToRas;
      volume->SetAndObserveImageData(toImageData(phantom.image, ijkToRas));
      volume->SetIJKToRASMatrix(ijkToRas);
      scene_->AddNode(volume);
      if (layout_ == "3D only" || layout_ == "3D + flat")
      {
        applyLayout(QStringLiteral("Four-Up"));
      }
      return true;
    }
  }
  catch (const std::exception& e)
  {
    QApplication::restoreOverrideCursor();
    error = std::string("demo data '") + name + "': " + e.what();
    return false;
  }
  error = "no demo data named '" + name + "' (colon, ct-colon)";
  return false;
}

void MainWindow::addRecent(const QString& path)
{
  if (options_.testing)
  {
    return;
  }
  QSettings settings("TubularShape", "TubularWorkbench");
  QStringList recent = settings.value("RecentFiles").toStringList();
  recent.removeAll(path);
  recent.prepend(path);
  while (recent.size() > 10)
  {
    recent.removeLast();
  }
  settings.setValue("RecentFiles", recent);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu()
{
  recentMenu_->clear();
  const QStringList recent =
      options_.testing
          ? QStringList()
          : QSettings("TubularShape", "TubularWorkbench").value("RecentFiles").toStringList();
  for (const QString& path : recent)
  {
    recentMenu_->addAction(path, this, [this, path] { openFiles({path}); });
  }
  recentMenu_->setEnabled(!recent.isEmpty());
}

bool MainWindow::askToSave()
{
  if (!modified_ || options_.testing || !options_.script.isEmpty())
  {
    return true;
  }
  const auto answer = QMessageBox::question(
      this, tr("Unsaved changes"), tr("The scene has changes that are not saved. Save them first?"),
      QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  if (answer == QMessageBox::Cancel)
  {
    return false;
  }
  if (answer == QMessageBox::Save)
  {
    const QString folder =
        QFileDialog::getSaveFileName(this, tr("Save the scene into a folder"), "scene");
    if (folder.isEmpty())
    {
      return false;
    }
    std::string error;
    if (!saveScene(folder.toStdString(), error))
    {
      QMessageBox::critical(this, tr("Save scene"), QString::fromStdString(error));
      return false;
    }
  }
  return true;
}

void MainWindow::closeEvent(QCloseEvent* event)
{
  if (!askToSave())
  {
    event->ignore();
    return;
  }
  if (runner_->busy())
  {
    runner_->cancel();
    runner_->wait(60.0);
  }
  event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event)
{
  if (event->mimeData()->hasUrls())
  {
    event->acceptProposedAction();
  }
}

void MainWindow::dropEvent(QDropEvent* event)
{
  QStringList paths;
  for (const QUrl& url : event->mimeData()->urls())
  {
    if (url.isLocalFile())
    {
      paths << url.toLocalFile();
    }
  }
  event->acceptProposedAction();
  // After the drop returns, as Slicer defers its Add Data dialog.
  QTimer::singleShot(0, this, [this, paths] { openFiles(paths); });
}

void MainWindow::showError(const QString& title, const QString& text)
{
  auto* box = new QMessageBox(QMessageBox::Critical, title, text, QMessageBox::Ok, this);
  box->setObjectName("ErrorMessageBox");
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->setWindowModality(Qt::NonModal);
  messageBoxes_.append(box);
  box->show();
  qWarning("%s: %s", title.toUtf8().constData(), text.toUtf8().constData());
}

// ---------------------------------------------------------------------------------------------
// Host

vtkTubularScene* MainWindow::scene()
{
  return scene_;
}

std::vector<std::string> MainWindow::moduleNames()
{
  std::vector<std::string> names;
  for (const LoadedModule& m : modules_)
  {
    names.push_back(m.module->name().toStdString());
  }
  return names;
}

std::string MainWindow::currentModule()
{
  ModulePanel* panel = currentPanel();
  return panel ? panel->module()->name().toStdString() : std::string();
}

bool MainWindow::selectModule(const std::string& name, std::string& error)
{
  const int index = moduleSelector_->findData(QString::fromStdString(name));
  if (index < 0)
  {
    QStringList names;
    for (const std::string& n : moduleNames())
    {
      names << QString::fromStdString(n);
    }
    error = "no module named '" + name + "'; the modules are: " + names.join(", ").toStdString();
    return false;
  }
  moduleSelector_->setCurrentIndex(index);
  QApplication::processEvents();
  return true;
}

bool MainWindow::runModule(const std::string& name, vtkTubularParameterNode* parameters,
                           const std::vector<vtkTubularNode*>& inputs,
                           const std::vector<vtkTubularNode*>& outputs,
                           std::vector<vtkTubularNode*>& results, std::string& error)
{
  LoadedModule* loaded = findModule(QString::fromStdString(name));
  if (!loaded)
  {
    selectModule(name, error);
    return false;
  }
  if (runner_->busy())
  {
    error = name + ": another module is running";
    return false;
  }
  const Description description = loaded->module->description();
  vtkNew<vtkTubularParameterNode> settings;
  QStringList known;
  for (const Setting& setting : description.settings)
  {
    known << setting.name;
    if (!setting.defaultValue.isEmpty())
    {
      settings->SetParameter(setting.name.toUtf8().constData(),
                             setting.defaultValue.toUtf8().constData());
    }
  }
  for (const std::string& key :
       parameters ? parameters->GetParameterNames() : std::vector<std::string>())
  {
    if (!known.contains(QString::fromStdString(key)))
    {
      error = name + " has no parameter '" + key +
              "'; its parameters are: " + known.join(", ").toStdString();
      return false;
    }
    settings->SetParameter(key.c_str(), parameters->GetParameter(key.c_str()));
  }
  const size_t required = std::count_if(description.inputs.begin(), description.inputs.end(),
                                        [](const Slot& s) { return !s.optional; });
  if (inputs.size() < required || inputs.size() > description.inputs.size())
  {
    error = name + " takes " + std::to_string(required) +
            (required == description.inputs.size()
                 ? ""
                 : " to " + std::to_string(description.inputs.size())) +
            " input nodes, not " + std::to_string(inputs.size());
    return false;
  }
  for (size_t i = 0; i < inputs.size(); ++i)
  {
    if (inputs[i] && !description.inputs[i].types.split('|').contains(
                         QString::fromUtf8(inputs[i]->GetNodeTagName())))
    {
      error = name + ": input " + std::to_string(i + 1) + " ('" + inputs[i]->GetName() +
              "') is a " + inputs[i]->GetNodeTagName() + " node, not " +
              description.inputs[i].types.toStdString();
      return false;
    }
  }
  std::vector<vtkTubularNode*> wanted = outputs;
  wanted.resize(std::max(outputs.size(), description.outputs.size()), nullptr);
  if (outputs.size() > description.outputs.size())
  {
    error = name + " has " + std::to_string(description.outputs.size()) + " outputs, not " +
            std::to_string(outputs.size());
    return false;
  }
  std::vector<vtkTubularNode*> given = inputs;
  given.resize(description.inputs.size(), nullptr);
  std::unique_ptr<Job> job = loaded->module->createJob(settings, given, wanted, error);
  if (!job)
  {
    return false;
  }
  bool ok = false, heard = false;
  QString message;
  std::vector<vtkSmartPointer<vtkTubularNode>> made;
  auto connection = connect(runner_, &JobRunner::finished, this,
                            [&](const QString&, bool success, bool, const QString& text,
                                const std::vector<vtkTubularNode*>& nodes, double)
                            {
                              if (heard)
                              {
                                return; // a later run's end, not ours
                              }
                              heard = true;
                              ok = success;
                              message = text;
                              made.assign(nodes.begin(), nodes.end());
                            });
  runner_->start(std::move(job), loaded->module, scene_);
  runner_->wait(1e9);
  disconnect(connection);
  if (!ok)
  {
    error = message.toStdString();
  }
  renderAll();
  results.clear();
  for (const vtkSmartPointer<vtkTubularNode>& node : made)
  {
    if (node->GetScene() == scene_)
    {
      results.push_back(node); // a result deleted meanwhile is not returned
    }
  }
  return ok;
}

std::vector<std::string> MainWindow::layoutNames()
{
  std::vector<std::string> names;
  for (const QString& name : ViewLayout::names())
  {
    names.push_back(name.toStdString());
  }
  return names;
}

std::string MainWindow::currentLayout()
{
  return layout_.toStdString();
}

bool MainWindow::setLayout(const std::string& name, std::string& error)
{
  if (!ViewLayout::names().contains(QString::fromStdString(name)))
  {
    error = "no layout named '" + name +
            "'; the layouts are: " + ViewLayout::names().join(", ").toStdString();
    return false;
  }
  applyLayout(QString::fromStdString(name));
  return true;
}

bool MainWindow::displayPositionOf(const std::string& name, const double lps[3], int pixel[2],
                                   std::string& error)
{
  RenderView* v = shownView(name, true, error);
  if (!v)
  {
    return false;
  }
  double ras[3];
  lpsToRas(lps, ras);
  double world[3] = {ras[0], ras[1], ras[2]};
  if (v == flat_)
  {
    NavigationResult result;
    if (!navigator_ || !navigator_->fromSurface(ras, result, error))
    {
      if (!navigator_)
      {
        error = "the flat view is not linked to a surface (run VirtualDissection)";
      }
      return false;
    }
    world[0] = result.flat[0];
    world[1] = result.flat[1];
    world[2] = 0.0;
  }
  if (!v->pixelOfWorld(world, pixel))
  {
    error = "the point is not on screen in the " + name + " view";
    return false;
  }
  return true;
}

bool MainWindow::windowPositionOf(const std::string& name, const int pixel[2], int window[2],
                                  std::string& error)
{
  RenderView* v = shownView(name, false, error);
  if (!v)
  {
    return false;
  }
  const QPoint at = v->vtkWidget()->mapTo(this, QPoint(pixel[0], pixel[1]));
  window[0] = at.x();
  window[1] = at.y();
  return true;
}

bool MainWindow::viewSize(const std::string& name, int size[2], std::string& error)
{
  RenderView* v = shownView(name, false, error);
  if (!v)
  {
    return false;
  }
  size[0] = v->vtkWidget()->width();
  size[1] = v->vtkWidget()->height();
  return true;
}

bool MainWindow::mouseInView(const std::string& name, int x, int y, bool twice, std::string& error)
{
  RenderView* v = shownView(name, true, error);
  if (!v)
  {
    return false;
  }
  if (twice)
  {
    QTest::mouseDClick(v->vtkWidget(), Qt::LeftButton, Qt::NoModifier, QPoint(x, y));
  }
  else
  {
    QTest::mouseClick(v->vtkWidget(), Qt::LeftButton, Qt::NoModifier, QPoint(x, y));
  }
  QApplication::processEvents();
  QApplication::processEvents();
  renderAll();
  return true;
}

bool MainWindow::click(const std::string& name, int x, int y, std::string& error)
{
  return mouseInView(name, x, y, false, error);
}

bool MainWindow::doubleClick(const std::string& name, int x, int y, std::string& error)
{
  return mouseInView(name, x, y, true, error);
}

std::vector<std::string> MainWindow::visibleViewNames()
{
  QApplication::processEvents();
  std::vector<std::string> names;
  for (RenderView* v : {static_cast<RenderView*>(threeD_), static_cast<RenderView*>(flat_),
                        static_cast<RenderView*>(slices_[0]), static_cast<RenderView*>(slices_[1]),
                        static_cast<RenderView*>(slices_[2])})
  {
    if (v->isVisible())
    {
      names.push_back(v->name().toStdString());
    }
  }
  return names;
}

void MainWindow::lookAt(const NavigationResult& result)
{
  vtkCamera* camera = threeD_->camera();
  camera->SetPosition(result.position);
  camera->SetFocalPoint(result.focalPoint);
  camera->SetViewUp(result.viewUp);
  camera->SetViewAngle(result.viewAngle);
  camera->OrthogonalizeViewUp();
  threeD_->renderer()->ResetCameraClippingRange();
}

void MainWindow::slicesTo(const double ras[3])
{
  setCrosshairRas(ras);
  // Centred on the spot and close enough to judge a polyp (80 mm across).
  for (SliceView* slice : slices_)
  {
    slice->centreOn(ras, 80.0);
  }
}

void MainWindow::goToFinding(int row)
{
  vtkTubularMarkupsNode* node = findingsNode(false);
  if (!node || row < 0 || row >= node->GetNumberOfControlPoints())
  {
    return;
  }
  double ras[3];
  node->GetNthControlPointPosition(row, ras);
  const char* label = node->GetNthControlPointLabel(row);
  goToSurfacePoint(ras, tr("Finding %1 of %2: %3")
                            .arg(row + 1)
                            .arg(node->GetNumberOfControlPoints())
                            .arg(QString::fromUtf8(label ? label : "")));
}

void MainWindow::goToSurfacePoint(const double ras[3], const QString& what)
{
  NavigationResult result;
  std::string error;
  if (navigator_ && navigator_->fromSurface(ras, result, error))
  {
    lookAt(result);
    display_->setMarkerScale(result.localScale);
    display_->setMarker(result.surface, result.flat);
  }
  else
  {
    threeD_->camera()->SetFocalPoint(ras);
    threeD_->renderer()->ResetCameraClippingRange();
    display_->setMarker(ras, nullptr);
  }
  slicesTo(ras);
  if (!what.isEmpty())
  {
    statusBar()->showMessage(what, 6000);
  }
  renderAll();
}

void MainWindow::addFindingAt(const double ras[3], const std::string& name, const std::string& note)
{
  const double lps[3] = {-ras[0], -ras[1], ras[2]};
  std::string error;
  if (!addFinding(lps, name, note, error))
  {
    statusBar()->showMessage(QString::fromStdString(error), 6000);
  }
}

void MainWindow::toggleMaximized(RenderView* view)
{
  if (viewLayout_->toggleMaximized(view))
  {
    renderAll();
  }
}

std::string MainWindow::dataPanelTooltip(const std::string& name)
{
  QApplication::processEvents();
  for (int i = 0; i < data_->topLevelItemCount(); ++i)
  {
    if (data_->topLevelItem(i)->text(0).toStdString() == name)
    {
      return data_->topLevelItem(i)->toolTip(0).toStdString();
    }
  }
  return "";
}

bool MainWindow::selectInDataPanel(const std::string& name, const std::string& key,
                                   std::string& error)
{
  QApplication::processEvents();
  QTreeWidgetItem* found = nullptr;
  for (int i = 0; i < data_->topLevelItemCount(); ++i)
  {
    if (data_->topLevelItem(i)->text(0).toStdString() == name)
    {
      found = data_->topLevelItem(i);
    }
  }
  if (!found)
  {
    error = "the data panel has no node named '" + name + "'";
    return false;
  }
  data_->clearSelection();
  data_->setCurrentItem(found);
  found->setSelected(true);
  activateWindow();
  data_->setFocus(Qt::OtherFocusReason);
  QApplication::processEvents();
  if (!key.empty())
  {
    const QKeySequence sequence(QString::fromStdString(key));
    if (sequence.isEmpty() || sequence[0] == Qt::Key_unknown)
    {
      error = "'" + key + "' is not a key";
      return false;
    }
    QTest::keyClick(data_, static_cast<Qt::Key>(sequence[0] & ~Qt::KeyboardModifierMask),
                    static_cast<Qt::KeyboardModifiers>(sequence[0] & Qt::KeyboardModifierMask));
    QApplication::processEvents();
    QApplication::processEvents();
  }
  return true;
}

bool MainWindow::viewWheel(const std::string& name, int steps, bool control, std::string& error)
{
  RenderView* v = shownView(name, true, error);
  if (!v)
  {
    return false;
  }
  QWidget* target = v->vtkWidget();
  const QPoint at(target->width() / 2, target->height() / 2);
  for (int i = 0; i < std::abs(steps); ++i)
  {
    QWheelEvent wheel(QPointF(at), QPointF(target->mapToGlobal(at)), QPoint(),
                      QPoint(0, steps > 0 ? 120 : -120), Qt::NoButton,
                      control ? Qt::ControlModifier : Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(target, &wheel);
    QApplication::processEvents();
  }
  renderAll();
  return true;
}

bool MainWindow::viewKey(const std::string& name, const std::string& key, std::string& error)
{
  RenderView* v = shownView(name, true, error);
  if (!v)
  {
    return false;
  }
  const QKeySequence sequence(QString::fromStdString(key));
  if (sequence.isEmpty() || sequence[0] == Qt::Key_unknown)
  {
    error = "'" + key + "' is not a key";
    return false;
  }
  const int combined = sequence[0];
  const auto code = static_cast<Qt::Key>(combined & ~Qt::KeyboardModifierMask);
  const auto modifiers = static_cast<Qt::KeyboardModifiers>(combined & Qt::KeyboardModifierMask);
  QWidget* target = v->vtkWidget();
  activateWindow();
  target->setFocus(Qt::OtherFocusReason);
  QApplication::processEvents();
  // As a key typed there: Qt's shortcut map sees it first, then the focused widget.
  QTest::keyClick(target, code, modifiers);
  QApplication::processEvents();
  QApplication::processEvents();
  renderAll();
  return true;
}

vtkCamera* MainWindow::camera(const std::string& name)
{
  RenderView* v = view(name);
  return v ? v->camera() : nullptr;
}

bool MainWindow::grabWindow(const std::string& path, std::string& error)
{
  QApplication::processEvents();
  renderAll();
  const QImage image = grab().toImage();
  if (image.isNull() || !image.save(QString::fromStdString(path), "PNG"))
  {
    error = "'" + path + "': the window image could not be written";
    return false;
  }
  return true;
}

void MainWindow::processEvents()
{
  QApplication::processEvents();
  renderAll();
}

bool MainWindow::pressButton(const std::string& text, std::string& error)
{
  const QString wanted = QString::fromStdString(text);
  QList<QAbstractButton*> candidates;
  if (ModulePanel* panel = currentPanel())
  {
    candidates = panel->findChildren<QAbstractButton*>();
  }
  candidates += findChildren<QAbstractButton*>();
  for (QAbstractButton* button : candidates)
  {
    if (button->isVisible() && button->text().remove('&') == wanted)
    {
      if (!button->isEnabled())
      {
        error = "the button '" + text + "' is disabled: " + button->toolTip().toStdString();
        return false;
      }
      QTest::mouseClick(button, Qt::LeftButton);
      QApplication::processEvents();
      return true;
    }
  }
  for (QAction* action : findChildren<QAction*>())
  {
    if (action->text().remove('&') == wanted)
    {
      action->trigger();
      QApplication::processEvents();
      return true;
    }
  }
  error = "no visible button '" + text + "'";
  return false;
}

std::string MainWindow::messageBoxText()
{
  QApplication::processEvents();
  for (const QPointer<QMessageBox>& box : messageBoxes_)
  {
    if (box && box->isVisible())
    {
      return box->text().toStdString();
    }
  }
  return "";
}

void MainWindow::closeMessageBoxes()
{
  for (const QPointer<QMessageBox>& box : messageBoxes_)
  {
    if (box)
    {
      box->close();
    }
  }
  messageBoxes_.clear();
  QApplication::processEvents();
}

bool MainWindow::isBusy()
{
  return runner_->busy();
}

bool MainWindow::waitForIdle(double seconds)
{
  const bool idle = runner_->wait(seconds);
  renderAll();
  return idle;
}

std::string MainWindow::panelStatus()
{
  ModulePanel* panel = currentPanel();
  return panel ? panel->status().toStdString() : std::string();
}

bool MainWindow::setPanelNode(const std::string& slot, vtkTubularNode* node, std::string& error)
{
  ModulePanel* panel = currentPanel();
  if (!panel)
  {
    error = "no module panel is shown";
    return false;
  }
  return panel->setNode(QString::fromStdString(slot), node, error);
}

bool MainWindow::setPanelParameter(const std::string& name, const std::string& value,
                                   std::string& error)
{
  ModulePanel* panel = currentPanel();
  if (!panel)
  {
    error = "no module panel is shown";
    return false;
  }
  return panel->setParameter(QString::fromStdString(name), QString::fromStdString(value), error);
}

std::vector<std::string> MainWindow::dataPanelNames()
{
  QApplication::processEvents();
  std::vector<std::string> names;
  for (int i = 0; i < data_->topLevelItemCount(); ++i)
  {
    names.push_back(data_->topLevelItem(i)->text(0).toStdString());
  }
  return names;
}

void MainWindow::consoleType(const std::string& line)
{
  consoleDock_->show();
  QLineEdit* input = console_->input();
  input->setFocus();
  input->setText(QString::fromStdString(line));
  QTest::keyClick(input, Qt::Key_Return);
  QApplication::processEvents();
}

std::string MainWindow::consoleKeys(const std::string& text, const std::string& key)
{
  consoleDock_->show();
  QLineEdit* input = console_->input();
  input->setFocus();
  if (!text.empty())
  {
    QTest::keyClicks(input, QString::fromStdString(text));
  }
  const std::map<std::string, Qt::Key> keys = {
      {"Tab", Qt::Key_Tab}, {"Up", Qt::Key_Up}, {"Down", Qt::Key_Down}, {"Return", Qt::Key_Return}};
  const auto found = keys.find(key);
  if (found != keys.end())
  {
    QTest::keyClick(input, found->second);
  }
  QApplication::processEvents();
  return input->text().toStdString();
}

std::string MainWindow::consoleText()
{
  QApplication::processEvents();
  return console_->outputText().toStdString();
}

bool MainWindow::setWindowLevelPreset(const std::string& name, std::string& error)
{
  for (const Preset& preset : kPresets)
  {
    if (name == preset.name)
    {
      for (SliceView* slice : slices_)
      {
        slice->setWindowLevel(preset.window, preset.level);
      }
      windowLevel_->setCurrentText(preset.name);
      return true;
    }
  }
  error = "no window/level preset '" + name + "' (CT-Abdomen, CT-Bone, CT-Lung, CT-Brain)";
  return false;
}

void MainWindow::crosshair(double lps[3])
{
  lps[0] = -crosshair_[0];
  lps[1] = -crosshair_[1];
  lps[2] = crosshair_[2];
}

bool MainWindow::setOverlay(const std::string& arrayName, std::string& error)
{
  return display_->setOverlay(arrayName, error);
}

bool MainWindow::marker(double lps[3])
{
  double ras[3];
  if (!display_->marker(ras))
  {
    return false;
  }
  lpsToRas(ras, lps);
  return true;
}

vtkTubularNode* MainWindow::addFinding(const double lps[3], const std::string& name,
                                       const std::string& note, std::string& error)
{
  for (int k = 0; k < 3; ++k)
  {
    if (!std::isfinite(lps[k]))
    {
      error = "a finding needs a finite position";
      return nullptr;
    }
  }
  vtkTubularMarkupsNode* node = findingsNode(true);
  const std::string label =
      name.empty() ? "F-" + std::to_string(node->GetNumberOfControlPoints() + 1) : name;
  const int index = node->AddControlPoint(-lps[0], -lps[1], lps[2], label.c_str());
  node->SetNthControlPointDescription(index, note.c_str());
  return node;
}

bool MainWindow::exportFindings(const std::string& path, std::string& error)
{
  vtkTubularMarkupsNode* node = findingsNode(false);
  if (!node || node->GetNumberOfControlPoints() == 0)
  {
    error = "there are no findings to export";
    return false;
  }
  try
  {
    tubular::writeMarkups(node, path);
  }
  catch (const std::exception& e)
  {
    error = e.what();
    return false;
  }
  return true;
}

double MainWindow::measure(const double a[3], const double b[3], std::string& error)
{
  for (int k = 0; k < 3; ++k)
  {
    if (!std::isfinite(a[k]) || !std::isfinite(b[k]))
    {
      error = "the ruler needs two finite points";
      return -1.0;
    }
  }
  vtkNew<vtkTubularMarkupsNode> line;
  line->SetMarkupType("Line");
  line->SetName(("Ruler " + std::to_string(++rulerCount_)).c_str());
  line->AddControlPoint(-a[0], -a[1], a[2]);
  line->AddControlPoint(-b[0], -b[1], b[2]);
  line->SetAttribute(display::Color, "1.0,0.9,0.2");
  scene_->AddNode(line);
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

} // namespace tubular::workbench
