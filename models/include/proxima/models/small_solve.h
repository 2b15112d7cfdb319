#ifndef PROXIMA_MODELS_SMALL_SOLVE_H_
#define PROXIMA_MODELS_SMALL_SOLVE_H_

#include <cmath>
#include <cstring>
#include <utility>

#include <Eigen/Core>

namespace proxima {

/// Solves A X = B for X, which overwrites B, by an LU factorisation with
/// partial pivoting. For the small fixed sizes of the integrators (n <= 12),
/// where loops the compiler unrolls are several times faster than Eigen's
/// LU solve, which takes its general blocked path for several right-hand
/// sides. Returns false, B unchanged, if a pivot is zero or not finite (A
/// singular, or not finite).
template <int N, int M>
bool SolveSmallInPlace(const Eigen::Matrix<double, N, N>& matrix, Eigen::Matrix<double, N, M>* b) {
  // Plain arrays, so that the compiler sees no aliasing and unrolls.
  double a[N][N];
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) a[i][j] = matrix(i, j);
  }
  int pivots[N];
  for (int k = 0; k < N; ++k) {
    int pivot = k;
    for (int i = k + 1; i < N; ++i) {
      if (std::abs(a[i][k]) > std::abs(a[pivot][k])) pivot = i;
    }
    if (!(std::abs(a[pivot][k]) > 0.0) || !std::isfinite(a[pivot][k])) return false;
    pivots[k] = pivot;
    if (pivot != k) {
      for (int j = 0; j < N; ++j) std::swap(a[k][j], a[pivot][j]);
    }
    const double inverse_pivot = 1.0 / a[k][k];
    for (int i = k + 1; i < N; ++i) {
      a[i][k] *= inverse_pivot;  // L below the diagonal
      for (int j = k + 1; j < N; ++j) a[i][j] -= a[i][k] * a[k][j];
    }
  }
  // All right-hand sides at once, row by row: the columns are independent,
  // so their updates overlap instead of waiting on each other.
  double x[N][M];
  for (int i = 0; i < N; ++i) {
    for (int c = 0; c < M; ++c) x[i][c] = (*b)(i, c);
  }
  for (int k = 0; k < N; ++k) {  // L's rows were swapped too: permute first
    if (pivots[k] == k) continue;
    for (int c = 0; c < M; ++c) std::swap(x[k][c], x[pivots[k]][c]);
  }
  for (int k = 0; k < N; ++k) {
    for (int i = k + 1; i < N; ++i) {
      for (int c = 0; c < M; ++c) x[i][c] -= a[i][k] * x[k][c];
    }
  }
  for (int k = N - 1; k >= 0; --k) {
    const double inverse_pivot = 1.0 / a[k][k];
    for (int c = 0; c < M; ++c) x[k][c] *= inverse_pivot;
    for (int i = 0; i < k; ++i) {
      for (int c = 0; c < M; ++c) x[i][c] -= a[i][k] * x[k][c];
    }
  }
  for (int i = 0; i < N; ++i) {
    for (int c = 0; c < M; ++c) (*b)(i, c) = x[i][c];
  }
  return true;
}

namespace internal {

// The Cholesky factor L of A (lower triangle read) into a plain array, in
// loops the compiler unrolls; false if a pivot is <= 0 or not finite.
template <int N>
bool CholeskyInto(const Eigen::Matrix<double, N, N>& matrix, double (&l)[N][N]) {
  for (int j = 0; j < N; ++j) {
    double pivot = matrix(j, j);
    for (int k = 0; k < j; ++k) pivot -= l[j][k] * l[j][k];
    if (!(pivot > 0.0) || !std::isfinite(pivot)) return false;
    l[j][j] = std::sqrt(pivot);
    const double inverse_diagonal = 1.0 / l[j][j];
    for (int i = j + 1; i < N; ++i) {
      double v = matrix(i, j);
      for (int k = 0; k < j; ++k) v -= l[i][k] * l[j][k];
      l[i][j] = v * inverse_diagonal;
    }
  }
  return true;
}

}  // namespace internal

