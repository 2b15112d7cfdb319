// End-to-end tests of the proxima command line: exit codes, messages, files.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "proxima/datasets/csv_log.h"

namespace proxima {
namespace {

TEST(Cli, HelpListsTheSubcommands) {
  const CommandResult run = Proxima("--help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.output.find("simulate"), std::string::npos);
  const CommandResult sub = Proxima("simulate --help");
  EXPECT_EQ(sub.exit_code, 0);
  EXPECT_NE(sub.output.find("--ceiling-distance"), std::string::npos);
}

TEST(Cli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(Proxima("").exit_code, 2);
  const CommandResult unknown = Proxima("simulate --no-such-option");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.output.find("--no-such-option"), std::string::npos);
  const CommandResult bad_value = Proxima("simulate --alpha fast");
  EXPECT_EQ(bad_value.exit_code, 2);
  EXPECT_NE(bad_value.output.find("--alpha"), std::string::npos);
  const CommandResult bad_model = Proxima("simulate --ceiling-model vortex");
  EXPECT_EQ(bad_model.exit_code, 2);
  EXPECT_NE(bad_model.output.find("vortex"), std::string::npos);
}

TEST(Cli, SimulateWritesAV1LogAndASummary) {
  const std::string log_path = TempPath("flight.csv");
  const CommandResult run =
      Proxima("simulate --controller pid -d 0.01 -T 10 --seed 3 -o " + log_path);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("ended stuck: yes"), std::string::npos) << run.output;
  const FlightLog log = ReadCsvLog(log_path);
  EXPECT_NEAR(log.num_rows(), 1000.0, 2.0);
  EXPECT_TRUE(log.HasColumn("fz_true"));
  EXPECT_TRUE(log.HasColumn("ceiling_distance"));
  EXPECT_EQ(log.Metadata("seed"), "3");
}

TEST(Cli, OptionsComeFromYamlAndFlagsOverrideThem) {
  const std::string config = TempPath("sim.yaml");
  WriteFile(config, "ceiling-distance: 0.11\nduration: 9\nalpha: 1.6\n");
  const CommandResult run = Proxima("simulate --config " + config + " --alpha 0.43");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("0.110 m below the ceiling"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("alpha 0.43"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("to 9.00 s"), std::string::npos) << run.output;
}

TEST(Cli, BadConfigNamesFileLineAndColumn) {
  const std::string config = TempPath("bad.yaml");
  WriteFile(config, "duration: 9\n  ceiling-distanse: 0.11\n");
  CommandResult run = Proxima("simulate --config " + config);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find(config + ":2:"), std::string::npos) << run.output;
  WriteFile(config, "duration: 9\nceiling-distanse: 0.11\n");
  run = Proxima("simulate --config " + config);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find(config + ":2:1: unknown option 'ceiling-distanse'"), std::string::npos)
      << run.output;
}

TEST(Cli, VehicleFileIsReadAndCheckedStrictly) {
  const std::string vehicle = TempPath("vehicle.yaml");
  WriteFile(vehicle, "mass: 1.6\ninertia: [0.015, 0.015, 0.028]\n");
  const std::string log_path = TempPath("flight.csv");
  CommandResult run = Proxima("simulate -T 9 --vehicle " + vehicle + " -o " + log_path);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(ReadCsvLog(log_path).Metadata("mass_kg").value().substr(0, 3), "1.6");
  WriteFile(vehicle, "mass: 1.6\nmas: 2\n");
  run = Proxima("simulate --vehicle " + vehicle);
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.output.find(vehicle + ":2:1: unknown vehicle key 'mas'"), std::string::npos)
      << run.output;
  WriteFile(vehicle, "mass: heavy\n");
  run = Proxima("simulate --vehicle " + vehicle);
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.output.find(":1:7: 'mass' must be a finite number"), std::string::npos)
      << run.output;
}

TEST(Cli, UnwritableOutputFails) {
  const CommandResult run = Proxima("simulate -T 9 -o /nonexistent/dir/flight.csv");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("/nonexistent/dir/flight.csv"), std::string::npos);
}

// A short simulated log to estimate on (written once per test).
std::string SimulatedLog(const std::string& extra = "") {
  const std::string path = TempPath("flight.csv");
  const CommandResult run =
      Proxima("simulate -T 8 --ceiling-model none --force-step 0 0 -1 --force-step-time 4 " +
              extra + " -o " + path);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  return path;
}

TEST(CliEstimate, WritesTheForceWithUncertaintyAndASummary) {
  const std::string log = SimulatedLog();
  const std::string out = TempPath("estimate.csv");
  for (const char* estimator : {"mhe", "ekf"}) {
    const CommandResult run = Proxima(std::string("estimate ") + log + " -o " + out +
                                      " --tune none --estimator " + estimator);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NE(run.output.find("mass 1.400 kg from the log's # mass_kg line"), std::string::npos)
        << run.output;
    EXPECT_NE(run.output.find("solve time       median"), std::string::npos);
    EXPECT_NE(run.output.find("RMS error        fx"), std::string::npos);
    EXPECT_EQ(run.output.find("["), std::string::npos) << "no progress bar off a terminal";
    std::ifstream file(out);
    std::string header;
    while (std::getline(file, header) && header[0] == '#') {
    }
    EXPECT_EQ(
        header.rfind("t,fx,fy,fz,sigma_fx,sigma_fy,sigma_fz,status,on_bound,x,y,z,vx,vy,vz", 0), 0u)
        << header;
  }
}

