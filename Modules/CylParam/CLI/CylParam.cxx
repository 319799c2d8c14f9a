// The CylParam Slicer CLI module: CylParam --xml prints its description; see CylParam.xml.
#include "CylParamCommand.h"

#include <iostream>

int main(int argc, char** argv)
{
  return runCylParamCommand(argc, argv, tubular::cli::OutputStyle::Slicer, std::cout, std::cerr);
}
