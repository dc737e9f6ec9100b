// frode verify: convergence-order studies of schemes on catalog problems with exact
// solutions (h = 2^-k), the declared order beside the observed one, and cross-checks
// between schemes and history strategies; with --adaptive, tolerance studies of adaptive
// solves instead (error against rtol, work against error). The logic is in
// verification/verify_run.h, verification/cross_check.h and verification/tolerance_study.h;
// this file parses, prints and writes. docs/verification.md, docs/adaptive.md.
#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "frode/cli/atomic_file.h"
#include "frode/cli/command.h"
#include "frode/cli/common.h"
#include "frode/cli/plot.h"
#include "frode/cli/problem_file_command.h"
#include "frode/cli/progress.h"
#include "frode/solvers/scheme.h"
#include "frode/solvers/solve.h"
#include "frode/verification/cross_check.h"
#include "frode/verification/problem_catalog.h"
#include "frode/verification/tolerance_study.h"
#include "frode/verification/verify_run.h"

namespace frode::cli {
namespace {

const char* const kCmd = "verify";

struct VerifyArgs {
  std::string problem = "relaxation";
  std::string scheme = "abm";
  std::string history = "direct";
  bool history_given = false;
  std::string alpha = "0.5";
  bool alpha_given = false;
  double lambda = -1.0;
  std::optional<double> dy0;
  int nx = 100;
  int kmin = 4;
  int kmax = 10;
  double T = 1.0;
  std::string out_dir;
  bool out_given = false;  // --out '' is refused, not taken as "no files"
  bool json = false;
  bool quiet = false;
  bool cross_check = false;
  int fit_rows = 4;
  double tolerance = 0.1;
  bool fail_on_mismatch = false;
  std::string nonlinear = "newton";
  std::string jacobian = "auto";
  std::string rational = "oustaloup";
  std::string rational_band = "1e-3,1e3";
  int rational_order = 0;
  ProblemFileArgs file;  // --problem-file, --param
  // --adaptive: a tolerance study over --rtol (docs/adaptive.md, "Tolerance study").
  bool adaptive = false;
  std::string rtol = "1e-4,1e-5,1e-6,1e-7,1e-8,1e-9,1e-10";
  std::string atol;  // empty: atol = rtol on each row
  double ratio_limit = 10.0;
  std::string h_study_flag;      // the first h-study flag given (refused with --adaptive)
  std::string tolerance_flag;    // the first tolerance-study flag given (needs --adaptive)
};

std::string Join(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::string FormatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string AlphaLabel(const std::vector<double>& alpha) {
  std::vector<std::string> parts;
  for (double a : alpha) parts.push_back(FormatNumber(a));
  return Join(parts, "/");
}

// "0.5,1.5" -> {{0.5}, {1.5}}; "0.3/0.7,0.5/0.9" -> {{0.3, 0.7}, {0.5, 0.9}} (multi-order).
std::optional<std::vector<std::vector<double>>> ParseAlphaList(const std::string& text,
                                                               std::string* error) {
  std::vector<std::vector<double>> out;
  std::stringstream in(text);
  std::string entry;
  while (std::getline(in, entry, ',')) {
    std::vector<double> orders;
    std::stringstream parts(entry);
    std::string item;
    while (std::getline(parts, item, '/')) {
      const auto v = ParseNumber(item);
      if (!v) {
        *error = "'" + item + "' is not a number";
        return std::nullopt;
      }
      orders.push_back(*v);
    }
    if (orders.empty()) {
      *error = "empty entry in '" + text + "'";
      return std::nullopt;
    }
    out.push_back(orders);
  }
  if (out.empty()) {
    *error = "empty list";
    return std::nullopt;
  }
  return out;
}

// Splits "a,b" into names; "all" expands to every available name.
std::vector<std::string> SplitNames(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

nlohmann::json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json AlphaJson(const std::vector<double>& alpha) {
  return alpha.size() == 1 ? nlohmann::json(alpha[0]) : nlohmann::json(alpha);
}

// log2 of h as a k label: h = 2^-k exactly on the study's meshes when T is a power of two.
std::string HLabel(double h) {
  const double k = -std::log2(h);
  if (std::abs(k - std::round(k)) < 1e-9) return "2^-" + std::to_string(static_cast<int>(std::round(k)));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", h);
  return buf;
}

struct Case {
  std::vector<double> alpha;
  CatalogProblem problem;
};

// The keys every verify.json starts with; `study` is "order" (the h study) or "tolerance".
nlohmann::json ReportHeader(const VerifyArgs& a, const CatalogProblem& problem, const char* study) {
  nlohmann::json j;
  j["problem"] = a.problem;
  j["study"] = study;
  j["description"] = problem.description;
  j["regularity"] = ToString(problem.regularity);
  if (a.file.loaded) AddProblemFileJson(*a.file.loaded, &j);
  j["T"] = a.T;
  return j;
}

struct RunRecord {
  VerifyRun run;
  std::vector<double> order_max;  // observed order of the max-over-grid error
  std::vector<int> ks;
};

nlohmann::json RunJson(const RunRecord& r, const std::vector<double>& alpha) {
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < r.run.study.rows.size(); ++i) {
    const ConvergenceRow& row = r.run.study.rows[i];
    nlohmann::json j = {{"k", r.ks[i]},
                        {"h", row.h},
                        {"steps", row.steps},
                        {"error", NumberOrNull(row.error_final)},
                        {"error_final", NumberOrNull(row.error_final)},
                        {"error_max", NumberOrNull(row.error_max)},
                        {"order", i == 0 || row.order == 0.0 ? nlohmann::json(nullptr) : nlohmann::json(row.order)},
                        {"order_max", i == 0 || r.order_max[i] == 0.0 ? nlohmann::json(nullptr) : nlohmann::json(r.order_max[i])},
                        {"seconds", row.seconds},
                        {"status", ToString(row.status)}};
    if (!row.message.empty()) j["message"] = row.message;
    rows.push_back(j);
  }
  nlohmann::json j = {{"scheme", r.run.scheme},
                      {"history", r.run.history},
                      {"alpha", AlphaJson(alpha)},
                      {"rows", rows},
                      {"fitted_order", NumberOrNull(r.run.fitted_order)},
                      {"fitted_order_all_rows", NumberOrNull(r.run.study.fitted_order)},
                      {"expected_order", r.run.expected_order},
                      {"verdict", ToString(r.run.verdict)}};
  if (r.run.fit_first >= 0)
    j["fit_range"] = {{"h_max", r.run.study.rows[r.run.fit_first].h},
                      {"h_min", r.run.study.rows[r.run.fit_last].h},
                      {"rows", r.run.fit_last - r.run.fit_first + 1}};
  return j;
}

nlohmann::json CrossCheckJson(const CrossCheckReport& report, const std::vector<double>& alpha) {
  nlohmann::json entries = nlohmann::json::array();
  for (const CrossCheckEntry& e : report.entries) {
    nlohmann::json j = {{"scheme", e.scheme},
                        {"history", e.history},
                        {"status", ToString(e.status)},
                        {"h", e.h},
                        {"order", e.order},
                        {"error_estimate", e.error_estimate},
                        {"error_final", e.error_final},
                        {"error_max", e.error_max},
                        {"seconds", e.seconds}};
    if (!e.message.empty()) j["message"] = e.message;
    entries.push_back(j);
  }
  nlohmann::json pairs = nlohmann::json::array();
  for (const CrossCheckPair& p : report.pairs)
    pairs.push_back({{"a", report.entries[p.a].scheme + "/" + report.entries[p.a].history},
                     {"b", report.entries[p.b].scheme + "/" + report.entries[p.b].history},
                     {"kind", p.same_scheme ? "history" : "scheme"},
                     {"difference_final", p.difference_final},
                     {"difference_max", p.difference_max},
                     {"bound", p.bound},
                     {"agrees", p.agrees}});
  nlohmann::json j = {{"alpha", AlphaJson(alpha)}, {"k", report.k},         {"h", report.h},
                      {"entries", entries},        {"pairs", pairs},        {"skipped", report.skipped},
                      {"all_agree", report.all_agree()}};
  const RationalComparison& r = report.rational;
  if (r.ran) {
    nlohmann::json differences = nlohmann::json::object();
    for (std::size_t i = 0; i < report.entries.size(); ++i)
      differences[report.entries[i].scheme + "/" + report.entries[i].history] = NumberOrNull(r.difference_final[i]);
    nlohmann::json rj = {{"method", r.method},
                         {"order", r.order},
                         {"band", {r.omega_low, r.omega_high}},
                         {"status", ToString(r.result.status)},
                         {"frequency_error", r.result.frequency_error},
                         {"frequency_error_middle", r.result.frequency_error_middle},
                         {"error_final", r.result.error_final},
                         {"error_max", r.result.error_max},
                         {"cvode_steps", r.result.cvode_steps},
                         {"ode_dimension", r.result.ode_dimension},
                         {"seconds", r.result.seconds},
                         {"difference_final", differences},
                         {"largest_difference_final", r.largest_with >= 0 ? nlohmann::json(r.largest_difference_final) : nlohmann::json(nullptr)}};
    if (r.largest_with >= 0)
      rj["largest_difference_with"] = report.entries[r.largest_with].scheme + "/" + report.entries[r.largest_with].history;
    if (!r.result.message.empty()) rj["message"] = r.result.message;
    j["rational"] = rj;
  }
  return j;
}

bool WriteRowsCsv(const std::string& path, const std::string& problem,
                  const std::vector<RunRecord>& runs, const std::vector<std::vector<double>>& alphas,
                  std::string* error) {
  return WriteFileAtomically(path, [&](std::FILE* out) {
    std::fprintf(out,
                 "problem,scheme,history,alpha,k,h,steps,error_final,error_max,order,order_max,seconds,"
                 "status,expected_order,fitted_order,verdict\n");
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const RunRecord& rec = runs[r];
      for (std::size_t i = 0; i < rec.run.study.rows.size(); ++i) {
        const ConvergenceRow& row = rec.run.study.rows[i];
        std::fprintf(out, "%s,%s,%s,%s,%d,%.17g,%zu,%.17g,%.17g,%.6g,%.6g,%.6g,%s,%.6g,%.6g,%s\n",
                     problem.c_str(), rec.run.scheme.c_str(), rec.run.history.c_str(),
                     AlphaLabel(alphas[r]).c_str(), rec.ks[i], row.h, row.steps, row.error_final,
                     row.error_max, row.order, rec.order_max[i], row.seconds, ToString(row.status),
                     rec.run.expected_order, rec.run.fitted_order, ToString(rec.run.verdict));
      }
    }
  }, error);
}

std::string RunFileStem(const RunRecord& r, const std::vector<double>& alpha) {
  std::string stem = r.run.scheme + "-" + r.run.history + "-alpha" + AlphaLabel(alpha);
  for (char& c : stem)
    if (c == '/') c = '_';
  return stem;
}

// Rows whose error at T exceeds this are diverged (an explicit scheme out of its stability
// region, exact solutions here are O(1)); they stay in verify.csv/json but not in the plot,
// whose scale they would flatten.
constexpr double kPlotDivergedError = 1e3;

// One CSV per run (h, error_final, error_max), read by the gnuplot script.
bool WriteRunCsv(const std::string& path, const RunRecord& r, std::string* error) {
  return WriteFileAtomically(path, [&](std::FILE* out) {
    std::fprintf(out, "h,error_final,error_max\n");
    for (const ConvergenceRow& row : r.run.study.rows)
      if (IsUsable(row.status) && row.error_final > 0 && row.error_final < kPlotDivergedError)
        std::fprintf(out, "%.17g,%.17g,%.17g\n", row.h, row.error_final, row.error_max);
  }, error);
}

// Error at T against h, one line per (scheme, history), with dashed reference slopes for
// each distinct expected order, drawn through the finest point of the first run with it.
void WritePlot(const std::string& dir, const std::string& label, const CatalogProblem& problem,
               const std::vector<const RunRecord*>& runs, const std::vector<double>& alpha,
               std::vector<std::string>* output_errors) {
  std::string error;
  PlotSpec spec;
  spec.output_png = dir + "/error-alpha" + label + ".png";
  spec.title = problem.description;
  spec.x_label = "h";
  spec.y_label = "error at T";
  spec.log_x = spec.log_y = true;
  spec.extra_commands.push_back("set key bottom right inside box");
  std::set<double> slopes_done;
  std::vector<std::string> left_out;  // runs without a usable row: named in the title
  bool any = false;
  for (const RunRecord* r : runs) {
    const std::string csv = dir + "/runs/" + RunFileStem(*r, alpha) + ".csv";
    const auto& rows = r->run.study.rows;
    int finest = -1;
    int diverged = 0;
    for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
      if (IsUsable(rows[i].status) && rows[i].error_final > 0 && rows[i].error_final < kPlotDivergedError)
        finest = i;
      diverged += !IsUsable(rows[i].status) || !(rows[i].error_final < kPlotDivergedError);
    }
    if (finest < 0) {
      left_out.push_back(r->run.scheme);
      continue;
    }
    any = true;
    char fitted[32] = "-";
    if (std::isfinite(r->run.fitted_order)) std::snprintf(fitted, sizeof fitted, "%.2f", r->run.fitted_order);
    const std::string title = r->run.scheme + (runs.size() > 1 && r->run.history != "direct"
                                                   ? " (" + r->run.history + ")"
                                                   : "") +
                              ", fitted " + fitted +
                              (diverged > 0 ? " (" + std::to_string(diverged) + " failed/diverged h left out)" : "");
    spec.series.push_back({csv, "h", "error_final", title, "linespoints", "lw 2 pt 7 ps 0.8"});
    const double p = r->run.expected_order;
    if (slopes_done.insert(std::round(p * 1000) / 1000).second) {
      char term[256];
      // Half a decade below the run's finest point, so the guide does not hide the data.
      std::snprintf(term, sizeof term,
                    "(%.6g*(x/%.6g)**%.6g) with lines dashtype %d lw 1.5 lc rgb '#555555' "
                    "title 'slope %.4g (expected)'",
                    0.3 * rows[finest].error_final, rows[finest].h, p,
                    static_cast<int>(slopes_done.size()) + 1, p);
      spec.function_series.push_back(term);
    }
  }
  if (!any) {
    Warn(kCmd, "alpha " + label + ": no successful rows, no plot written");
    return;
  }
  if (!left_out.empty()) spec.title += "   (not drawn, every h failed or diverged: " + Join(left_out) + ")";
  if (!RenderPlot(spec, &error)) output_errors->push_back(error);
}

int RunToleranceVerify(const VerifyArgs& a, const std::vector<Case>& cases,
                       const std::vector<SchemeType>& schemes, bool all_schemes,
                       const std::vector<HistoryType>& histories, bool all_histories,
                       const SolverOptions& solver);

int RunVerify(const VerifyArgs& a) {
  std::string error;
  if (a.adaptive && !a.h_study_flag.empty())
    return Fail(kCmd, a.h_study_flag + " belongs to the h study; --adaptive runs a tolerance study over --rtol "
                "(docs/adaptive.md, \"Tolerance study\")", kExitUsage);
  if (!a.adaptive && !a.tolerance_flag.empty())
    return Fail(kCmd, a.tolerance_flag + " applies to the tolerance study: add --adaptive", kExitUsage);

  // Orders: one entry per run; bagley-torvik has fixed orders (2, 3/2).
  std::vector<std::vector<double>> alphas;
  if (a.file.loaded) {
    alphas.push_back(ProblemFileOrders(*a.file.loaded));
  } else if (a.problem == "bagley-torvik") {
    if (a.alpha_given)
      return Fail(kCmd, "--alpha: problem 'bagley-torvik' has fixed orders 2 and 3/2; drop --alpha",
                  kExitUsage);
    alphas.push_back({2.0, 1.5});
  } else {
    const auto parsed = ParseAlphaList(a.alpha, &error);
    if (!parsed) return Fail(kCmd, "--alpha: " + error, kExitUsage);
    alphas = *parsed;
  }

  VerifyOptions base;
  base.kmin = a.kmin;
  base.kmax = a.kmax;
  base.fit_rows = a.fit_rows;
  base.tolerance = a.tolerance;
  if (!ValidateVerifyOptions(base, &error)) return Fail(kCmd, error, kExitUsage);
  if (a.cross_check && a.kmax < 1)
    return Fail(kCmd, "--cross-check compares on h = 2^-kmax with estimates from 2^-(kmax-1); kmax must be >= 1", kExitUsage);
  const auto nonlinear = NonlinearSolverTypeFromString(a.nonlinear);
  if (!nonlinear) return Fail(kCmd, "--nonlinear: unknown solver '" + a.nonlinear + "' (known: newton, fixed-point, kinsol)", kExitUsage);
  base.solver.nonlinear.type = *nonlinear;
  const auto jacobian = JacobianTypeFromString(a.jacobian);
  if (!jacobian) return Fail(kCmd, "--jacobian: unknown Jacobian '" + a.jacobian + "' (known: auto, dense, sparse, fd)", kExitUsage);
  base.solver.nonlinear.jacobian = *jacobian;
  RationalApproximationOptions rational;
  const bool use_rational = a.rational != "none";
  if (use_rational) {
    if (a.rational == "oustaloup") rational.method = RationalMethod::kOustaloup;
    else if (a.rational == "carlson") rational.method = RationalMethod::kCarlson;
    else return Fail(kCmd, "--rational: unknown method '" + a.rational + "' (known: oustaloup, carlson, none)", kExitUsage);
    const auto band = ParseNumberList(a.rational_band, &error);
    if (!band || band->size() != 2)
      return Fail(kCmd, "--rational-band: expected LOW,HIGH in rad/s, got '" + a.rational_band + "'", kExitUsage);
    rational.omega_low = (*band)[0];
    rational.omega_high = (*band)[1];
    rational.order = a.rational_order;
    if (!rational.IsValid(&error)) return Fail(kCmd, "--rational-band/--rational-order: " + error, kExitUsage);
  }

  // The problems, one per order entry, each validated before anything runs.
  std::vector<Case> cases;
  for (const auto& alpha : alphas) {
    if (a.file.loaded) {
      cases.push_back({alpha, a.file.loaded->ToCatalogProblem()});
      continue;
    }
    ProblemParameters params;
    params.alpha = alpha;
    params.lambda = a.lambda;
    params.T = a.T;
    params.nx = a.nx;
    // y'(0) is an initial value of orders above 1 only: a list mixing orders below and
    // above 1 applies --dy0 to the latter.
    if (a.dy0 && alpha.size() == 1 && alpha[0] > 1.0) params.dy0 = a.dy0;
    if (a.dy0 && a.problem != "relaxation" && a.problem != "stiff")
      return Fail(kCmd, "--dy0 applies to the relaxation and stiff problems only", kExitUsage);
    auto catalog = MakeCatalogProblem(a.problem, params, &error);
    if (!catalog) return Fail(kCmd, error, kExitUsage);
    if (!catalog->problem.IsValid(&error)) return Fail(kCmd, error, kExitUsage);
    cases.push_back({alpha, std::move(*catalog)});
  }

  // Schemes and histories. "all" takes every available scheme that accepts the problem;
  // a scheme named explicitly that cannot solve it is an input error.
  const bool all_schemes = a.scheme == "all";
  std::vector<SchemeType> schemes;
  for (const std::string& name : all_schemes ? SchemeNames() : SplitNames(a.scheme)) {
    if (all_schemes && !IsAvailable(*SchemeTypeFromString(name))) continue;
    const auto type = ParseSchemeName(name, &error);
    if (!type) return Fail(kCmd, "--scheme: " + error, kExitUsage);
    schemes.push_back(*type);
  }
  if (schemes.empty()) return Fail(kCmd, "--scheme: no scheme given", kExitUsage);
  std::vector<HistoryType> histories;
  const bool all_histories = a.history == "all" || (a.cross_check && !a.history_given);
  for (const std::string& name : all_histories ? HistoryNames() : SplitNames(a.history)) {
    if (all_histories && !IsAvailable(*HistoryTypeFromString(name))) continue;
    const auto type = ParseHistoryName(name, &error);
    if (!type) return Fail(kCmd, "--history: " + error, kExitUsage);
    histories.push_back(*type);
  }
  if (histories.empty()) return Fail(kCmd, "--history: no history strategy given", kExitUsage);
  if (a.adaptive)
    return RunToleranceVerify(a, cases, schemes, all_schemes, histories, all_histories, base.solver);
  // The convergence table uses the listed histories (direct only when --cross-check chose
  // all of them by default, so the table is not repeated per strategy).
  std::vector<HistoryType> study_histories = histories;
  if (a.cross_check && !a.history_given) study_histories = {HistoryType::kDirect};

  struct Job {
    int case_index;
    SchemeType scheme;
    HistoryType history;
  };
  std::vector<Job> jobs;
  std::vector<std::string> skipped;
  for (int c = 0; c < static_cast<int>(cases.size()); ++c) {
    for (SchemeType s : schemes) {
      SolverOptions probe = base.solver;
      probe.scheme = s;
      std::string why;
      if (!SchemeAccepts(s, cases[c].problem, probe, &why)) {
        if (!all_schemes)
          return Fail(kCmd, why + " (problem '" + a.problem + "', alpha " + AlphaLabel(cases[c].alpha) + ")",
                      kExitUsage);
        skipped.push_back("alpha " + AlphaLabel(cases[c].alpha) + ": " + why);
        continue;
      }
      for (HistoryType h : study_histories) {
        probe.history = h;
        if (!CombinationAccepted(cases[c].problem, probe, &why)) {
          if (!all_schemes && !all_histories)
            return Fail(kCmd, why + " (problem '" + a.problem + "', alpha " + AlphaLabel(cases[c].alpha) + ")",
                        kExitUsage);
          skipped.push_back("alpha " + AlphaLabel(cases[c].alpha) + ": " + why);
          continue;
        }
        jobs.push_back({c, s, h});
      }
    }
  }
  if (jobs.empty()) return Fail(kCmd, "no scheme accepts problem '" + a.problem + "': " + Join(skipped, "; "), kExitUsage);

  if (a.out_given) {
    if (!CheckOutputDirectory(a.out_dir, &error) || !CheckOutputDirectory(a.out_dir + "/runs", &error))
      return Fail(kCmd, "--out: " + error, kExitUsage);
  }

  // Progress: work counted in steps over all rows of all runs.
  double total_steps = 0.0;
  for (std::size_t j = 0; j < jobs.size(); ++j)
    for (int k = a.kmin; k <= a.kmax; ++k) total_steps += std::ldexp(a.T, k);
  ProgressReporter progress("frode verify", a.quiet || a.json);
  double steps_done = 0.0;

  std::vector<RunRecord> runs;
  std::vector<std::vector<double>> run_alphas;
  const std::string problem_label = cases.front().problem.problem.name;
  // An output that cannot be written fails the run (exit 1) once everything else is
  // written; the intermediate rewrites of verify.csv only warn, the final one counts.
  std::vector<std::string> output_errors;
  auto write_files = [&](bool final_write) {
    if (!a.out_given) return;
    std::string e;
    if (!WriteRowsCsv(a.out_dir + "/verify.csv", a.problem, runs, run_alphas, &e)) {
      if (final_write) output_errors.push_back(e);
      else Warn(kCmd, e);
    }
    if (final_write)
      for (std::size_t r = 0; r < runs.size(); ++r)
        if (!WriteRunCsv(a.out_dir + "/runs/" + RunFileStem(runs[r], run_alphas[r]) + ".csv", runs[r], &e))
          output_errors.push_back(e);
  };

  for (const Job& job : jobs) {
    const Case& c = cases[job.case_index];
    VerifyOptions o = base;
    o.scheme = job.scheme;
    o.history = job.history;
    std::string detail_prefix = std::string(ToString(job.scheme)) + " alpha " + AlphaLabel(c.alpha);
    int current_k = a.kmin;
    o.solver.progress = [&](std::size_t n, std::size_t, double) {
      progress.Update(static_cast<std::size_t>(steps_done + static_cast<double>(n)),
                      static_cast<std::size_t>(total_steps),
                      detail_prefix + " h = 2^-" + std::to_string(current_k));
    };
    RunRecord rec;
    rec.run = RunVerification(c.problem, o, [&](const ConvergenceRow&, int index, int) {
      steps_done += std::ldexp(a.T, a.kmin + index);
      current_k = a.kmin + index + 1;
    });
    for (int k = a.kmin; k <= a.kmax; ++k) rec.ks.push_back(k);
    rec.order_max.assign(rec.run.study.rows.size(), 0.0);
    for (std::size_t i = 1; i < rec.run.study.rows.size(); ++i) {
      const ConvergenceRow &p = rec.run.study.rows[i - 1], &r = rec.run.study.rows[i];
      if (IsUsable(p.status) && IsUsable(r.status) && p.error_max > 0 && r.error_max > 0)
        rec.order_max[i] = std::log2(p.error_max / r.error_max) / std::log2(p.h / r.h);
    }
    runs.push_back(std::move(rec));
    run_alphas.push_back(c.alpha);
    write_files(false);  // the rows done so far survive an interrupted run
  }

  // Cross-checks: one per order entry, over the schemes given and the histories.
  std::vector<CrossCheckReport> checks;
  progress.Finish();
  if (a.cross_check) {
    ProgressReporter check_progress("frode verify --cross-check", a.quiet || a.json);
    for (const Case& c : cases) {
      CrossCheckOptions co;
      co.k = a.kmax;
      co.solver = base.solver;
      co.solver.progress = nullptr;
      co.histories = histories;
      co.rational = use_rational;
      co.rational_options = rational;
      for (SchemeType s : schemes) co.schemes.push_back(s);
      checks.push_back(RunCrossCheck(c.problem, co, [&](const CrossCheckEntry& e, int i, int n) {
        check_progress.Update(static_cast<std::size_t>(i + 1), static_cast<std::size_t>(n),
                              e.scheme + "/" + e.history + " alpha " + AlphaLabel(c.alpha) + " done");
      }));
    }
    check_progress.Finish();
  }
  write_files(true);

  // JSON: the contract of issue 6 plus the fields a reviewer needs.
  nlohmann::json j = ReportHeader(a, cases.front().problem, "order");
  j["kmin"] = a.kmin;
  j["kmax"] = a.kmax;
  j["tolerance"] = a.tolerance;
  j["fit_rows"] = a.fit_rows;
  // Heat: the time error is measured against the semi-discrete exact solution; the space
  // error of the nx-point Laplacian is separate and reported here, not mixed in.
  if (a.problem == "heat") {
    j["space_error"] = nlohmann::json::array();
    for (const Case& c : cases)
      j["space_error"].push_back({{"alpha", AlphaJson(c.alpha)}, {"nx", a.nx},
                                  {"error_at_T", HeatSpaceError(c.alpha[0], a.nx, a.T)}});
  }
  j["runs"] = nlohmann::json::array();
  for (std::size_t r = 0; r < runs.size(); ++r) j["runs"].push_back(RunJson(runs[r], run_alphas[r]));
  if (!skipped.empty()) j["skipped"] = skipped;
  if (a.cross_check) {
    j["cross_check"] = nlohmann::json::array();
    for (std::size_t c = 0; c < checks.size(); ++c) j["cross_check"].push_back(CrossCheckJson(checks[c], cases[c].alpha));
  }

  if (a.out_given) {
    const std::string path = a.out_dir + "/verify.json";
    if (std::string e; !WriteJsonFile(path, j, &e)) output_errors.push_back(e);
    // One plot per order entry, one line per (scheme, history).
    for (std::size_t c = 0; c < cases.size(); ++c) {
      std::vector<const RunRecord*> group;
      for (std::size_t r = 0; r < runs.size(); ++r)
        if (run_alphas[r] == cases[c].alpha) group.push_back(&runs[r]);
      std::string label = AlphaLabel(cases[c].alpha);
      for (char& ch : label)
        if (ch == '/') ch = '_';
      WritePlot(a.out_dir, label, cases[c].problem, group, cases[c].alpha, &output_errors);
    }
  }

  if (a.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("problem   %s (%s solution), T = %g, h = 2^-%d .. 2^-%d\n",
                cases.front().problem.description.c_str(), ToString(cases.front().problem.regularity),
                a.T, a.kmin, a.kmax);
    if (a.file.loaded)
      for (const std::string& note : ProblemFileNotes(*a.file.loaded)) std::printf("note      %s\n", note.c_str());
    for (const std::string& s : skipped) std::printf("skipped   %s\n", s.c_str());
    if (a.problem == "heat")
      for (const Case& c : cases)
        std::printf("space     alpha %s, nx = %d: the semi-discrete solution differs from the PDE's by "
                    "%.3e at T (not in the errors below, which are the time errors)\n",
                    AlphaLabel(c.alpha).c_str(), a.nx, HeatSpaceError(c.alpha[0], a.nx, a.T));
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const RunRecord& rec = runs[r];
      std::printf("\n%s, history %s, alpha %s: expected order %.3g\n", rec.run.scheme.c_str(),
                  rec.run.history.c_str(), AlphaLabel(run_alphas[r]).c_str(), rec.run.expected_order);
      std::printf("   %-6s %10s %11s %6s %11s %6s %8s %9s  %s\n", "h", "= h", "error(T)", "order",
                  "max error", "order", "steps", "seconds", "status");
      for (std::size_t i = 0; i < rec.run.study.rows.size(); ++i) {
        const ConvergenceRow& row = rec.run.study.rows[i];
        const bool in_fit = static_cast<int>(i) >= rec.run.fit_first && static_cast<int>(i) <= rec.run.fit_last;
        char order[16] = "", order_max[16] = "";
        if (i > 0 && row.order != 0.0) std::snprintf(order, sizeof order, "%6.3f", row.order);
        if (i > 0 && rec.order_max[i] != 0.0) std::snprintf(order_max, sizeof order_max, "%6.3f", rec.order_max[i]);
        std::printf(" %s %-6s %10.3e %11.3e %6s %11.3e %6s %8zu %9.3f  %s\n", in_fit ? "*" : " ",
                    HLabel(row.h).c_str(), row.h, row.error_final, order, row.error_max, order_max,
                    row.steps, row.seconds, ToString(row.status));
      }
      if (rec.run.fit_first >= 0)
        std::printf("   fitted order %.3f over the %d rows marked * (all rows: %.3f), expected %.3g: %s\n",
                    rec.run.fitted_order, rec.run.fit_last - rec.run.fit_first + 1,
                    rec.run.study.fitted_order, rec.run.expected_order, ToString(rec.run.verdict));
      else
        std::printf("   no order fitted (fewer than 2 usable rows above the round-off floor): %s\n",
                    ToString(rec.run.verdict));
    }
    std::printf("\nsummary (flag: |fitted - expected| > %g over the last %d usable rows)\n", a.tolerance, a.fit_rows);
    std::printf("  %-20s %-7s %-9s %9s %8s  %-15s %s\n", "scheme", "history", "alpha", "expected",
                "fitted", "fit range", "verdict");
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const RunRecord& rec = runs[r];
      std::string range = "-";
      if (rec.run.fit_first >= 0)
        range = HLabel(rec.run.study.rows[rec.run.fit_first].h) + ".." + HLabel(rec.run.study.rows[rec.run.fit_last].h);
      std::printf("  %-20s %-7s %-9s %9.3g %8.3f  %-15s %s\n", rec.run.scheme.c_str(), rec.run.history.c_str(),
                  AlphaLabel(run_alphas[r]).c_str(), rec.run.expected_order, rec.run.fitted_order,
                  range.c_str(), ToString(rec.run.verdict));
    }
    for (std::size_t c = 0; c < checks.size(); ++c) {
      const CrossCheckReport& rep = checks[c];
      std::printf("\ncross-check, alpha %s, on h = %s (error estimates by Richardson from 2h)\n",
                  AlphaLabel(cases[c].alpha).c_str(), HLabel(rep.h).c_str());
      std::printf("  %-20s %-7s %6s %12s %12s %12s  %s\n", "scheme", "history", "order", "estimate",
                  "error(T)", "max error", "status");
      for (const CrossCheckEntry& e : rep.entries)
        std::printf("  %-20s %-7s %6.3g %12.3e %12.3e %12.3e  %s\n", e.scheme.c_str(), e.history.c_str(),
                    e.order, e.error_estimate, e.error_final, e.error_max, ToString(e.status));
      for (const std::string& s : rep.skipped) std::printf("  skipped: %s\n", s.c_str());
      auto pair_name = [&](const CrossCheckPair& p) {
        return rep.entries[p.a].scheme + "/" + rep.entries[p.a].history + " vs " +
               rep.entries[p.b].scheme + "/" + rep.entries[p.b].history;
      };
      if (rep.largest_difference >= 0) {
        const CrossCheckPair& p = rep.pairs[rep.largest_difference];
        std::printf("  largest difference between schemes at T: %.3e (%s), bound %.3e: %s\n",
                    p.difference_final, pair_name(p).c_str(), p.bound, p.agrees ? "agree" : "DISAGREE");
      }
      double history_max = -1.0;
      const CrossCheckPair* history_pair = nullptr;
      for (const CrossCheckPair& p : rep.pairs)
        if (p.same_scheme && p.difference_max > history_max) {
          history_max = p.difference_max;
          history_pair = &p;
        }
      if (history_pair)
        std::printf("  largest difference between history strategies over the grid: %.3e (%s), bound %.3e: %s\n",
                    history_pair->difference_max, pair_name(*history_pair).c_str(), history_pair->bound,
                    history_pair->agrees ? "agree" : "DISAGREE");
      if (rep.largest_ratio >= 0) {
        const CrossCheckPair& p = rep.pairs[rep.largest_ratio];
        std::printf("  closest to its bound: %s, %.2f of the bound\n", pair_name(p).c_str(),
                    (p.same_scheme ? p.difference_max : p.difference_final) / p.bound);
      }
      const RationalComparison& rc = rep.rational;
      if (rc.ran) {
        std::printf("  rational (%s, band [%g, %g] rad/s, order %d, CVODE BDF): %s",
                    rc.method.c_str(), rc.omega_low, rc.omega_high, rc.order, ToString(rc.result.status));
        if (rc.result.IsUsable()) {
          std::printf(", %ld steps, %.3f s\n", rc.result.cvode_steps, rc.result.seconds);
          std::printf("    approximation error of s^gamma over the band %.3e (middle third %.3e)\n",
                      rc.result.frequency_error, rc.result.frequency_error_middle);
          std::printf("    error against the exact solution: %.3e at T, %.3e max over the grid\n",
                      rc.result.error_final, rc.result.error_max);
          if (rc.largest_with >= 0)
            std::printf("    largest difference from a scheme at T: %.3e (%s/%s)\n", rc.largest_difference_final,
                        rep.entries[rc.largest_with].scheme.c_str(), rep.entries[rc.largest_with].history.c_str());
        } else {
          std::printf(": %s\n", rc.result.message.c_str());
        }
      }
      std::printf("  %zu pairs: %s\n", rep.pairs.size(),
                  rep.all_agree() ? "all agree" : (std::to_string(rep.num_disagreeing()) + " disagree").c_str());
      for (const CrossCheckPair& p : rep.pairs)
        if (!p.agrees)
          std::printf("    DISAGREE %s: %.3e > bound %.3e\n", pair_name(p).c_str(),
                      p.same_scheme ? p.difference_max : p.difference_final, p.bound);
    }
    if (a.out_given) std::printf("\nwrote     %s/verify.csv, verify.json, runs/*.csv, error-alpha*.png\n", a.out_dir.c_str());
  }

  // Failed solves: one warning each (scheme, alpha, h, the solver's message with step and
  // time), then one error line. The rows computed are in the output either way.
  int failed = 0;
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (const ConvergenceRow& row : runs[r].run.study.rows)
      if (!IsUsable(row.status)) {
        ++failed;
        Warn(kCmd, runs[r].run.scheme + " alpha " + AlphaLabel(run_alphas[r]) + " h = " + HLabel(row.h) +
                       ": " + ToString(row.status) + ": " + row.message);
      }
  // Stability-probe warnings: one per run, at its largest warned h (smaller h may be fine).
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (const ConvergenceRow& row : runs[r].run.study.rows)
      if (!row.warning.empty()) {
        Warn(kCmd, runs[r].run.scheme + " alpha " + AlphaLabel(run_alphas[r]) + " h = " +
                       HLabel(row.h) + ": " + row.warning);
        break;
      }
  int disagreeing = 0, failed_checks = 0;
  for (const CrossCheckReport& rep : checks) {
    disagreeing += rep.num_disagreeing();
    for (const CrossCheckEntry& e : rep.entries)
      if (!e.usable()) {
        ++failed_checks;
        Warn(kCmd, "cross-check " + e.scheme + "/" + e.history + ": " + e.message);
      }
  }
  for (std::size_t c = 0; c < checks.size(); ++c) {
    const RationalComparison& rc = checks[c].rational;
    // The rational route is a reference, not a frode solve: its failure is reported, not
    // counted as a failed run (multi-term problems and Carlson with gamma != 1/2 are not
    // implemented there, kUnavailable).
    if (rc.ran && !rc.result.IsUsable())
      Warn(kCmd, "cross-check rational (" + rc.method + ") alpha " + AlphaLabel(cases[c].alpha) + ": " +
                     ToString(rc.result.status) + ": " + rc.result.message);
  }
  for (const std::string& e : output_errors)
    Fail(kCmd, e + (a.json ? "; the report is on stdout" : "; the report above has every row"), kExitFailure);
  int mismatches = 0;
  for (const RunRecord& r : runs) mismatches += r.run.verdict != VerifyVerdict::kAgrees;
  if (failed > 0 || failed_checks > 0 || disagreeing > 0 || (a.fail_on_mismatch && mismatches > 0)) {
    std::ostringstream msg;
    if (failed > 0) msg << failed << " solve(s) failed; ";
    if (failed_checks > 0) msg << failed_checks << " cross-check solve(s) failed; ";
    if (disagreeing > 0) msg << disagreeing << " cross-check pair(s) disagree; ";
    if (a.fail_on_mismatch && mismatches > 0) msg << mismatches << " run(s) flagged; ";
    msg << "the rows computed are "
        << (!a.out_given ? std::string("in the output above") : "in " + a.out_dir);
    return Fail(kCmd, msg.str(), kExitFailure);
  }
  return output_errors.empty() ? kExitSuccess : kExitFailure;
}

