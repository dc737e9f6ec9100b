// `frode simulate automobile|robot|delay --formulation continuous --adaptive --rtol R --atol A`
// and `frode simulate lambda-tracking --adaptive ...`: the run on its own mesh, the step
// counts in the JSON and the text, the CSV on the non-uniform grid, the comparison with the
// run beside it, and the refusals naming the field (the wmr, which is only sampled, too).
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "frode/tests/cli/run_frode.h"

namespace frode::testing {
namespace {

// The t column of a trajectory CSV.
std::vector<double> Times(const std::filesystem::path& csv) {
  std::istringstream in(ReadFile(csv));
  std::string line;
  std::getline(in, line);  // header
  std::vector<double> t;
  while (std::getline(in, line)) t.push_back(std::stod(line.substr(0, line.find(','))));
  return t;
}

TEST(SimulateAdaptiveCli, AutomobileContinuousRunsOnItsOwnMesh) {
  const auto dir = ScratchDir("adaptive-automobile");
  const auto r = RunFrode("simulate automobile --formulation continuous --adaptive --rtol 1e-3 --atol 1e-6 "
                          "--T 2 --no-robustness --no-plots --json --quiet --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "success");
  EXPECT_EQ(j["adaptive"], true);
  EXPECT_DOUBLE_EQ(j["rtol"].get<double>(), 1e-3);
  EXPECT_DOUBLE_EQ(j["atol"].get<double>(), 1e-6);
  EXPECT_FALSE(j.contains("h"));
  EXPECT_EQ(j["history"], "soe");  // auto with adaptive (docs/adaptive.md)
  const std::size_t accepted = j["accepted_steps"].get<std::size_t>();
  EXPECT_EQ(j["steps"].get<std::size_t>(), accepted);
  EXPECT_GT(accepted, 20u);
  EXPECT_LT(accepted, 2000u / 4);  // h = 1e-3 would take 2000
  EXPECT_NE(j["mesh"].get<std::string>().find("adaptive, rtol 0.001, atol 1e-06: " + std::to_string(accepted) +
                                              " steps accepted"),
            std::string::npos)
      << j["mesh"];
  // The sampled loop at h = 1e-3 beside it, compared through interpolation.
  EXPECT_LT(j["formulation_max_diff_after_1s"].get<double>(), 1e-3);
  EXPECT_GT(j["formulation_max_diff"].get<double>(), 1e-2);  // the ZOH in the layer
  EXPECT_NEAR(j["max_abs_u"].get<double>(), 240.55, 0.02);  // u(0) = 240.54, peak just after

  const std::vector<double> t = Times(dir / "trajectory.csv");
  ASSERT_EQ(t.size(), accepted + 1);
  EXPECT_DOUBLE_EQ(t.back(), 2.0);
  EXPECT_LT(t[1] - t[0], 1e-4);  // refined in the layer ...
  EXPECT_GT(t.back() - t[t.size() - 2], 1e-2);  // ... coarse after it
  EXPECT_EQ(Times(dir / "trajectory_sampled.csv").size(), 2001u);

  const auto text = RunFrode("simulate automobile --formulation continuous --adaptive --T 0.5 "
                             "--no-robustness --no-plots --no-compare --quiet --out " + dir.string());
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("run           continuous, T = 0.5, adaptive, rtol 1e-06, atol 1e-09: "),
            std::string::npos)
      << text.out;
}

TEST(SimulateAdaptiveCli, ConfigKeysGiveTheToleranceAndFlagsOverrideThem) {
  const auto dir = ScratchDir("adaptive-config");
  std::ofstream(dir / "c.yaml") << "simulation: {formulation: continuous, adaptive: true, rtol: 1e-3, atol: 1e-6, T: 0.5}\n";
  auto r = RunFrode("simulate automobile --config " + (dir / "c.yaml").string() +
                    " --no-robustness --no-plots --no-compare --json --quiet --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["rtol"].get<double>(), 1e-3);
  EXPECT_DOUBLE_EQ(j["atol"].get<double>(), 1e-6);
  r = RunFrode("simulate automobile --config " + (dir / "c.yaml").string() +
               " --rtol 1e-5 --no-robustness --no-plots --no-compare --json --quiet --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["rtol"].get<double>(), 1e-5);
  EXPECT_DOUBLE_EQ(j["atol"].get<double>(), 1e-6);
}

TEST(SimulateAdaptiveCli, RefusalsNameTheField) {
  const auto dir = ScratchDir("adaptive-refusals");
  auto r = RunFrode("simulate automobile --adaptive --T 1 --quiet --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("simulation.adaptive: the sampled formulation is a digital controller with the fixed sample time"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  r = RunFrode("simulate automobile --formulation continuous --adaptive --history fft --T 1 --quiet --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("simulation.history: adaptive steps run with history soe, direct or auto, not 'fft'"), std::string::npos) << r.err;
  r = RunFrode("simulate automobile --formulation continuous --adaptive --rtol 0 --quiet --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--rtol"), std::string::npos) << r.err;
  std::ofstream(dir / "bad.yaml") << "simulation: {formulation: continuous, adaptive: true, atol: -1}\n";
  r = RunFrode("simulate automobile --config " + (dir / "bad.yaml").string() + " --quiet --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("simulation.atol: must be a finite number > 0, got -1"), std::string::npos) << r.err;
  r = RunFrode("simulate robot --adaptive --T 1 --quiet --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("simulation.adaptive: the sampled formulation"), std::string::npos) << r.err;
}

TEST(SimulateAdaptiveCli, RobotContinuousRunsOnItsOwnMesh) {
  const auto dir = ScratchDir("adaptive-robot");
  const auto r = RunFrode("simulate robot --formulation continuous --adaptive --rtol 1e-3 --atol 1e-6 --T 2 "
                          "--no-robustness --no-plots --no-compare --json --quiet --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "success");
  EXPECT_EQ(j["adaptive"], true);
  EXPECT_FALSE(j.contains("h"));
  const std::size_t accepted = j["accepted_steps"].get<std::size_t>();
  EXPECT_EQ(j["steps"].get<std::size_t>(), accepted);
  EXPECT_LT(accepted, 2000u / 3);
  EXPECT_EQ(Times(dir / "trajectory.csv").size(), accepted + 1);
}

// The fields every adaptive model run writes, and its CSV on the accepted mesh.
void ExpectAnAdaptiveRun(const nlohmann::json& j, const std::filesystem::path& csv, double rtol, double T) {
  EXPECT_EQ(j["status"], "success");
  EXPECT_EQ(j["adaptive"], true);
  EXPECT_FALSE(j.contains("h"));
  EXPECT_EQ(j["history"], "soe");
  EXPECT_DOUBLE_EQ(j["rtol"].get<double>(), rtol);
  const std::size_t accepted = j["accepted_steps"].get<std::size_t>();
  EXPECT_EQ(j["steps"].get<std::size_t>(), accepted);
  EXPECT_TRUE(j["rejected_steps"].is_number_unsigned());
  EXPECT_NE(j["mesh"].get<std::string>().find(std::to_string(accepted) + " steps accepted"), std::string::npos);
  const std::vector<double> t = Times(csv);
  ASSERT_EQ(t.size(), accepted + 1);
  EXPECT_DOUBLE_EQ(t.back(), T);
  EXPECT_LT(t[1] - t[0], 0.01 * (t.back() - t[t.size() - 2])) << "not refined at t0";
}

TEST(SimulateAdaptiveCli, LambdaTrackingRunsOnItsOwnMesh) {
  const auto dir = ScratchDir("adaptive-lambda");
  const auto r = RunFrode("simulate lambda-tracking --adaptive --rtol 1e-2 --atol 1e-6 --T 2 --no-plots --json "
                          "--quiet --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ExpectAnAdaptiveRun(j, dir / "trajectory.csv", 1e-2, 2.0);
  EXPECT_LT(j["accepted_steps"].get<std::size_t>(), 2000u);  // h = 1e-3: 2000
  EXPECT_EQ(j["comparison"]["adaptive"], true);  // alpha = 1 beside it, on its own mesh
  EXPECT_EQ(Times(dir / "trajectory_alpha1.csv").size(), j["comparison"]["accepted_steps"].get<std::size_t>() + 1);
}

TEST(SimulateAdaptiveCli, DelayContinuousRunsOnItsOwnMesh) {
  const auto dir = ScratchDir("adaptive-delay");
  const auto r = RunFrode("simulate delay --formulation continuous --adaptive --rtol 1e-4 --atol 1e-7 --T 1 "
                          "--no-compare --no-sweep --no-plots --json --quiet --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ExpectAnAdaptiveRun(nlohmann::json::parse(r.out), dir / "trajectory.csv", 1e-4, 1.0);
}

TEST(SimulateAdaptiveCli, TheOtherModelsRefusalsNameTheField) {
  const auto dir = ScratchDir("adaptive-refusals-models");
  const std::pair<std::string, std::string> cases[] = {
      {"simulate wmr --adaptive --T 1", "simulation.adaptive: the wmr loop is only a digital controller"},
      {"simulate delay --adaptive --T 1", "simulation.adaptive: the sampled formulation is a digital controller"},
      {"simulate delay --formulation continuous --adaptive --rtol 0 --T 1", "--rtol"},
      {"simulate lambda-tracking --adaptive --atol -1 --T 1", "--atol"},
  };
  for (const auto& [args, expected] : cases) {
    const auto r = RunFrode(args + " --quiet --out " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  }
  std::ofstream(dir / "fft.yaml") << "simulation: {adaptive: true, history: fft}\n";
  const auto r = RunFrode("simulate lambda-tracking --config " + (dir / "fft.yaml").string() + " --quiet --out " +
                          dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("simulation.history: adaptive steps run with history soe, direct or auto, not 'fft'"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace frode::testing
