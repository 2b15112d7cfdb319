#ifndef PROXIMA_ESTIMATION_INTERNAL_WINDOW_NORMAL_EQUATIONS_H_
#define PROXIMA_ESTIMATION_INTERNAL_WINDOW_NORMAL_EQUATIONS_H_

#include <algorithm>
#include <array>
#include <vector>

#include <Eigen/Core>

#include "proxima/models/small_solve.h"

namespace proxima {

/// The Gauss-Newton normal equations J'J dz = -J'r of an estimation window
/// over the node variables z_k = [x_k, u_k]. They are block tridiagonal: a
/// residual touches one node (a measurement, the arrival cost) or one
/// interval (node k and the state of node k + 1: the process model).
/// Accumulated residual by residual, then solved by forward elimination from
/// the oldest node to the newest (the Kalman filter's order) and back
/// substitution: O(N (nx + nu)^3), no allocation after construction. The
/// last Schur complement is the newest node's information matrix, whose
/// inverse is its marginal (Laplace) covariance. Products are coefficient
/// based (lazyProduct): at these sizes Eigen's blocked GEMM costs more than
/// the arithmetic.
template <int NX, int NU>
class WindowNormalEquations {
 public:
  static constexpr int kNz = NX + NU;
  using NodeVector = Eigen::Matrix<double, kNz, 1>;
  using NodeMatrix = Eigen::Matrix<double, kNz, kNz>;

  explicit WindowNormalEquations(int max_nodes)
      : hessian_(max_nodes),
        coupling_(max_nodes),
        gradient_(max_nodes),
        factor_(max_nodes),
        scaled_(max_nodes),
        step_(max_nodes) {}

  /// Clears the equations and sizes them for n <= max_nodes nodes.
  void Reset(int n) {
    n_ = n;
    // Column by column: a whole block's setZero compiles to `rep stos`,
    // whose start-up costs more than the stores at a kilobyte (the reset
    // of 40 nodes 2.0 us against 3.4, measured).
    for (int k = 0; k < n; ++k) {
      for (int j = 0; j < kNz; ++j) hessian_[k].col(j).setZero();
      for (int j = 0; j < NX; ++j) coupling_[k].col(j).setZero();
      gradient_[k].setZero();
    }
  }

  /// Adds a residual r(z_k) with Jacobian jz = dr/dz_k.
  template <int R>
  void AddNode(int k, const Eigen::Matrix<double, R, kNz>& jz,
               const Eigen::Matrix<double, R, 1>& r) {
    for (int i = 0; i < R; ++i) {
      RowNonzeros row(jz, i);
      AddRow(k, row, r[i]);
    }
  }

  /// Adds a process residual r(z_k, x_{k+1}) with Jacobians dr/dz_k and
  /// dr/dx_{k+1} = diag(jx_next): a whitened x_{k+1} - f(z_k), NX rows.
  void AddInterval(int k, const Eigen::Matrix<double, NX, kNz>& jz,
                   const Eigen::Matrix<double, NX, 1>& jx_next,
                   const Eigen::Matrix<double, NX, 1>& r) {
    for (int i = 0; i < NX; ++i) {
      RowNonzeros row(jz, i);
      AddRow(k, row, r[i]);
      // Row i's block (k, k+1) term: column i of the coupling, the same
      // nonzeros times x_{k+1,i}'s coefficient.
      for (int a = 0; a < row.count; ++a) {
        coupling_[k](row.columns[a], i) += jx_next[i] * row.values[a];
      }
    }
    hessian_[k + 1].template topLeftCorner<NX, NX>().diagonal() += jx_next.cwiseAbs2();
    gradient_[k + 1].template head<NX>() += jx_next.cwiseProduct(r);
  }

  /// The gradient J'r of node k's variables, before Solve().
  const NodeVector& gradient(int k) const { return gradient_[k]; }

  /// Holds variable i of node k where it is (its step is zero): removes its
  /// row and column, as projected Newton methods do for a variable on an
  /// active bound. Before Solve().
  void Fix(int k, int i) {
    hessian_[k].row(i).setZero();
    hessian_[k].col(i).setZero();
    hessian_[k](i, i) = 1.0;
    gradient_[k][i] = 0.0;
    coupling_[k].row(i).setZero();
    if (i < NX && k > 0) coupling_[k - 1].col(i).setZero();
  }