// ---- --adaptive: the tolerance study (verification/tolerance_study.h) ----

struct ToleranceRecord {
  ToleranceStudy study;
  std::vector<double> alpha;
};

nlohmann::json ToleranceRunJson(const ToleranceRecord& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (const ToleranceRow& row : r.study.rows) {
    nlohmann::json j = {{"rtol", row.rtol},
                        {"atol", row.atol},
                        {"accepted_steps", row.accepted_steps},
                        {"rejected_steps", row.rejected_steps},
                        {"rhs_evaluations", row.rhs_evaluations},
                        {"h_min", NumberOrNull(row.h_min)},
                        {"h_max", NumberOrNull(row.h_max)},
                        {"error_final", NumberOrNull(row.error_final)},
                        {"error_max", NumberOrNull(row.error_max)},
                        {"ratio", NumberOrNull(row.ratio)},
                        {"slope", row.slope == 0.0 ? nlohmann::json(nullptr) : nlohmann::json(row.slope)},
                        {"within", row.within},
                        {"seconds", row.seconds},
                        {"status", ToString(row.status)}};
    if (!row.message.empty()) j["message"] = row.message;
    rows.push_back(j);
  }
  return {{"scheme", r.study.scheme},
          {"history", r.study.history},
          {"alpha", AlphaJson(r.alpha)},
          {"rows", rows},
          {"slope_final", NumberOrNull(r.study.slope_final)},
          {"slope_max", NumberOrNull(r.study.slope_max)},
          {"ratio_min", NumberOrNull(r.study.ratio_min)},
          {"ratio_max", NumberOrNull(r.study.ratio_max)},
          {"verdict", ToString(r.study.verdict)}};
}