TEST(CliEstimate, MassMustComeFromSomewhere) {
  const std::string log = TempPath("nomass.csv");
  WriteFile(log,
            "t,x,y,z,vx,vy,vz,roll,pitch,yaw,thrust\n0,0,0,1,0,0,0,0,0,0,13.7\n"
            "0.01,0,0,1,0,0,0,0,0,0,13.7\n");
  const CommandResult run = Proxima("estimate " + log + " -o " + TempPath("e.csv"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("mass is unknown"), std::string::npos) << run.output;
  EXPECT_EQ(Proxima("estimate " + log + " --mass 1.4 -o " + TempPath("e.csv")).exit_code, 0);
}

TEST(CliEstimate, ThrottleOnlyLogsNeedAThrustModel) {
  const std::string log = TempPath("throttle.csv");
  WriteFile(log,
            "# mass_kg: 1.4\nt,x,y,z,vx,vy,vz,roll,pitch,yaw,throttle\n"
            "0,0,0,1,0,0,0,0,0,0,0.5\n0.01,0,0,1,0,0,0,0,0,0,0.5\n");
  CommandResult run = Proxima("estimate " + log + " -o " + TempPath("e.csv"));
  EXPECT_EQ(run.exit_code, 3);
  // The log's mass is known, but nothing scales its throttle.
  EXPECT_NE(run.output.find("cannot yield thrust in newtons"), std::string::npos) << run.output;
  const std::string vehicle = TempPath("vehicle.yaml");
  WriteFile(vehicle, "mass: 1.4\nthrottle_max_thrust: 35.0\nthrottle_curve: 0.38\n");
  run = Proxima("estimate " + log + " --vehicle " + vehicle + " -o " + TempPath("e.csv"));
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// A finite but absurd cell (z = 1e308 on data row 121): one line that names
// the row, no solver internals, no solver failure. With the plausibility
// limit lifted, the estimator itself leaves the overflowing entry out.
TEST(CliEstimate, AbsurdValuesGiveOneLineNamingTheRow) {
  std::string text = "# mass_kg: 1.4\nt,x,y,z,vx,vy,vz,roll,pitch,yaw,thrust\n";
  for (int k = 0; k < 300; ++k) {
    text +=
        std::to_string(0.01 * k) + ",0,0," + (k == 120 ? "1e308" : "1") + ",0,0,0,0,0,0,13.734\n";
  }
  const std::string log = TempPath("absurd.csv");
  WriteFile(log, text);
  for (const char* extra :
       {"", " --max-position 1.7e308", " --estimator ekf --max-position 1.7e308",
        " --mode smooth --max-position 1.7e308"}) {
    SCOPED_TRACE(extra);
    const CommandResult run = Proxima("estimate " + log + " -q -o " + TempPath("e.csv") + extra);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const std::string line =
        std::string(extra).empty()
            ? "skipped          1 sample with an implausible position "
              "(|x|, |y| or |z| > 10000 m): position skipped, data row 121"
            : "skipped          1 sample with a measurement entry not finite "
              "once weighted (it would overflow): entry left out, data row 121";
    EXPECT_NE(run.output.find(line), std::string::npos) << run.output;
    EXPECT_NE(run.output.find(" 0 solver failures"), std::string::npos) << run.output;
    for (const char* internal : {"residual_block", "WARNING", "InitGoogleLogging", ".cc:"}) {
      EXPECT_EQ(run.output.find(internal), std::string::npos) << internal << "\n" << run.output;
    }
  }
}

TEST(CliEstimate, BadLogsNameLineAndColumn) {
  const std::string log = TempPath("bad.csv");
  WriteFile(log,
            "# mass_kg: 1.4\nt,x,y,z,vx,vy,vz,roll,pitch,yaw,thrust\n"
            "0,0,0,1,0,0,0,0,0,0,13.7\n0.01,0,0,oops,0,0,0,0,0,0,13.7\n");
  const CommandResult run = Proxima("estimate " + log + " -o " + TempPath("e.csv"));
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.output.find(log + ":4:4: 'oops' is not a number in column 'z'"), std::string::npos)
      << run.output;
}

// One column of a CSV file with '#' comment lines (an estimate's output).
std::vector<double> CsvColumn(const std::string& path, const std::string& name) {
  std::ifstream file(path);
  std::string line;
  while (std::getline(file, line) && line[0] == '#') {
  }
  std::vector<std::string> header;
  std::stringstream names(line);
  for (std::string cell; std::getline(names, cell, ',');) header.push_back(cell);
  const size_t index = std::find(header.begin(), header.end(), name) - header.begin();
  std::vector<double> values;
  while (std::getline(file, line)) {
    std::stringstream row(line);
    std::string cell;
    for (size_t i = 0; i <= index && std::getline(row, cell, ','); ++i) {
    }
    values.push_back(std::stod(cell));
  }
  return values;
}

TEST(CliEstimate, EstimatorTuningFromTheConfigSection) {
  // The config's section by itself: no fit of the noise model on top.
  const std::string log = SimulatedLog();
  const std::string config = TempPath("estimate.yaml");
  WriteFile(config, "estimator: mhe\nestimator:\n  window: 20\n");
  CommandResult run =
      Proxima("estimate " + log + " --tune none -o " + TempPath("e.csv") + " --config " + config);
  EXPECT_NE(run.exit_code, 0) << "duplicate key";
  WriteFile(config, "preset: paper\nestimator:\n  window: 20\n  loss: cauchy\n");
  run = Proxima("estimate " + log + " --tune none -o " + TempPath("e.csv") + " --config " + config);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("preset paper"), std::string::npos) << run.output;
  WriteFile(config, "estimator:\n  window: 20\n  windw: 3\n");
  run = Proxima("estimate " + log + " --tune none -o " + TempPath("e.csv") + " --config " + config);
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.output.find(config + ":3:3: unknown estimator key 'windw'"), std::string::npos)
      << run.output;
  // Both window solvers on the same log give the same estimate.
  const std::string gauss_newton = TempPath("gn.csv"), ceres = TempPath("ceres.csv");
  WriteFile(config, "estimator:\n  solver: gauss-newton\n  max_iterations: 10\n");
  ASSERT_EQ(Proxima("estimate " + log + " --tune none -o " + gauss_newton + " --config " + config)
                .exit_code,
            0);
  WriteFile(config, "estimator:\n  solver: ceres\n  max_iterations: 10\n");
  ASSERT_EQ(
      Proxima("estimate " + log + " --tune none -o " + ceres + " --config " + config).exit_code, 0);
  const std::vector<double> a = CsvColumn(gauss_newton, "fz"), b = CsvColumn(ceres, "fz");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 100u);
  for (size_t r = 0; r < a.size(); ++r) EXPECT_NEAR(a[r], b[r], 1e-4) << r;
  WriteFile(config, "estimator:\n  solver: lm\n");
  run = Proxima("estimate " + log + " --tune none -o " + TempPath("e.csv") + " --config " + config);
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.output.find("expected gauss-newton or ceres"), std::string::npos) << run.output;
  WriteFile(config, "estimator:\n  process_weight: [1, 2]\n");
  run = Proxima("estimate " + log + " --tune none -o " + TempPath("e.csv") + " --config " + config);
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.output.find("'process_weight' must be a list of 9 numbers"), std::string::npos)
      << run.output;
}

