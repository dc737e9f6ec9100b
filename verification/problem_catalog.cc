#include "frode/verification/problem_catalog.h"

#include <cmath>
#include <memory>
#include <sstream>
#include <utility>
#include <vector>

#include "frode/special/mittag_leffler.h"

namespace frode {
namespace {

// The argument lambda t^alpha of the Mittag-Leffler solutions, for `exact` and the grid
// alike.
double ScaledPower(double lambda, double alpha, double t) { return lambda * std::pow(t, alpha); }

// E_{alpha,beta}(lambda t^alpha) for a few beta on pieces of a grid, one evaluator per beta
// (each keeps its coefficients and contours for the whole grid): values(b, j) at t[j].
// The free functions that `exact` calls use the same evaluator class from a thread's
// cache, so the values are theirs, bit for bit.
class MittagLefflerGrid {
 public:
  MittagLefflerGrid(double alpha, double lambda, const std::vector<double>& betas)
      : alpha_(alpha), lambda_(lambda) {
    for (double beta : betas) evaluators_.emplace_back(alpha, beta);
  }
  void Evaluate(const double* t, std::size_t count) {
    z_.resize(count);
    for (std::size_t j = 0; j < count; ++j) z_[j] = ScaledPower(lambda_, alpha_, t[j]);
    values_.resize(static_cast<Eigen::Index>(evaluators_.size()), static_cast<Eigen::Index>(count));
    for (std::size_t b = 0; b < evaluators_.size(); ++b) {
      buffer_.resize(count);
      evaluators_[b].EvaluateMany(z_.data(), count, buffer_.data());
      for (std::size_t j = 0; j < count; ++j) values_(b, j) = buffer_[j];
    }
  }
  double value(std::size_t b, std::size_t j) const { return values_(b, j); }

