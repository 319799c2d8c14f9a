// The VirtualDissection Slicer CLI module: VirtualDissection --xml prints its description.
#include "VirtualDissectionCommand.h"

#include <iostream>

int main(int argc, char** argv)
{
  return runVirtualDissectionCommand(argc, argv, tubular::cli::OutputStyle::Slicer, std::cout,
                                     std::cerr);
}