TEST(CliEstimate, TunesTheNoiseModelAndWritesItForReuse) {
  const std::string log = SimulatedLog();
  const std::string tuned_out = TempPath("tuned.csv"), reused_out = TempPath("reused.csv");
  CommandResult run = Proxima("estimate " + log + " -o " + tuned_out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* line : {"tuned from preset default", "tuning           ", "force model      ",
                           "position_xy", "innovations      NIS", "robust loss      Huber"}) {
    EXPECT_NE(run.output.find(line), std::string::npos) << line << "\n" << run.output;
  }
  // --tune-only writes the estimator: section; --config reads it back and
  // does not tune again: the same estimate.
  const std::string config = TempPath("tuning.yaml");
  run = Proxima("estimate " + log + " --tune-only -o " + config);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::ifstream file(config);
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("tune: none\ninterval-input: mean\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nestimator:\n  force_model: "), std::string::npos) << text;
  run = Proxima("estimate " + log + " --config " + config + " -o " + reused_out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(run.output.find("tuning           "), std::string::npos) << run.output;
  const std::vector<double> a = CsvColumn(tuned_out, "fz"), b = CsvColumn(reused_out, "fz");
  ASSERT_EQ(a.size(), b.size());
  for (size_t r = 0; r < a.size(); ++r) EXPECT_NEAR(a[r], b[r], 1e-6) << r;
  // --tune none is the preset as it is; a forced force model is kept.
  run = Proxima("estimate " + log + " --tune none -o " + TempPath("none.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("(filter, preset default)"), std::string::npos) << run.output;
  run = Proxima("estimate " + log + " --force-model force-rate --tune-only -o " + config);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("force model      force-rate by BIC: force-rate"), std::string::npos)
      << run.output;
  run = Proxima("estimate " + log + " --force-model vortex -o " + TempPath("e.csv"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("--force-model"), std::string::npos) << run.output;
  run = Proxima("estimate " + log + " --tune none --tune-only -o " + config);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("--tune-only: needs --tune auto"), std::string::npos) << run.output;
}

// A force-rate model tuned on a Force-NMPC flight for a real-time estimator
// (each sample's input held over the next interval, as the closed loop's
// MHE holds it), flown by the Force-NMPC at 1 cm: it holds without touching.
TEST(CliSimulate, ForceNmpcFliesATunedEstimatorConfig) {
  const std::string first = TempPath("first.csv"), config = TempPath("tuned.yaml");
  ASSERT_EQ(
      Proxima("simulate --controller force-nmpc -d 0.01 --switch-time 1 -o " + first).exit_code, 0);
  CommandResult run =
      Proxima("estimate " + first +
              " --force-model force-rate --interval-input held --tune-only -o " + config);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  run = Proxima(
      "simulate --controller force-nmpc -d 0.01 --switch-time 1 --seed 2 "
      "--estimator-config " +
      config + " -o " + TempPath("second.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("ceiling contact  0.00 s in total; ended stuck: no"), std::string::npos)
      << run.output;
  const std::string bad = TempPath("bad.yaml");
  WriteFile(bad, "preset: fast\n");
  run = Proxima("simulate --controller force-nmpc --estimator-config " + bad + " -o " +
                TempPath("third.csv"));
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.output.find(bad + ":1:1: needs an 'estimator:' map"), std::string::npos)
      << run.output;
}

TEST(CliEstimate, SmoothModeWritesEveryStep) {
  const std::string log = SimulatedLog();
  const std::string out = TempPath("smooth.csv");
  const CommandResult run = Proxima("estimate " + log + " --mode smooth -o " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::ifstream file(out);
  size_t rows = 0;
  for (std::string line; std::getline(file, line);) rows += !line.empty() && line[0] != '#';
  EXPECT_EQ(rows - 1, ReadCsvLog(log).num_rows());
}

TEST(CliSimulate, ForceNmpcHoldsOneCentimetreBelowTheCeilingAndReportsSolveTimes) {
  const std::string log = TempPath("force_nmpc.csv");
  const CommandResult run = Proxima(
      "simulate --controller force-nmpc -d 0.01 --switch-time 1 -T 9 --settle-time 1 -o " + log);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("ceiling contact  0.00 s in total; ended stuck: no"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("NMPC step        median"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("estimator step   median"), std::string::npos) << run.output;
  const FlightLog flight = ReadCsvLog(log);
  EXPECT_TRUE(flight.HasColumn("fz_est"));
  EXPECT_EQ(flight.Metadata("controller"), "force-nmpc");
}

TEST(CliSimulate, NmpcClearanceHoldsTheVehicleAtTheSoftBound) {
  const std::string log = TempPath("clearance.csv");
  const CommandResult run =
      Proxima("simulate --controller force-nmpc -d 0.01 --nmpc-clearance 0.05 -o " + log);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // Commanded to 1 cm, held about 5 cm below: an error of about +4 cm.
  const FlightLog flight = ReadCsvLog(log);
  const auto& t = flight.Column("t");
  const auto& distance = flight.Column("ceiling_distance");
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] > 9.0) {
      EXPECT_NEAR(distance[k], 0.05, 0.008) << t[k];
    }
  }
}

TEST(CliSimulate, NmpcOptionsAreChecked) {
  EXPECT_EQ(Proxima("simulate --controller mpc").exit_code, 2);
  EXPECT_EQ(Proxima("simulate --controller nmpc --r-order diagonal").exit_code, 2);
  EXPECT_EQ(Proxima("simulate --controller nmpc --sqp-iterations 0").exit_code, 2);
  EXPECT_EQ(Proxima("simulate --controller nmpc --nmpc-clearance -0.1").exit_code, 2);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

int CountLines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(CliExperiment, PaperOnlyLeavesTheProximityVariantOut) {
  const std::string flags =
      "experiment ceiling --distances 0.16 --controllers force-nmpc --seeds 1 --no-figures -q "
      "-T 3 --hover-time 1 --climb-time 1 --settle-time 0.5 -o " +
      TempPath("paper_only");
  const CommandResult both = Proxima(flags);
  ASSERT_EQ(both.exit_code, 0) << both.output;
  EXPECT_NE(both.output.find("3 flights (2 variants"), std::string::npos) << both.output;
  EXPECT_NE(both.output.find("| proximity | force-nmpc | 16 cm |"), std::string::npos)
      << both.output;
  const CommandResult paper = Proxima(flags + " --paper-only");
  ASSERT_EQ(paper.exit_code, 0) << paper.output;
  EXPECT_NE(paper.output.find("2 flights (1 variants"), std::string::npos) << paper.output;
  EXPECT_EQ(paper.output.find("| proximity |"), std::string::npos) << paper.output;
}

TEST(CliExperiment, WritesTablesLogsAndFigures) {
  const std::string dir = TempPath("experiment");
  // The paper's setting (PaperOnlyLeavesTheProximityVariantOut flies the variant).
  // Short flights (a 2 s climb, 1 s of hold statistics): the tables and
  // figures, not the outcome, are under test here.
  const CommandResult run = Proxima(
      "experiment ceiling --distances 0.01 --controllers pid,force-nmpc --seeds 1 --paper-only "
      "-T 6 --hover-time 1 --climb-time 2 --settle-time 1 -o " +
      dir);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("3 flights"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("| baseline | force-nmpc | 1 cm | 0.58 |"), std::string::npos)
      << run.output;
  // Header plus the two flights and the free-air reference.
  EXPECT_EQ(CountLines(ReadFile(dir + "/runs.csv")), 4);
  EXPECT_EQ(CountLines(ReadFile(dir + "/aggregates.csv")), 3);
  EXPECT_NE(ReadFile(dir + "/summary.md").find("## The paper's claims at 1 cm"), std::string::npos);
  const FlightLog log = ReadCsvLog(dir + "/logs/baseline_force-nmpc_01cm_seed1.csv");
  EXPECT_EQ(log.Metadata("controller"), "force-nmpc");
  EXPECT_TRUE(log.HasColumn("fz_est"));
  EXPECT_EQ(ReadCsvLog(dir + "/logs/reference_pid_01cm_seed1.csv").Metadata("ceiling_model"),
            "none");
  for (const char* figure : {"ceiling_01cm", "error_per_distance", "power_per_distance"}) {
    const std::string png = ReadFile(dir + "/figures/" + figure + ".png");
    EXPECT_GT(png.size(), 10000u) << figure;
    EXPECT_EQ(png.substr(1, 3), "PNG") << figure;
  }
}

TEST(CliExperiment, BadOptionsNameTheRule) {
  CommandResult run = Proxima("experiment ceiling --distances 0.16,0.9 --no-figures");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("90cm"), std::string::npos) << run.output;
  run = Proxima("experiment ceiling --sensitivity gravity");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("gravity"), std::string::npos) << run.output;
  run = Proxima("experiment ceiling --controllers lqr");
  EXPECT_EQ(run.exit_code, 2);
  run = Proxima("experiment");
  EXPECT_EQ(run.exit_code, 2);
}

