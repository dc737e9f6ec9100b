#include "frode/problems/problem_file.h"

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "frode/models/yaml_field_reader.h"
#include "frode/problems/internal/expression.h"
#include "frode/problems/internal/tape.h"
#include "frode/problems/internal/problem_builder.h"
#include "frode/solvers/solve.h"

namespace frode {

const char* ToString(ProblemFileJacobian jacobian) {
  switch (jacobian) {
    case ProblemFileJacobian::kAuto: return "auto";
    case ProblemFileJacobian::kDense: return "dense";
    case ProblemFileJacobian::kSparse: return "sparse";
    case ProblemFileJacobian::kNone: return "none";
  }
  return "unknown";
}

std::optional<ProblemFileJacobian> ProblemFileJacobianFromString(const std::string& name) {
  for (auto j : {ProblemFileJacobian::kAuto, ProblemFileJacobian::kDense,
                 ProblemFileJacobian::kSparse, ProblemFileJacobian::kNone})
    if (name == ToString(j)) return j;
  return std::nullopt;
}

namespace {

using problems::Expression;
using problems::ExpressionError;
using problems::SymbolTable;

// Reads the YAML tree of one problem file (the schema of docs/problem-files.md) into the
// parsed expressions of a problems::ProblemSpec; the first error wins and names the file,
// the line, the key path and, inside an expression, the column.
class ProblemFileReader {
 public:
  ProblemFileReader(std::string source, const ProblemFileOptions& options)
      : source_(std::move(source)), options_(options) {}

  bool Read(const YAML::Node& root, problems::ProblemSpec* spec, ProblemFile* out);
  const std::string& error() const { return error_; }

 private:
  bool Fail(const YAML::Node& node, const std::string& path, const std::string& message,
            int column = 0) {
    if (!error_.empty()) return false;
    std::ostringstream s;
    s << source_ << ": ";
    if (node && !node.Mark().is_null()) s << "line " << node.Mark().line + 1 << ": ";
    s << path;
    if (column > 0) s << ", column " << column;
    s << ": " << message;
    error_ = s.str();
    return false;
  }
  bool CheckReader() {
    if (reader_.ok()) return true;
    if (error_.empty()) error_ = source_ + ": " + reader_.error();
    return false;
  }
  std::optional<Expression> Parse(const YAML::Node& node, const std::string& path, bool allow_t,
                                  bool allow_states,
                                  const std::string& t_alone = "an exact solution");
  std::optional<double> Constant(const YAML::Node& node, const std::string& path);

  bool ReadParameters(const YAML::Node& node, ProblemFile* out);
  bool DeclareStates(const YAML::Node& states);
  bool ReadState(const YAML::Node& node, int i, problems::ProblemSpec* spec);
  bool ReadOrders(const YAML::Node& node, const std::string& path, problems::StateSpec* state);
  bool ReadInitialValues(const YAML::Node& node, const std::string& path,
                         problems::StateSpec* state);
  bool ReadExact(const YAML::Node& root, problems::ProblemSpec* spec);
  bool ReadTime(const YAML::Node& node, problems::ProblemSpec* spec);
  bool ReadDefaults(const YAML::Node& node, ProblemFile* out);
  bool ReadRegularity(const YAML::Node& node, ProblemFile* out);
  bool ReadJacobian(const YAML::Node& node, problems::ProblemSpec* spec);

  std::string source_;
  const ProblemFileOptions& options_;
  std::string error_;
  YamlFieldReader reader_;

