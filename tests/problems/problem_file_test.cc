// The problem-file loader: the schema, its error messages (file, key path, column), the
// symbolic Jacobian against finite differences, dense and sparse storage, run-time
// failures of an expression, and self-convergence without an exact solution.
#include "frode/problems/problem_file.h"

#include <cmath>
#include <random>
#include <string>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "frode/solvers/solve.h"
#include "frode/verification/convergence.h"

namespace frode {
namespace {

using ::testing::HasSubstr;

constexpr const char* kBrusselator = R"(
name: brusselator
parameters: {a: 1, b: 3}
states:
  - {name: x, order: 0.8, initial: 1.2, rhs: "a - (b + 1)*x + x^2*y"}
  - {name: y, order: 0.7, initial: 2.8, rhs: "b*x - x^2*y"}
time: {T: 2}
exact: none
)";

// A one-state file around the given fields.
std::string OneState(const std::string& fields, const std::string& extra = "") {
  return "name: test\nparameters: {a: 2}\nstates:\n  - {name: y, " + fields + "}\ntime: {T: 1}\n" +
         extra;
}

std::string LoadError(const std::string& text, const ProblemFileOptions& options = {}) {
  std::string error;
  const auto file = ParseProblemFile(text, "bad.yaml", options, &error);
  EXPECT_FALSE(file) << "loaded, expected an error";
  return error;
}

TEST(ProblemFile, LoadsTheBrusselatorWithNamesDefaultsAndADenseJacobian) {
  std::string error;
  const auto file = ParseProblemFile(kBrusselator, "b.yaml", {}, &error);
  ASSERT_TRUE(file) << error;
  EXPECT_EQ(file->name, "brusselator");
  EXPECT_EQ(file->state_names, (std::vector<std::string>{"x", "y"}));
  EXPECT_FALSE(file->has_exact());
  EXPECT_EQ(file->jacobian, ProblemFileJacobian::kDense);
  EXPECT_EQ(file->jacobian_nonzeros, 4u);
  EXPECT_TRUE(file->problem.dense_jacobian);
  Eigen::VectorXd y(2), f(2);
  y << 1.5, 2.5;
  file->problem.rhs(0.0, y, f);
  EXPECT_DOUBLE_EQ(f[0], 1.0 - 4.0 * 1.5 + 1.5 * 1.5 * 2.5);
  EXPECT_DOUBLE_EQ(f[1], 3.0 * 1.5 - 1.5 * 1.5 * 2.5);
  EXPECT_EQ(file->regularity, Regularity::kSingular);  // undeclared: the conservative choice
  EXPECT_FALSE(file->regularity_declared);
}

TEST(ProblemFile, DefaultsAreReadAndPowersOfTwoAccepted) {
  std::string error;
  const auto file = ParseProblemFile(
      OneState("order: 0.5, initial: 1, rhs: -y", "defaults: {scheme: pi2-implicit, history: fft, h: 2^-10}\n"),
      "d.yaml", {}, &error);
  ASSERT_TRUE(file) << error;
  EXPECT_EQ(file->defaults.scheme, SchemeType::kPi2Implicit);
  EXPECT_EQ(file->defaults.history, HistoryType::kFft);
  EXPECT_EQ(file->defaults.step_size, std::ldexp(1.0, -10));
}

// Symbolic derivatives of every kind of function, against central differences.
TEST(ProblemFile, SymbolicJacobianAgreesWithFiniteDifferences) {
  const std::string text = R"yaml(
name: functions
parameters: {c: 0.5}
states:
  - {name: u, order: 0.6, initial: 0.3, rhs: "sin(u*v) + exp(-u)*cos(v) + abs(u - 1)^(3/2) + t*u^3"}
  - {name: v, order: 0.9, initial: 0.7, rhs: "ml(c, 1, -u*v) + ml3(c, 1.5, 2, -v) + log(1 + v^2) - atan(u/v)"}
  - {name: w, order: 1.0, initial: 0.1, rhs: "tanh(w) + sqrt(1 + u^2) + sinh(v)/cosh(w) + sign(u)*w"}
time: {T: 1}
)yaml";
  std::string error;
  const auto file = ParseProblemFile(text, "f.yaml", {}, &error);
  ASSERT_TRUE(file) << error;
  Eigen::VectorXd y(3);
  y << 0.3, 0.7, 0.1;
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(3, 3);
  file->problem.dense_jacobian(0.4, y, jac);
  for (int j = 0; j < 3; ++j) {
    const double step = 1e-6;
    Eigen::VectorXd plus = y, minus = y, fp(3), fm(3);
    plus[j] += step;
    minus[j] -= step;
    file->problem.rhs(0.4, plus, fp);
    file->problem.rhs(0.4, minus, fm);
    const Eigen::VectorXd fd = (fp - fm) / (2 * step);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(jac(i, j), fd[i], 1e-7) << "d f" << i << " / d y" << j;
  }
  EXPECT_EQ(file->jacobian_nonzeros, 7u);  // w depends on u, v, w; u on u, v; v on u, v
}

