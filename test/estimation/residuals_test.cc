#include "proxima/estimation/internal/residuals.h"

#include <gtest/gtest.h>

#include "finite_difference.h"
#include "proxima/models/accelerometer_model.h"
#include "proxima/models/translational_model.h"

namespace proxima {
namespace {

using Model = TranslationalModel;

// Compares a cost function's Jacobians with central differences, block by block.
void ExpectJacobiansMatch(const ceres::CostFunction& cost, std::vector<Eigen::VectorXd> blocks) {
  const int nr = cost.num_residuals();
  std::vector<const double*> pointers;
  for (const auto& b : blocks) pointers.push_back(b.data());
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jac;
  std::vector<double*> jac_pointers;
  for (const auto& b : blocks) {
    jac.emplace_back(nr, b.size());
  }
  for (auto& j : jac) jac_pointers.push_back(j.data());
  Eigen::VectorXd residual(nr);
  ASSERT_TRUE(cost.Evaluate(pointers.data(), residual.data(), jac_pointers.data()));
  const double h = 1e-6;
  for (size_t b = 0; b < blocks.size(); ++b) {
    const Eigen::MatrixXd numeric = testing::CentralDifference(
        [&](const Eigen::VectorXd& value) {
          std::vector<Eigen::VectorXd> perturbed = blocks;
          perturbed[b] = value;
          std::vector<const double*> p;
          for (const auto& v : perturbed) p.push_back(v.data());
          Eigen::VectorXd r(nr);
          EXPECT_TRUE(cost.Evaluate(p.data(), r.data(), nullptr));
          return r;
        },
        blocks[b], h);
    const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
    EXPECT_LE((numeric - Eigen::MatrixXd(jac[b])).cwiseAbs().maxCoeff(),
              testing::CentralDifferenceTolerance(h, 10.0 * scale))
        << "block " << b;
  }
}

Eigen::VectorXd State() {
  Eigen::VectorXd x(9);
  x << 0.1, -0.2, 1.5, 0.3, -0.4, 0.2, 0.5, -0.3, 1.2;
  return x;
}

TEST(Residuals, MeasurementJacobians) {
  NodeData<10> node;
  node.measurement << 0.1, 0.2, 1.4, 0.0, 0.1, 0.3, 13.0, 0.05, -0.02, 0.4;
  Eigen::Matrix<double, 10, 1> w;
  w << 10, 10, 10, 3, 3, 3, 2, 5, 5, 5;
  const Model model;
  const auto p = MakeModelParameters(1.3, {0.2, 0.1});
  const MeasurementResidual<Model> cost(&node, &model, p.data(), w);
  ExpectJacobiansMatch(cost, {State(), Eigen::Vector4d(14.0, 0.1, -0.2, 0.7)});
}

// The accelerometer's specific force depends on the state and the inputs
// (the attitude turns the force into the body frame); an absent entry has no
// residual and no Jacobian.
TEST(Residuals, AccelerometerMeasurementJacobians) {
  NodeData<13> node;
  node.measurement << 0.1, 0.2, 1.4, 0.0, 0.1, 0.3, 0.4, -0.3, 9.9, 13.0, 0.05, -0.02, 0.4;
  Eigen::Matrix<double, 13, 1> w;
  w << 10, 10, 10, 3, 3, 3, 4, 4, 4, 2, 5, 5, 5;
  const AccelerometerModel model;
  const auto p = MakeModelParameters(1.3, {0.2, 0.1});
  const MeasurementResidual<AccelerometerModel> cost(&node, &model, p.data(), w);
  Eigen::VectorXd x(12);
  x << State(), 0.05, -0.1, 0.2;
  ExpectJacobiansMatch(cost, {x, Eigen::Vector4d(14.0, 0.1, -0.2, 0.7)});

  node.present.segment<3>(6).setZero();
  Eigen::Matrix<double, 13, 1> r;
  JacobianBlock<13, 12> jx;
  JacobianBlock<13, 4> ju;
  const Eigen::Vector4d u(14.0, 0.1, -0.2, 0.7);
  const double* parameters[] = {x.data(), u.data()};
  double* jacobians[] = {jx.data(), ju.data()};
  ASSERT_TRUE(cost.Evaluate(parameters, r.data(), jacobians));
  EXPECT_EQ(r.segment<3>(6).norm(), 0.0);
  EXPECT_EQ(jx.middleRows<3>(6).norm(), 0.0);
  EXPECT_EQ(ju.middleRows<3>(6).norm(), 0.0);
  EXPECT_GT(r.head<6>().norm(), 0.0);
}

TEST(Residuals, ProcessJacobiansForBothIntegrators) {
  NodeData<10> node;
  node.dt_next = 0.013;
  const auto p = MakeModelParameters(1.3, {0.2, 0.1});
  Eigen::Matrix<double, 9, 1> w;
  w << 100, 100, 100, 20, 20, 20, 3, 3, 3;
  for (IntegratorKind kind : {IntegratorKind::kGaussLegendre4, IntegratorKind::kRk4}) {
    const DiscreteDynamics<Model> dynamics(kind);
    const ProcessResidual<Model> cost(&node, &dynamics, p.data(), w, 0.01);
    Eigen::VectorXd next = State();
    next[2] += 0.01;
    ExpectJacobiansMatch(cost, {State(), Eigen::Vector4d(14.0, 0.1, -0.2, 0.7), next});
  }
}

TEST(Residuals, ProcessWeightScalesAsARandomWalk) {
  NodeData<10> node;
  const auto p = MakeModelParameters(1.3);
  const Eigen::Matrix<double, 9, 1> w = Eigen::Matrix<double, 9, 1>::Constant(2.0);
  const DiscreteDynamics<Model> dynamics;
  const ProcessResidual<Model> cost(&node, &dynamics, p.data(), w, 0.01);
  node.dt_next = 0.04;  // four nominal intervals: a quarter of the weight
  EXPECT_NEAR(cost.ScaledSqrtWeight()[0], 1.0, 1e-15);
}

TEST(Residuals, ArrivalJacobians) {
  ArrivalCost<9> arrival;
  arrival.center = State() * 0.5;
  arrival.sqrt_information = Eigen::Matrix<double, 9, 9>::Random().triangularView<Eigen::Upper>();
  const ArrivalResidual<9> cost(&arrival);
  ExpectJacobiansMatch(cost, {State()});
}

}  // namespace
}  // namespace proxima
