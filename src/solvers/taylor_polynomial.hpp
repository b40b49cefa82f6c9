// A step's interpolating polynomial held as its Taylor coefficients at the
// step's end, evaluated by Horner's rule. The BDF packages interpolate inside
// their last step with one polynomial of the step's order; asking them for a
// sample combines their whole history array in a library call, while this
// costs a few multiplications per unknown once the order + 1 derivatives at
// the step's end have been read.
#pragma once

#include <cstddef>
#include <vector>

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

  void evaluate(double t, double* y) const {
    const double tau = t - t_end_;
    // Unrolled for the sizes of the actuator's state (4 to 6) as well as the
    // orders BDF uses: a sample of the grid costs a third less.
    switch (n_) {
      case 4: return horner_sized<4>(tau, y);
      case 5: return horner_sized<5>(tau, y);
      case 6: return horner_sized<6>(tau, y);
      default: return horner_sized<0>(tau, y);
    }
  }

 private:
  // Size: the number of unknowns, or 0 when it is only known at run time.
  template <std::size_t Size>
  void horner_sized(double tau, double* y) const {
    switch (order_) {
      case 1: return horner<1, Size>(tau, y);
      case 2: return horner<2, Size>(tau, y);
      case 3: return horner<3, Size>(tau, y);
      case 4: return horner<4, Size>(tau, y);
      case 5: return horner<5, Size>(tau, y);
      default: return horner_any(tau, y);
    }
  }
  template <int Order, std::size_t Size>
  void horner(double tau, double* y) const {
    const double* c = coefficients_.data();
    const std::size_t n = Size != 0 ? Size : n_;
    for (std::size_t i = 0; i < n; ++i) {
      double value = c[Order * n + i];
      for (int k = Order - 1; k >= 0; --k) value = value * tau + c[static_cast<std::size_t>(k) * n + i];
      y[i] = value;
    }
  }
  void horner_any(double tau, double* y) const {
    const double* c = coefficients_.data();
    for (std::size_t i = 0; i < n_; ++i) {
      double value = c[static_cast<std::size_t>(order_) * n_ + i];
      for (int k = order_ - 1; k >= 0; --k) value = value * tau + c[static_cast<std::size_t>(k) * n_ + i];
      y[i] = value;
    }
  }

  std::vector<double> coefficients_;  // row k: the k-th derivative / k!
  double t_end_ = 0.0;
  int order_ = 0;
  std::size_t n_ = 0;
};

}  // namespace frictionlab
