// The PolypCandidates Slicer CLI module: PolypCandidates --xml prints its description.
#include "PolypCandidatesCommand.h"

#include <iostream>

int main(int argc, char** argv)
{
  return runPolypCandidatesCommand(argc, argv, tubular::cli::OutputStyle::Slicer, std::cout,
                                   std::cerr);
}
