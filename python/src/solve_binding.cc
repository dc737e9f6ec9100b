// frode._frode._solve and Solution: Solve() with Python callbacks (docs/python.md).
//
// The solve runs with the GIL released; each callback takes it back for the call, so two
// solves in two Python threads run their C++ parts concurrently. A Python exception
// raised in a callback is kept (with the GIL) and turned into a C++ exception, which
// Solve() reports as kCallbackFailed with the step and t; the Python wrapper re-raises
// the kept exception after the solve, with the partial Solution attached.
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "solve_common.h"
#include "frode/cli/common.h"
#include "frode/solvers/solve.h"

namespace frode::python {
namespace {

namespace py = pybind11;

// A Solution owned by Python; t and y are numpy views of its buffers (no copy), which
// keep the Solution alive through their base object.
struct PySolution {
  Solution solution;
};

// A 1-D float64 array of n entries whose buffer the wrapper writes; Python sees it
// read-only when `read_only`. Reused for every call of one callback (docs/python.md: copy
// y if you keep it).
py::array_t<double> Buffer1d(py::ssize_t n, bool read_only, double** data) {
  py::array_t<double> a(n);
  *data = a.mutable_data();
  if (read_only) a.attr("setflags")(py::arg("write") = false);
  return a;
}

std::string ShapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// One Python callback: the callable, the arrays it is handed (reused for every call) and
// where its exception goes. Held by shared_ptr, so frode may copy the std::function
// around it with the GIL released (copying a py::object would change its reference count
// without the GIL); the last owner is the Problem or SolverOptions that SolveWithPython
// destroys with the GIL held.
struct Callback {
  Callback(py::function callable, bool writes_out, int d, CallbackErrors* errors)
      : callable(std::move(callable)), writes_out(writes_out), d(d), errors(errors) {
    y = Buffer1d(d, /*read_only=*/true, &y_data);
  }

  // Takes the GIL, copies y in and runs `call`, which returns "" on success or the
  // message of a contract violation it kept; a Python exception is kept too. Either
  // becomes the C++ exception that Solve() reports as kCallbackFailed with the step and t.
  template <typename Call>
  auto Run(const double* y_values, Call&& call) {
    py::gil_scoped_acquire gil;
    std::memcpy(y_data, y_values, sizeof(double) * d);
    std::string failure;
    try {
      return call();
    } catch (py::error_already_set& e) {
      failure = errors->Keep(e);
    } catch (const ContractViolation& e) {
      failure = errors->KeepValueError(e.what());
    }
    throw std::runtime_error(failure);
  }

  struct ContractViolation : std::runtime_error {
    using std::runtime_error::runtime_error;
  };

  py::function callable;
  bool writes_out;
  int d;
  CallbackErrors* errors;
  py::array_t<double> y;
  double* y_data = nullptr;
  py::array out;  // f's (d,) or jac's (d, d) out array, when the callback has one
  double* out_data = nullptr;
};

// f(t, y) -> array of d values, or f(t, y, out) writing into out (a reused array).
class PythonRhs {
 public:
  PythonRhs(py::function f, bool writes_out, int d, CallbackErrors* errors)
      : c_(std::make_shared<Callback>(std::move(f), writes_out, d, errors)) {
    c_->out = Buffer1d(d, /*read_only=*/false, &c_->out_data);
  }

  void operator()(double t, const Eigen::VectorXd& y, Eigen::VectorXd& f) {
    const int d = c_->d;
    c_->Run(y.data(), [&] {
      if (c_->writes_out) {
        c_->callable(t, c_->y, c_->out);
        std::memcpy(f.data(), c_->out_data, sizeof(double) * d);
        return;
      }
      py::object r = c_->callable(t, c_->y);
      if (r.is_none())
        throw Callback::ContractViolation(
            "f returned None; an f that writes into out needs exactly three required "
            "parameters f(t, y, out), or frode.solve(..., inplace=True)");
      auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(r);
      if (!a) throw py::error_already_set();
      if (a.ndim() > 1 || a.size() != d)
        throw Callback::ContractViolation("f returned an array of shape " + ShapeText(a) +
                                          ", expected (" + std::to_string(d) + ",)");
      std::memcpy(f.data(), a.data(), sizeof(double) * d);
    });
  }

