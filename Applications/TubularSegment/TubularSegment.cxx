// The TubularSegment Slicer CLI module: TubularSegment --xml prints its description; see
// TubularSegment.xml.
#include "SegmentCommand.h"

#include <iostream>

int main(int argc, char** argv)
{
  return runSegmentCommand(argc, argv, tubular::cli::OutputStyle::Slicer, std::cout, std::cerr);
}
