"""The running TubularWorkbench, from its Python console or a --python-script.

    import tubularshape.workbench as wb
    scene = wb.scene()                         # the scene the window shows (not a copy)
    colon = wb.loadModel("colon.vtp")
    param = wb.runModule("CylParam", {"Method": "conformal"}, [colon])[0]
    flat = wb.runModule("VirtualDissection", {}, [param])[0]
    wb.setLayout("3D + flat")
    x, y = wb.flatView().displayPositionOf(polyp_lps)
    wb.flatView().click(x, y)                  # the 3D camera moves to the spot
    wb.grabWindow("window.png")

Points given to and returned by these functions are LPS millimetres (as in files); the scene
and camera() are RAS millimetres, as in Slicer. Failures raise TubularShapeError with the
application's message. Outside the application every function raises TubularShapeError.
"""

from . import TubularShapeError, vtkTubularParameterNode
from .TubularWorkbenchBridge import vtkTubularWorkbenchBridge  # noqa: F401 (Python knows the class)

_bridge = None


def _attach(bridge):
    """Called by the application when its interpreter starts."""
    global _bridge
    _bridge = bridge


def _host():
    if _bridge is None or not _bridge.HasHost():
        raise TubularShapeError("not running inside TubularWorkbench (start it with "
                                "TubularWorkbench, or use the functions of tubularshape)")
    return _bridge


def _checked(ok):
    if not ok:
        raise TubularShapeError(_bridge.GetErrorMessage())
    return ok


def _lines(text):
    return [line for line in text.split("\n") if line]


