// The frame predicted over the motion capture's latency: the commands in
// force over it, the translational model integrated exactly enough.
#include "proxima/control/delay_compensation.h"

#include <memory>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "proxima/models/constants.h"

namespace proxima {
namespace {

TEST(CommandHistory, GivesTheCommandInForceAndRestartsWhenTimeGoesBack) {
  CommandHistory h;
  EXPECT_FALSE(h.At(0.0));
  h.Add(0.01, Eigen::Vector4d::Constant(1.0));
  h.Add(0.02, Eigen::Vector4d::Constant(2.0));
  h.Add(0.03, Eigen::Vector4d::Constant(3.0));
  EXPECT_FALSE(h.At(0.005));
  EXPECT_EQ((*h.At(0.01))[0], 1.0);
  EXPECT_EQ((*h.At(0.025))[0], 2.0);
  EXPECT_EQ((*h.At(1.0))[0], 3.0);
  h.DropBefore(0.025);  // keeps the command in force then
  ASSERT_EQ(h.entries().size(), 2u);
  EXPECT_EQ((*h.At(0.025))[0], 2.0);
  h.Add(0.0, Eigen::Vector4d::Zero());
  EXPECT_EQ(h.entries().size(), 1u);
}

TEST(PredictFrame, FollowsTheCommandsOverTheLatency) {
  const double mass = 1.4;
  const Eigen::Vector3d force(0.3, -0.2, 0.5);
  CommandHistory h;
  // Level at hover thrust plus 1 N, then rolled by 0.1 rad from 0.02 s on.
  const double t1 = mass * kGravity + 0.4, roll = 0.1;
  h.Add(0.0, Eigen::Vector4d(mass * kGravity + 1.0, 0.0, 0.0, 0.0));
  h.Add(0.02, Eigen::Vector4d(t1, roll, 0.0, 0.0));
  MotionCaptureSample frame;
  frame.capture_time = 0.005;
  frame.position = Eigen::Vector3d(1.0, 2.0, 3.0);
  frame.velocity = Eigen::Vector3d(0.5, 0.0, -0.2);
  const double time = 0.035;
  const MotionCaptureSample p = PredictFrame(frame, time, h, force, mass, {});
  // Constant acceleration on each piece: 0.015 s level, then 0.015 s rolled
  // (body z = (0, -sin roll, cos roll) for a roll about x).
  const Eigen::Vector3d g(0.0, 0.0, -kGravity);
  const Eigen::Vector3d a0 = (Eigen::Vector3d(0, 0, mass * kGravity + 1.0) + force) / mass + g;
  const Eigen::Vector3d a1 =
      (t1 * Eigen::Vector3d(0.0, -std::sin(roll), std::cos(roll)) + force) / mass + g;
  const double h0 = 0.015, h1 = 0.015;
  const Eigen::Vector3d v0 = frame.velocity + a0 * h0;
  const Eigen::Vector3d p0 = frame.position + frame.velocity * h0 + 0.5 * a0 * h0 * h0;
  const Eigen::Vector3d v1 = v0 + a1 * h1;
  const Eigen::Vector3d p1 = p0 + v0 * h1 + 0.5 * a1 * h1 * h1;
  EXPECT_LT((p.position - p1).norm(), 1e-12);
  EXPECT_LT((p.velocity - v1).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(p.capture_time, time);
  EXPECT_EQ(p.euler, frame.euler);

  // No command at the capture (the first ticks), or nothing to predict.
  MotionCaptureSample early = frame;
  early.capture_time = -0.01;
  EXPECT_EQ(PredictFrame(early, time, h, force, mass, {}).position, early.position);
  EXPECT_EQ(PredictFrame(frame, frame.capture_time, h, force, mass, {}).position, frame.position);
}

// An outer loop that commands a fixed input and keeps the frames it sees.
class FixedLoop : public OuterLoopController {
 public:
  explicit FixedLoop(const Eigen::Vector4d& u, std::vector<MotionCaptureSample>* seen)
      : u_(u), seen_(seen) {}
  Eigen::Vector4d Feedback(double, const MotionCaptureSample& frame, const ReferenceTrajectory&,
                           double) override {
    seen_->push_back(frame);
    return u_;
  }
  void Prepare(double, const std::optional<Eigen::Vector3d>&, const ReferenceTrajectory&) override {
  }
  const OuterLoopStatistics& statistics() const override { return statistics_; }

 private:
  Eigen::Vector4d u_;
  std::vector<MotionCaptureSample>* seen_;
  OuterLoopStatistics statistics_;
};

// Under a known ceiling the loop predicts with its pull: the thrust that
// hovers there (the weight over the rotors' gain) keeps the predicted
// vehicle still, where the free-air model would let it fall.
TEST(DelayCompensatedOuterLoop, PredictsWithTheCeilingItKnows) {
  const double mass = 1.4;
  CeilingKnowledge ceiling;
  ceiling.height = 1.1;
  const double hover = mass * kGravity / CeilingThrustGain(ceiling, 1.0, 0.0, 0.0);
  std::vector<MotionCaptureSample> seen;
  DelayCompensatedOuterLoop loop(
      std::make_unique<FixedLoop>(Eigen::Vector4d(hover, 0.0, 0.0, 0.0), &seen), mass, {}, ceiling);
  const ReferenceTrajectory reference = [](double) { return PositionReference{}; };
  MotionCaptureSample frame;
  frame.position = Eigen::Vector3d(0.0, 0.0, 1.0);
  loop.Prepare(0.0, Eigen::Vector3d::Zero(), reference);
  loop.Feedback(0.0, frame, reference, 0.01);  // the command from t = 0 on
  frame.capture_time = 0.005;
  loop.Feedback(0.03, frame, reference, 0.01);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_DOUBLE_EQ(seen[1].capture_time, 0.03);
  EXPECT_LT(seen[1].velocity.norm(), 1e-9);
  EXPECT_LT((seen[1].position - frame.position).norm(), 1e-9);
  // The free-air model falls by the ceiling's share of the weight.
  CommandHistory history;
  history.Add(0.0, Eigen::Vector4d(hover, 0.0, 0.0, 0.0));
  EXPECT_LT(PredictFrame(frame, 0.03, history, Eigen::Vector3d::Zero(), mass, {}).velocity.z(),
            -1e-3);
}

}  // namespace
}  // namespace proxima