bool WriteToleranceCsv(const std::string& path, const std::string& problem,
                       const std::vector<ToleranceRecord>& runs, std::string* error) {
  return WriteFileAtomically(path, [&](std::FILE* out) {
    std::fprintf(out,
                 "problem,scheme,history,alpha,rtol,atol,accepted_steps,rejected_steps,rhs_evaluations,"
                 "h_min,h_max,error_final,error_max,ratio,slope,seconds,status,within,slope_final,"
                 "slope_max,verdict\n");
    for (const ToleranceRecord& r : runs)
      for (const ToleranceRow& row : r.study.rows)
        std::fprintf(out, "%s,%s,%s,%s,%.17g,%.17g,%zu,%zu,%zu,%.17g,%.17g,%.17g,%.17g,%.6g,%.6g,%.6g,%s,%d,%.6g,%.6g,%s\n",
                     problem.c_str(), r.study.scheme.c_str(), r.study.history.c_str(),
                     AlphaLabel(r.alpha).c_str(), row.rtol, row.atol, row.accepted_steps,
                     row.rejected_steps, row.rhs_evaluations, row.h_min, row.h_max, row.error_final,
                     row.error_max, row.ratio, row.slope, row.seconds, ToString(row.status),
                     row.within ? 1 : 0, r.study.slope_final, r.study.slope_max,
                     ToString(r.study.verdict));
  }, error);
}