std::string RealULog(const std::string& name) {
  return std::string(PROXIMA_TEST_DATA_DIR) + "/px4_ulog/" + name;
}

// The Monte Carlo from the command line: its tables and figure, every
// flight's draw and outcome.
TEST(CliExperiment, MonteCarloWritesFlightsBinsSummaryAndFigure) {
  const std::string dir = TempPath("mc");
  const CommandResult run = Proxima(
      "experiment monte-carlo --draws 2 -j 2 -T 8 --hover-time 1 "
      "--climb-time 3 --settle-time 1 --controllers pid,force-nmpc,force-nmpc-proximity "
      "--failure-logs -o " +
      dir);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(CountLines(ReadFile(dir + "/flights.csv")), 7);  // header + 2 draws x 3
  // One log per flight that does not hold, named by its draw and controller.
  std::istringstream flights(ReadFile(dir + "/flights.csv"));
  std::string row;
  std::getline(flights, row);
  while (std::getline(flights, row)) {
    std::istringstream fields(row);
    std::string draw, controller;
    std::getline(fields, draw, ',');
    std::getline(fields, controller, ',');
    char name[64];
    std::snprintf(name, sizeof(name), "/logs/draw-%03d-%s.csv", std::stoi(draw),
                  controller.c_str());
    EXPECT_EQ(std::ifstream(dir + name).good(), row.find(",holds,") == std::string::npos) << row;
  }
  EXPECT_NE(ReadFile(dir + "/flights.csv").find("mass_error,thrust_scale_error,alpha"),
            std::string::npos);
  EXPECT_NE(ReadFile(dir + "/flights.csv").find(",force-nmpc-proximity,"), std::string::npos);
  EXPECT_EQ(CountLines(ReadFile(dir + "/bins.csv")),
            1 + 9 * 4 * 3);  // factors x bins x controllers
  EXPECT_NE(ReadFile(dir + "/summary.md").find("| force-nmpc |"), std::string::npos);
  EXPECT_NE(ReadFile(dir + "/summary.md").find("| force-nmpc-proximity |"), std::string::npos);
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0) {
    EXPECT_GT(ReadFile(dir + "/outcomes.png").size(), 1000u);
  }
  EXPECT_EQ(Proxima("experiment monte-carlo --draws 0 -o " + dir).exit_code, 2);
}

