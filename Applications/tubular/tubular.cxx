// tubular: the suite's command for people at a shell. Each subcommand calls the same code as
// the corresponding Slicer CLI module.
#include "ColonRegistrationCommand.h"
#include "CylParamCommand.h"
#include "Demo.h"
#include "PlateDesignCommand.h"
#include "PolypCandidatesCommand.h"
#include "SegmentCommand.h"
#include "TubularSSMAnalysisCommand.h"
#include "TubularSSMCommand.h"
#include "VirtualDissectionCommand.h"
#include "vtkTubularSSMAnalysisLogic.h"

#include "Core/Errors.h"
#include "IO/ImageConversion.h"
#include "IO/ImageIO.h"
#include "IO/MeshConversion.h"
#include "IO/MeshIO.h"
#include "IO/PhantomFiles.h"
#include "Mesh/MeshTopology.h"
#include "Phantoms/CTPhantoms.h"
#include "Phantoms/DefectPhantoms.h"
#include "Phantoms/PolypPhantoms.h"
#include "Phantoms/TubePhantoms.h"

#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#ifndef TUBULAR_VERSION
#define TUBULAR_VERSION "unknown"
#endif

namespace
{

const char* kUsage = R"(tubular - cylindrical parameterization of tubular anatomy

Usage:
  tubular param <input> <output> [options]   map a tube onto a cylinder of optimal length
                                             (the options of the CylParam module; see
                                             'tubular param --help')
  tubular unfold <input> <flat> [options]    unfold a colon to a flat dissection view and
                                             navigate it (the options of VirtualDissection;
                                             see 'tubular unfold --help')
    tubular polyps <colon> <candidates.mrk.json> [options]
                                             polyp candidates on a colon surface, in rank
                                             order with their sizes (the options of
                                             PolypCandidates; see 'tubular polyps --help')
  tubular register <source> <target> <points.mrk.json> <target points.mrk.json> [options]
                                             prone-supine registration: the points of one
                                             scan of a colon found again on the other (the
                                             options of ColonRegistration; see
                                             'tubular register --help')
  tubular segment <image> <surface> [options]
                                             segment a CT volume or label map into a clean
                                             surface, opened at both ends for a tube (the
                                             options of TubularSegment; see
                                             'tubular segment --help')
  tubular ssm build <folder> <model folder> [options]
                                             a statistical shape model with optimized
                                             correspondence from a folder of segmentations
                                             (the options of TubularSSM; see
                                             'tubular ssm build --help')
  tubular ssm analyze <model folder> <report folder> [options]
                                             the model's quality, shape space and group
                                             differences as a report (the options of
                                             TubularSSMAnalysis)
  tubular ssm fit <model folder> <surface> <output folder> [--side L|R] [--threads N]
                                             is this bone unusual? a new subject fitted to
                                             the model: coefficients (SD), Mahalanobis
                                             distance, residual map
  tubular plates <model folder> <plates folder> --regionBox a0,a1,t0,t1 [options]
                                             fixation-plate shapes that fit the population of
                                             a TubularSSM model (the options of PlateDesign;
                                             see 'tubular plates --help')
  tubular topology <surface>                 print the topology of a surface and whether it
                                             is a valid tube
  tubular phantom <name> <output> [vertices] write a built-in phantom: cylinder, annulus,
                                                                                          cone, vessel, colon, bone (surfaces), colon-handle
                                             and closed-colon-handle (a fold touching the
                                             opposite wall: genus 1, open or closed),
                                             polyp-colon (crescent folds between three
                                             teniae, 9 sessile polyps of 4-12 mm), or
                                             ct-colon, ct-bone (CT volumes: .nrrd .nii.gz
                                             .nii .mha)
  tubular phantom clavicles <folder> [count] [voxel mm]
                                             a population of clavicle-like label maps with
                                             subjects.csv (default 12 subjects, 1 mm voxels)
  tubular phantom supine-prone <folder> [vertices] [--collapsed]
                                             two scans of one colon with a known
                                             correspondence: supine.vtk, prone.vtk and
                                             their polyps (default 42,000 vertices)
  tubular phantom tubes <folder> [count] [vertices] [seed]
                                             open tubes in random poses with a known
                                             correspondence (a bump near one end, a sliding
                                             swelling), subjects.csv and features.csv
                                             (default 16 tubes of 5,808 vertices)
  tubular demo [folder]                      run the demo on built-in data (default:
                                             demo-output)
  tubular --help | --version

Surfaces: .vtk .vtp .stl .ply .obj, read as LPS unless the file says SPACE=RAS; written in
LPS with the SPACE tag, as 3D Slicer does. Images: .nrrd .nii .nii.gz .mha, a DICOM file or a
folder holding a DICOM series. Points on the command line are LPS millimetres.
)";

