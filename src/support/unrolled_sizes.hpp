// The sizes the small hot loops are compiled for, picked once from a value
// known at run time: the actuator's state sizes (4 to 6 unknowns) and the
// orders BDF takes (1 to 5). With the size a constant the compiler unrolls the
// loops and keeps small arrays in registers; any other value runs the same
// code with the size read at run time (the constant 0 says so). The
// arithmetic is the same either way.
#pragma once

#include <cstddef>
#include <type_traits>

namespace frictionlab {

template <std::size_t N>
using SizeConstant = std::integral_constant<std::size_t, N>;
template <int N>
using OrderConstant = std::integral_constant<int, N>;

// f(SizeConstant<n>) for n = 4, 5 or 6; f(SizeConstant<0>) for any other n.
template <class F>
decltype(auto) with_state_size(std::size_t n, F&& f) {
  switch (n) {
    case 4: return f(SizeConstant<4>{});
    case 5: return f(SizeConstant<5>{});
    case 6: return f(SizeConstant<6>{});
    default: return f(SizeConstant<0>{});
  }
}

// f(OrderConstant<q>) for q = 1 to 5; f(OrderConstant<0>) for any other q.
template <class F>
decltype(auto) with_bdf_order(int q, F&& f) {
  switch (q) {
    case 1: return f(OrderConstant<1>{});
    case 2: return f(OrderConstant<2>{});
    case 3: return f(OrderConstant<3>{});
    case 4: return f(OrderConstant<4>{});
    case 5: return f(OrderConstant<5>{});
    default: return f(OrderConstant<0>{});
  }
}

}  // namespace frictionlab