TEST(CliULog, InfoListsTopicsRatesAndParameters) {
  const CommandResult run = Proxima("info " + RealULog("sample_log_small.ulg"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("PX4 on CUBEPILOT_CUBEORANGE, PX4 v1.11.2"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("battery_status (1)"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("MPC_THR_HOVER=0.45"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("12 sync markers"), std::string::npos) << run.output;
}

TEST(CliULog, ConvertWritesAV1LogThatEstimateReads) {
  const std::string csv = TempPath("events.csv");
  CommandResult run = Proxima("convert " + RealULog("sample_px4_events.ulg") + " -o " + csv);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("throttle from vehicle_thrust_setpoint"), std::string::npos)
      << run.output;
  CsvReadOptions relaxed;
  relaxed.throttle_may_replace_thrust = true;
  const FlightLog log = ReadCsvLog(csv, relaxed);
  EXPECT_GT(log.num_rows(), 300u);
  EXPECT_FALSE(log.HasColumn("thrust"));
  EXPECT_TRUE(log.HasColumn("voltage"));
  // Without a mass there are no newtons, and estimate says what to give.
  run = Proxima("estimate " + RealULog("sample_px4_events.ulg") + " -o " + TempPath("e.csv"));
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.output.find("--mass"), std::string::npos) << run.output;
  // With one, the hover throttle gives the thrust, on the .ulg directly.
  run = Proxima("estimate " + RealULog("sample_px4_events.ulg") + " --mass 1.5 -q --rate 20 -o " +
                TempPath("e.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("thrust from the hover throttle 0.487 (hover_thrust_estimate"),
            std::string::npos)
      << run.output;
  // Rows at the accelerometer, the position on its own 10 Hz rows.
  EXPECT_TRUE(log.HasColumn("az"));
  EXPECT_NE(run.output.find("channels         position 10.0 Hz, velocity 10.0 Hz, "
                            "accelerometer"),
            std::string::npos)
      << run.output;
}

// A CSV table (an estimate: no flight-log schema) with its metadata.
FlightLog ReadTable(const std::string& path) {
  std::ifstream in(path);
  FlightLog table;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) {
      if (header) {
        table.AddColumn(cell);
      } else {
        row.push_back(cell.empty() ? std::nan("") : std::stod(cell));
      }
    }
    if (!header) {
      row.resize(table.column_names().size(), std::nan(""));
      table.AppendRow(row);
    }
    header = false;
  }
  return table;
}

// Every real PX4 log, convert, estimate with the accelerometer, and the
// figure: exit 0, the accelerometer used, no solver failure, the
// estimate's body-frame force, bias and flight phases written.
TEST(CliULog, RealLogsRunEndToEndWithTheAccelerometer) {
  for (const char* name :
       {"sample.ulg", "sample_appended_multiple.ulg", "sample_log_small.ulg",
        "sample_logging_tagged_and_default_params.ulg", "sample_px4_events.ulg"}) {
    SCOPED_TRACE(name);
    const std::string converted = TempPath("converted.csv");
    CommandResult run = Proxima("convert " + RealULog(name) + " -o " + converted);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    CsvReadOptions relaxed;
    relaxed.throttle_may_replace_thrust = true;
    const FlightLog log = ReadCsvLog(converted, relaxed);
    EXPECT_TRUE(log.HasColumn("ax") && log.HasColumn("wz") && log.HasColumn("airborne"));
    const std::string estimate = TempPath("estimate.csv");
    run = Proxima("estimate " + RealULog(name) + " --mass 1.5 -q -o " + estimate);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NE(run.output.find("accelerometer    ax, ay, az with a bias state"), std::string::npos)
        << run.output;
    EXPECT_NE(run.output.find(" 0 solver failures"), std::string::npos) << run.output;
    const FlightLog e = ReadTable(estimate);
    for (const char* c : {"fbx", "fbz", "bz", "thrust", "thrust_reliable", "airborne"}) {
      ASSERT_TRUE(e.HasColumn(c)) << c;
    }
    // On the ground the ground carries what the thrust does not: there the
    // force and the thrust add up to the weight (with the accelerometer
    // reading g, whatever the throttle map), but for the moments around
    // touch-down and lift-off that PX4's land detector takes to decide.
    const auto& t = e.Column("t");
    const auto& airborne = e.Column("airborne");
    const auto& fz = e.Column("fz");
    const auto& thrust = e.Column("thrust");
    std::vector<double> error;  // relative to the weight
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (airborne[k] != 0.0 || t[k] < t.front() + 1.0) continue;
      error.push_back(std::abs(fz[k] + thrust[k] - 1.5 * 9.81) / (1.5 * 9.81));
    }
    ASSERT_GT(error.size(), 100u);
    std::sort(error.begin(), error.end());
    EXPECT_LT(error[error.size() * 9 / 10], 0.05);
    if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0) {
      const std::string png = TempPath("estimate.png");
      EXPECT_EQ(
          std::system(("/usr/bin/python3 " + std::string(PROXIMA_SOURCE_DIR) +
                       "/apps/plot/plot_estimate.py " + estimate + " -o " + png + " > /dev/null")
                          .c_str()),
          0);
      EXPECT_TRUE(std::ifstream(png).good());
    }
  }
}

