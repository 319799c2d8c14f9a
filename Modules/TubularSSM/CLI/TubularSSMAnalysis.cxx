// The TubularSSMAnalysis Slicer CLI module: TubularSSMAnalysis --xml prints its description.
#include "TubularSSMAnalysisCommand.h"

#include <iostream>

int main(int argc, char** argv)
{
  return runTubularSSMAnalysisCommand(argc, argv, tubular::cli::OutputStyle::Slicer, std::cout,
                                      std::cerr);
}