std::string ToleranceFileStem(const ToleranceRecord& r) {
  std::string stem = r.study.scheme + "-" + r.study.history + "-adaptive-alpha" + AlphaLabel(r.alpha);
  for (char& c : stem)
    if (c == '/') c = '_';
  return stem;
}

// One CSV per run for gnuplot: the successful rows only.
bool WriteToleranceRunCsv(const std::string& path, const ToleranceRecord& r, std::string* error) {
  return WriteFileAtomically(path, [&](std::FILE* out) {
    std::fprintf(out, "rtol,error_final,error_max,accepted_steps,seconds\n");
    for (const ToleranceRow& row : r.study.rows)
      if (IsUsable(row.status) && row.error_max > 0)
        std::fprintf(out, "%.17g,%.17g,%.17g,%zu,%.17g\n", row.rtol, row.error_final, row.error_max,
                     row.accepted_steps, row.seconds);
  }, error);
}

// tolerance-alpha*.png: error against rtol with the line error = rtol and the band edges;
// work-alpha*.png: the work-precision diagram, error against accepted steps.
void WriteTolerancePlots(const std::string& dir, const std::string& label, const std::string& title,
                         const std::vector<const ToleranceRecord*>& runs, double ratio_limit,
                         std::vector<std::string>* output_errors) {
  PlotSpec tol, work;
  tol.output_png = dir + "/tolerance-alpha" + label + ".png";
  work.output_png = dir + "/work-alpha" + label + ".png";
  tol.title = work.title = title;
  tol.x_label = "rtol";
  tol.y_label = work.y_label = "error (max over the accepted points)";
  work.x_label = "accepted steps";
  tol.log_x = tol.log_y = work.log_x = work.log_y = true;
  tol.extra_commands = {"set logscale x 10", "set format x '10^{%L}'", "set key top left inside box"};
  work.extra_commands.push_back("set key top right inside box");
  for (const ToleranceRecord* r : runs) {
    bool any = false;
    for (const ToleranceRow& row : r->study.rows) any = any || (IsUsable(row.status) && row.error_max > 0);
    if (!any) continue;
    const std::string csv = dir + "/runs/" + ToleranceFileStem(*r) + ".csv";
    char slope[32] = "-";
    if (std::isfinite(r->study.slope_max)) std::snprintf(slope, sizeof slope, "%.2f", r->study.slope_max);
    const std::string name = r->study.scheme + ", slope " + slope;
    tol.series.push_back({csv, "rtol", "error_max", name, "linespoints", "lw 2 pt 7 ps 0.8"});
    tol.series.push_back({csv, "rtol", "error_final", r->study.scheme + " (error at T)", "linespoints",
                          "lw 1 pt 6 ps 0.8 dashtype 3"});
    work.series.push_back({csv, "accepted_steps", "error_max", r->study.scheme, "linespoints",
                           "lw 2 pt 7 ps 0.8"});
  }
  if (tol.series.empty()) {
    Warn(kCmd, "alpha " + label + ": no successful rows, no plots written");
    return;
  }
  char band[160];
  tol.function_series.push_back("x with lines lw 1.5 lc rgb '#333333' title 'error = rtol'");
  std::snprintf(band, sizeof band, "%.6g*x with lines dashtype 2 lc rgb '#888888' title 'x %g, x 1/%g'",
                ratio_limit, ratio_limit, ratio_limit);
  tol.function_series.push_back(band);
  std::snprintf(band, sizeof band, "x/%.6g with lines dashtype 2 lc rgb '#888888' notitle", ratio_limit);
  tol.function_series.push_back(band);
  std::string error;
  if (!RenderPlot(tol, &error)) output_errors->push_back(error);
  if (!RenderPlot(work, &error)) output_errors->push_back(error);
}