 private:
  std::shared_ptr<Callback> c_;
};

// jac(t, y) -> d x d array, or jac(t, y, out) writing into a zeroed d x d array.
class PythonDenseJacobian {
 public:
  PythonDenseJacobian(py::function jac, bool writes_out, int d, CallbackErrors* errors)
      : c_(std::make_shared<Callback>(std::move(jac), writes_out, d, errors)) {
    // Fortran order: the same layout as Eigen's column-major matrix, copied in one go.
    auto out = py::array_t<double, py::array::f_style>({d, d});
    c_->out_data = out.mutable_data();
    c_->out = std::move(out);
  }

  void operator()(double t, const Eigen::VectorXd& y, Eigen::MatrixXd& jac) {
    const int d = c_->d;
    const std::size_t bytes = sizeof(double) * d * d;
    c_->Run(y.data(), [&] {
      if (c_->writes_out) {
        std::memset(c_->out_data, 0, bytes);
        c_->callable(t, c_->y, c_->out);
        std::memcpy(jac.data(), c_->out_data, bytes);
        return;
      }
      py::object r = c_->callable(t, c_->y);
      auto a = py::array_t<double, py::array::f_style | py::array::forcecast>::ensure(r);
      if (!a) throw py::error_already_set();
      if (a.ndim() != 2 || a.shape(0) != d || a.shape(1) != d)
        throw Callback::ContractViolation("jac returned an array of shape " + ShapeText(a) +
                                          ", expected (" + std::to_string(d) + ", " +
                                          std::to_string(d) + ")");
      std::memcpy(jac.data(), a.data(), bytes);
    });
  }

