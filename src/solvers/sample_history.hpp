// What the CVODE and IDA integrators ask of a package's own history before
// they ask the package: a sample formed in place from the history's vectors.
#pragma once

#include <cstddef>

namespace frictionlab {

// A package's own history, read in place of its get_dky where it can be
// (nordsieck_history.hpp, ida_history.hpp).
class SampleHistory {
 public:
  virtual ~SampleHistory() = default;
  // y(t) at count sorted times in the last step; false: ask the package.
  virtual bool evaluate(void* package_memory, const double* times, std::size_t count, double* y) = 0;
  // How many samples the caller is about to ask in the step.
  virtual void expect(std::size_t /*count*/) {}
  // get_dky calls the history made itself.
  virtual long package_calls() const = 0;
};

}  // namespace frictionlab