// True when the arguments ask for help (-h, --help).
bool asksForHelp(const std::vector<std::string>& args)
{
  return std::any_of(args.begin(), args.end(),
                     [](const std::string& a) { return a == "--help" || a == "-h"; });
}

constexpr const char* kTopologyHelp = R"(usage: tubular topology <surface>

Prints the topology of a surface (.vtk .vtp .stl .ply .obj): its components, boundary loops and
their sizes, genus, non-manifold edges and vertices, degenerate triangles, orientability, and
whether it is a valid tube (one component, two boundary loops, genus 0, manifold). Exit 0 when
the file was read, 1 when it cannot be.
)";

constexpr const char* kPhantomHelp = R"(usage:
  tubular phantom <name> <output> [vertices]
      a built-in surface (about `vertices` vertices, default 20,000): cylinder, annulus, cone,
            vessel, colon, bone, colon-handle, closed-colon-handle, polyp-colon; or a CT volume: ct-colon,
      ct-bone (.nrrd .nii.gz .nii .mha)
  tubular phantom ct-colon <output> [--fluid mm] [--prone] [--collapsed]
      the CT colonography phantom with tagged fluid (+600 HU) pooled `mm` deep at the
      dependent side of two long stretches of the colon (default none), scanned supine or
      prone (the fluid on the other side, the transverse colon sagging anteriorly), or
      collapsed over two stretches of 40 mm (three air segments)
  tubular phantom clavicles <folder> [count] [voxel mm]
      clavicle-like label maps of two groups and both sides with subjects.csv (default 12, 1 mm)
  tubular phantom supine-prone <folder> [vertices] [--collapsed]
      two scans of one material colon for prone-supine registration: the prone on another
      centreline, stretched along by +-15 %, twisted by +-35 degrees, distended by +-15 %,
      rolled by 120 degrees, the body turned over, from its other end, 8 % longer, on its own
      mesh; supine.vtk, prone.vtk (`vertices` for the supine, default 42,000; three quarters
      for the prone) and the polyps of each, same labels, as supine-polyps.mrk.json and
      prone-polyps.mrk.json (the known answer); --collapsed: the prone collapsed over two
      stretches of 40 mm around two of the polyps, in three segments (cell array Segment)
  tubular phantom tubes <folder> [count] [vertices] [seed]
      open tubes in random poses with a known correspondence: a bump near one end at a fixed
      angle and a swelling further along, both placed independently of the tube's length, half
      of them with the other end first; subjects.csv and features.csv (the features, LPS)
      (default 16 tubes of 5,808 vertices, seed 21)
)";

constexpr const char* kFitHelp =
    R"(usage: tubular ssm fit <model folder> <subject> <output folder> [--side L|R] [--threads N]

Fits a new subject (a surface, label map, CT volume or DICOM folder) to a TubularSSM model: it is
prepared as the model's subjects were, corresponded to the model (rigid, then the model's levels,
the model's subjects held fixed), and described by its coefficients along the modes (in standard
deviations), its Mahalanobis distance over the modes that hold 99 % of the variance and the
distance of each landmark to the model's best reconstruction. Writes fit.vtp (the subject at the
model's landmarks, point array Residual), fit.json and coefficients.csv into the output folder
(new, empty or written by this command before); fit.vtp lies in the subject's own coordinates
with the matrix SubjectToModel, as the model's corresponded/ files. --side L mirrors a left subject
as the model's left subjects were, --side R does not; without --side both are tried and the one
the model describes better (lower description length) is kept, and the report says which. Only
the modes that hold 99 % of the variance are fitted; the rest are reported. Exit 0 when fitted, 1 when the inputs are refused, 2 for a bad command line.
)";

