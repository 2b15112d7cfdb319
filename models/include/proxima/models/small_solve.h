#ifndef PROXIMA_MODELS_SMALL_SOLVE_H_
#define PROXIMA_MODELS_SMALL_SOLVE_H_

#include <cmath>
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

/// The Cholesky factor A = L L' of a small symmetric positive definite
/// matrix (its lower triangle read), in plain arrays and loops the compiler
/// unrolls, with the two triangular solves: where a block elimination
/// needs L^-1 B and, later, L^-T y, this saves the full solves and the
/// inverse (InvertSpdSmall).
template <int N>
class SmallCholesky {
 public:
  /// Factorises A; false if it is not positive definite to working
  /// precision or not finite (the factor is then undefined).
  bool Compute(const Eigen::Matrix<double, N, N>& matrix) {
    return internal::CholeskyInto(matrix, l_);
  }

  /// B = L^-1 B (forward substitution, every column at once).
  template <int M>
  void SolveLowerInPlace(Eigen::Matrix<double, N, M>* b) const {
    double x[N][M];
    Load(*b, x);
    for (int i = 0; i < N; ++i) {
      for (int k = 0; k < i; ++k) {
        for (int c = 0; c < M; ++c) x[i][c] -= l_[i][k] * x[k][c];
      }
      const double inverse_diagonal = 1.0 / l_[i][i];
      for (int c = 0; c < M; ++c) x[i][c] *= inverse_diagonal;
    }
    Store(x, b);
  }

  /// B = L^-T B (back substitution, every column at once).
  template <int M>
  void SolveUpperInPlace(Eigen::Matrix<double, N, M>* b) const {
    double x[N][M];
    Load(*b, x);
    for (int i = N - 1; i >= 0; --i) {
      for (int k = i + 1; k < N; ++k) {
        for (int c = 0; c < M; ++c) x[i][c] -= l_[k][i] * x[k][c];
      }
      const double inverse_diagonal = 1.0 / l_[i][i];
      for (int c = 0; c < M; ++c) x[i][c] *= inverse_diagonal;
    }
    Store(x, b);
  }

 private:
  // Row by row in plain arrays: the columns are independent, so their
  // updates overlap instead of waiting on each other.
  template <int M>
  static void Load(const Eigen::Matrix<double, N, M>& b, double (&x)[N][M]) {
    for (int i = 0; i < N; ++i) {
      for (int c = 0; c < M; ++c) x[i][c] = b(i, c);
    }
  }
  template <int M>
  static void Store(const double (&x)[N][M], Eigen::Matrix<double, N, M>* b) {
    for (int i = 0; i < N; ++i) {
      for (int c = 0; c < M; ++c) (*b)(i, c) = x[i][c];
    }
  }

  double l_[N][N] = {};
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
