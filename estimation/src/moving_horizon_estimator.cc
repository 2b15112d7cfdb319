#include "proxima/estimation/internal/moving_horizon_estimator_impl.h"

#include <glog/logging.h>

namespace proxima {

template class BasicMovingHorizonEstimator<TranslationalModel>;

namespace internal {

void ConfigureEstimatorSolver(int max_iterations, ceres::Solver::Options* options) {
  options->logging_type = ceres::SILENT;
  // Ceres logs through glog, which a program that never set it up
  // (InitGoogleLogging) prints to stderr: solver internals are reported in
  // the summaries instead. A program that set glog up keeps its own levels.
  if (!google::IsGoogleLoggingInitialized()) FLAGS_minloglevel = google::GLOG_FATAL;
  // The window's normal equations are block banded: sparse Cholesky. On
  // this problem CXSparse's simplicial factorisation beats CHOLMOD's
  // supernodal one (the estimator benchmark measures both).
  options->linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::CX_SPARSE)) {
    options->sparse_linear_algebra_library_type = ceres::CX_SPARSE;
  } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    options->sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
    options->sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  } else {
    options->linear_solver_type = ceres::DENSE_QR;
  }
  options->max_num_iterations = max_iterations;
  options->num_threads = 1;
  options->logging_type = ceres::SILENT;
  options->minimizer_progress_to_stdout = false;
  // A huge initial trust region makes the first Levenberg-Marquardt step a
  // Gauss-Newton step: what a real-time iteration takes.
  options->initial_trust_region_radius = 1e16;
  options->max_trust_region_radius = 1e32;
  // Bounds are enforced by projection (ParameterBlock::Plus); the extra
  // projected line search would cost one more Jacobian evaluation per
  // iteration.
  options->max_num_line_search_step_size_iterations = 0;
  options->function_tolerance = 1e-12;
  options->gradient_tolerance = 1e-14;
  options->parameter_tolerance = 1e-12;
}

}  // namespace internal
}  // namespace proxima
