// The PlateDesign Slicer CLI module: PlateDesign --xml prints its description; see PlateDesign.xml.
#include "PlateDesignCommand.h"

#include <iostream>

int main(int argc, char** argv)
{
  return runPlateDesignCommand(argc, argv, tubular::cli::OutputStyle::Slicer, std::cout, std::cerr);
}
