// A simulation that cannot go on (a blow-up, an undefined quantity) stops with this error; its
// message names the frame, the body, the point and the quantity where they are known.
#pragma once

#include <stdexcept>

namespace softlab {

class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace softlab