 private:
  double alpha_, lambda_;
  std::vector<MittagLefflerEvaluator> evaluators_;
  std::vector<double> z_, buffer_;
  Eigen::MatrixXd values_;
};

// y(t) of the relaxation from e1 = E_alpha(z) and e2 = E_{alpha,2}(z), z = lambda t^alpha.
struct RelaxationSolution {
  double alpha, lambda, y0, dy0;
  bool has_dy0;
  double Value(double t, double e1, double e2) const {
    double y = y0 * e1;
    if (has_dy0) y += dy0 * t * e2;
    return y;
  }
};

// `exact` point by point, for closed forms and the matrix function (whose free functions
// keep thread_local caches): thread-safe wherever `exact` is.
std::function<ExactOnGrid()> PointByPoint(std::function<Eigen::VectorXd(double)> exact) {
  return [exact = std::move(exact)]() -> ExactOnGrid {
    return [exact](const double* t, std::size_t count, Eigen::Ref<Eigen::MatrixXd> values) {
      for (std::size_t j = 0; j < count; ++j) values.col(static_cast<Eigen::Index>(j)) = exact(t[j]);
    };
  };
}

}  // namespace

ExactOnGrid MakeExactOnGrid(const CatalogProblem& problem) {
  return problem.exact_on_grid ? problem.exact_on_grid() : PointByPoint(problem.exact)();
}

CatalogProblem MakeRelaxation(double alpha, double lambda, double y0, double dy0, double T) {
  CatalogProblem c;
  std::vector<double> ic = {y0};
  if (alpha > 1.0) ic.push_back(dy0);
  c.problem = Problem::Scalar(
      "relaxation", alpha, ic, [lambda](double, double y) { return lambda * y; }, 0.0, T);
  c.problem.dense_jacobian = [lambda](double, const Eigen::VectorXd&, Eigen::MatrixXd& jac) {
    jac(0, 0) = lambda;
  };
  const RelaxationSolution solution{alpha, lambda, y0, dy0, alpha > 1.0 && dy0 != 0.0};
  c.exact = [solution](double t) {
    const double z = ScaledPower(solution.lambda, solution.alpha, t);
    const double e1 = MittagLeffler(solution.alpha, 1.0, z);
    const double e2 = solution.has_dy0 ? MittagLeffler(solution.alpha, 2.0, z) : 0.0;
    return Eigen::VectorXd::Constant(1, solution.Value(t, e1, e2));
  };
  c.exact_on_grid = [solution]() -> ExactOnGrid {
    std::vector<double> betas = {1.0};
    if (solution.has_dy0) betas.push_back(2.0);
    auto grid = std::make_shared<MittagLefflerGrid>(solution.alpha, solution.lambda, betas);
    return [solution, grid](const double* t, std::size_t count, Eigen::Ref<Eigen::MatrixXd> values) {
      grid->Evaluate(t, count);
      for (std::size_t j = 0; j < count; ++j) {
        const double e2 = solution.has_dy0 ? grid->value(1, j) : 0.0;
        values(0, static_cast<Eigen::Index>(j)) = solution.Value(t[j], grid->value(0, j), e2);
      }
    };
  };
  c.regularity = Regularity::kSingular;
  std::ostringstream d;
  d << "D^" << alpha << " y = " << lambda << " y, y(0) = " << y0;
  if (alpha > 1.0) d << ", y'(0) = " << dy0;
  c.description = d.str();
  return c;
}

CatalogProblem MakeDiethelm(double alpha, double T) {
  CatalogProblem c;
  const double a = alpha;
  const double c1 = 40320.0 / std::tgamma(9.0 - a);
  const double c2 = 3.0 * std::tgamma(5.0 + a / 2.0) / std::tgamma(5.0 - a / 2.0);
  const double c3 = 9.0 / 4.0 * std::tgamma(a + 1.0);
  std::vector<double> ic = {0.0};
  if (alpha > 1.0) ic.push_back(0.0);
  c.problem = Problem::Scalar(
      "diethelm", alpha, ic,
      [=](double t, double y) {
        const double s = 1.5 * std::pow(t, a / 2.0) - std::pow(t, 4.0);
        // The benchmark writes y^{3/2}. |y|^{3/2} is the same on the exact solution (y >= 0
        // on [0, 1]) and keeps a slightly negative iterate from turning into NaN.
        return c1 * std::pow(t, 8.0 - a) - c2 * std::pow(t, 4.0 - a / 2.0) + c3 + s * s * s -
               std::pow(std::abs(y), 1.5);
      },
      0.0, T);
  c.problem.dense_jacobian = [](double, const Eigen::VectorXd& y, Eigen::MatrixXd& jac) {
    jac(0, 0) = -1.5 * std::sqrt(std::abs(y[0])) * (y[0] >= 0 ? 1.0 : -1.0);
  };
  c.exact = [a](double t) {
    return Eigen::VectorXd::Constant(
        1, std::pow(t, 8.0) - 3.0 * std::pow(t, 4.0 + a / 2.0) + 2.25 * std::pow(t, a));
  };
  c.regularity = Regularity::kSingularSmoothRhs;
  c.description = "Diethelm-Ford-Freed nonlinear benchmark, y = t^8 - 3 t^{4+a/2} + 9/4 t^a";
  return c;
}

CatalogProblem MakePolynomial(double alpha, double T) {
  CatalogProblem c;
  const double g = 6.0 / std::tgamma(4.0 - alpha);
  std::vector<double> ic(NumInitialValues(alpha), 0.0);
  c.problem = Problem::Scalar(
      "polynomial", alpha, ic,
      [=](double t, double y) { return g * std::pow(t, 3.0 - alpha) + std::pow(t, 6.0) - y * y; },
      0.0, T);
  c.problem.dense_jacobian = [](double, const Eigen::VectorXd& y, Eigen::MatrixXd& jac) {
    jac(0, 0) = -2.0 * y[0];
  };
  c.exact = [](double t) { return Eigen::VectorXd::Constant(1, t * t * t); };
  c.regularity = Regularity::kSmooth;
  std::ostringstream d;
  d << "D^" << alpha << " y = 6/Gamma(4-a) t^(3-a) + t^6 - y^2, y = t^3";
  c.description = d.str();
  return c;
}

CatalogProblem MakeBagleyTorvik(double a, double b, double T) {
  CatalogProblem c;
  // y = t^{7/2}: y'' = 35/4 t^{3/2}, D^{3/2} y = Gamma(9/2)/Gamma(3) t^2. (A polynomial y is
  // integrated exactly by the trapezoidal scheme and would test nothing.)
  const double g = a * std::tgamma(4.5) / 2.0;
  c.problem = Problem::Scalar(
      "bagley-torvik", 2.0, {0.0, 0.0},
      [=](double t, double y) {
        return 8.75 * std::pow(t, 1.5) + g * t * t + b * std::pow(t, 3.5) - b * y;
      },
      0.0, T);
  c.problem.multi_term = {{{2.0, 1.5}, {1.0, a}}};
  c.problem.dense_jacobian = [b](double, const Eigen::VectorXd&, Eigen::MatrixXd& jac) {
    jac(0, 0) = -b;
  };
  c.exact = [](double t) { return Eigen::VectorXd::Constant(1, std::pow(t, 3.5)); };
  c.regularity = Regularity::kSmooth;
  std::ostringstream d;
  d << "Bagley-Torvik y'' + " << a << " D^1.5 y + " << b << " y = f, y = t^3.5";
  c.description = d.str();
  return c;
}

CatalogProblem MakeFirstOrderPlusFractional(double eps, double alpha, double delta, double T) {
  CatalogProblem c;
  const double g = 6.0 / std::tgamma(4.0 - alpha);  // D^alpha t^3
  c.problem = Problem::Scalar(
      "first-order-plus-fractional", 1.0, {0.0},
      [=](double t, double y) {
        return 3.0 * eps * t * t + g * std::pow(t, 3.0 - alpha) + delta * t * t * t - delta * y;
      },
      0.0, T);
  c.problem.multi_term = {{{1.0, alpha}, {eps, 1.0}}};
  c.problem.dense_jacobian = [delta](double, const Eigen::VectorXd&, Eigen::MatrixXd& jac) {
    jac(0, 0) = -delta;
  };
  c.exact = [](double t) { return Eigen::VectorXd::Constant(1, t * t * t); };
  c.regularity = Regularity::kSmooth;
  std::ostringstream d;
  d << eps << " y' + D^" << alpha << " y + " << delta << " y = f, y = t^3";
  c.description = d.str();
  return c;
}

CatalogProblem MakeLinearSystem(double alpha, double scale, double T) {
  CatalogProblem c;
  Eigen::Matrix3d a;
  a << -1.0, 4.0, 0.0, 0.0, -2.0, 4.0, 0.0, 0.0, -3.0;
  a *= scale;
  const Eigen::Vector3d y0(1.0, -1.0, 2.0);
  Problem& p = c.problem;
  p.name = "linear-system";
  p.alpha = Eigen::VectorXd::Constant(3, alpha);
  for (int i = 0; i < 3; ++i) {
    Eigen::VectorXd ic = Eigen::VectorXd::Zero(NumInitialValues(alpha));
    ic[0] = y0[i];
    p.initial_conditions.push_back(ic);
  }
  p.t0 = 0.0;
  p.T = T;
  const Eigen::MatrixXd am = a;
  p.rhs = [am](double, const Eigen::VectorXd& y, Eigen::VectorXd& f) { f.noalias() = am * y; };
  p.dense_jacobian = [am](double, const Eigen::VectorXd&, Eigen::MatrixXd& jac) { jac = am; };
  c.exact = [am, alpha, y0](double t) -> Eigen::VectorXd {
    if (t == 0.0) return y0;
    return MittagLefflerMatrix(alpha, 1.0, Eigen::MatrixXd(am * std::pow(t, alpha))) * y0;
  };
  c.regularity = Regularity::kSingular;
  std::ostringstream d;
  d << "D^" << alpha << " y = A y, A non-normal 3x3 (scale " << scale << "), exact E_a(A t^a) y0";
  c.description = d.str();
  return c;
}

namespace {
double HeatEigenvalue(int nx) {
  const double dx = 1.0 / (nx + 1);
  const double s = std::sin(M_PI * dx / 2.0);
  return 4.0 / (dx * dx) * s * s;
}
}  // namespace

CatalogProblem MakeHeat(double alpha, int nx, double T) {
  CatalogProblem c;
  Problem& p = c.problem;
  p.name = "heat";
  p.alpha = Eigen::VectorXd::Constant(nx, alpha);
  const double dx = 1.0 / (nx + 1);
  Eigen::VectorXd profile(nx);
  for (int i = 0; i < nx; ++i) profile[i] = std::sin(M_PI * (i + 1) * dx);
  for (int i = 0; i < nx; ++i) {
    Eigen::VectorXd ic = Eigen::VectorXd::Zero(NumInitialValues(alpha));
    ic[0] = profile[i];
    p.initial_conditions.push_back(ic);
  }
  p.t0 = 0.0;
  p.T = T;
  const double inv_dx2 = 1.0 / (dx * dx);
  p.rhs = [nx, inv_dx2](double, const Eigen::VectorXd& u, Eigen::VectorXd& f) {
    for (int i = 0; i < nx; ++i) {
      const double left = i > 0 ? u[i - 1] : 0.0, right = i + 1 < nx ? u[i + 1] : 0.0;
      f[i] = (left - 2.0 * u[i] + right) * inv_dx2;
    }
  };
  p.sparse_jacobian = [nx, inv_dx2](double, const Eigen::VectorXd&, Eigen::SparseMatrix<double>& jac) {
    if (jac.nonZeros() != 3 * nx - 2) {
      std::vector<Eigen::Triplet<double>> entries;
      entries.reserve(3 * nx);
      for (int i = 0; i < nx; ++i) {
        if (i > 0) entries.emplace_back(i, i - 1, inv_dx2);
        entries.emplace_back(i, i, -2.0 * inv_dx2);
        if (i + 1 < nx) entries.emplace_back(i, i + 1, inv_dx2);
      }
      jac.resize(nx, nx);
      jac.setFromTriplets(entries.begin(), entries.end());
      jac.makeCompressed();
    }
    // The Jacobian is constant; the pattern and the values are already in place.
  };
  const double lambda_h = HeatEigenvalue(nx);
  c.exact = [alpha, lambda_h, profile](double t) -> Eigen::VectorXd {
    return MittagLeffler(alpha, 1.0, ScaledPower(-lambda_h, alpha, t)) * profile;
  };
  c.exact_on_grid = [alpha, lambda_h, profile]() -> ExactOnGrid {
    auto grid = std::make_shared<MittagLefflerGrid>(alpha, -lambda_h, std::vector<double>{1.0});
    return [profile, grid](const double* t, std::size_t count, Eigen::Ref<Eigen::MatrixXd> values) {
      grid->Evaluate(t, count);
      for (std::size_t j = 0; j < count; ++j)
        values.col(static_cast<Eigen::Index>(j)) = grid->value(0, j) * profile;
    };
  };
  c.regularity = Regularity::kSingular;
  std::ostringstream d;
  d << "heat D^" << alpha << " u = u_xx, nx = " << nx << ", u0 = sin(pi x)";
  c.description = d.str();
  return c;
}

double HeatSpaceError(double alpha, int nx, double t) {
  const double ta = std::pow(t, alpha);
  return std::abs(MittagLeffler(alpha, 1.0, -HeatEigenvalue(nx) * ta) -
                  MittagLeffler(alpha, 1.0, -M_PI * M_PI * ta));
}

CatalogProblem MakeMultiOrderPolynomial(double alpha1, double alpha2, double T) {
  CatalogProblem c;
  Problem& p = c.problem;
  p.name = "multi-order";
  p.alpha.resize(2);
  p.alpha << alpha1, alpha2;
  p.initial_conditions.resize(2);
  for (int i = 0; i < 2; ++i)
    p.initial_conditions[i] = Eigen::VectorXd::Zero(NumInitialValues(p.alpha[i]));
  p.t0 = 0.0;
  p.T = T;
  const double g1 = 2.0 / std::tgamma(3.0 - alpha1);
  const double g2 = 6.0 / std::tgamma(4.0 - alpha2);
  p.rhs = [=](double t, const Eigen::VectorXd& y, Eigen::VectorXd& f) {
    f[0] = g1 * std::pow(t, 2.0 - alpha1) + y[1] - t * t * t;
    f[1] = g2 * std::pow(t, 3.0 - alpha2) + y[0] * y[0] - t * t * t * t;
  };
  p.dense_jacobian = [](double, const Eigen::VectorXd& y, Eigen::MatrixXd& jac) {
    jac << 0.0, 1.0, 2.0 * y[0], 0.0;
  };
  c.exact = [](double t) {
    Eigen::VectorXd y(2);
    y << t * t, t * t * t;
    return y;
  };
  c.regularity = Regularity::kSmooth;
  std::ostringstream d;
  d << "multi-order system (" << alpha1 << ", " << alpha2 << "), y = (t^2, t^3)";
  c.description = d.str();
  return c;
}

std::vector<std::string> CatalogProblemNames() {
  return {"relaxation", "stiff",         "polynomial", "diethelm",
          "multi-order", "bagley-torvik", "linear-system", "heat"};
}

namespace {
std::optional<CatalogProblem> MakeCatalogProblemByName(const std::string& name,
                                                       const ProblemParameters& p,
                                                       std::string* error);
}  // namespace

std::optional<CatalogProblem> MakeCatalogProblem(const std::string& name,
                                                 const ProblemParameters& p, std::string* error) {
  std::optional<CatalogProblem> c = MakeCatalogProblemByName(name, p, error);
  // Every catalog exact solution is a closed form or a Mittag-Leffler function of its own
  // captured parameters: thread-safe, so the point-by-point grid is declared as such.
  if (c && !c->exact_on_grid) c->exact_on_grid = PointByPoint(c->exact);
  return c;
}

namespace {
std::optional<CatalogProblem> MakeCatalogProblemByName(const std::string& name,
                                                       const ProblemParameters& p,
                                                       std::string* error) {
  auto fail = [&](const std::string& message) -> std::optional<CatalogProblem> {
    *error = message;
    return std::nullopt;
  };
  auto need_orders = [&](std::size_t count) {
    return p.alpha.size() == count;
  };
  const auto order_text = [](double a) {
    std::ostringstream s;
    s << a;
    return s.str();
  };
  // Orders are range-checked by Problem::IsValid in Solve(); here only what the closed
  // form of the exact solution needs.
  if (name == "relaxation") {
    if (!need_orders(1)) return fail("problem 'relaxation' takes one order --alpha, got " +
                                     std::to_string(p.alpha.size()));
    if (p.y0.size() > 1)
      return fail("problem 'relaxation' has 1 component; --y0 got " +
                  std::to_string(p.y0.size()) + " values");
    if (p.dy0 && !(p.alpha[0] > 1.0))
      return fail("--dy0 sets y'(0), an initial value only orders alpha > 1 take; alpha = " +
                  order_text(p.alpha[0]) + " needs y(0) alone");
    return MakeRelaxation(p.alpha[0], p.lambda, p.y0.empty() ? 1.0 : p.y0[0], p.dy0.value_or(0.0),
                          p.T);
  }
  if (name == "polynomial") {
    if (!need_orders(1)) return fail("problem 'polynomial' takes one order --alpha");
    if (!p.y0.empty() || p.dy0)
      return fail("problem 'polynomial' has fixed initial values y(0) = 0; drop --y0/--dy0");
    return MakePolynomial(p.alpha[0], p.T);
  }
  if (name == "diethelm") {
    if (!need_orders(1)) return fail("problem 'diethelm' takes one order --alpha");
    if (!p.y0.empty() || p.dy0)
      return fail("problem 'diethelm' has fixed initial values y(0) = 0; drop --y0/--dy0");
    return MakeDiethelm(p.alpha[0], p.T);
  }
  if (name == "stiff") {
    // Stiff relaxation: the relaxation equation with lambda = -1e4 unless --lambda is given.
    if (!need_orders(1)) return fail("problem 'stiff' takes one order --alpha");
    ProblemParameters q = p;
    if (q.lambda == -1.0) q.lambda = -1e4;
    auto c = MakeCatalogProblemByName("relaxation", q, error);
    if (c) c->problem.name = "stiff";
    return c;
  }
  if (name == "linear-system") {
    if (!need_orders(1)) return fail("problem 'linear-system' takes one order --alpha");
    if (!p.y0.empty() || p.dy0) return fail("problem 'linear-system' has fixed y0 = (1, -1, 2); drop --y0/--dy0");
    return MakeLinearSystem(p.alpha[0], p.scale, p.T);
  }
  if (name == "heat") {
    if (!need_orders(1)) return fail("problem 'heat' takes one order --alpha");
    if (p.nx < 1) return fail("problem 'heat' needs --nx >= 1, got " + std::to_string(p.nx));
    if (!p.y0.empty() || p.dy0) return fail("problem 'heat' has fixed u(x, 0) = sin(pi x); drop --y0/--dy0");
    return MakeHeat(p.alpha[0], p.nx, p.T);
  }
  if (name == "bagley-torvik") {
    if (!p.y0.empty() || p.dy0)
      return fail("problem 'bagley-torvik' has fixed initial values y(0) = y'(0) = 0; drop --y0/--dy0");
    return MakeBagleyTorvik(1.0, 1.0, p.T);
  }
  if (name == "multi-order") {
    if (!need_orders(2))
      return fail("problem 'multi-order' takes two orders, --alpha A1,A2");
    if (!p.y0.empty() || p.dy0)
      return fail("problem 'multi-order' has fixed initial values y(0) = 0; drop --y0/--dy0");
    return MakeMultiOrderPolynomial(p.alpha[0], p.alpha[1], p.T);
  }
  std::string names;
  for (const auto& n : CatalogProblemNames()) names += (names.empty() ? "" : ", ") + n;
  return fail("unknown problem '" + name + "' (known: " + names + ")");
}
}  // namespace

}  // namespace frode
