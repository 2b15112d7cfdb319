#include "proxima/models/motion_capture.h"

#include <cmath>

#include <gtest/gtest.h>

namespace proxima {
namespace {

// Observes a still vehicle for `duration` at 1 kHz, returning each newly
// delivered frame.
std::vector<MotionCaptureSample> Record(MotionCaptureOptions options, double duration,
                                        double check_latency = -1) {
  MotionCaptureSensor sensor(options);
  PlantState truth;
  truth.position = {1.0, 2.0, 3.0};
  std::vector<MotionCaptureSample> frames;
  double last = -1.0;
  for (int k = 0; k <= std::lround(duration * 1000); ++k) {
    const double t = k * 0.001;
    sensor.Observe(t, truth);
    const auto latest = sensor.Latest(t);
    if (latest && latest->capture_time != last) {
      if (check_latency >= 0) {
        EXPECT_GE(t - latest->capture_time, check_latency - 1e-9);
      }
      frames.push_back(*latest);
      last = latest->capture_time;
    }
  }
  return frames;
}

TEST(MotionCaptureSensor, DeliversFramesAtItsRateAfterItsLatency) {
  MotionCaptureOptions o;
  o.drop_probability = 0.0;
  const auto frames = Record(o, 1.0, o.latency);
  // Frames captured up to 1 s - latency are delivered by 1 s.
  EXPECT_EQ(frames.size(), static_cast<size_t>(std::floor((1.0 - o.latency) * o.rate)) + 1);
  for (size_t i = 1; i < frames.size(); ++i) {
    EXPECT_NEAR(frames[i].capture_time - frames[i - 1].capture_time, 1.0 / o.rate, 1e-12);
  }
}

TEST(MotionCaptureSensor, NoiseHasTheConfiguredStandardDeviation) {
  MotionCaptureOptions o;
  o.drop_probability = 0.0;
  o.position_noise = 0.001;
  const auto frames = Record(o, 20.0);
  double sum = 0.0, sum2 = 0.0;
  for (const auto& f : frames) {
    const double e = f.position.x() - 1.0;
    sum += e;
    sum2 += e * e;
  }
  const double n = frames.size();
  EXPECT_NEAR(sum / n, 0.0, 5.0 * 0.001 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.001, 0.05 * 0.001);
}

TEST(MotionCaptureSensor, DropsFramesWithTheConfiguredProbability) {
  MotionCaptureOptions o;
  o.drop_probability = 0.2;
  MotionCaptureSensor sensor(o);
  for (int k = 0; k <= 20000; ++k) sensor.Observe(k * 0.001, PlantState());
  const double fraction = static_cast<double>(sensor.frames_dropped()) / sensor.frames_captured();
  EXPECT_NEAR(fraction, 0.2, 0.02);
}

TEST(MotionCaptureSensor, IsDeterministicForASeed) {
  MotionCaptureOptions o;
  const auto a = Record(o, 0.5), b = Record(o, 0.5);
  o.seed = 2;
  const auto c = Record(o, 0.5);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].position, b[i].position);
  EXPECT_NE(a[0].position, c[0].position);
}

TEST(MotionCaptureSensor, RejectsInvalidOptions) {
  MotionCaptureOptions o;
  o.drop_probability = 1.0;
  EXPECT_THROW(MotionCaptureSensor{o}, std::invalid_argument);
}

}  // namespace
}  // namespace proxima