void PrintToleranceTable(const VerifyArgs& a, const std::vector<Case>& cases,
                         const std::vector<std::string>& skipped,
                         const std::vector<ToleranceRecord>& runs) {
  std::printf("problem   %s (%s solution), T = %g, adaptive, rtol %s, atol %s\n",
              cases.front().problem.description.c_str(), ToString(cases.front().problem.regularity), a.T,
              a.rtol.c_str(), a.atol.empty() ? "= rtol" : a.atol.c_str());
  for (const std::string& s : skipped) std::printf("skipped   %s\n", s.c_str());
  for (const ToleranceRecord& r : runs) {
    std::printf("\n%s, history %s, alpha %s: tolerance study\n", r.study.scheme.c_str(),
                r.study.history.c_str(), AlphaLabel(r.alpha).c_str());
    std::printf("  %9s %11s %11s %8s %6s %8s %6s %9s %9s %9s  %s\n", "rtol", "error(T)", "max error",
                "err/rtol", "slope", "accepted", "rej", "h min", "h max", "seconds", "status");
    for (const ToleranceRow& row : r.study.rows) {
      char slope[16] = "";
      if (row.slope != 0.0) std::snprintf(slope, sizeof slope, "%6.3f", row.slope);
      std::printf(" %s%9.2e %11.3e %11.3e %8.3g %6s %8zu %6zu %9.2e %9.2e %9.3f  %s\n",
                  IsUsable(row.status) && !row.within ? "!" : " ", row.rtol, row.error_final,
                  row.error_max, row.ratio, slope, row.accepted_steps, row.rejected_steps, row.h_min,
                  row.h_max, row.seconds, ToString(row.status));
    }
    std::printf("   slope of log(error) against log(rtol): %.3f (max error), %.3f (at T); ideal 1\n",
                r.study.slope_max, r.study.slope_final);
    std::printf("   error/rtol from %.3g to %.3g, criterion within [1/%g, %g] (rows marked !): %s\n",
                r.study.ratio_min, r.study.ratio_max, r.study.ratio_limit, r.study.ratio_limit,
                ToString(r.study.verdict));
  }
  std::printf("\nsummary (flag: error/rtol outside [1/%g, %g] on a row)\n", a.ratio_limit, a.ratio_limit);
  std::printf("  %-14s %-7s %-9s %8s %8s %10s %10s  %s\n", "scheme", "history", "alpha", "slope",
              "slope(T)", "ratio min", "ratio max", "verdict");
  for (const ToleranceRecord& r : runs)
    std::printf("  %-14s %-7s %-9s %8.3f %8.3f %10.3g %10.3g  %s\n", r.study.scheme.c_str(),
                r.study.history.c_str(), AlphaLabel(r.alpha).c_str(), r.study.slope_max,
                r.study.slope_final, r.study.ratio_min, r.study.ratio_max, ToString(r.study.verdict));
  if (a.out_given)
    std::printf("\nwrote     %s/verify.csv, verify.json, runs/*.csv, tolerance-alpha*.png, work-alpha*.png\n",
                a.out_dir.c_str());
}