int topology(const std::vector<std::string>& args)
{
  if (asksForHelp(args))
  {
    std::cout << kTopologyHelp;
    return 0;
  }
  if (args.size() != 1)
  {
    std::cerr << "tubular topology: expects one surface file\n";
    return 2;
  }
  try
  {
    const tubular::TriangleMesh mesh = tubular::toTriangleMesh(tubular::readSurface(args[0]));
    const tubular::TopologyReport report = tubular::analyzeTopology(mesh);
    std::cout << args[0] << "\n" << report.toString();
    const auto problems = tubular::tubeProblems(report);
    if (problems.empty())
    {
      std::cout << "a valid tube\n";
    }
    for (const auto& problem : problems)
    {
      std::cout << "not a tube: " << problem << "\n";
    }
    return 0;
  }
  catch (const tubular::Error& error)
  {
    std::cerr << "tubular topology: " << error.what() << "\n";
    return 1;
  }
}

int clavicles(const std::vector<std::string>& args)
{
  if (args.size() < 2 || args.size() > 4)
  {
    std::cerr << "tubular phantom clavicles: expects <folder> [count] [voxel mm]\n";
    return 2;
  }
  char* end = nullptr;
  const long count = args.size() > 2 ? std::strtol(args[2].c_str(), &end, 10) : 12;
  if (args.size() > 2 && (*end != '\0' || count < 3 || count > 500))
  {
    std::cerr << "tubular phantom clavicles: the count must be a whole number from 3 to 500\n";
    return 2;
  }
  const double spacing = args.size() > 3 ? std::strtod(args[3].c_str(), &end) : 1.0;
  if (args.size() > 3 && (*end != '\0' || !(spacing >= 0.2 && spacing <= 3.0)))
  {
    std::cerr << "tubular phantom clavicles: the voxel size must be between 0.2 and 3 mm\n";
    return 2;
  }
  try
  {
    tubular::writeClaviclePopulation(args[1], static_cast<int>(count), spacing);
    std::cout << "wrote " << count << " clavicle label maps and subjects.csv to " << args[1]
              << "\n";
    return 0;
  }
  catch (const tubular::Error& error)
  {
    std::cerr << "tubular phantom clavicles: " << error.what() << "\n";
    return 1;
  }
}

int featureTubes(const std::vector<std::string>& args)
{
  if (args.size() < 2 || args.size() > 5)
  {
    std::cerr << "tubular phantom tubes: expects <folder> [count] [vertices] [seed]\n";
    return 2;
  }
  char* end = nullptr;
  const long count = args.size() > 2 ? std::strtol(args[2].c_str(), &end, 10) : 16;
  if (args.size() > 2 && (*end != '\0' || count < 3 || count > 1000))
  {
    std::cerr << "tubular phantom tubes: the count must be a whole number from 3 to 1000\n";
    return 2;
  }
  const long vertices = args.size() > 3 ? std::strtol(args[3].c_str(), &end, 10) : 48 * 121;
  if (args.size() > 3 && (*end != '\0' || vertices < 500 || vertices > 2000000))
  {
    std::cerr << "tubular phantom tubes: the vertex count must be a whole number from 500 to "
                 "2000000\n";
    return 2;
  }
  const long seed = args.size() > 4 ? std::strtol(args[4].c_str(), &end, 10) : 21;
  if (args.size() > 4 && (*end != '\0' || seed < 0))
  {
    std::cerr << "tubular phantom tubes: the seed must be a whole number from 0\n";
    return 2;
  }
  tubular::phantoms::FeatureTubeSpec spec;
  spec.count = static_cast<int>(count);
  spec.seed = static_cast<std::uint64_t>(seed);
  // Rings of about square cells on a tube about 15 radii long.
  spec.around = std::max(12, static_cast<int>(std::lround(std::sqrt(vertices / 2.5))));
  spec.along = std::max(8, static_cast<int>(vertices / spec.around));
  try
  {
    tubular::writeFeatureTubePopulation(args[1], spec);
    std::cout << "wrote " << count << " tubes of " << spec.around * spec.along
              << " vertices, subjects.csv and features.csv to " << args[1] << "\n";
    return 0;
  }
  catch (const tubular::Error& error)
  {
    std::cerr << "tubular phantom tubes: " << error.what() << "\n";
    return 1;
  }
}