namespace internal {

// Two doubles in one vector register (SSE2, NEON), by the GCC and Clang
// vector extensions: the triangular loops below are too short and
// irregular for the compiler to vectorise them itself. Loaded and stored
// through memcpy, which compiles to unaligned moves.
typedef double DoublePair __attribute__((vector_size(16)));

inline DoublePair LoadPair(const double* from) {
  DoublePair pair;
  std::memcpy(&pair, from, sizeof pair);
  return pair;
}

inline void StorePair(double* to, DoublePair pair) { std::memcpy(to, &pair, sizeof pair); }

// y[0, n) -= a x[0, n).
inline void SubtractScaled(int n, double a, const double* x, double* y) {
  int i = 0;
  for (; i + 1 < n; i += 2) StorePair(y + i, LoadPair(y + i) - a * LoadPair(x + i));
  if (i < n) y[i] -= a * x[i];
}

// One row of a triangular solve over M right-hand sides stored row by row:
// row i = (row i - sum over k in [first, last) of coefficient(k) row k) *
// scale, accumulated in registers.
template <int M, class Coefficient>
void SolveRow(double* x, int i, int first, int last, const Coefficient& coefficient, double scale) {
  constexpr int kPairs = M / 2;
  DoublePair sums[kPairs > 0 ? kPairs : 1];
  for (int c = 0; c < kPairs; ++c) sums[c] = LoadPair(x + i * M + 2 * c);
  double tail = M % 2 ? x[i * M + M - 1] : 0.0;
  for (int k = first; k < last; ++k) {
    const double a = coefficient(k);
    for (int c = 0; c < kPairs; ++c) sums[c] -= a * LoadPair(x + k * M + 2 * c);
    if (M % 2) tail -= a * x[k * M + M - 1];
  }
  for (int c = 0; c < kPairs; ++c) StorePair(x + i * M + 2 * c, sums[c] * scale);
  if (M % 2) x[i * M + M - 1] = tail * scale;
}

}  // namespace internal

/// The Cholesky factor A = L L' of a small symmetric positive definite
/// matrix (its lower triangle read), in plain arrays and loops the compiler
/// unrolls, with the two triangular solves: where a block elimination
/// needs L^-1 B and, later, L^-T y, this saves the full solves and the
/// inverse (InvertSpdSmall). The right-hand sides are stored row by row
/// (RowMajorColumns), so that a row's update runs over its columns two at a
/// time.
template <int N>
class SmallCholesky {
 public:
  /// M right-hand sides, row-major (a single one is a plain vector).
  template <int M>
  using RowMajorColumns = Eigen::Matrix<double, N, M, M == 1 ? Eigen::ColMajor : Eigen::RowMajor>;

  /// Factorises A; false if it is not positive definite to working
  /// precision or not finite (the factor is then undefined).
  bool Compute(const Eigen::Matrix<double, N, N>& matrix) {
    if (!internal::CholeskyInto(matrix, l_)) return false;
    for (int i = 0; i < N; ++i) inverse_diagonal_[i] = 1.0 / l_[i][i];
    return true;
  }

  /// B = L^-1 B (forward substitution, every column at once).
  template <int M>
  void SolveLowerInPlace(RowMajorColumns<M>* b) const {
    for (int i = 0; i < N; ++i) {
      internal::SolveRow<M>(
          b->data(), i, 0, i, [this, i](int k) { return l_[i][k]; }, inverse_diagonal_[i]);
    }
  }

  /// B = L^-T B (back substitution, every column at once).
  template <int M>
  void SolveUpperInPlace(RowMajorColumns<M>* b) const {
    for (int i = N - 1; i >= 0; --i) {
      internal::SolveRow<M>(
          b->data(), i, i + 1, N, [this, i](int k) { return l_[k][i]; }, inverse_diagonal_[i]);
    }
  }

 private:
  double l_[N][N] = {};
  double inverse_diagonal_[N] = {};
};

/// The inverse of a symmetric positive definite matrix A (its lower
/// triangle is read) by its Cholesky factor L: A^-1 = L^-T L^-1, in loops for
/// small fixed sizes, so that each later solve is one small product.
/// Returns false if A is not positive definite to working precision (a
/// pivot <= 0), or A or its inverse is not finite.
template <int N>
bool InvertSpdSmall(const Eigen::Matrix<double, N, N>& matrix,
                    Eigen::Matrix<double, N, N>* inverse) {
  double l[N][N] = {};  // L
  if (!internal::CholeskyInto(matrix, l)) return false;
  double w[N][N] = {};  // L^-1, lower triangular
  for (int i = 0; i < N; ++i) {
    w[i][i] = 1.0 / l[i][i];
    for (int j = 0; j < i; ++j) {
      double v = 0.0;
      for (int k = j; k < i; ++k) v -= l[i][k] * w[k][j];
      w[i][j] = v * w[i][i];
    }
  }
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j <= i; ++j) {
      double v = 0.0;
      for (int k = i; k < N; ++k) v += w[k][i] * w[k][j];
      (*inverse)(i, j) = (*inverse)(j, i) = v;
    }
  }
  return inverse->allFinite();
}

}  // namespace proxima

#endif  // PROXIMA_MODELS_SMALL_SOLVE_H_
