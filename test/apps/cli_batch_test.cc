// `proxima batch estimate`: many logs, the same estimates as one by one,
// resumable, and a bad log reported without stopping the others.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "cli_runner.h"

namespace proxima {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A folder of three short simulated flights and a malformed log.
std::string LogFolder() {
  const std::string dir = TempPath("logs");
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (int seed = 1; seed <= 3; ++seed) {
    const CommandResult run =
        Proxima("simulate -T 4 --hover-time 1 --climb-time 1.5 --settle-time 1 --seed " +
                std::to_string(seed) + " -o " + dir + "/flight" + std::to_string(seed) + ".csv");
    EXPECT_EQ(run.exit_code, 0) << run.output;
  }
  WriteFile(dir + "/broken.csv", "t,x\n0,zero\n");
  return dir;
}

TEST(CliBatch, EstimatesEveryLogAsEstimateDoesAndReportsTheBadOne) {
  const std::string dir = LogFolder(), out = TempPath("out");
  fs::remove_all(out);
  const CommandResult run = Proxima("batch estimate " + dir + " -o " + out + " -j 2 --rate 0");
  EXPECT_EQ(run.exit_code, 1) << run.output;  // one log failed
  EXPECT_NE(run.output.find("3 done, 0 up to date, 1 failed"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(dir + "/broken.csv:1: missing required column 'y'"), std::string::npos)
      << run.output;
  for (int seed = 1; seed <= 3; ++seed) {
    const std::string stem = "flight" + std::to_string(seed);
    const std::string single = TempPath(stem + ".csv");
    const CommandResult one =
        Proxima("estimate " + dir + "/" + stem + ".csv --rate 0 -o " + single);
    ASSERT_EQ(one.exit_code, 0) << one.output;
    EXPECT_EQ(ReadText(out + "/" + stem + ".estimate.csv"), ReadText(single)) << stem;
    // The report is the one estimate prints, without the timings' lines.
    const std::string report = ReadText(out + "/" + stem + ".report.txt");
    const std::size_t steps = report.find("  steps  ");
    ASSERT_NE(steps, std::string::npos) << report;
    EXPECT_NE(one.output.find(report.substr(steps, report.find('\n', steps) - steps)),
              std::string::npos);
  }
  const std::string summary = ReadText(out + "/summary.csv");
  EXPECT_EQ(summary.rfind("log,outcome,rows,steps,rate_hz,position_hz,tuning,force_model", 0), 0u);
  EXPECT_NE(summary.find(dir + "/flight2.csv,done,"), std::string::npos) << summary;
  EXPECT_NE(summary.find(dir + "/broken.csv,failed,"), std::string::npos) << summary;
  const std::string markdown = ReadText(out + "/summary.md");
  EXPECT_NE(markdown.find("4 logs: 3 done, 0 up to date, 1 failed"), std::string::npos);
  EXPECT_NE(markdown.find("| " + dir + "/flight1.csv | done | "), std::string::npos);
}

TEST(CliBatch, ResumesAfterAnInterruptedRun) {
  const std::string dir = LogFolder(), out = TempPath("out");
  fs::remove(dir + "/broken.csv");
  fs::remove_all(out);
  ASSERT_EQ(Proxima("batch estimate " + dir + " -o " + out + " -q").exit_code, 0);
  const std::string first = ReadText(out + "/flight1.estimate.csv");
  // An interrupted run: flight2's summary (written last) never came, a
  // partial file is left behind.
  fs::remove(out + "/flight2.summary.csv");
  WriteFile(out + "/flight2.estimate.csv.part", "t,fx\n0.01,");
  CommandResult run = Proxima("batch estimate " + dir + " -o " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("1 done, 2 up to date, 0 failed"), std::string::npos) << run.output;
  EXPECT_EQ(ReadText(out + "/flight1.estimate.csv"), first);
  // A log changed since: estimated again.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  fs::last_write_time(dir + "/flight3.csv", fs::file_time_type::clock::now());
  run = Proxima("batch estimate " + dir + " -o " + out);
  EXPECT_NE(run.output.find("1 done, 2 up to date, 0 failed"), std::string::npos) << run.output;
  // Other options: every log again.
  run = Proxima("batch estimate " + dir + " -o " + out + " --tune none");
  EXPECT_NE(run.output.find("3 done, 0 up to date, 0 failed"), std::string::npos) << run.output;
  run = Proxima("batch estimate " + dir + " -o " + out + " --tune none --no-resume");
  EXPECT_NE(run.output.find("3 done, 0 up to date"), std::string::npos) << run.output;
}

// Throttle logs of one vehicle (T_max 32 N, curve 0.38), one per "vehicle".
TEST(CliBatch, CalibratesEachLogOnItsOwn) {
  const std::string dir = TempPath("throttle"), out = TempPath("vehicles");
  fs::remove_all(dir);
  fs::remove_all(out);
  fs::create_directories(dir);
  const std::string vehicle = dir + "/true_vehicle.yaml";
  WriteFile(vehicle, "mass: 1.4\nthrottle_max_thrust: 32\nthrottle_curve: 0.38\n");
  for (int i = 1; i <= 2; ++i) {
    const std::string log = dir + "/throttle" + std::to_string(i) + ".csv";
    ASSERT_EQ(Proxima("simulate --vehicle " + vehicle +
                      " --log-throttle --ceiling-model none --no-ground-effect --ceiling-height 4 "
                      "--start-distance 1.5 -d 0.5 --hover-time 1 --climb-time 2 -T 6 --seed " +
                      std::to_string(i) + " -o " + log)
                  .exit_code,
              0);
    // Alone, as the batch calibrates it.
    ASSERT_EQ(
        Proxima("calibrate " + log + " -o " + TempPath("alone" + std::to_string(i))).exit_code, 0);
  }
  CommandResult run = Proxima("batch calibrate " + dir + " -o " + out + " -j 2");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("2 done, 0 up to date, 0 failed"), std::string::npos) << run.output;
  for (int i = 1; i <= 2; ++i) {
    const std::string n = std::to_string(i);
    EXPECT_EQ(ReadText(out + "/throttle" + n + ".vehicle.yaml"), ReadText(TempPath("alone" + n)));
  }
  const std::string summary = ReadText(out + "/summary.csv");
  EXPECT_EQ(summary.rfind("log,outcome,status,mass,max_thrust,thrust_curve", 0), 0u) << summary;
  EXPECT_NE(summary.find("/throttle2.csv,done,converged,1.4,"), std::string::npos) << summary;
  run = Proxima("batch calibrate " + dir + " -o " + out);
  EXPECT_NE(run.output.find("0 done, 2 up to date"), std::string::npos) << run.output;
  // A fit the data cannot support is a status, and no vehicle file.
  run = Proxima("batch calibrate " + dir + " -o " + out + " --fit mass,max_thrust");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(ReadText(out + "/summary.csv").find(",done,not identifiable,"), std::string::npos);
  EXPECT_FALSE(fs::exists(out + "/throttle1.vehicle.yaml"));
}

TEST(CliBatch, BadArgumentsNameWhatIsWrong) {
  CommandResult run = Proxima("batch estimate /nonexistent -o " + TempPath("o"));
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.output.find("/nonexistent: no such file or directory"), std::string::npos)
      << run.output;
  const std::string a = TempPath("a"), b = TempPath("b");
  fs::create_directories(a);
  fs::create_directories(b);
  WriteFile(a + "/same.csv", "t\n");
  WriteFile(b + "/same.csv", "t\n");
  run = Proxima("batch estimate " + a + " " + b + " -o " + TempPath("o"));
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.output.find("has the same name as"), std::string::npos) << run.output;
  fs::create_directories(TempPath("empty"));
  run = Proxima("batch estimate " + TempPath("empty") + " -o " + TempPath("o"));
  EXPECT_NE(run.output.find("a directory without *.csv or *.ulg logs"), std::string::npos);
  run = Proxima("batch estimate " + a + " -o " + TempPath("o") + " -j -1");
  EXPECT_EQ(run.exit_code, 2);
}

}  // namespace
}  // namespace proxima