int supineProne(const std::vector<std::string>& input)
{
  std::vector<std::string> args;
  bool collapsed = false;
  for (const std::string& a : input)
  {
    if (a == "--collapsed")
    {
      collapsed = true;
    }
    else
    {
      args.push_back(a);
    }
  }
  if (args.size() < 2 || args.size() > 3)
  {
    std::cerr << "tubular phantom supine-prone: expects <folder> [vertices] [--collapsed]\n";
    return 2;
  }
  char* end = nullptr;
  const long vertices = args.size() > 2 ? std::strtol(args[2].c_str(), &end, 10) : 42000;
  if (args.size() > 2 && (*end != '\0' || vertices < 5000 || vertices > 4000000))
  {
    std::cerr << "tubular phantom supine-prone: the vertex count must be a whole number from "
                 "5000 to 4000000\n";
    return 2;
  }
  try
  {
    const int polyps =
        tubular::writeSupineProneScans(args[1], static_cast<int>(vertices), 0, collapsed);
    std::cout << "wrote supine.vtk, prone.vtk" << (collapsed ? " (in three segments)" : "")
              << " and " << polyps << " polyps (supine-polyps.mrk.json, prone-polyps.mrk.json) to "
              << args[1] << "\n";
    return 0;
  }
  catch (const tubular::Error& error)
  {
    std::cerr << "tubular phantom supine-prone: " << error.what() << "\n";
    return 1;
  }
}