def _text(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return ",".join(_text(v) for v in value)
    return str(value)


class Application:
    """The application object (what app() returns)."""

    def moduleNames(self):
        return _lines(_host().GetModuleNames())

    def currentModule(self):
        return _host().GetCurrentModule()

    def layoutNames(self):
        return _lines(_host().GetLayoutNames())

    def currentLayout(self):
        return _host().GetCurrentLayout()

    def visibleViews(self):
        """The names of the views on screen."""
        return _lines(_host().GetVisibleViewNames())

    def currentWindowLevel(self):
        """The window/level preset of the slice views, as the toolbar names it."""
        return _host().GetCurrentWindowLevel()

    def isSceneModified(self):
        return bool(_host().IsSceneModified())

    def dataPanelNames(self):
        """The node names the data panel lists, top to bottom."""
        return _lines(_host().GetDataPanelNames())

    def consoleType(self, line):
        """Types a line into the Python console and presses Return (through Qt key events)."""
        _host().ConsoleType(line)

    def consoleKeys(self, text="", key=""):
        """Types `text` into the console's input without Return, then presses `key` ("Tab",
        "Up", "Down", "Return" or ""); returns the input line."""
        return _host().ConsoleKeys(text, key)

    def consoleText(self):
        """Everything the console shows."""
        return _host().GetConsoleText()

    def pressButton(self, text):
        """Clicks (through Qt events) the visible button with this text in the module panel,
        the view tool bar or the main window."""
        _checked(_host().PressButton(text))

    def messageBoxText(self):
        """The text of the message box on screen ("" when none)."""
        return _host().GetMessageBoxText()

    def closeMessageBoxes(self):
        _host().CloseMessageBoxes()

    def isBusy(self):
        return bool(_host().IsBusy())

    def waitForIdle(self, timeout=600.0):
        """Processes events until no module runs; raises after `timeout` seconds."""
        _checked(_host().WaitForIdle(float(timeout)))

    def panelStatus(self):
        """The module panel's status line ("Completed (3.2 s)", "Cancelled", ...)."""
        return _host().GetPanelStatus()

    def setPanelNode(self, slot, node):
        """Selects `node` in the current panel's node selector labelled `slot`."""
        _checked(_host().SetPanelNode(slot, node))

    def setPanelParameter(self, name, value):
        """Sets a setting of the current panel (and its parameter node)."""
        _checked(_host().SetPanelParameter(name, _text(value)))


_application = Application()


def app():
    _host()
    return _application


def scene():
    return _host().GetScene()


def loadData(path, kind="auto", series=""):
    """Loads a model, volume, label map, markups file or DICOM folder into the scene."""
    import os

    node = _host().LoadData(os.fsdecode(path), kind, series)
    if node is None:
        raise TubularShapeError(_bridge.GetErrorMessage())
    return node


def dataPanelTooltip(name):
    """The tooltip of the data panel's row of the node named `name`: the whole name, its kind,
    the file it came from ("" when there is no such row)."""
    return _host().GetDataPanelTooltip(str(name))


def selectInDataPanel(name, key=""):
    """Selects the node's row in the data panel (the panel gets the focus) and, with `key`,
    presses that key there, as a user would ("Delete")."""
    _checked(_host().SelectInDataPanel(str(name), str(key)))


def openFile(path):
    """Opens a file as File > Add Data does: a bad file gets a message box (see
    app().messageBoxText()), new data is framed in the 3D view."""
    import os

    _host().OpenFile(os.fsdecode(path))


def loadModel(path):
    return loadData(path, "model")


def loadVolume(path, labelMap=False):
    return loadData(path, "labelmap" if labelMap else "volume")


def loadScene(folder):
    import os

    _checked(_host().LoadScene(os.fsdecode(folder)))


def saveScene(folder):
    import os

    _checked(_host().SaveScene(os.fsdecode(folder)))


def loadDemo(name="colon"):
    """Loads a demo data set, as the File menu does: "colon" (a colon surface with polyps) or
    "ct-colon" (a CT colonography volume)."""
    _checked(_host().LoadDemo(name))


def selectModule(name):
    _checked(_host().SelectModule(name))


def runModule(name, parameters=None, inputs=(), outputs=None):
    """Runs a module as its panel's Apply does and waits for it. `parameters`: a dict with the
    names of the module's parameter node; `inputs`: nodes; `outputs`: nodes to fill, or None for
    new nodes. Returns the output nodes, the main one first."""
    import vtkmodules.vtkCommonCore as vc

    host = _host()
    settings = vtkTubularParameterNode()
    for key, value in (parameters or {}).items():
        settings.SetParameter(str(key), _text(value))
    if not isinstance(inputs, (list, tuple)):
        inputs = [inputs]
    given = vc.vtkCollection()
    for node in inputs:
        given.AddItem(node)
    wanted = None
    if outputs is not None:
        if not isinstance(outputs, (list, tuple)):
            outputs = [outputs]
        wanted = vc.vtkCollection()
        for node in outputs:
            wanted.AddItem(node if node is not None else vc.vtkObject())
    results = host.RunModule(name, settings, given, wanted)
    if results is None:
        raise TubularShapeError(host.GetErrorMessage())
    return [results.GetItemAsObject(i) for i in range(results.GetNumberOfItems())]


def setLayout(name):
    _checked(_host().SetLayout(name))


def grabWindow(path):
    """Writes a PNG of the whole main window."""
    import os

    _checked(_host().GrabWindow(os.fsdecode(path)))


def processEvents():
    _host().ProcessEvents()


def setWindowLevelPreset(name):
    """"CT-Abdomen", "CT-Lung", "CT-Bone" or "CT-Brain", as Slicer names them."""
    _checked(_host().SetWindowLevelPreset(name))


def crosshair():
    """The slice views' crosshair, LPS."""
    point = [0.0, 0.0, 0.0]
    _host().GetCrosshair(point)
    return tuple(point)


def coverage():
    """The share of the colon wall (0 to 1) the endoluminal view has seen so far: flat-view
    clicks and the fly-through count what their camera sees (within 60 mm, in view, facing it,
    not hidden by a fold); -1 before any."""
    return _host().GetCoverage()


def marker():
    """The navigation marker (the last spot clicked in the flat or 3D view), LPS."""
    point = [0.0, 0.0, 0.0]
    _checked(_host().GetMarker(point))
    return tuple(point)


def setOverlay(array_name):
    """Colours the flat view by a cell or point array ("" for the shaded wall alone)."""
    _checked(_host().SetOverlay(array_name or ""))


def addFinding(point_lps, name="", note=""):
    """Adds a finding (a markups point with a name and a note) to the findings list."""
    node = _host().AddFinding([float(v) for v in point_lps], name, note)
    if node is None:
        raise TubularShapeError(_bridge.GetErrorMessage())
    return node


def exportFindings(path):
    """Writes the findings list as a Slicer markups file (.mrk.json)."""
    import os

    _checked(_host().ExportFindings(os.fsdecode(path)))


def measure(a_lps, b_lps):
    """The ruler: a line between two points, added to the scene; returns its length in mm."""
    length = _host().Measure([float(v) for v in a_lps], [float(v) for v in b_lps])
    if length < 0:
        raise TubularShapeError(_bridge.GetErrorMessage())
    return length


class View:
    """One view of the main window: "3D", "flat", "Red", "Yellow" or "Green"."""

    def __init__(self, name):
        self.name = name

    def __repr__(self):
        return "<TubularWorkbench view %s>" % self.name

    def displayPositionOf(self, point_lps):
        """The widget pixel (x, y from the top-left corner) where a surface point is drawn."""
        pixel = [0, 0]
        _checked(_host().DisplayPositionOf(self.name, [float(v) for v in point_lps], pixel))
        return tuple(pixel)

    def windowPositionOf(self, pixel):
        """Where a widget pixel of this view lies in grabWindow()'s image."""
        window = [0, 0]
        _checked(_host().WindowPositionOf(self.name, [int(pixel[0]), int(pixel[1])], window))
        return tuple(window)

    def size(self):
        size = [0, 0]
        _checked(_host().GetViewSize(self.name, size))
        return tuple(size)

    def click(self, x, y):
        """A real mouse press and release at this widget pixel, through Qt events."""
        _checked(_host().Click(self.name, int(x), int(y)))

    def doubleClick(self, x, y):
        """A real mouse double-click at this widget pixel: the view is shown alone, or the
        layout comes back."""
        _checked(_host().DoubleClick(self.name, int(x), int(y)))

    def key(self, key):
        """A real key press and release in this view (it gets the keyboard focus first):
        "3", "w", "Delete", "Left", "Ctrl+Z", ..."""
        _checked(_host().ViewKey(self.name, str(key)))

    def wheel(self, steps, control=False):
        """Real wheel notches at the view's centre (positive: away from the user), with Ctrl
        held when `control`."""
        _checked(_host().ViewWheel(self.name, int(steps), bool(control)))

    def camera(self):
        """The view's vtkCamera (RAS millimetres)."""
        camera = _host().GetCamera(self.name)
        if camera is None:
            raise TubularShapeError(_bridge.GetErrorMessage())
        return camera


def threeDView():
    return View("3D")


def flatView():
    return View("flat")


def sliceView(name):
    """"Red" (axial), "Yellow" (sagittal) or "Green" (coronal)."""
    return View(name)
