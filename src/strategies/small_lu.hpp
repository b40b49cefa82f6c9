// LU with partial pivoting of a small dense matrix, without the overhead of a
// dynamic-size library factorisation: kikuuwe-fixed factors a 4x4 to 6x6
// matrix every step, and Eigen's PartialPivLU<MatrixXd> with its triangular
// solves was half of that step (docs/performance.md). The operations are
// Eigen's for small sizes, in its order (unblocked elimination, the first
// largest pivot, column-oriented substitutions), so the results are the same.
#pragma once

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
// loops then unroll; a 4x4 step of kikuuwe-fixed costs a third less), 0 where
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
  }

  // Solves in place for two right-hand sides: b := A^-1 b, c := A^-1 c. Each
  // column gets the operations of a single solve, in its order; interleaved,
  // the two chains of dependent operations (the back substitution divides by
  // every pivot in turn) overlap. kikuuwe-fixed solves for two every step.
  template <std::size_t Size = 0>
  void solve_pair(double* b, double* c) const {
    solve_pair_in_place<Size>(lu_.data(), pivots_.data(), n_, b, c);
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

  template <std::size_t Size>
  static void solve_pair_in_place(const double* a, const std::size_t* pivots, std::size_t runtime_n, double* __restrict b,
                                  double* __restrict c) {
    const std::size_t n = Size != 0 ? Size : runtime_n;
    FRICTIONLAB_UNROLL
    for (std::size_t k = 0; k < n; ++k) std::swap(b[k], b[pivots[k]]), std::swap(c[k], c[pivots[k]]);
    FRICTIONLAB_UNROLL
    for (std::size_t k = 0; k < n; ++k) {
      FRICTIONLAB_UNROLL
      for (std::size_t i = k + 1; i < n; ++i) b[i] -= b[k] * a[i + k * n], c[i] -= c[k] * a[i + k * n];
    }
    FRICTIONLAB_UNROLL
    for (std::size_t r = 0; r < n; ++r) {
      const std::size_t k = n - 1 - r;
      b[k] /= a[k + k * n];
      c[k] /= a[k + k * n];
      FRICTIONLAB_UNROLL
      for (std::size_t i = 0; i < k; ++i) b[i] -= b[k] * a[i + k * n], c[i] -= c[k] * a[i + k * n];
    }
  }

  std::vector<double> lu_;
  std::vector<std::size_t> pivots_;
  std::size_t n_ = 0;
};

}  // namespace frictionlab