int phantom(const std::vector<std::string>& args)
{
  if (asksForHelp(args))
  {
    std::cout << kPhantomHelp;
    return 0;
  }
  if (!args.empty() && args[0] == "clavicles")
  {
    return clavicles(args);
  }
  if (!args.empty() && args[0] == "tubes")
  {
    return featureTubes(args);
  }
  if (!args.empty() && args[0] == "supine-prone")
  {
    return supineProne(args);
  }
  namespace ph = tubular::phantoms;
  ph::CTColonSpec ctColon;
  if (!args.empty() && args[0] == "ct-colon" && args.size() > 2)
  {
    // Options of the CT colon: --fluid mm, --prone.
    std::vector<std::string> rest(args.begin() + 2, args.end());
    for (size_t i = 0; i < rest.size(); ++i)
    {
      if (rest[i] == "--prone")
      {
        ctColon.prone = true;
      }
      else if (rest[i] == "--collapsed")
      {
        ctColon.collapsed = {{0.34, 0.38}, {0.63, 0.67}};
      }
      else if (rest[i] == "--fluid" && i + 1 < rest.size())
      {
        char* end = nullptr;
        const double depth = std::strtod(rest[i + 1].c_str(), &end);
        if (rest[i + 1].empty() || *end || !(depth >= 0.0 && depth <= 20.0))
        {
          std::cerr << "tubular phantom ct-colon: the fluid depth must be a number of mm from 0 "
                       "to 20, not '"
                    << rest[i + 1] << "'\n";
          return 2;
        }
        ctColon.fluidDepth = depth;
        ++i;
      }
      else
      {
        std::cerr << "tubular phantom ct-colon: unknown option '" << rest[i]
                  << "' (--fluid mm, --prone, --collapsed)\n";
        return 2;
      }
    }
  }
  else if (args.size() < 2 || args.size() > 3)
  {
    std::cerr << "tubular phantom: expects <name> <output> [vertices]\n";
    return 2;
  }
  if (args[0] == "ct-colon" || args[0] == "ct-bone")
  {
    try
    {
      vtkNew<vtkMatrix4x4> ijkToRas;
      const ph::VoxelImage image =
          args[0] == "ct-colon" ? ph::ctColonPhantom(ctColon).image : ph::ctBonePhantom().image;
      tubular::writeImage(tubular::toImageData(image, ijkToRas), ijkToRas, args[1]);
      return 0;
    }
    catch (const tubular::Error& error)
    {
      std::cerr << "tubular phantom: " << error.what() << "\n";
      return 1;
    }
  }
  long vertices = 20000;
  if (args.size() == 3)
  {
    char* end = nullptr;
    errno = 0;
    vertices = std::strtol(args[2].c_str(), &end, 10);
    if (args[2].empty() || *end || errno == ERANGE || vertices < 100 || vertices > 20000000)
    {
      std::cerr << "tubular phantom: the vertex count must be a whole number from 100 to "
                   "20000000, not '"
                << args[2] << "'\n";
      return 2;
    }
  }
  const int around = std::max(12, static_cast<int>(std::sqrt(vertices / 4.0)));
  const int along = std::max(4, static_cast<int>(vertices / around));
  const std::map<std::string, std::function<tubular::TriangleMesh()>> makers = {
      {"cylinder", [&] { return ph::openCylinder(10.0, 60.0, around, along); }},
      {"annulus", [&] { return ph::planarAnnulus(10.0, 30.0, around, std::max(4, along / 4)); }},
      {"cone", [&] { return ph::coneFrustum(15.0, 7.0, 60.0, around, along); }},
      {"vessel", [&] { return ph::curvedVessel(4.0, 80.0, around, along); }},
      {"colon",
       [&]
       {
         ph::ColonSpec spec;
         spec.vertexCount = static_cast<int>(vertices);
         return ph::colonPhantom(spec).mesh;
       }},
      {"colon-handle",
       [&]
       {
         ph::ColonSpec spec;
         spec.vertexCount = static_cast<int>(vertices);
         return ph::colonWithTouchingFolds(spec, false, 0.3);
       }},
      {"closed-colon-handle",
       [&]
       {
         ph::ColonSpec spec;
         spec.vertexCount = static_cast<int>(vertices);
         return ph::colonWithTouchingFolds(spec, true, 0.3);
       }},
      {"bone", [&] { return ph::boneLikeSurface(150.0, static_cast<int>(vertices)); }},
      {"polyp-colon",
       [&]
       {
         ph::DetectionColonSpec spec;
         spec.vertexCount = static_cast<int>(vertices);
         spec.polyps = 9;
         return ph::detectionColonPhantom(spec).mesh;
       }},
  };
  const auto found = makers.find(args[0]);
  if (found == makers.end())
  {
    std::cerr << "tubular phantom: unknown phantom '" << args[0]
              << "' (cylinder, annulus, cone, vessel, colon, colon-handle, closed-colon-handle, "
                 "polyp-colon, bone, ct-colon, ct-bone)\n";
    return 2;
  }
  try
  {
    tubular::writeSurface(tubular::toPolyData(found->second()), args[1]);
    return 0;
  }
  catch (const tubular::Error& error)
  {
    std::cerr << "tubular phantom: " << error.what() << "\n";
    return 1;
  }
}