TEST(ProblemFile, SparseAndDenseJacobiansGiveTheSameSolve) {
  const std::string path = std::string(FRODE_SOURCE_DIR) + "/examples/problems/heat.yaml";
  std::string error;
  ProblemFileOptions dense_options;
  dense_options.jacobian = ProblemFileJacobian::kDense;
  const auto sparse = LoadProblemFile(path, {}, &error);
  ASSERT_TRUE(sparse) << error;
  const auto dense = LoadProblemFile(path, dense_options, &error);
  ASSERT_TRUE(dense) << error;
  EXPECT_EQ(sparse->jacobian, ProblemFileJacobian::kSparse);  // 40 states > 32
  EXPECT_TRUE(sparse->problem.sparse_jacobian && !sparse->problem.dense_jacobian);
  EXPECT_EQ(sparse->jacobian_nonzeros, 3u * 40 - 2);  // the tridiagonal pattern, no more
  EXPECT_EQ(dense->jacobian, ProblemFileJacobian::kDense);
  SolverOptions options;
  options.scheme = SchemeType::kPi1Implicit;
  options.step_size = 1.0 / 32;
  const Solution a = Solve(sparse->problem, options), b = Solve(dense->problem, options);
  ASSERT_TRUE(a.IsUsable()) << a.message;
  ASSERT_TRUE(b.IsUsable()) << b.message;
  EXPECT_LE((a.y - b.y).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ProblemFile, SyntaxErrorNamesFileKeyPathAndColumn) {
  const std::string error = LoadError(OneState("order: 0.5, initial: 1, rhs: \"a*y + * 2\""));
  EXPECT_THAT(error, HasSubstr("bad.yaml"));
  EXPECT_THAT(error, HasSubstr("states[0].rhs, column 7"));  // the second '*'
  EXPECT_THAT(error, HasSubstr("syntax error"));
}

TEST(ProblemFile, UnclosedParenthesisPointsPastTheEnd) {
  const std::string error = LoadError(OneState("order: 0.5, initial: 1, rhs: \"(a*y\""));
  EXPECT_THAT(error, HasSubstr("states[0].rhs, column 5"));
}

TEST(ProblemFile, UnknownSymbolNamesItselfAndListsTheKnownOnes) {
  const std::string error = LoadError(OneState("order: 0.5, initial: 1, rhs: \"a*y + z\""));
  EXPECT_THAT(error, HasSubstr("states[0].rhs, column 7: unknown symbol 'z' (known: t, y, a, pi)"));
}

TEST(ProblemFile, UnknownFunctionListsTheKnownOnes) {
  const std::string error = LoadError(OneState("order: 0.5, initial: 1, rhs: \"erf(y)\""));
  EXPECT_THAT(error, HasSubstr("column 1: unknown function"));
  EXPECT_THAT(error, HasSubstr("ml/3, ml3/4"));
}

TEST(ProblemFile, ConstantFieldsRefuseStatesAndTime) {
  EXPECT_THAT(LoadError(OneState("order: 0.5, initial: t, rhs: -y")),
              HasSubstr("states[0].initial, column 1: 't' cannot be used here: this value must be a constant"));
  EXPECT_THAT(LoadError(OneState("order: 0.5, initial: 1, rhs: -y, exact: y")),
              HasSubstr("states[0].exact, column 1: 'y' cannot be used here: an exact solution is a function of t alone"));
}

TEST(ProblemFile, WrongNumberOfInitialValuesIsAnError) {
  EXPECT_THAT(LoadError(OneState("order: 1.5, initial: 1, rhs: -y")),
              HasSubstr("states[0].initial: got 1 value(s); order 1.5 needs two initial values"));
  EXPECT_THAT(LoadError(OneState("order: 0.5, initial: [1, 0], rhs: -y")),
              HasSubstr("order 0.5 needs one initial value"));
}

TEST(ProblemFile, OrderOutOfRangeIsAnError) {
  EXPECT_THAT(LoadError(OneState("order: 2.5, initial: [1, 0], rhs: -y")),
              HasSubstr("states[0].order: the (highest) order must be in (0, 2]"));
  EXPECT_THAT(LoadError(OneState("order: a - 2, initial: 1, rhs: -y")),
              HasSubstr("must be in (0, 2], got 0"));
}

TEST(ProblemFile, ExactSolutionMissingTheInitialValueWarns) {
  std::string error;
  const auto file = ParseProblemFile(OneState("order: 1.5, initial: [1, 0], rhs: -y, exact: 1 + 2*t"),
                                     "w.yaml", {}, &error);
  ASSERT_TRUE(file) << error;
  ASSERT_EQ(file->warnings.size(), 1u);  // y(0) matches, y'(0) = 2 does not
  EXPECT_THAT(file->warnings[0], HasSubstr("states[0].exact' at t0 = 0 is 2, but states[0].initial[1] is 0"));
}

TEST(ProblemFile, DivisionByZeroAtRunTimeEndsWithStepTimeAndKeptPoints) {
  std::string error;
  const auto file = ParseProblemFile(OneState("order: 0.5, initial: 1, rhs: \"y/(t - 0.5)\""),
                                     "z.yaml", {}, &error);
  ASSERT_TRUE(file) << error;
  SolverOptions options;
  options.step_size = 1.0 / 8;
  options.history = HistoryType::kDirect;
  const Solution s = Solve(file->problem, options);
  EXPECT_EQ(s.status, SolverStatus::kNonFiniteRhs);
  EXPECT_DOUBLE_EQ(s.failed_time, 0.5);
  EXPECT_EQ(s.failed_step, 4u);
  EXPECT_EQ(s.t.size(), 4u);  // t_0 .. t_3 kept
  EXPECT_THAT(s.message, HasSubstr("f[0] = "));
}

TEST(ProblemFile, NonFiniteValueAtRunTimeIsReported) {
  std::string error;
  const auto file = ParseProblemFile(OneState("order: 1, initial: 1, rhs: \"-log(t - 0.25)\""),
                                     "n.yaml", {}, &error);
  ASSERT_TRUE(file) << error;
  SolverOptions options;
  options.step_size = 1.0 / 16;
  const Solution s = Solve(file->problem, options);
  EXPECT_EQ(s.status, SolverStatus::kNonFiniteRhs);  // log of a negative number: NaN at t = 0
  EXPECT_EQ(s.t.size(), 1u);
  EXPECT_GE(s.failed_time, 0.0);
}

TEST(ProblemFile, SchemaErrorsNameTheKey) {
  EXPECT_THAT(LoadError(OneState("order: 0.5, initial: 1, rhs: -y", "stats: 1\n")),
              HasSubstr("stats: unknown key (known: name, description"));
  EXPECT_THAT(LoadError(OneState("order: 0.5, initial: 1")), HasSubstr("states[0].rhs: missing"));
  EXPECT_THAT(LoadError(OneState("order: 0.5, initial: 1, rhs: -y", "defaults: {scheme: rk4}\n")),
              HasSubstr("defaults.scheme: unknown scheme 'rk4' (known: abm"));
  EXPECT_THAT(LoadError("states:\n  - {name: t, order: 1, initial: 0, rhs: 1}\ntime: {T: 1}\n"),
              HasSubstr("states[0].name: 't' is reserved"));
  EXPECT_THAT(LoadError("states: [\n"), HasSubstr("bad.yaml: line"));
  ProblemFileOptions unknown_param;
  unknown_param.parameters = {{"q", 1.0}};
  EXPECT_THAT(LoadError(OneState("order: 0.5, initial: 1, rhs: -y"), unknown_param),
              HasSubstr("parameter override 'q': the file declares no such parameter (declared: a)"));
}

TEST(ProblemFile, MultiTermEquationsAreSortedAndChecked) {
  std::string error;
  const auto file = ParseProblemFile(
      OneState("lhs: [{coefficient: a, order: 1/2}, {order: 2}], initial: [0, 0], rhs: 1"), "m.yaml",
      {}, &error);
  ASSERT_TRUE(file) << error;
  ASSERT_TRUE(file->problem.is_multi_term());
  EXPECT_EQ(file->problem.multi_term[0].orders, (std::vector<double>{2.0, 0.5}));
  EXPECT_EQ(file->problem.multi_term[0].coefficients, (std::vector<double>{1.0, 2.0}));
  EXPECT_DOUBLE_EQ(file->problem.alpha[0], 2.0);
  EXPECT_THAT(LoadError(OneState("lhs: [{order: 1}, {order: 1}], initial: 0, rhs: 1")),
              HasSubstr("order given twice"));
  EXPECT_THAT(LoadError(OneState("order: 1, lhs: [{order: 1}], initial: 0, rhs: 1")),
              HasSubstr("not both"));
}

TEST(ProblemFile, RegularityFromExponents) {
  const auto regularity = [](const std::string& r) {
    std::string error;
    const auto file = ParseProblemFile(OneState("order: 0.5, initial: 1, rhs: -y", "regularity: " + r + "\n"),
                                       "r.yaml", {}, &error);
    EXPECT_TRUE(file) << error;
    return file ? file->regularity : Regularity::kSmooth;
  };
  EXPECT_EQ(regularity("{y: 3}"), Regularity::kSmooth);
  EXPECT_EQ(regularity("{y: 2.5, f: 0.5}"), Regularity::kSmooth);
  EXPECT_EQ(regularity("{y: 0.5, f: 3.75}"), Regularity::kSingularSmoothRhs);
  EXPECT_EQ(regularity("{y: 0.5, f: 0.5}"), Regularity::kSingular);
  EXPECT_EQ(regularity("{y: 1.5}"), Regularity::kSingular);
  EXPECT_EQ(regularity("singular-y-smooth-f"), Regularity::kSingularSmoothRhs);
}

// Without an exact solution the study measures differences to the next finer solve; on a
// problem whose exact solution is known both estimates give the same order.
TEST(ProblemFile, SelfConvergenceEstimatesTheOrderTheExactSolutionGives) {
  const std::string path = std::string(FRODE_SOURCE_DIR) + "/examples/problems/polynomial.yaml";
  std::string error;
  auto file = LoadProblemFile(path, {}, &error);
  ASSERT_TRUE(file) << error;
  CatalogProblem with_exact = file->ToCatalogProblem();
  CatalogProblem without = with_exact;
  without.exact = nullptr;
  SolverOptions options;
  options.scheme = SchemeType::kPi2Implicit;
  options.history = HistoryType::kDirect;
  const ConvergenceStudy exact = RunConvergenceStudy(with_exact, options, 4, 8);
  const ConvergenceStudy self = RunConvergenceStudy(without, options, 4, 8);
  EXPECT_FALSE(exact.self_convergence);
  EXPECT_TRUE(self.self_convergence);
  ASSERT_EQ(self.rows.size(), exact.rows.size());
  EXPECT_NEAR(self.fitted_order, exact.fitted_order, 0.1);
  EXPECT_NEAR(self.rows.back().order, exact.rows.back().order, 0.1);
  EXPECT_GT(self.fitted_order, 1.4);
}

// GiNaC evaluates exact integers eagerly; literals are read as doubles so that this
// finishes (as +inf, refused as not finite) instead of computing 10^(10^10) digits.
TEST(ProblemFile, HugePowersOfLiteralsFinish) {
  EXPECT_THAT(LoadError(OneState("order: 0.5, initial: 10^(10^10), rhs: -y")),
              HasSubstr("states[0].initial"));
  EXPECT_THAT(LoadError(OneState("order: 0.5, initial: 1e400, rhs: -y")),
              HasSubstr("states[0].initial, column 1: a number outside the double range"));
  std::string error;
  EXPECT_TRUE(ParseProblemFile(OneState("order: 0.5, initial: 1, rhs: \"-y^(10^10) + 2^-3\""), "p.yaml",
                               {}, &error)) << error;
}

// The header's promise: loads may run on several threads (they are serialised), and the
// callbacks of one loaded problem may be called by concurrent solves.
TEST(ProblemFile, ConcurrentLoadsAndSolvesAgree) {
  std::string error;
  const auto shared = ParseProblemFile(kBrusselator, "b.yaml", {}, &error);
  ASSERT_TRUE(shared) << error;
  SolverOptions options;
  options.scheme = SchemeType::kPi2Implicit;
  options.step_size = 1.0 / 64;
  const Solution reference = Solve(shared->problem, options);
  ASSERT_TRUE(reference.IsUsable()) << reference.message;
  Solution results[4];
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      if (k % 2 == 0) {
        results[k] = Solve(shared->problem, options);  // the same callbacks, concurrently
      } else {
        std::string e;
        const auto own = ParseProblemFile(kBrusselator, "b.yaml", {}, &e);  // concurrent load
        if (own) results[k] = Solve(own->problem, options);
      }
    });
  for (auto& t : threads) t.join();
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(results[k].IsUsable()) << results[k].message;
    // Bit for bit, also from a new load: GiNaC orders a sum's terms by hashes of its new
    // symbols, the tape by their names (expression.cc, OrderKey).
    EXPECT_EQ(results[k].y, reference.y) << "solve " << k;
  }
}

// A bounded mutation loop over a valid file: the loader never throws and either loads or
// says why (the libFuzzer harness fuzz/problem_file_fuzzer.cc goes further).
TEST(ProblemFile, MutatedFilesNeverThrow) {
  std::mt19937 random(14);
  const std::string base = kBrusselator;
  const std::string alphabet = "()*^/+-,:[]{}\n #xyab0123.e";
  for (int trial = 0; trial < 300; ++trial) {
    std::string text = base;
    const int edits = 1 + static_cast<int>(random() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t pos = random() % text.size();
      switch (random() % 3) {
        case 0: text[pos] = alphabet[random() % alphabet.size()]; break;
        case 1: text.erase(pos, 1); break;
        default: text.insert(pos, 1, alphabet[random() % alphabet.size()]);
      }
    }
    std::string error;
    std::optional<ProblemFile> file;
    ASSERT_NO_THROW(file = ParseProblemFile(text, "m.yaml", {}, &error)) << text;
    EXPECT_TRUE(file.has_value() || !error.empty()) << text;
  }
}

}  // namespace
}  // namespace frode