// The study's options from --rtol, --atol, --ratio-limit and the solver's flags.
std::optional<ToleranceStudyOptions> ToleranceOptionsFromArgs(const VerifyArgs& a, const SolverOptions& solver,
                                                               std::string* error) {
  ToleranceStudyOptions o;
  o.solver = solver;
  o.ratio_limit = a.ratio_limit;
  const auto rtol = ParseNumberList(a.rtol, error);
  if (!rtol) return *error = "--rtol: " + *error, std::nullopt;
  o.rtol = *rtol;
  if (!a.atol.empty()) {
    const auto atol = ParseNumberList(a.atol, error);
    if (!atol) return *error = "--atol: " + *error, std::nullopt;
    o.atol = *atol;
  }
  return o;
}

int RunToleranceVerify(const VerifyArgs& a, const std::vector<Case>& cases,
                       const std::vector<SchemeType>& schemes, bool all_schemes,
                       const std::vector<HistoryType>& histories, bool all_histories,
                       const SolverOptions& solver) {
  std::string error;
  auto base = ToleranceOptionsFromArgs(a, solver, &error);
  if (!base) return Fail(kCmd, error, kExitUsage);
  struct Job {
    int case_index;
    ToleranceStudyOptions options;
  };
  std::vector<Job> jobs;
  std::vector<std::string> skipped;
  for (int c = 0; c < static_cast<int>(cases.size()); ++c) {
    if (!ValidateToleranceStudyOptions(cases[c].problem, *base, &error))
      return Fail(kCmd, "--adaptive: " + error, kExitUsage);
    for (SchemeType s : schemes)
      for (HistoryType h : histories) {
        ToleranceStudyOptions o = *base;
        o.scheme = s;
        o.history = h;
        std::string why;
        if (AdaptiveAccepted(cases[c].problem, o, &why)) {
          jobs.push_back({c, std::move(o)});
          continue;
        }
        const std::string where = " (problem '" + a.problem + "', alpha " + AlphaLabel(cases[c].alpha) + ")";
        if (!all_schemes && !all_histories) return Fail(kCmd, "--adaptive: " + why + where, kExitUsage);
        // A scheme refused whatever the history is listed once.
        const std::string line = "alpha " + AlphaLabel(cases[c].alpha) + ": " + why;
        if (std::find(skipped.begin(), skipped.end(), line) == skipped.end()) skipped.push_back(line);
      }
  }
  if (jobs.empty())
    return Fail(kCmd, "--adaptive: no scheme takes an adaptive solve of problem '" + a.problem + "': " +
                          Join(skipped, "; "), kExitUsage);
  if (a.out_given &&
      (!CheckOutputDirectory(a.out_dir, &error) || !CheckOutputDirectory(a.out_dir + "/runs", &error)))
    return Fail(kCmd, "--out: " + error, kExitUsage);

  ProgressReporter progress("frode verify --adaptive", a.quiet || a.json);
  const std::size_t total_rows = jobs.size() * base->rtol.size();
  std::size_t rows_done = 0;
  std::vector<ToleranceRecord> runs;
  std::vector<std::string> output_errors;
  for (const Job& job : jobs) {
    const Case& c = cases[job.case_index];
    const std::string detail = std::string(ToString(job.options.scheme)) + " alpha " + AlphaLabel(c.alpha);
    ToleranceRecord rec;
    rec.alpha = c.alpha;
    rec.study = RunToleranceStudy(c.problem, job.options, [&](const ToleranceRow& row, int, int) {
      char buf[64];
      std::snprintf(buf, sizeof buf, " rtol %.0e done", row.rtol);
      progress.Update(++rows_done, total_rows, detail + buf);
    });
    runs.push_back(std::move(rec));
    // The rows done so far survive an interrupted run; the final write below counts.
    if (a.out_given && !WriteToleranceCsv(a.out_dir + "/verify.csv", a.problem, runs, &error)) Warn(kCmd, error);
  }
  progress.Finish();

  nlohmann::json j = ReportHeader(a, cases.front().problem, "tolerance");
  j["rtol"] = base->rtol;
  j["atol"] = base->atol.empty() ? nlohmann::json("rtol") : nlohmann::json(base->atol);
  j["ratio_limit"] = a.ratio_limit;
  j["runs"] = nlohmann::json::array();
  for (const ToleranceRecord& r : runs) j["runs"].push_back(ToleranceRunJson(r));
  if (!skipped.empty()) j["skipped"] = skipped;

  if (a.out_given) {
    if (!WriteToleranceCsv(a.out_dir + "/verify.csv", a.problem, runs, &error)) output_errors.push_back(error);
    for (const ToleranceRecord& r : runs)
      if (!WriteToleranceRunCsv(a.out_dir + "/runs/" + ToleranceFileStem(r) + ".csv", r, &error))
        output_errors.push_back(error);
    if (!WriteJsonFile(a.out_dir + "/verify.json", j, &error)) output_errors.push_back(error);
    for (const Case& c : cases) {
      std::vector<const ToleranceRecord*> group;
      for (const ToleranceRecord& r : runs)
        if (r.alpha == c.alpha) group.push_back(&r);
      std::string label = AlphaLabel(c.alpha);
      for (char& ch : label)
        if (ch == '/') ch = '_';
      WriteTolerancePlots(a.out_dir, label, c.problem.description + ", adaptive", group, a.ratio_limit,
                          &output_errors);
    }
  }
  if (a.json) std::cout << j.dump(2) << "\n";
  else PrintToleranceTable(a, cases, skipped, runs);

  int failed = 0, outside = 0;
  for (const ToleranceRecord& r : runs) {
    outside += r.study.verdict != ToleranceVerdict::kWithin;
    for (const ToleranceRow& row : r.study.rows)
      if (!IsUsable(row.status)) {
        ++failed;
        char tol[32];
        std::snprintf(tol, sizeof tol, "%g", row.rtol);
        Warn(kCmd, r.study.scheme + " alpha " + AlphaLabel(r.alpha) + " rtol " + tol + ": " +
                       ToString(row.status) + ": " + row.message);
      }
  }
  for (const std::string& e : output_errors)
    Fail(kCmd, e + (a.json ? "; the report is on stdout" : "; the report above has every row"), kExitFailure);
  if (failed > 0 || (a.fail_on_mismatch && outside > 0)) {
    std::ostringstream msg;
    if (failed > 0) msg << failed << " solve(s) failed; ";
    if (a.fail_on_mismatch && outside > 0) msg << outside << " run(s) flagged; ";
    msg << "the rows computed are " << (!a.out_given ? std::string("in the output above") : "in " + a.out_dir);
    return Fail(kCmd, msg.str(), kExitFailure);
  }
  return output_errors.empty() ? kExitSuccess : kExitFailure;
}

