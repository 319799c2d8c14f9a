// The ColonRegistration Slicer CLI module: ColonRegistration --xml prints its description.
#include "ColonRegistrationCommand.h"

#include <iostream>

int main(int argc, char** argv)
{
  return runColonRegistrationCommand(argc, argv, tubular::cli::OutputStyle::Slicer, std::cout,
                                     std::cerr);
}
