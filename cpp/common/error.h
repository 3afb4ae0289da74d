#pragma once
// The project's C++ error types. Bad arguments throw std::invalid_argument (Python ValueError)
// or std::out_of_range (IndexError); failures of a resource the caller named (a model file, an
// unknown link or body) throw cogbaxter::Error, which Python sees as cogbaxter.CogbaxterError.
// Expected outcomes such as "IK did not converge" are results with a status, never exceptions.

#include <stdexcept>
#include <string>

namespace cogbaxter {

/// Root of the project's C++ exceptions; bound as a subclass of cogbaxter.CogbaxterError.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cogbaxter