// The tuned config of a PX4 log keeps the accelerometer and reads back.
TEST(CliULog, TheTunedConfigKeepsTheAccelerometer) {
  const std::string config = TempPath("imu.yaml");
  CommandResult run = Proxima("estimate " + RealULog("sample_px4_events.ulg") +
                              " --mass 1.5 --rate 20 --tune-only -o " + config);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(ReadFile(config).find("accelerometer: true"), std::string::npos);
  run = Proxima("estimate " + RealULog("sample_px4_events.ulg") +
                " --mass 1.5 -q --rate 20 "
                "--config " +
                config + " -o " + TempPath("e.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("accelerometer    ax, ay, az with a bias state: white noise 0.1 "
                            "m/s^2 (not tuned)"),
            std::string::npos)
      << run.output;
  WriteFile(config, "estimator:\n  accelerometer: maybe\n");
  run = Proxima("estimate " + RealULog("sample_px4_events.ulg") +
                " --mass 1.5 -q --rate 20 "
                "--config " +
                config + " -o " + TempPath("e.csv"));
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.output.find("imu.yaml:2:18: 'accelerometer' must be true or false"),
            std::string::npos)
      << run.output;
}

// A PX4 log's 10 Hz fixes beside its 250 Hz throttle and attitude: the fit
// runs through the commands between the fixes and reports its verdict
// (this short ground test flight is a poor fit, and says so, writing no
// vehicle file), instead of finding no two consecutive usable rows.
TEST(CliULog, CalibrateFitsAMultiRateLog) {
  const std::string vehicle = TempPath("px4_vehicle.yaml");
  const CommandResult run =
      Proxima("calibrate " + RealULog("sample_px4_events.ulg") + " --mass 1.5 -o " + vehicle);
  EXPECT_EQ(run.output.find("no two consecutive usable samples"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("proxima calibrate: 1 log"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(" segments, "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("no vehicle file written"), std::string::npos) << run.output;
  EXPECT_EQ(run.exit_code, 1) << run.output;
}

// A throttle with nothing to scale it (no hover throttle, no thrust model):
// the message says the log cannot yield thrust, not to give the mass again.
TEST(CliULog, ALogWithoutAHoverThrottleSaysItCannotYieldThrust) {
  const std::string csv = TempPath("no_hover.csv");
  std::string text = "t,x,y,z,vx,vy,vz,roll,pitch,yaw,throttle\n";
  for (int k = 0; k < 50; ++k) text += std::to_string(0.01 * k) + ",0,0,1,0,0,0,0,0,0,0.4\n";
  WriteFile(csv, text);
  const CommandResult run = Proxima("estimate " + csv + " --mass 1.5 -q -o " + TempPath("e.csv"));
  EXPECT_EQ(run.exit_code, 3) << run.output;
  EXPECT_NE(run.output.find("cannot yield thrust in newtons"), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("--mass KG"), std::string::npos) << run.output;
}

TEST(CliULog, BrokenFilesExitWithThreeNamingTheByte) {
  const std::string bad = TempPath("bad.ulg");
  WriteFile(bad, std::string("ULog\x01\x12\x35\x01", 8) + std::string(8, '\0') +
                     std::string("\x28\x00\x42", 3) + std::string(40, '\0') +
                     std::string("\x08\x00\x46garbage!", 11));
  CommandResult run = Proxima("info " + bad);
  EXPECT_EQ(run.exit_code, 0) << run.output;  // readable: the problem is reported
  EXPECT_NE(run.output.find("problem"), std::string::npos) << run.output;
  run = Proxima("convert " + bad + " -o " + TempPath("x.csv"));
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.output.find("no vehicle_local_position"), std::string::npos) << run.output;
  WriteFile(bad, std::string("ULog\x01\x12\x35\x01", 8) + std::string(8, '\0') +
                     std::string("\x28\x00\x42", 3) + std::string(8, '\0') +
                     std::string("\x00\x04", 2) + std::string(30, '\0'));
  run = Proxima("info " + bad);
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_NE(run.output.find("byte 16: unknown incompatible flag"), std::string::npos) << run.output;
}

// Throttle-only flights of a vehicle whose throttle map is known.
std::vector<std::string> ThrottleFlights(const std::string& extra = "") {
  const std::string vehicle = TempPath("true_vehicle.yaml");
  WriteFile(vehicle, "mass: 1.4\nthrottle_max_thrust: 32\nthrottle_curve: 0.38\n");
  std::vector<std::string> logs;
  for (int i = 1; i <= 3; ++i) {
    logs.push_back(TempPath("throttle" + std::to_string(i) + ".csv"));
    const CommandResult run =
        Proxima("simulate --vehicle " + vehicle +
                " --log-throttle --ceiling-model none "
                "--no-ground-effect --ceiling-height 4 --start-distance " +
                std::to_string(1.0 + 0.5 * i) + " -d 0.5 --hover-time 1 --climb-time " +
                std::to_string(1.0 + 0.5 * i) + " -T 6 --seed " + std::to_string(i) + " " + extra +
                " -o " + logs.back());
    EXPECT_EQ(run.exit_code, 0) << run.output;
  }
  return logs;
}

// Gusty air: the fit does not explain the logs, says so, and writes the
// vehicle file only when told to.
TEST(CliCalibrate, APoorFitWritesNoVehicleFileUnlessForced) {
  const std::vector<std::string> logs =
      ThrottleFlights("--force-sine 0.8 0 0.8 0.3 --force-step 0 0 -1 --force-step-time 3");
  const std::string fitted = TempPath("windy.yaml");
  std::remove(fitted.c_str());  // from an earlier run
  const std::string all = logs[0] + " " + logs[1] + " " + logs[2];
  CommandResult run = Proxima("calibrate " + all + " -o " + fitted);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("poor fit: reduced chi-square"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("--force-write"), std::string::npos) << run.output;
  EXPECT_FALSE(std::ifstream(fitted).good());
  run = Proxima("calibrate " + all + " --force-write -o " + fitted);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(std::ifstream(fitted).good());
  // With the wind fitted as a nuisance the fit explains the logs, and
  // says what the force costs the map.
  std::remove(fitted.c_str());
  run = Proxima("calibrate " + all + " --objective prediction-error -o " + fitted);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("noise z"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("nuisance force leaves max_thrust"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("solver         converged"), std::string::npos) << run.output;
  EXPECT_TRUE(std::ifstream(fitted).good());
}

// A number out of its range is told in words, not as CLI11's 1.8e308 limit.
TEST(Cli, NumberOptionsSayTheirRule) {
  CommandResult run = Proxima("simulate -d -1");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("--ceiling-distance: must be >= 0, got -1"), std::string::npos)
      << run.output;
  EXPECT_EQ(run.output.find("1797693"), std::string::npos) << run.output;
  run = Proxima("simulate --mass 0");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("must be > 0, got 0"), std::string::npos) << run.output;
  run = Proxima("simulate --mass heavy");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("'heavy' is not a number"), std::string::npos) << run.output;
}

