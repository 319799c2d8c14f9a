#pragma once

// Slicer CLI modules as Workbench modules: each executable of the CLI folder with an XML
// description (a sibling <name>.xml, else the output of `<name> --xml`) gets a panel generated
// from the XML (groups as collapsible sections, node selectors for its images, models, tables
// and markups) and runs as a process: inputs written to temporary files, progress read from
// <filter-progress>, Cancel terminating the process, outputs read back into nodes.

#include "WorkbenchModule.h"

#include <QStringList>

#include <memory>
#include <vector>

namespace tubular::workbench
{

/// The CLI modules of `folder`; a name already in `taken` gets " (CLI)" appended. Problems (an
/// executable without a description, an XML that does not parse) are added to `problems`.
std::vector<std::unique_ptr<Module>>
discoverCliModules(const QString& folder, const QStringList& taken, QStringList& problems);

} // namespace tubular::workbench