// tubular ssm fit MODEL SUBJECT OUT [--side L|R] [--threads N]
int fitSubject(const std::vector<std::string>& args)
{
  if (asksForHelp(args))
  {
    std::cout << kFitHelp;
    return 0;
  }
  std::vector<std::string> positional;
  std::string side; // both tried
  int threads = 0;
  for (size_t i = 1; i < args.size(); ++i)
  {
    if ((args[i] == "--side" || args[i] == "--threads") && i + 1 < args.size())
    {
      if (args[i] == "--side")
      {
        side = args[++i];
      }
      else
      {
        char* end = nullptr;
        const long n = std::strtol(args[++i].c_str(), &end, 10);
        if (!end || *end || n < 0 || n > 1024)
        {
          std::cerr << "tubular ssm fit: --threads takes a whole number from 0 to 1024\n";
          return 2;
        }
        threads = static_cast<int>(n);
      }
    }
    else if (args[i].rfind("--", 0) == 0)
    {
      std::cerr << "tubular ssm fit: unknown option '" << args[i]
                << "'; usage: tubular ssm fit <model folder> <subject> <output folder> "
                   "[--side L|R] [--threads N]\n";
      return 2;
    }
    else
    {
      positional.push_back(args[i]);
    }
  }
  if (positional.size() != 3)
  {
    std::cerr << "tubular ssm fit: expects <model folder> <subject> <output folder> "
                 "[--side L|R] [--threads N]\n";
    return 2;
  }
  vtkNew<vtkTubularSSMAnalysisLogic> logic;
  if (!logic->FitSubject(positional[0].c_str(), positional[1].c_str(), side.c_str(),
                         positional[2].c_str(), threads))
  {
    std::cerr << "tubular ssm fit: " << logic->GetErrorMessage() << "\n";
    return 1;
  }
  std::cout << logic->GetReport();
  std::istringstream warnings(logic->GetWarnings());
  for (std::string line; std::getline(warnings, line);)
  {
    std::cerr << "tubular ssm fit: warning: " << line << "\n";
  }
  std::cout << "Written: " << positional[2] << "/fit.vtp (Residual per landmark), fit.json, "
            << "coefficients.csv\n";
  return 0;
}

} // namespace

int main(int argc, char** argv)
{
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
      !std::strcmp(argv[1], "help"))
  {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  if (command == "--version")
  {
    std::cout << "tubular " << TUBULAR_VERSION << "\n";
    return 0;
  }
  std::vector<std::string> rest(argv + 2, argv + argc);
  if (command == "param" || command == "unfold" || command == "segment" || command == "polyps" ||
      command == "register")
  {
    const std::string program = "tubular " + command;
    std::vector<const char*> forwarded = {program.c_str()};
    for (int i = 2; i < argc; ++i)
    {
      forwarded.push_back(argv[i]);
    }
    const auto run = command == "param"      ? runCylParamCommand
                     : command == "unfold"   ? runVirtualDissectionCommand
                     : command == "polyps"   ? runPolypCandidatesCommand
                     : command == "register" ? runColonRegistrationCommand
                                             : runSegmentCommand;
    return run(static_cast<int>(forwarded.size()), forwarded.data(),
               tubular::cli::OutputStyle::Shell, std::cout, std::cerr);
  }
  if (command == "ssm")
  {
    if (!rest.empty() && rest[0] == "fit")
    {
      return fitSubject(rest);
    }
    if (rest.empty() || (rest[0] != "build" && rest[0] != "analyze"))
    {
      std::cerr << "tubular ssm: expects 'build <folder> <model folder> [options]' or 'analyze "
                   "<model folder> <report folder> [options]'\n";
      return 2;
    }
    const std::string program = "tubular ssm " + rest[0];
    std::vector<const char*> forwarded = {program.c_str()};
    for (int i = 3; i < argc; ++i)
    {
      forwarded.push_back(argv[i]);
    }
    const auto run = rest[0] == "build" ? runTubularSSMCommand : runTubularSSMAnalysisCommand;
    return run(static_cast<int>(forwarded.size()), forwarded.data(),
               tubular::cli::OutputStyle::Shell, std::cout, std::cerr);
  }
  if (command == "plates")
  {
    const std::string program = "tubular plates";
    std::vector<const char*> forwarded = {program.c_str()};
    for (int i = 2; i < argc; ++i)
    {
      forwarded.push_back(argv[i]);
    }
    return runPlateDesignCommand(static_cast<int>(forwarded.size()), forwarded.data(),
                                 tubular::cli::OutputStyle::Shell, std::cout, std::cerr);
  }
  if (command == "topology")
  {
    return topology(rest);
  }
  if (command == "phantom")
  {
    return phantom(rest);
  }
  if (command == "demo")
  {
    return runDemo(rest.empty() ? "demo-output" : rest[0], std::cout, std::cerr);
  }
  std::cerr << "tubular: unknown command '" << command << "'\n\n" << kUsage;
  return 2;
}
