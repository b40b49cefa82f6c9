// A step's interpolating polynomial held as its Taylor coefficients at the
// step's end, evaluated by Horner's rule. The BDF packages interpolate inside
// their last step with one polynomial of the step's order; asking them for a
// sample combines their whole history array in a library call, while this
// costs a few multiplications per unknown once the order + 1 derivatives at
// the step's end have been read.
#pragma once

#include <cstddef>
#include <vector>

#include "unrolled_sizes.hpp"

namespace frictionlab {

class TaylorPolynomial {
 public:
  // derivative(k, out) writes the polynomial's k-th derivative at t_end (n values).
  template <class Derivative>
  void read(double t_end, int order, std::size_t n, Derivative&& derivative) {
    t_end_ = t_end;
    order_ = order;
    n_ = n;
    coefficients_.resize(static_cast<std::size_t>(order + 1) * n);
    double factorial = 1.0;
    for (int k = 0; k <= order; ++k) {
      if (k > 0) factorial *= k;
      double* row = coefficients_.data() + static_cast<std::size_t>(k) * n;
      derivative(k, row);
      for (std::size_t i = 0; i < n; ++i) row[i] /= factorial;
    }
  }

  // A polynomial of the order whose coefficients the caller writes: row k
  // (n values, zeroed here) the coefficient of (t - t_end)^k, k = 0..order.
  double* reset(double t_end, int order, std::size_t n) {
    t_end_ = t_end;
    order_ = order;
    n_ = n;
    coefficients_.assign(static_cast<std::size_t>(order + 1) * n, 0.0);
    return coefficients_.data();
  }

  void evaluate(double t, double* y) const { evaluate_many(&t, 1, y); }
  // At count times, into count rows of n values.
  void evaluate_many(const double* times, std::size_t count, double* y) const {
    // Unrolled for the sizes of the actuator's state as well as the orders
    // BDF uses (unrolled_sizes.hpp), chosen once for all the times.
    with_state_size(n_, [&](auto size) {
      with_bdf_order(order_, [&](auto order) {
        constexpr std::size_t constant_size = decltype(size)::value;
        const std::size_t n = constant_size != 0 ? constant_size : n_;
        const double t_end = t_end_;
        for (std::size_t k = 0; k < count; ++k)
          horner<decltype(order)::value, constant_size>(times[k] - t_end, y + k * n);
      });
    });
  }

 private:
  // Order, Size: 0 when known at run time only.
  template <int Order, std::size_t Size>
  void horner(double tau, double* y) const {
    const double* c = coefficients_.data();
    const int q = Order != 0 ? Order : order_;
    const std::size_t n = Size != 0 ? Size : n_;
    for (std::size_t i = 0; i < n; ++i) {
      double value = c[static_cast<std::size_t>(q) * n + i];
      for (int k = q - 1; k >= 0; --k) value = value * tau + c[static_cast<std::size_t>(k) * n + i];
      y[i] = value;
    }
  }

  std::vector<double> coefficients_;  // row k: the k-th derivative / k!
  double t_end_ = 0.0;
  int order_ = 0;
  std::size_t n_ = 0;
};

}  // namespace frictionlab