  /// Factorises the equations (overwriting the diagonal blocks with the
  /// Schur complements) and solves for the step. False if a Schur
  /// complement is not positive definite or the step is not finite.
  bool Solve() {
    // Per node S_k = L L': the coupling and the right-hand side scaled by
    // L^-1 (Y = L^-1 C, y = L^-1 v), so that the next Schur complement
    // takes C' S^-1 C = Y'Y and the back substitution one solve with L'.
    NodeVector v = -gradient_[0];
    for (int k = 0; k < n_; ++k) {
      if (k + 1 == n_) {
        // The newest node's inverse is its covariance.
        if (!InvertSpdSmall(hessian_[k], &newest_inverse_)) return false;
        forward_newest_ = newest_inverse_.lazyProduct(v);
        break;
      }
      if (!factor_[k].Compute(hessian_[k])) return false;
      Scaled& scaled = scaled_[k];
      scaled << coupling_[k], v;
      factor_[k].SolveLowerInPlace(&scaled);
      SubtractLowerGram(scaled, FilledColumns(coupling_[k]), &hessian_[k + 1]);
      v = -gradient_[k + 1];
      v.template head<NX>() -=
          scaled.template leftCols<NX>().transpose().lazyProduct(scaled.col(NX));
    }
    // dz_k = S^-1 (v_k - C dx_{k+1}) = L^-T (y_k - Y dx_{k+1}).
    step_[n_ - 1] = forward_newest_;
    for (int k = n_ - 2; k >= 0; --k) {
      step_[k] = scaled_[k].col(NX) -
                 scaled_[k].template leftCols<NX>().lazyProduct(step_[k + 1].template head<NX>());
      factor_[k].SolveUpperInPlace(&step_[k]);
    }
    for (int k = 0; k < n_; ++k) {
      if (!step_[k].allFinite()) return false;
    }
    return true;
  }

  /// The step of node k, after Solve().
  const NodeVector& step(int k) const { return step_[k]; }

  /// The decrease of the cost 1/2 ||r + J dz||^2 that the step predicts,
  /// -1/2 g'dz (since J'J dz = -g), after Solve().
  double PredictedDecrease() const {
    double sum = 0.0;
    for (int k = 0; k < n_; ++k) sum += gradient_[k].dot(step_[k]);
    return -0.5 * sum;
  }

  /// Marginal covariance of the newest node's z, after Solve().
  const NodeMatrix& NewestCovariance() const { return newest_inverse_; }

 private:
  using Coupling = Eigen::Matrix<double, kNz, NX>;
  // [L_k^-1 C_k, L_k^-1 v_k]: the scaled coupling and right-hand side, row
  // by row (SmallCholesky's solves and SubtractLowerGram read rows).
  using Scaled = typename SmallCholesky<kNz>::template RowMajorColumns<NX + 1>;

  // A residual row's nonzero Jacobian entries: the models' rows touch few
  // variables (a position's measurement one, its process row the position,
  // velocity, force and inputs), a quarter of a dense product.
  struct RowNonzeros {
    template <int R>
    RowNonzeros(const Eigen::Matrix<double, R, kNz>& jz, int i) {
      for (int c = 0; c < kNz; ++c) {
        if (jz(i, c) == 0.0) continue;
        columns[count] = c;
        values[count++] = jz(i, c);
      }
    }
    int columns[kNz];
    double values[kNz];
    int count = 0;
  };

  // The row's terms of node k's gradient and Hessian (lower triangle).
  void AddRow(int k, const RowNonzeros& row, double r) {
    for (int a = 0; a < row.count; ++a) {
      gradient_[k][row.columns[a]] += row.values[a] * r;
      for (int b = 0; b <= a; ++b) {
        hessian_[k](row.columns[a], row.columns[b]) += row.values[a] * row.values[b];
      }
    }
  }

  // S's leading NX x NX block -= Y'Y for Y = L^-1 C, the first NX columns
  // of `scaled`, on its lower triangle alone (the factorisations read no
  // other): row by row of Y over its filled columns, each row's outer
  // product down the columns of S, two entries at a time. In the models'
  // layout C is lower triangular (a state depends on no component of z_k
  // before its own: a position on itself, its velocity, force and the
  // inputs, a random walk on itself), so Y'Y is half the dense product.
  static void SubtractLowerGram(const Scaled& scaled, const std::array<int, kNz>& filled,
                                NodeMatrix* s) {
    for (int r = 0; r < kNz; ++r) {
      const double* row = &scaled(r, 0);
      const int m = filled[r];
      for (int j = 0; j < m; ++j) internal::SubtractScaled(m - j, row[j], row + j, &(*s)(j, j));
    }
  }

  // How many leading columns of each row of Y = L^-1 C can be nonzero: C's
  // column j is zero above the first variable x_{k+1,j} depends on, and a
  // forward substitution keeps those zeros.
  static std::array<int, kNz> FilledColumns(const Coupling& coupling) {
    std::array<int, kNz> filled{};
    for (int j = 0; j < NX; ++j) {
      int first = 0;
      while (first < kNz && coupling(first, j) == 0.0) ++first;
      if (first < kNz) filled[first] = j + 1;
    }
    for (int r = 1; r < kNz; ++r) filled[r] = std::max(filled[r], filled[r - 1]);
    return filled;
  }

  int n_ = 0;
  std::vector<NodeMatrix> hessian_;  // diagonal blocks, then Schur complements: lower triangles
  std::vector<Coupling> coupling_;   // the x_{k+1} columns of block (k, k+1)
  std::vector<NodeVector> gradient_;
  NodeMatrix newest_inverse_ = NodeMatrix::Zero();  // S_{n-1}^-1
  std::vector<SmallCholesky<kNz>> factor_;          // S_k = L_k L_k'
  std::vector<Scaled> scaled_;
  NodeVector forward_newest_ = NodeVector::Zero();  // S_{n-1}^-1 v_{n-1}
  std::vector<NodeVector> step_;
};

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_INTERNAL_WINDOW_NORMAL_EQUATIONS_H_
