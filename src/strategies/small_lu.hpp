// LU with partial pivoting of a small dense matrix, without the overhead of a
// dynamic-size library factorisation: kikuuwe-fixed factors a 4x4 to 6x6
// matrix every step, and a dynamic-size factorisation's overhead would be
// much of that step. The elimination is
// Eigen's for small sizes, in its order (unblocked, the first largest pivot);
// the substitutions are column-oriented as Eigen's but multiply by the pivots'
// reciprocals, which moves kikuuwe-fixed's results by round-off (at most
// 3e-15 m on the reference runs).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

// Full unrolling at a size known when compiling: the indices become constants,
// so the compiler keeps the matrix in registers instead of reloading it after
// every store into the same array.
// (GCC only: clang unrolls such short constant loops by itself, and warns
// where the pragma meets the run-time size.)
#if defined(__GNUC__) && !defined(__clang__)
#define FRICTIONLAB_UNROLL _Pragma("GCC unroll 8")
#else
#define FRICTIONLAB_UNROLL
#endif

namespace frictionlab {

// Sizes: Size is the matrix's order where it is known when compiling (the
// loops then unroll), 0 where
// it is only known at run time. Both run the same operations in the same order.
class SmallLu {
 public:
  // Factors the column-major n x n matrix held in matrix (overwritten).
  template <std::size_t Size = 0>
  void factor(std::vector<double>& matrix, std::size_t n) {
    n_ = Size != 0 ? Size : n;
    lu_.swap(matrix);
    pivots_.resize(n_);
    factor_in_place<Size>(lu_.data(), pivots_.data(), n_);
    order_.resize(n_);
    inverse_pivots_.resize(n_);
    for (std::size_t k = 0; k < n_; ++k) order_[k] = k;
    for (std::size_t k = 0; k < n_; ++k) std::swap(order_[k], order_[pivots_[k]]);
    for (std::size_t k = 0; k < n_; ++k) inverse_pivots_[k] = 1.0 / lu_[k + k * n_];
  }

  // Solves in place for two right-hand sides: b := A^-1 b, c := A^-1 c.
  // kikuuwe-fixed solves for two every step. The columns' substitutions are
  // interleaved, so their two chains of dependent operations overlap; the row
  // exchanges are one gather (the pivots' permutation, composed when
  // factoring), so at a size known when compiling the substitutions run in
  // registers; and they multiply by the pivots' reciprocals, a division being
  // four times a product's latency on that chain.
  template <std::size_t Size = 0>
  void solve_pair(double* b, double* c) const {
    if constexpr (Size != 0) {
      double x[Size], z[Size];
      FRICTIONLAB_UNROLL
      for (std::size_t k = 0; k < Size; ++k) x[k] = b[order_[k]], z[k] = c[order_[k]];
      substitute<Size>(lu_.data(), inverse_pivots_.data(), Size, x, z);
      FRICTIONLAB_UNROLL
      for (std::size_t k = 0; k < Size; ++k) b[k] = x[k], c[k] = z[k];
    } else {
      gather_.resize(2 * n_);
      for (std::size_t k = 0; k < n_; ++k) gather_[k] = b[order_[k]], gather_[n_ + k] = c[order_[k]];
      std::copy(gather_.begin(), gather_.begin() + static_cast<std::ptrdiff_t>(n_), b);
      std::copy(gather_.begin() + static_cast<std::ptrdiff_t>(n_), gather_.end(), c);
      substitute<0>(lu_.data(), inverse_pivots_.data(), n_, b, c);
    }
  }

 private:
  template <std::size_t Size>
  static void factor_in_place(double* a, std::size_t* pivots, std::size_t runtime_n) {
    const std::size_t n = Size != 0 ? Size : runtime_n;
    FRICTIONLAB_UNROLL
    for (std::size_t k = 0; k < n; ++k) {
      std::size_t pivot = k;
      double biggest = std::abs(a[k + k * n]);
      FRICTIONLAB_UNROLL
      for (std::size_t i = k + 1; i < n; ++i)
        if (std::abs(a[i + k * n]) > biggest) biggest = std::abs(a[i + k * n]), pivot = i;
      pivots[k] = pivot;
      if (biggest != 0.0) {
        if (pivot != k) {
          FRICTIONLAB_UNROLL
          for (std::size_t j = 0; j < n; ++j) std::swap(a[k + j * n], a[pivot + j * n]);
        }
        FRICTIONLAB_UNROLL
        for (std::size_t i = k + 1; i < n; ++i) a[i + k * n] /= a[k + k * n];
      }
      FRICTIONLAB_UNROLL
      for (std::size_t j = k + 1; j < n; ++j) {
        FRICTIONLAB_UNROLL
        for (std::size_t i = k + 1; i < n; ++i) a[i + j * n] -= a[i + k * n] * a[k + j * n];
      }
    }
  }

  // The forward (L, unit diagonal) and back (U) substitutions on the permuted b and c.
  template <std::size_t Size>
  static void substitute(const double* a, const double* inverse_pivots, std::size_t runtime_n, double* __restrict b,
                         double* __restrict c) {
    const std::size_t n = Size != 0 ? Size : runtime_n;
    FRICTIONLAB_UNROLL
    for (std::size_t k = 0; k < n; ++k) {
      FRICTIONLAB_UNROLL
      for (std::size_t i = k + 1; i < n; ++i) b[i] -= b[k] * a[i + k * n], c[i] -= c[k] * a[i + k * n];
    }
    FRICTIONLAB_UNROLL
    for (std::size_t r = 0; r < n; ++r) {
      const std::size_t k = n - 1 - r;
      b[k] *= inverse_pivots[k];
      c[k] *= inverse_pivots[k];
      FRICTIONLAB_UNROLL
      for (std::size_t i = 0; i < k; ++i) b[i] -= b[k] * a[i + k * n], c[i] -= c[k] * a[i + k * n];
    }
  }

  std::vector<double> lu_;
  std::vector<std::size_t> pivots_;
  std::vector<std::size_t> order_;      // row k of the permuted system is row order_[k] of the original
  std::vector<double> inverse_pivots_;  // 1 / U(k, k)
  mutable std::vector<double> gather_;  // work space of the run-time size
  std::size_t n_ = 0;
};

}  // namespace frictionlab
