// The TubularSSM Slicer CLI module: TubularSSM --xml prints its description; see TubularSSM.xml.
#include "TubularSSMCommand.h"

#include <iostream>

int main(int argc, char** argv)
{
  return runTubularSSMCommand(argc, argv, tubular::cli::OutputStyle::Slicer, std::cout, std::cerr);
}
