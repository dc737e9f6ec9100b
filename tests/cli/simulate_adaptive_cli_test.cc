// `frode simulate automobile|robot --formulation continuous --adaptive --rtol R --atol A`:
// the run on its own mesh, the step counts in the JSON and the text, the CSV on the
// non-uniform grid, the comparison with the sampled loop, and the refusals naming the field.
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
  const auto r = RunFrode("simulate automobile --formulation continuous --adaptive --rtol 1e-4 --atol 1e-7 "
                          "--T 2 --no-robustness --no-plots --json --quiet --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "success");
  EXPECT_EQ(j["adaptive"], true);
  EXPECT_DOUBLE_EQ(j["rtol"].get<double>(), 1e-4);
  EXPECT_DOUBLE_EQ(j["atol"].get<double>(), 1e-7);
  EXPECT_FALSE(j.contains("h"));
  EXPECT_EQ(j["history"], "soe");  // auto with adaptive (docs/adaptive.md)
  const std::size_t accepted = j["accepted_steps"].get<std::size_t>();
  EXPECT_EQ(j["steps"].get<std::size_t>(), accepted);
  EXPECT_GT(accepted, 20u);
  EXPECT_LT(accepted, 2000u / 4);  // h = 1e-3 would take 2000
  EXPECT_NE(j["mesh"].get<std::string>().find("adaptive, rtol 0.0001, atol 1e-07: " + std::to_string(accepted) +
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
  const auto r = RunFrode("simulate robot --formulation continuous --adaptive --rtol 1e-4 --atol 1e-7 --T 2 "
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

}  // namespace
}  // namespace frode::testing
