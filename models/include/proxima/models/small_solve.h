#ifndef PROXIMA_MODELS_SMALL_SOLVE_H_
#define PROXIMA_MODELS_SMALL_SOLVE_H_

#include <cmath>
#include <cstring>
#include <utility>

#include <Eigen/Core>

namespace proxima {

/// An LU factorisation with partial pivoting of a small fixed-size matrix,
/// for the sizes of the integrators (n <= 12), where loops the compiler
/// unrolls are several times faster than Eigen's LU solve, which takes its
/// general blocked path for several right-hand sides. Factorised once, it
/// solves for right-hand sides that are known only one after the other
/// (the steps of an interval).
template <int N>
class SmallLu {
 public:
  /// Factorises A; false if a pivot is zero or not finite (A singular, or
  /// not finite).
  bool Compute(const Eigen::Matrix<double, N, N>& matrix) {
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) a_[i][j] = matrix(i, j);
    }
    for (int k = 0; k < N; ++k) {
      int pivot = k;
      for (int i = k + 1; i < N; ++i) {
        if (std::abs(a_[i][k]) > std::abs(a_[pivot][k])) pivot = i;
      }
      if (!(std::abs(a_[pivot][k]) > 0.0) || !std::isfinite(a_[pivot][k])) return false;
      pivots_[k] = pivot;
      if (pivot != k) {
        for (int j = 0; j < N; ++j) std::swap(a_[k][j], a_[pivot][j]);
      }
      const double inverse_pivot = 1.0 / a_[k][k];
      for (int i = k + 1; i < N; ++i) {
        a_[i][k] *= inverse_pivot;  // L below the diagonal
        for (int j = k + 1; j < N; ++j) a_[i][j] -= a_[i][k] * a_[k][j];
      }
    }
    return true;
  }

  /// Overwrites B with A^-1 B, after Compute() succeeded.
  template <int M>
  void SolveInPlace(Eigen::Matrix<double, N, M>* b) const {
    // All right-hand sides at once, row by row: the columns are
    // independent, so their updates overlap instead of waiting on each
    // other.
    double x[N][M];
    for (int i = 0; i < N; ++i) {
      for (int c = 0; c < M; ++c) x[i][c] = (*b)(i, c);
    }
    for (int k = 0; k < N; ++k) {  // L's rows were swapped too: permute first
      if (pivots_[k] == k) continue;
      for (int c = 0; c < M; ++c) std::swap(x[k][c], x[pivots_[k]][c]);
    }
    for (int k = 0; k < N; ++k) {
      for (int i = k + 1; i < N; ++i) {
        for (int c = 0; c < M; ++c) x[i][c] -= a_[i][k] * x[k][c];
      }
    }
    for (int k = N - 1; k >= 0; --k) {
      const double inverse_pivot = 1.0 / a_[k][k];
      for (int c = 0; c < M; ++c) x[k][c] *= inverse_pivot;
      for (int i = 0; i < k; ++i) {
        for (int c = 0; c < M; ++c) x[i][c] -= a_[i][k] * x[k][c];
      }
    }
    for (int i = 0; i < N; ++i) {
      for (int c = 0; c < M; ++c) (*b)(i, c) = x[i][c];
    }
  }

 private:
  // Plain arrays, so that the compiler sees no aliasing and unrolls.
  double a_[N][N];  // L (unit diagonal, below) and U, rows swapped
  int pivots_[N];
};

/// Solves A X = B for X, which overwrites B, by SmallLu. Returns false, B
/// unchanged, if a pivot is zero or not finite (A singular, or not finite).
template <int N, int M>
bool SolveSmallInPlace(const Eigen::Matrix<double, N, N>& matrix, Eigen::Matrix<double, N, M>* b) {
  SmallLu<N> lu;
  if (!lu.Compute(matrix)) return false;
  lu.SolveInPlace(b);
  return true;
}

