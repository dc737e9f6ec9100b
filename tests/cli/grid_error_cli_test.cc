// error_max of `frode solve`, computed on a second thread during the solve
// (--error-max-thread on, or auto on two free cores) or after it (off): the same double, bit
// for bit, and the
// largest entry of the --out CSV's error columns, which `exact` writes point by point
// (cli/grid_error.h, issue 21).
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "frode/tests/cli/run_frode.h"

namespace frode::testing {
namespace {

// The largest value in the columns named error* of a CSV written with %.17g (which reads
// back to the same double).
double MaxCsvError(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<bool> is_error;
  std::istringstream header(line);
  for (std::string name; std::getline(header, name, ',');) is_error.push_back(name.rfind("error", 0) == 0);
  double max_error = -1.0;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::size_t column = 0;
    for (std::string cell; std::getline(row, cell, ','); ++column)
      if (column < is_error.size() && is_error[column]) max_error = std::max(max_error, std::strtod(cell.c_str(), nullptr));
  }
  return max_error;
}

TEST(GridErrorCli, ThreadedAndSerialErrorMaxAreTheCsvMaximumBitForBit) {
  const std::vector<std::string> cases = {
      // the series and, near z = -1, the contour
      "--problem relaxation --alpha 0.5 --scheme abm --history fft --h 2^-12",
      // alpha > 1 with y'(0): two Mittag-Leffler functions, zeros of E (certified fallbacks)
      "--problem relaxation --alpha 1.7 --lambda -20 --dy0 0.5 --T 3 --scheme pi2-implicit "
      "--history fft --h 2^-10",
      // a graded mesh, planned before the solve too
      "--problem stiff --alpha 0.6 --lambda -1000 --scheme pi1-implicit --history soe --h 2^-9 "
      "--grading 2",
      "--problem heat --alpha 0.8 --nx 9 --scheme pi2-implicit --history fft --h 2^-9",
      "--problem linear-system --alpha 0.7 --scheme abm --history direct --h 2^-7",
      // an adaptive mesh: not known before the solve, so evaluated after it
      "--problem relaxation --alpha 0.6 --scheme abm --history soe --adaptive --h 2^-6",
  };
  const auto dir = ScratchDir("grid-error");
  for (const std::string& c : cases) {
    const std::string csv = (dir / "out.csv").string();
    const auto threaded = RunFrode("solve " + c + " --json --quiet --error-max-thread on --out " + csv);
    ASSERT_EQ(threaded.exit_code, 0) << c << "\n" << threaded.err;
    const double from_csv = MaxCsvError(ReadFile(csv));
    const auto serial = RunFrode("solve " + c + " --json --quiet --error-max-thread off");
    const auto automatic = RunFrode("solve " + c + " --json --quiet");
    ASSERT_EQ(automatic.exit_code, 0) << c << "\n" << automatic.err;
    ASSERT_EQ(serial.exit_code, 0) << c << "\n" << serial.err;
    const double threaded_max = nlohmann::json::parse(threaded.out)["error_max"].get<double>();
    const double serial_max = nlohmann::json::parse(serial.out)["error_max"].get<double>();
    EXPECT_EQ(threaded_max, serial_max) << c;
    EXPECT_EQ(nlohmann::json::parse(automatic.out)["error_max"].get<double>(), serial_max) << c;
    EXPECT_EQ(threaded_max, from_csv) << c;
    EXPECT_GT(threaded_max, 0.0) << c;
  }
}

// The flag is documented in --help, a bad mode is refused naming it, and --no-error-max
// still skips the grid error with it.
TEST(GridErrorCli, ThreadFlagIsDocumentedCheckedAndKeepsNoErrorMax) {
  const auto help = RunFrode("solve --help");
  EXPECT_NE(help.out.find("--error-max-thread"), std::string::npos);
  const auto bad = RunFrode("solve --problem relaxation --h 2^-8 --error-max-thread sometimes");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--error-max-thread"), std::string::npos) << bad.err;
  const auto r = RunFrode(
      "solve --problem relaxation --alpha 0.5 --h 2^-8 --json --quiet --no-error-max "
      "--error-max-thread on");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out).contains("error_max"));
}

}  // namespace
}  // namespace frode::testing
