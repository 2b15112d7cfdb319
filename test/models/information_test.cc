// The identifiability verdict of the tuner and the calibration.
#include "proxima/models/information.h"

#include <cmath>

#include <gtest/gtest.h>

namespace proxima {
namespace {

// Two parameters that only their sum identifies, and a third on its own.
Eigen::MatrixXd SumIdentified(double sum_curvature, double third_curvature) {
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(3, 3);
  h.topLeftCorner<2, 2>().setConstant(sum_curvature);
  h(2, 2) = third_curvature;
  return h;
}

TEST(Information, AFlatDirectionNamesItsParametersAndAddsNoVariance) {
  FlatDirectionRule rule;
  rule.min_curvature = 0.01;
  const InformationAnalysis a = AnalyseInformation(SumIdentified(50.0, 4.0), rule);
  EXPECT_EQ(a.flattest, (std::vector<int>{0, 1}));
  EXPECT_EQ(a.flat, (std::vector<bool>{true, true, false}));
  // The sum's direction (1, 1) / sqrt(2) has curvature 100; the third 4.
  EXPECT_NEAR(a.covariance(0, 0), 0.5 / 100.0, 1e-12);
  EXPECT_NEAR(a.covariance(0, 1), 0.5 / 100.0, 1e-12);
  EXPECT_NEAR(a.covariance(2, 2), 0.25, 1e-12);
}

TEST(Information, FullRankGivesTheInverse) {
  Eigen::MatrixXd h(2, 2);
  h << 4.0, 1.0, 1.0, 3.0;
  FlatDirectionRule rule;
  rule.min_curvature = 0.01;
  const InformationAnalysis a = AnalyseInformation(h, rule);
  EXPECT_TRUE(a.flattest.empty());
  EXPECT_TRUE((a.covariance - h.inverse()).norm() < 1e-12);
}

TEST(Information, TheRelativeRuleJudgesAgainstTheLargestCurvature) {
  // At a ratio of 1e-9: 0.1 beside 1e7 is not flat, 1e-3 is.
  FlatDirectionRule rule;
  rule.min_relative_curvature = 1e-9;
  const Eigen::Vector2d curvatures(1e7, 0.1);
  EXPECT_TRUE(AnalyseInformation(curvatures.asDiagonal().toDenseMatrix(), rule).flattest.empty());
  const Eigen::Vector2d flatter(1e7, 1e-3);
  const InformationAnalysis a = AnalyseInformation(flatter.asDiagonal().toDenseMatrix(), rule);
  EXPECT_EQ(a.flattest, std::vector<int>{1});
}

TEST(Information, NoParametersNothingToJudge) {
  const InformationAnalysis a = AnalyseInformation(Eigen::MatrixXd(0, 0), {});
  EXPECT_EQ(a.covariance.size(), 0);
  EXPECT_TRUE(a.flat.empty());
}

}  // namespace
}  // namespace proxima