 public:
  SymbolTable symbols;
};

std::optional<Expression> ProblemFileReader::Parse(const YAML::Node& node,
                                                   const std::string& path, bool allow_t,
                                                   bool allow_states, const std::string& t_alone) {
  if (!node.IsScalar()) {
    Fail(node, path, "expected an expression, got " + YamlFieldReader::Show(node));
    return std::nullopt;
  }
  ExpressionError e;
  auto parsed = symbols.Parse(node.Scalar(), allow_t, allow_states, &e, t_alone);
  if (!parsed) Fail(node, path, e.message + " in '" + node.Scalar() + "'", e.column);
  return parsed;
}

std::optional<double> ProblemFileReader::Constant(const YAML::Node& node, const std::string& path) {
  const auto e = Parse(node, path, false, false);
  if (!e) return std::nullopt;
  ExpressionError why;
  const auto value = symbols.EvaluateConstant(*e, &why);
  if (!value) {
    Fail(node, path, why.message);
    return std::nullopt;
  }
  if (!std::isfinite(*value)) {
    Fail(node, path, "'" + node.Scalar() + "' is not finite");
    return std::nullopt;
  }
  return value;
}

bool ProblemFileReader::ReadParameters(const YAML::Node& node, ProblemFile* out) {
  if (node) {
    if (!node.IsMap()) return Fail(node, "parameters", "expected a mapping name: value");
    for (const auto& kv : node) {
      const std::string name = kv.first.Scalar();
      const std::string path = "parameters." + name;
      // Each value may use the parameters above it; an override replaces the value before
      // later parameters read it.
      auto value = Constant(kv.second, path);
      if (!value) return false;
      for (const auto& [n, v] : options_.parameters)
        if (n == name) value = v;
      std::string why;
      if (!symbols.AddParameter(name, *value, &why)) return Fail(kv.first, path, why);
      out->parameters.emplace_back(name, *value);
    }
  }
  for (const auto& [name, value] : options_.parameters) {
    if (symbols.HasParameter(name)) continue;
    std::string declared;
    for (const auto& p : out->parameters) declared += (declared.empty() ? "" : ", ") + p.first;
    error_ = source_ + ": parameter override '" + name + "': the file declares no such parameter (" +
             (declared.empty() ? "it declares none" : "declared: " + declared) + ")";
    return false;
  }
  return true;
}

bool ProblemFileReader::DeclareStates(const YAML::Node& states) {
  if (!states) return Fail(states, "states", "missing: a problem file needs a list of states");
  if (!states.IsSequence() || states.size() == 0)
    return Fail(states, "states", "expected a non-empty list of states");
  for (std::size_t i = 0; i < states.size(); ++i) {
    const std::string path = "states[" + std::to_string(i) + "]";
    if (!reader_.Map(states[i], path, {"name", "order", "lhs", "initial", "rhs", "exact", "history"}))
      return CheckReader();
    const auto name = reader_.String(states[i], path, "name");
    if (!CheckReader()) return false;
    if (!name) return Fail(states[i], path + ".name", "missing: every state needs a name");
    std::string why;
    if (!symbols.AddState(*name, &why)) return Fail(states[i]["name"], path + ".name", why);
  }
  return true;
}

bool ProblemFileReader::ReadOrders(const YAML::Node& node, const std::string& path,
                                   problems::StateSpec* state) {
  const YAML::Node order = node["order"], lhs = node["lhs"];
  if (order && lhs)
    return Fail(node, path, "give either order (D^order y = rhs) or lhs (a multi-term "
                            "equation), not both");
  if (!order && !lhs) return Fail(node, path + ".order", "missing: the Caputo order of the state");
  if (order) {
    const auto a = Constant(order, path + ".order");
    if (!a) return false;
    state->orders = {*a};
    state->coefficients = {1.0};
  } else {
    if (!lhs.IsSequence() || lhs.size() == 0)
      return Fail(lhs, path + ".lhs", "expected a list of {coefficient, order} terms");
    std::vector<std::pair<double, double>> terms;  // (order, coefficient)
    for (std::size_t k = 0; k < lhs.size(); ++k) {
      const std::string p = path + ".lhs[" + std::to_string(k) + "]";
      if (!reader_.Map(lhs[k], p, {"coefficient", "order"})) return CheckReader();
      if (!lhs[k]["order"]) return Fail(lhs[k], p + ".order", "missing");
      const auto o = Constant(lhs[k]["order"], p + ".order");
      if (!o) return false;
      const auto c = lhs[k]["coefficient"] ? Constant(lhs[k]["coefficient"], p + ".coefficient")
                                           : std::optional<double>(1.0);
      if (!c) return false;
      if (*o < 0.0 || *o > 2.0)
        return Fail(lhs[k]["order"], p + ".order", "must be in [0, 2], got " + std::to_string(*o));
      for (const auto& [other, unused] : terms)
        if (other == *o) return Fail(lhs[k]["order"], p + ".order", "order given twice");
      terms.emplace_back(*o, *c);
    }
    std::sort(terms.begin(), terms.end(), [](auto a, auto b) { return a.first > b.first; });
    for (const auto& [o, c] : terms) state->orders.push_back(o), state->coefficients.push_back(c);
  }
  const double alpha = state->orders[0];
  if (!(alpha > 0.0 && alpha <= 2.0))
    return Fail(order ? order : lhs, path + (order ? ".order" : ".lhs"),
                "the (highest) order must be in (0, 2], got " + std::to_string(alpha));
  if (state->coefficients[0] == 0.0)
    return Fail(lhs, path + ".lhs", "the coefficient of the highest order must not be 0");
  return true;
}

bool ProblemFileReader::ReadInitialValues(const YAML::Node& node, const std::string& path,
                                          problems::StateSpec* state) {
  const YAML::Node initial = node["initial"];
  const int needed = NumInitialValues(state->orders[0]);
  const std::string expect = needed == 1 ? "one initial value y(t0)"
                                         : "two initial values [y(t0), y'(t0)]";
  char order_text[32];
  std::snprintf(order_text, sizeof order_text, "%g", state->orders[0]);
  if (!initial) return Fail(node, path + ".initial", std::string("missing: order ") + order_text +
                                                         " needs " + expect);
  std::vector<YAML::Node> items;
  if (initial.IsSequence()) {
    for (std::size_t k = 0; k < initial.size(); ++k) items.push_back(initial[k]);
  } else {
    items.push_back(initial);
  }
  if (static_cast<int>(items.size()) != needed)
    return Fail(initial, path + ".initial",
                "got " + std::to_string(items.size()) + " value(s); order " + order_text +
                    " needs " + expect + " (ceil(order) values)");
  for (std::size_t k = 0; k < items.size(); ++k) {
    const auto v = Constant(items[k], path + ".initial" +
                                          (initial.IsSequence() ? "[" + std::to_string(k) + "]" : ""));
    if (!v) return false;
    state->initial.push_back(*v);
  }
  return true;
}

bool ProblemFileReader::ReadState(const YAML::Node& node, int i, problems::ProblemSpec* spec) {
  const std::string path = "states[" + std::to_string(i) + "]";
  problems::StateSpec state;
  if (!ReadOrders(node, path, &state) || !ReadInitialValues(node, path, &state)) return false;
  if (!node["rhs"]) return Fail(node, path + ".rhs", "missing: the right-hand side f_i(t, y)");
  auto rhs = Parse(node["rhs"], path + ".rhs", true, true);
  if (!rhs) return false;
  ExpressionError lag_error;
  if (!symbols.ResolveLags(&*rhs, node["rhs"].Scalar(), &spec->lags, &lag_error))
    return Fail(node["rhs"], path + ".rhs",
                lag_error.message + " in '" + node["rhs"].Scalar() + "'", lag_error.column);
  if (node["history"]) {
    auto history = Parse(node["history"], path + ".history", true, false,
                         "a history phi(t) on [t0 - max lag, t0)");
    if (!history) return false;
    state.history = std::move(*history);
    state.history_text = node["history"].Scalar();
  }
  state.rhs = std::move(*rhs);
  state.rhs_path = path + ".rhs";
  state.rhs_text = node["rhs"].Scalar();
  if (node["exact"]) {
    auto exact = Parse(node["exact"], path + ".exact", true, false);
    if (!exact) return false;
    state.exact = std::move(*exact);
  }
  spec->states.push_back(std::move(state));
  return true;
}

bool ProblemFileReader::ReadExact(const YAML::Node& root, problems::ProblemSpec* spec) {
  const YAML::Node exact = root["exact"];
  const auto given = std::count_if(spec->states.begin(), spec->states.end(),
                                   [](const auto& s) { return s.exact.has_value(); });
  if (exact) {
    if (!exact.IsScalar() || exact.Scalar() != "none")
      return Fail(exact, "exact", "the only top-level value is 'none' (each state's exact "
                                  "solution goes in states[i].exact)");
    if (given > 0)
      return Fail(exact, "exact", "'none', but " + std::to_string(given) +
                                      " state(s) give an exact solution");
    return true;
  }
  if (given > 0 && given < static_cast<long>(spec->states.size())) {
    for (std::size_t i = 0; i < spec->states.size(); ++i)
      if (!spec->states[i].exact)
        return Fail(root["states"][i], "states[" + std::to_string(i) + "].exact",
                    "missing: the other states give an exact solution, so this one must too "
                    "(or write exact: none at the top)");
  }
  return true;
}

bool ProblemFileReader::ReadTime(const YAML::Node& node, problems::ProblemSpec* spec) {
  if (node && !reader_.Map(node, "time", {"t0", "T"})) return CheckReader();
  if (node && node["t0"]) {
    const auto t0 = Constant(node["t0"], "time.t0");
    if (!t0) return false;
    spec->t0 = *t0;
  }
  if (options_.T) {
    spec->T = *options_.T;
  } else if (node && node["T"]) {
    const auto T = Constant(node["T"], "time.T");
    if (!T) return false;
    spec->T = *T;
  } else {
    return Fail(node, "time.T", "missing: the final time");
  }
  if (!(spec->T > spec->t0))
    return Fail(node, "time.T", "must be greater than t0 = " + std::to_string(spec->t0) +
                                    ", got " + std::to_string(spec->T));
  return true;
}

bool ProblemFileReader::ReadDefaults(const YAML::Node& node, ProblemFile* out) {
  if (!node) return true;
  if (!reader_.Map(node, "defaults", {"scheme", "history", "h"})) return CheckReader();
  const auto names = [](const std::vector<std::string>& list) {
    std::string s;
    for (const auto& n : list) s += (s.empty() ? "" : ", ") + n;
    return s;
  };
  if (const auto scheme = reader_.String(node, "defaults", "scheme")) {
    out->defaults.scheme = SchemeTypeFromString(*scheme);
    if (!out->defaults.scheme)
      return Fail(node["scheme"], "defaults.scheme",
                  "unknown scheme '" + *scheme + "' (known: " + names(SchemeNames()) + ")");
  }
  if (const auto history = reader_.String(node, "defaults", "history")) {
    out->defaults.history = HistoryTypeFromString(*history);
    if (!out->defaults.history)
      return Fail(node["history"], "defaults.history",
                  "unknown history '" + *history + "' (known: auto, " + names(HistoryNames()) + ")");
  }
  if (!CheckReader()) return false;
  if (node["h"]) {
    const auto h = Constant(node["h"], "defaults.h");
    if (!h) return false;
    if (!(*h > 0.0)) return Fail(node["h"], "defaults.h", "must be > 0");
    out->defaults.step_size = *h;
  }
  return true;
}

// An exponent counts as smooth when it is a non-negative integer or at least 2: the
// schemes' orders are at most 2, and (t - t0)^e with e >= 2 has the integrable second
// derivative their analysis needs (docs/problem-files.md, "Regularity").
bool SmoothExponent(double e) { return e >= 2.0 || (e >= 0.0 && e == std::floor(e)); }

bool ProblemFileReader::ReadRegularity(const YAML::Node& node, ProblemFile* out) {
  if (!node) return true;
  out->regularity_declared = true;
  if (node.IsScalar()) {
    for (auto r : {Regularity::kSmooth, Regularity::kSingular, Regularity::kSingularSmoothRhs})
      if (node.Scalar() == ToString(r)) return out->regularity = r, true;
    return Fail(node, "regularity",
                "unknown regularity '" + node.Scalar() + "' (known: smooth, singular, "
                "singular-y-smooth-f, or {y: exponent, f: exponent})");
  }
  if (!reader_.Map(node, "regularity", {"y", "f"})) return CheckReader();
  if (!node["y"]) return Fail(node, "regularity.y", "missing: the leading exponent of y - T(t)");
  const auto y = Constant(node["y"], "regularity.y");
  if (!y) return false;
  out->y_exponent = *y;
  if (node["f"]) {
    const auto f = Constant(node["f"], "regularity.f");
    if (!f) return false;
    out->f_exponent = *f;
  }
  if (SmoothExponent(*y))
    out->regularity = Regularity::kSmooth;
  else if (out->f_exponent && SmoothExponent(*out->f_exponent))
    out->regularity = Regularity::kSingularSmoothRhs;
  else
    out->regularity = Regularity::kSingular;
  return true;
}

bool ProblemFileReader::ReadJacobian(const YAML::Node& node, problems::ProblemSpec* spec) {
  if (node) {
    const auto j = node.IsScalar() ? ProblemFileJacobianFromString(node.Scalar()) : std::nullopt;
    if (!j) return Fail(node, "jacobian", "expected auto, dense, sparse or none");
    spec->jacobian = *j;
  }
  if (options_.jacobian) spec->jacobian = *options_.jacobian;
  return true;
}

bool ProblemFileReader::Read(const YAML::Node& root, problems::ProblemSpec* spec,
                             ProblemFile* out) {
  if (!root || !root.IsMap())
    return Fail(root, "(top level)", "expected a mapping with name, parameters, states, time, ...");
  if (!reader_.Map(root, "", {"name", "description", "parameters", "states", "exact", "time",
                              "defaults", "jacobian", "regularity"}))
    return CheckReader();
  out->name = reader_.String(root, "", "name").value_or("problem-file");
  out->description = reader_.String(root, "", "description").value_or("");
  if (!CheckReader() || !ReadParameters(root["parameters"], out) ||
      !DeclareStates(root["states"]))
    return false;
  for (std::size_t i = 0; i < root["states"].size(); ++i)
    if (!ReadState(root["states"][i], static_cast<int>(i), spec)) return false;
  for (std::size_t i = 0; i < spec->states.size() && spec->lags.empty(); ++i)
    if (spec->states[i].history)
      out->warnings.push_back("states[" + std::to_string(i) + "].history is not used: no rhs "
                              "has a lagged state x(t - tau)");
  return ReadExact(root, spec) && ReadTime(root["time"], spec) &&
         ReadDefaults(root["defaults"], out) && ReadRegularity(root["regularity"], out) &&
         ReadJacobian(root["jacobian"], spec);
}

// GiNaC keeps global state (its function registry, hash caches): one load at a time.
std::mutex& GinacMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

std::optional<ProblemFile> ParseProblemFile(const std::string& yaml_text,
                                            const std::string& source_name,
                                            const ProblemFileOptions& options,
                                            std::string* error) {
  std::string scratch;
  if (!error) error = &scratch;
  try {
    const std::optional<YAML::Node> root = LoadSingleYamlDocument(yaml_text, source_name, error);
    if (!root) return std::nullopt;
    std::lock_guard<std::mutex> lock(GinacMutex());
    ProblemFile file;
    file.source = source_name;
    ProblemFileReader reader(source_name, options);
    problems::ProblemSpec spec;
    if (!reader.Read(*root, &spec, &file)) {
      *error = reader.error();
      return std::nullopt;
    }
    if (!problems::BuildProblem(reader.symbols, spec, &file, error)) {
      *error = source_name + ": " + *error;
      return std::nullopt;
    }
    return file;
  } catch (const std::exception& e) {
    *error = source_name + ": " + e.what();
  } catch (...) {
    *error = source_name + ": unknown error while loading the problem file";
  }
  return std::nullopt;
}

std::optional<ProblemFile> LoadProblemFile(const std::string& path,
                                           const ProblemFileOptions& options,
                                           std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = path + ": cannot be read (" + std::strerror(errno) + ")";
    return std::nullopt;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseProblemFile(text.str(), path, options, error);
}

}  // namespace frode
