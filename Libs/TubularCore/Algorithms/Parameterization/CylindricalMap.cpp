#include "Parameterization/CylindricalMap.h"

#include <cmath>

namespace tubular
{

double wrapAngle(double angle)
{
  double wrapped = std::fmod(angle, kTwoPi);
  if (wrapped < 0.0)
  {
    wrapped += kTwoPi;
  }
  return wrapped >= kTwoPi ? 0.0 : wrapped;
}

double angleDifference(double a, double b)
{
  return std::remainder(a - b, kTwoPi);
}

} // namespace tubular