 private:
  std::shared_ptr<Callback> c_;
};

template <typename T>
T Pop(py::dict& options, const char* key) {
  if (!options.contains(key)) throw py::type_error(std::string("missing solver option '") + key + "'");
  T value = options[key].cast<T>();
  PyDict_DelItemString(options.ptr(), key);
  return value;
}

}  // namespace

ObserverCallback PythonObserver(py::function observer, int d, CallbackErrors* errors) {
  auto c = std::make_shared<Callback>(std::move(observer), false, d, errors);
  return [c](std::size_t n, double t, const Eigen::Ref<const Eigen::VectorXd>& y) {
    return c->Run(y.data(), [&] {
      return py::bool_(c->callable(n, t, c->y)) ? ObserverAction::kStop : ObserverAction::kContinue;
    });
  };
}

// Names follow docs/python.md; the values are checked by Solve() itself (IsValid).
SolverOptions OptionsFrom(py::dict options) {
  SolverOptions o;
  std::string error;
  const auto scheme = cli::ParseSchemeName(Pop<std::string>(options, "scheme"), &error);
  if (!scheme) throw py::value_error("scheme: " + error);
  o.scheme = *scheme;
  const auto history = cli::ParseHistoryName(Pop<std::string>(options, "history"), &error);
  if (!history) throw py::value_error("history: " + error);
  o.history = *history;
  const std::string nonlinear = Pop<std::string>(options, "nonlinear");
  const auto type = NonlinearSolverTypeFromString(nonlinear);
  if (!type) throw py::value_error("nonlinear: '" + nonlinear + "' is not newton, fixed-point or kinsol");
  o.nonlinear.type = *type;
  const std::string jacobian = Pop<std::string>(options, "newton_jacobian");
  const auto jtype = JacobianTypeFromString(jacobian);
  if (!jtype) throw py::value_error("newton_jacobian: '" + jacobian + "' is not auto, dense, sparse or fd");
  o.nonlinear.jacobian = *jtype;
  o.step_size = Pop<double>(options, "h");
  o.num_steps = Pop<std::size_t>(options, "num_steps");
  o.mesh_grading = Pop<double>(options, "mesh_grading");
  o.corrector_iterations = Pop<int>(options, "corrector_iterations");
  o.soe_tolerance = Pop<double>(options, "soe_tolerance");
  o.soe_local_window = Pop<std::size_t>(options, "soe_local_window");
  o.nonlinear.function_tolerance = Pop<double>(options, "nonlinear_tolerance");
  o.nonlinear.max_iterations = Pop<int>(options, "max_iterations");
  o.memory_limit_bytes = Pop<std::size_t>(options, "memory_limit");
  o.max_work = Pop<double>(options, "max_work");
  o.stability_probe = Pop<bool>(options, "stability_probe");
  o.output_every = Pop<std::size_t>(options, "output_every");
  o.mesh = Pop<std::vector<double>>(options, "mesh");
  o.adaptive = Pop<bool>(options, "adaptive");
  o.rtol = Pop<double>(options, "rtol");
  o.atol = Pop<double>(options, "atol");
  o.component_rtol = Pop<std::vector<double>>(options, "component_rtol");
  o.component_atol = Pop<std::vector<double>>(options, "component_atol");
  o.initial_step = Pop<double>(options, "initial_step");
  o.min_step = Pop<double>(options, "min_step");
  o.max_step = Pop<double>(options, "max_step");
  o.max_steps = Pop<std::size_t>(options, "max_steps");
  if (!options.empty())
    throw py::type_error("unknown solver option '" +
                         std::string(py::str(options.begin()->first)) + "'");
  return o;
}

py::array ValuesAtTimes(const py::array_t<double, py::array::forcecast>& times, py::ssize_t d,
                        const std::function<Eigen::VectorXd(double)>& value) {
  const py::ssize_t n = times.size();
  py::array_t<double> out = times.ndim() == 0 ? py::array_t<double>(d) : py::array_t<double>({d, n});
  double* data = out.mutable_data();
  for (py::ssize_t k = 0; k < n; ++k) {
    const Eigen::VectorXd v = value(times.data()[k]);
    for (py::ssize_t i = 0; i < d; ++i) data[i * n + k] = v(i);
  }
  return out;
}

namespace {
template <typename AnyProblem>
py::tuple SolveAndDropCallbacks(AnyProblem problem, SolverOptions options,
                                std::unique_ptr<CallbackErrors> errors) {
  auto result = std::make_unique<PySolution>();
  {
    py::gil_scoped_release release;
    result->solution = Solve(problem, options);
  }
  // The callbacks hold Python objects: drop them with the GIL held, before returning.
  problem = AnyProblem();
  options = SolverOptions();
  py::object exception = errors->exception;
  return py::make_tuple(py::cast(std::move(result)), exception);
}
}  // namespace

py::tuple SolveReleasingGil(Problem problem, SolverOptions options,
                            std::unique_ptr<CallbackErrors> errors) {
  return SolveAndDropCallbacks(std::move(problem), std::move(options), std::move(errors));
}

py::tuple SolveReleasingGil(DelayProblem problem, SolverOptions options,
                            std::unique_ptr<CallbackErrors> errors) {
  return SolveAndDropCallbacks(std::move(problem), std::move(options), std::move(errors));
}

namespace {

// The defaults of SolverOptions under the names OptionsFrom reads, so frode.solve's
// signature shows frode's own defaults and cannot drift from them.
py::dict DefaultOptions() {
  const SolverOptions o;
  py::dict d;
  d["scheme"] = ToString(o.scheme);
  d["history"] = ToString(o.history);
  d["nonlinear"] = ToString(o.nonlinear.type);
  d["newton_jacobian"] = ToString(o.nonlinear.jacobian);
  d["mesh_grading"] = o.mesh_grading;
  d["corrector_iterations"] = o.corrector_iterations;
  d["soe_tolerance"] = o.soe_tolerance;
  d["soe_local_window"] = o.soe_local_window;
  d["nonlinear_tolerance"] = o.nonlinear.function_tolerance;
  d["max_iterations"] = o.nonlinear.max_iterations;
  d["memory_limit"] = o.memory_limit_bytes;
  d["max_work"] = o.max_work;
  d["stability_probe"] = o.stability_probe;
  d["output_every"] = o.output_every;
  d["rtol"] = o.rtol;
  d["atol"] = o.atol;
  d["initial_step"] = o.initial_step;
  d["min_step"] = o.min_step;
  d["max_step"] = o.max_step;
  d["max_steps"] = o.max_steps;
  return d;
}

// The solve of frode.solve: returns (Solution, the kept callback exception or None).
py::tuple SolveWithPython(py::function f, bool f_writes_out, const Eigen::VectorXd& alpha,
                          const Eigen::VectorXd& y0, std::optional<Eigen::VectorXd> dy0,
                          double t0, double T, py::dict options, std::optional<py::function> jac,
                          bool jac_writes_out, std::optional<std::vector<int>> pattern_rows,
                          std::optional<std::vector<int>> pattern_cols,
                          std::optional<py::function> observer) {
  const int d = static_cast<int>(alpha.size());
  auto errors = std::make_unique<CallbackErrors>();
  Problem problem = Problem::System(alpha, y0, PythonRhs(f, f_writes_out, d, errors.get()), t0, T,
                                    dy0.value_or(Eigen::VectorXd()));
  problem.name = "python";
  if (jac) problem.dense_jacobian = PythonDenseJacobian(*jac, jac_writes_out, d, errors.get());
  if (pattern_rows && pattern_cols) {
    std::vector<Eigen::Triplet<double>> entries;
    for (std::size_t k = 0; k < pattern_rows->size(); ++k) {
      const int i = (*pattern_rows)[k], j = (*pattern_cols)[k];
      if (i < 0 || i >= d || j < 0 || j >= d)
        throw py::value_error("jac_sparsity: entry (" + std::to_string(i) + ", " +
                              std::to_string(j) + ") outside the " + std::to_string(d) + " x " +
                              std::to_string(d) + " matrix");
      entries.emplace_back(i, j, 1.0);
    }
    problem.jacobian_pattern.resize(d, d);
    problem.jacobian_pattern.setFromTriplets(entries.begin(), entries.end());
  }
  SolverOptions o = OptionsFrom(options);
  if (observer) o.observer = PythonObserver(*observer, d, errors.get());

  return SolveReleasingGil(std::move(problem), std::move(o), std::move(errors));
}

py::dict StatsDict(const SolverStats& s) {
  py::dict d;
  d["steps"] = s.steps;
  d["accepted_steps"] = s.accepted_steps;
  d["rejected_steps"] = s.rejected_steps;
  d["rhs_evaluations"] = s.rhs_evaluations;
  d["jacobian_evaluations"] = s.jacobian_evaluations;
  d["newton_iterations"] = s.newton_iterations;
  d["seconds_total"] = s.seconds_total;
  d["seconds_history"] = s.seconds_history;
  d["seconds_rhs"] = s.seconds_rhs;
  return d;
}

py::array ReadOnly(py::array a) {
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

// y(time) at one time (shape (d,)) or at an array of times (shape (d, len)).
py::array ValueAt(const PySolution& s, const py::array_t<double, py::array::forcecast>& times) {
  const Solution& sol = s.solution;
  if (sol.t.empty()) throw py::value_error("at(): the solution has no points (status " +
                                           std::string(ToString(sol.status)) + ")");
  return ValuesAtTimes(times, sol.y.rows(), [&](double t) {
    Eigen::VectorXd v = sol.ValueAt(t);
    if (v.size() != sol.y.rows())
      throw py::value_error("at(): t = " + std::string(py::str(py::float_(t))) +
                            " is outside the solution's [" + std::string(py::str(py::float_(sol.t.front()))) +
                            ", " + std::string(py::str(py::float_(sol.t.back()))) + "]");
    return v;
  });
}

}  // namespace

void BindSolve(py::module_& m) {
  py::class_<PySolution>(m, "Solution", R"(What frode.solve returns: how the solve ended and the points it kept.

t, y        times (n+1,) and values (d, n+1), column k = y(t_k): read-only views of
            frode's buffers (no copy), valid as long as any view or the Solution lives
status      'success', 'invalid_input', 'unavailable', 'insufficient_memory',
            'work_limit_exceeded', 'non_finite_rhs', 'non_finite_solution',
            'nonlinear_solver_failed', 'callback_failed', 'unstable',
            'stopped_by_observer', 'step_size_too_small' (an adaptive solve below its step
            floor or at max_steps), 'internal_error' (docs/library.md, "Errors and statuses")
success     True only for 'success'; message: the cause with the step and t
failed_step, failed_time   where a step failed (None otherwise)
warnings    doubts about a successful result (the stability probe's findings)
stats       steps, accepted_steps, rejected_steps (adaptive solves; 0 otherwise),
            rhs_evaluations, jacobian_evaluations, newton_iterations,
            seconds_total, seconds_history, seconds_rhs
history     the history strategy that ran; at(t): interpolated y(t)
On a failure t and y hold every step completed before it.)")
      .def_property_readonly(
          "t",
          [](py::object self) {
            const Solution& s = self.cast<PySolution&>().solution;
            return ReadOnly(py::array_t<double>(static_cast<py::ssize_t>(s.t.size()), s.t.data(), self));
          },
          "Times t_0..t_n of the kept points, shape (n+1,): a read-only view, no copy.")
      .def_property_readonly(
          "y",
          [](py::object self) {
            const Solution& s = self.cast<PySolution&>().solution;
            const py::ssize_t d = s.y.rows(), n = s.y.cols();
            return ReadOnly(py::array_t<double>(
                {d, n}, {static_cast<py::ssize_t>(sizeof(double)), static_cast<py::ssize_t>(sizeof(double) * d)},
                s.y.data(), self));
          },
          "Values, shape (d, n+1), column k is y(t_k) (scipy's solve_ivp layout): a read-only "
          "view of frode's column-major buffer, no copy.")
      .def_property_readonly("status", [](const PySolution& s) { return ToString(s.solution.status); },
                             "How the solve ended: 'success', 'non_finite_rhs', ... (docs/library.md).")
      .def_property_readonly("status_description",
                             [](const PySolution& s) { return Describe(s.solution.status); })
      .def_property_readonly("success", [](const PySolution& s) { return s.solution.IsUsable(); },
                             "True only for status 'success'.")
      .def_property_readonly("message", [](const PySolution& s) { return s.solution.message; })
      .def_property_readonly("warnings", [](const PySolution& s) { return s.solution.warnings; })
      .def_property_readonly(
          "failed_step",
          [](const PySolution& s) -> py::object {
            if (s.solution.IsUsable() || s.solution.t.empty()) return py::none();
            return py::int_(s.solution.failed_step);
          },
          "The step n that failed (None for success and for refusals before the first step).")
      .def_property_readonly(
          "failed_time",
          [](const PySolution& s) -> py::object {
            if (s.solution.IsUsable() || s.solution.t.empty()) return py::none();
            return py::float_(s.solution.failed_time);
          })
      .def_property_readonly("stats", [](const PySolution& s) { return StatsDict(s.solution.stats); })
      .def_property_readonly("history", [](const PySolution& s) { return ToString(s.solution.history); },
                             "The history strategy that ran (what 'auto' resolved to).")
      .def_property_readonly("num_points", [](const PySolution& s) { return s.solution.num_points(); })
      .def("at", &ValueAt, py::arg("t"),
           "y at time(s) t by 4-point Lagrange interpolation of the kept points: shape (d,) for "
           "a scalar t, (d, len(t)) for an array; ValueError outside [t[0], t[-1]].")
      .def("brief_report", [](const PySolution& s) { return s.solution.BriefReport(); })
      .def("__repr__", [](const PySolution& s) {
        return "<frode.Solution " + s.solution.BriefReport() + ">";
      });

  m.def("_solve", &SolveWithPython, py::arg("f"), py::arg("f_writes_out"), py::arg("alpha"),
        py::arg("y0"), py::arg("dy0"), py::arg("t0"), py::arg("T"), py::arg("options"),
        py::arg("jac"), py::arg("jac_writes_out"), py::arg("pattern_rows"),
        py::arg("pattern_cols"), py::arg("observer"));
  m.attr("_solver_defaults") = DefaultOptions();
  py::list schemes;
  for (const std::string& name : SchemeNames())
    if (IsAvailable(*SchemeTypeFromString(name))) schemes.append(name);
  m.attr("schemes") = py::tuple(schemes);
  py::list histories;
  for (const std::string& name : HistoryNames())
    if (IsAvailable(*HistoryTypeFromString(name))) histories.append(name);
  histories.append("auto");
  m.attr("histories") = py::tuple(histories);
}

}  // namespace frode::python