TEST(CliSimulate, AFailedValidationLeavesNoOutput) {
  const std::string log = TempPath("never.csv");
  std::remove(log.c_str());
  const CommandResult run = Proxima("simulate --log-throttle -o " + log);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("log_throttle needs the vehicle's thrust model"), std::string::npos)
      << run.output;
  EXPECT_FALSE(std::ifstream(log).good());
}

TEST(CliSimulate, DelayCompensationNeedsAForceEstimator) {
  const CommandResult run =
      Proxima("simulate --delay-compensation -T 1 -o " + TempPath("never_compensated.csv"));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("the pid flight has no force estimator"), std::string::npos)
      << run.output;
  const CommandResult with_mhe = Proxima("simulate --delay-compensation --estimator mhe -T 1 -o " +
                                         TempPath("compensated.csv"));
  EXPECT_EQ(with_mhe.exit_code, 0) << with_mhe.output;
}

TEST(CliCalibrate, FitsTheThrottleMapThenEstimateUsesIt) {
  const std::vector<std::string> logs = ThrottleFlights();
  const std::string fitted = TempPath("fitted.yaml");
  CommandResult run =
      Proxima("calibrate " + logs[0] + " " + logs[1] + " " + logs[2] + " -o " + fitted);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("mass 1.400 kg from the log's # mass_kg line"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("correlation"), std::string::npos) << run.output;
  const std::string yaml = ReadFile(fitted);
  const std::size_t at = yaml.find("throttle_max_thrust: ");
  ASSERT_NE(at, std::string::npos) << yaml;
  EXPECT_NEAR(std::stod(yaml.substr(at + 21)), 32.0, 0.32) << yaml;
  // The calibrated vehicle turns the throttle log into newtons.
  run = Proxima("estimate " + logs[0] + " --vehicle " + fitted + " -q -o " + TempPath("e.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("thrust from the thrust model of " + fitted), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("RMS error        fx "), std::string::npos) << run.output;
}

TEST(CliCalibrate, UnidentifiableMassIsReportedNotGuessed) {
  const std::vector<std::string> logs = ThrottleFlights();
  const std::string out = TempPath("never.yaml");
  CommandResult run = Proxima("calibrate " + logs[0] + " --fit mass,max_thrust -o " + out);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("cannot separate mass and max_thrust"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("T_max / m = 22."), std::string::npos) << run.output;
  EXPECT_FALSE(std::ifstream(out).good());
  // The command line's rules: one payload per log, known names, possible bounds.
  run = Proxima("calibrate " + logs[0] + " " + logs[1] + " --payload 0.2 -o " + out);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("one payload per log"), std::string::npos) << run.output;
  run = Proxima("calibrate " + logs[0] + " --fix gravity=9 -o " + out);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("unknown calibration parameter 'gravity'"), std::string::npos);
  const std::string thrust_only = TempPath("thrust_only.csv");
  ASSERT_EQ(Proxima("simulate -T 9 -o " + thrust_only).exit_code, 0);
  run = Proxima("calibrate " + thrust_only + " -o " + out);
  EXPECT_EQ(run.exit_code, 3) << run.output;
  EXPECT_NE(run.output.find(thrust_only + ": no 'throttle' column"), std::string::npos)
      << run.output;
  run = Proxima("calibrate " + logs[0] + " --bounds max_thrust=40,20 -o " + out);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("impossible bounds"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace proxima