namespace internal {

// The Cholesky factor L of A (lower triangle read) into a plain array, in
// loops the compiler unrolls; false if a pivot is <= 0 or not finite.
template <int N>
bool CholeskyInto(const Eigen::Matrix<double, N, N>& matrix, double (&l)[N][N]) {
  // Each dot product in two partial sums (even and odd k): the chain of
  // dependent subtractions, what a column's pivot waits on, half as long.
  auto row_dot = [&l](int i, int j) {
    double even = 0.0, odd = 0.0;
    int k = 0;
    for (; k + 1 < j; k += 2) {
      even += l[i][k] * l[j][k];
      odd += l[i][k + 1] * l[j][k + 1];
    }
    if (k < j) even += l[i][k] * l[j][k];
    return even + odd;
  };
  for (int j = 0; j < N; ++j) {
    const double pivot = matrix(j, j) - row_dot(j, j);
    if (!(pivot > 0.0) || !std::isfinite(pivot)) return false;
    l[j][j] = std::sqrt(pivot);
    const double inverse_diagonal = 1.0 / l[j][j];
    for (int i = j + 1; i < N; ++i) l[i][j] = (matrix(i, j) - row_dot(i, j)) * inverse_diagonal;
  }
  return true;
}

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

namespace internal {

// The 4 x 4 case of InvertSpdSmall by its 2 x 2 blocks, A = [P Q; Q' R]:
// with W = P^-1 Q and the Schur complement S = R - Q' W, A^-1 = [P^-1 + W
// S^-1 W', -W S^-1; -S^-1 W', S^-1], each 2 x 2 inverse in closed form. Two
// divisions and no square root: the Cholesky's chain of four square roots
// and divisions is most of its time at this size (the NMPC's input
// Hessian, 4 times faster measured). A is positive definite exactly when
// P and S are (their leading entries and determinants positive).
inline bool InvertSpd4(const Eigen::Matrix<double, 4, 4>& a, Eigen::Matrix<double, 4, 4>* inverse) {
  const double det_p = a(0, 0) * a(1, 1) - a(1, 0) * a(1, 0);
  if (!(a(0, 0) > 0.0) || !(det_p > 0.0)) return false;
  const double rp = 1.0 / det_p;
  const double p00 = a(1, 1) * rp, p10 = -a(1, 0) * rp, p11 = a(0, 0) * rp;  // P^-1
  const double q00 = a(2, 0), q01 = a(3, 0), q10 = a(2, 1), q11 = a(3, 1);   // Q, from below
  const double w00 = p00 * q00 + p10 * q10, w01 = p00 * q01 + p10 * q11;
  const double w10 = p10 * q00 + p11 * q10, w11 = p10 * q01 + p11 * q11;
  const double s00 = a(2, 2) - (q00 * w00 + q10 * w10);
  const double s10 = a(3, 2) - (q01 * w00 + q11 * w10);
  const double s11 = a(3, 3) - (q01 * w01 + q11 * w11);
  const double det_s = s00 * s11 - s10 * s10;
  if (!(s00 > 0.0) || !(det_s > 0.0)) return false;
  const double rs = 1.0 / det_s;
  const double i00 = s11 * rs, i10 = -s10 * rs, i11 = s00 * rs;  // S^-1
  // M = -W S^-1, the top-left block P^-1 - M W'.
  const double m00 = -(w00 * i00 + w01 * i10), m01 = -(w00 * i10 + w01 * i11);
  const double m10 = -(w10 * i00 + w11 * i10), m11 = -(w10 * i10 + w11 * i11);
  const double t00 = p00 - (m00 * w00 + m01 * w01);
  const double t10 = p10 - (m10 * w00 + m11 * w01);
  const double t11 = p11 - (m10 * w10 + m11 * w11);
  *inverse << t00, t10, m00, m01,  //
      t10, t11, m10, m11,          //
      m00, m10, i00, i10,          //
      m01, m11, i10, i11;
  return inverse->allFinite();
}

}  // namespace internal

/// The inverse of a symmetric positive definite matrix A (its lower
/// triangle is read) by its Cholesky factor L: A^-1 = L^-T L^-1, in loops for
/// small fixed sizes, so that each later solve is one small product (4 x 4:
/// by its 2 x 2 blocks, internal::InvertSpd4). Returns false if A is not
/// positive definite to working precision (a pivot <= 0), or A or its
/// inverse is not finite.
template <int N>
bool InvertSpdSmall(const Eigen::Matrix<double, N, N>& matrix,
                    Eigen::Matrix<double, N, N>* inverse) {
  if constexpr (N == 4) return internal::InvertSpd4(matrix, inverse);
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