CommandAction SetupVerify(CLI::App& app) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* sub = app.add_subcommand(
      "verify", "Convergence-order study on a problem with an exact solution, with cross-checks");
  std::string problems;
  for (const auto& n : CatalogProblemNames()) problems += (problems.empty() ? "" : ", ") + n;
  sub->add_option("--problem", args->problem, "Problem: " + problems)->capture_default_str();
  std::string schemes;
  for (const auto& n : SchemeNames()) schemes += (schemes.empty() ? "" : ", ") + n;
  sub->add_option("--scheme", args->scheme, "Scheme(s) S[,S2,...] or all: " + schemes)->capture_default_str();
  std::string histories;
  for (const auto& n : HistoryNames()) histories += (histories.empty() ? "" : ", ") + n;
  auto* history = sub->add_option("--history", args->history,
                                  "History strategy(ies) H[,H2] or all: " + histories +
                                      " (--cross-check: all available unless given)")
                      ->capture_default_str();
  auto* alpha = sub->add_option("--alpha", args->alpha,
                                "Order(s) A[,A2,...], one run each; A1/A2 for multi-order")
                    ->capture_default_str();
  auto* kmin = sub->add_option("--kmin", args->kmin, "Coarsest step h = 2^-kmin")->capture_default_str();
  auto* kmax = sub->add_option("--kmax", args->kmax, "Finest step h = 2^-kmax")->capture_default_str();
  sub->add_option("--T", args->T, "Final time > 0")
      ->check(FiniteIn(0.0, std::numeric_limits<double>::infinity(), true))->capture_default_str();
  sub->add_option("--lambda", args->lambda, "relaxation, stiff: D^a y = lambda y (stiff defaults to -1e4)")
      ->check(FiniteIn())->capture_default_str();
  sub->add_option("--dy0", args->dy0, "relaxation: y'(0) for the orders above 1")->check(FiniteIn());
  sub->add_option("--nx", args->nx, "heat: interior grid points")
      ->check(CLI::Range(1, std::numeric_limits<int>::max()))->capture_default_str();
  auto* out = sub->add_option("--out", args->out_dir, "Write verify.csv, verify.json, runs/*.csv and error-alpha*.png here");
  auto* fit_rows = sub->add_option("--fit-rows", args->fit_rows, "Rows (finest usable) in the fitted order")
                       ->check(CLI::Range(2, 1000))->capture_default_str();
  auto* tolerance = sub->add_option("--tolerance", args->tolerance, "Flag runs with |fitted - expected| above this")
                        ->check(FiniteIn(0.0))->capture_default_str();
  sub->add_flag("--fail-on-mismatch", args->fail_on_mismatch, "Exit 1 when a run is flagged");
  auto* cross_check = sub->add_flag("--cross-check", args->cross_check,
                "Also compare the schemes and history strategies with each other on h = 2^-kmax");
  sub->add_option("--rational", args->rational,
                  "--cross-check: rational approximation of the operator, integrated by CVODE BDF: "
                  "oustaloup, carlson (alpha with gamma = 1/2 only) or none")->capture_default_str();
  sub->add_option("--rational-band", args->rational_band, "--cross-check: its band LOW,HIGH in rad/s")
      ->capture_default_str();
  sub->add_option("--rational-order", args->rational_order,
                  "--cross-check: Oustaloup N (2N+1 pairs) or Carlson iterations; 0 = from the band")
      ->capture_default_str();
  sub->add_option("--nonlinear", args->nonlinear, "Implicit steps: newton (frode's modified Newton on KLU for sparse Jacobians, KINSOL otherwise), kinsol (KINSOL for every Jacobian) or fixed-point")
      ->capture_default_str();
  sub->add_option("--jacobian", args->jacobian, "Newton Jacobian: auto, dense, sparse (KLU), fd")
      ->capture_default_str();
  sub->add_flag("--adaptive", args->adaptive,
                "Tolerance study of adaptive solves instead of the h study: one solve per --rtol, "
                "error against rtol, work against error (docs/adaptive.md)");
  auto* rtol = sub->add_option("--rtol", args->rtol, "--adaptive: relative tolerances R[,R2,...], each in [1e-14, 1)")
                   ->capture_default_str();
  auto* atol = sub->add_option("--atol", args->atol,
                               "--adaptive: absolute tolerance(s): one for every row or one per rtol "
                               "(default: atol = rtol)");
  auto* ratio_limit = sub->add_option("--ratio-limit", args->ratio_limit,
                                      "--adaptive: flag a run with error/rtol outside [1/L, L] on a row")
                          ->check(FiniteIn(1.0, std::numeric_limits<double>::infinity(), true))
                          ->capture_default_str();
  AddProblemFileOptions(sub, &args->file);
  sub->add_flag("--json", args->json, "Print the JSON report on stdout");
  sub->add_flag("--quiet", args->quiet, "No progress output");
  const std::vector<CLI::Option*> h_study = {kmin, kmax, fit_rows, tolerance, cross_check};
  const std::vector<CLI::Option*> tolerance_study = {rtol, atol, ratio_limit};
  return [args, history, alpha, out, sub, h_study, tolerance_study] {
    args->out_given = out->count() > 0;
    for (const CLI::Option* o : h_study)
      if (o->count() > 0 && args->h_study_flag.empty()) args->h_study_flag = o->get_name();
    for (const CLI::Option* o : tolerance_study)
      if (o->count() > 0 && args->tolerance_flag.empty()) args->tolerance_flag = o->get_name();
    args->history_given = history->count() > 0;
    args->alpha_given = alpha->count() > 0;
    if (const int code = PrepareProblemFile("verify", sub, &args->file,
                                            {nullptr, &args->scheme, &args->history, nullptr, &args->T}))
      return code;
    if (args->file.loaded) args->problem = args->file.path;  // JSON, CSV and messages name the file
    return RunVerify(*args);
  };
}

}  // namespace

FRODE_REGISTER_COMMAND(verify, 15, SetupVerify);

}  // namespace frode::cli
