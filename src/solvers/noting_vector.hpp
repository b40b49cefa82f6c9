// A vector that notes what the package combines into it. CVodeGetDky and
// IDAGetDky both form their result with one N_VLinearCombination on the
// caller's vector, whose operation table is the vector's own: replaced on a
// probe vector, it sees the package's history vectors and their coefficients
// (and still forms the result). That is how the history is found without the
// packages' internal headers; what is found is checked against the package's
// own result before it is used (nordsieck_history.hpp, ida_history.hpp).
#pragma once

#include <array>

#include <nvector/nvector_serial.h>

namespace frictionlab {

struct NotedCombination {
  static constexpr int capacity = 13;  // CVODE's largest order + 1 (Adams); BDF needs 6
  int count = -1;                      // -1: nothing noted
  std::array<const double*, capacity> vectors{};
  std::array<double, capacity> coefficients{};
};

namespace detail {
// What the noting combination fills, for the call being made on this thread.
inline thread_local NotedCombination* noting = nullptr;

inline int noting_linear_combination(int count, sunrealtype* c, N_Vector* vectors, N_Vector z) {
  if (noting != nullptr) {
    noting->count = count;
    for (int i = 0; i < count && i < NotedCombination::capacity; ++i) {
      noting->vectors[static_cast<std::size_t>(i)] = N_VGetArrayPointer(vectors[i]);
      noting->coefficients[static_cast<std::size_t>(i)] = c[i];
    }
  }
  return N_VLinearCombination_Serial(count, c, vectors, z);
}
}  // namespace detail

// Makes probe a noting vector (a serial vector, its other operations untouched).
inline void make_noting(N_Vector probe) { probe->ops->nvlinearcombination = detail::noting_linear_combination; }

// Runs call() (one get_dky into a noting vector) and returns what it combined.
template <class Call>
NotedCombination noted_during(Call&& call, int& flag) {
  NotedCombination noted;
  detail::noting = &noted;
  flag = call();
  detail::noting = nullptr;
  return noted;
}

}  // namespace frictionlab
