#include "frode/problems/internal/expression.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <ginac/ginac.h>

namespace frode::problems {
namespace {

// Functions GiNaC does not have, or whose GiNaC form does not fit a real-valued solver:
// GiNaC's abs differentiates to x/abs(x), NaN at x = 0 (the Diethelm benchmark's y(0) = 0),
// so abs here differentiates to sign(x); gamma is evaluated by std::tgamma rather than
// folded by CLN, so a file reproduces the C++ catalog's constants bit for bit.
DECLARE_FUNCTION_1P(frode_abs)
DECLARE_FUNCTION_1P(frode_sign)
DECLARE_FUNCTION_1P(frode_gamma)
DECLARE_FUNCTION_3P(frode_ml)
DECLARE_FUNCTION_4P(frode_ml3)
// A lagged state x(t - tau) as parsed: frode_delayed(x, column, t - tau), the column being
// that of the call in the text (for messages). Never evaluated: SymbolTable::ResolveLags
// replaces each by an input symbol before anything is differentiated or compiled.
DECLARE_FUNCTION_3P(frode_delayed)

// A derivative frode cannot evaluate: thrown inside GiNaC's diff, reported by DiffState.
struct NoDerivative : std::runtime_error {
  using std::runtime_error::runtime_error;
};

GiNaC::ex AbsDerivative(const GiNaC::ex& x, unsigned) { return frode_sign(x); }
GiNaC::ex SignDerivative(const GiNaC::ex&, unsigned) { return 0; }
GiNaC::ex GammaDerivative(const GiNaC::ex&, unsigned) {
  throw NoDerivative("gamma(...) of a state or of t has no derivative in frode (no digamma)");
}
// d/dz E_{a,b}(z) = E^2_{a,a+b}(z) and d/dz E^g_{a,b}(z) = g E^{g+1}_{a,a+b}(z)
// (Prabhakar's differentiation formula, Kilbas et al. 2004, eq. (1.9.6) with k = 1).
GiNaC::ex MlDerivative(const GiNaC::ex& a, const GiNaC::ex& b, const GiNaC::ex& z,
                       unsigned param) {
  if (param != 2)
    throw NoDerivative("ml(alpha, beta, z) is differentiated in z only; alpha and beta must "
                       "not depend on the states or t");
  return frode_ml3(a, a + b, 2, z);
}
GiNaC::ex Ml3Derivative(const GiNaC::ex& a, const GiNaC::ex& b, const GiNaC::ex& g,
                        const GiNaC::ex& z, unsigned param) {
  if (param != 3)
    throw NoDerivative("ml3(alpha, beta, gamma, z) is differentiated in z only; alpha, beta "
                       "and gamma must not depend on the states or t");
  return g * frode_ml3(a, a + b, g + 1, z);
}

GiNaC::ex DelayedDerivative(const GiNaC::ex&, const GiNaC::ex&, const GiNaC::ex&, unsigned) {
  throw NoDerivative("a lagged state x(t - tau) is an input, not differentiated");
}
// Printed as written: x(t - tau).
void PrintDelayed(const GiNaC::ex& state, const GiNaC::ex&, const GiNaC::ex& time,
                  const GiNaC::print_context& c) {
  state.print(c);
  c.s << "(";
  time.print(c);
  c.s << ")";
}

// GiNaC's registry already has an "abs": this one is registered as frode_abs and printed
// as abs.
void PrintAbs(const GiNaC::ex& x, const GiNaC::print_context& c) {
  c.s << "abs(";
  x.print(c);
  c.s << ")";
}
REGISTER_FUNCTION(frode_abs, derivative_func(AbsDerivative).print_func<GiNaC::print_context>(PrintAbs))
REGISTER_FUNCTION(frode_sign, derivative_func(SignDerivative).set_name("sign"))
REGISTER_FUNCTION(frode_gamma, derivative_func(GammaDerivative).set_name("gamma"))
REGISTER_FUNCTION(frode_ml, derivative_func(MlDerivative).set_name("ml"))
REGISTER_FUNCTION(frode_ml3, derivative_func(Ml3Derivative).set_name("ml3"))
REGISTER_FUNCTION(frode_delayed, derivative_func(DelayedDerivative)
                                     .print_func<GiNaC::print_context>(PrintDelayed))

// A call with the wrong number of arguments, thrown by the parser's readers: GiNaC matches a
// call without arguments, f(), with a reader of any arity, which must check. The column
// is the call's, or 0 to have Parse look for `name`.
struct ArityError : std::runtime_error {
  ArityError(const std::string& what, int column, std::string name)
      : std::runtime_error(what), column(column), name(std::move(name)) {}
  int column;
  std::string name;
};
constexpr const char* kDelayedName = "frode_delayed";

void CheckArity(const GiNaC::exvector& a, std::size_t arity, const char* name) {
  if (a.size() == arity) return;
  throw ArityError(std::string(name) + "(...) takes " + std::to_string(arity) + " argument" +
                       (arity == 1 ? "" : "s") + ", got " + std::to_string(a.size()),
                   0, name);
}

// The column RewriteLaggedCalls put into a call; 0 for anything else (a user may write
// frode_delayed(...) with any arguments).
int CallColumn(const GiNaC::ex& column) {
  if (!GiNaC::is_a<GiNaC::numeric>(column) || !GiNaC::ex_to<GiNaC::numeric>(column).is_real())
    return 0;
  const double c = GiNaC::ex_to<GiNaC::numeric>(column).to_double();
  return c >= 1.0 && c <= 1e9 && c == std::floor(c) ? static_cast<int>(c) : 0;
}

// The readers of x(...) after RewriteLaggedCalls, frode_delayed(x, column, args...): one
// argument is a lagged state, any other number an error at the call's column.
GiNaC::ex ReadDelayed(const GiNaC::exvector& a) {
  if (a.size() == 3) return frode_delayed(a[0], a[1], a[2]);
  if (a.size() < 2)
    throw ArityError(std::string(kDelayedName) + " is frode's own name for a lagged state", 0,
                     kDelayedName);
  std::ostringstream s;
  s << a[0] << "(...) has " << a.size() - 2 << " arguments: a lagged state takes one, the "
    << "delayed time, as in " << a[0] << "(t - 0.5)";
  throw ArityError(s.str(), CallColumn(a[1]), kDelayedName);
}

// One entry per function an expression may call: its name and arity in the text, the
// parser's reader and the tape operation (matched by GiNaC serial when compiling).
struct KnownFunction {
  const char* name;
  int arity;
  GiNaC::reader_func reader;
  TapeOp op;
  unsigned serial;
};

#define FRODE_READER1(F, NAME)                      \
  [](const GiNaC::exvector& a) -> GiNaC::ex {       \
    CheckArity(a, 1, NAME);                         \
    return F(a[0]);                                 \
  }
const std::vector<KnownFunction>& KnownFunctions() {
  static const std::vector<KnownFunction> table = {
      {"sqrt", 1, FRODE_READER1(GiNaC::sqrt, "sqrt"), TapeOp::kSqrt, 0},  // becomes x^(1/2)
      {"exp", 1, FRODE_READER1(GiNaC::exp, "exp"), TapeOp::kExp, GiNaC::exp_SERIAL::serial},
      {"log", 1, FRODE_READER1(GiNaC::log, "log"), TapeOp::kLog, GiNaC::log_SERIAL::serial},
      {"sin", 1, FRODE_READER1(GiNaC::sin, "sin"), TapeOp::kSin, GiNaC::sin_SERIAL::serial},
      {"cos", 1, FRODE_READER1(GiNaC::cos, "cos"), TapeOp::kCos, GiNaC::cos_SERIAL::serial},
      {"tan", 1, FRODE_READER1(GiNaC::tan, "tan"), TapeOp::kTan, GiNaC::tan_SERIAL::serial},
      {"asin", 1, FRODE_READER1(GiNaC::asin, "asin"), TapeOp::kAsin, GiNaC::asin_SERIAL::serial},
      {"acos", 1, FRODE_READER1(GiNaC::acos, "acos"), TapeOp::kAcos, GiNaC::acos_SERIAL::serial},
      {"atan", 1, FRODE_READER1(GiNaC::atan, "atan"), TapeOp::kAtan, GiNaC::atan_SERIAL::serial},
      {"sinh", 1, FRODE_READER1(GiNaC::sinh, "sinh"), TapeOp::kSinh, GiNaC::sinh_SERIAL::serial},
      {"cosh", 1, FRODE_READER1(GiNaC::cosh, "cosh"), TapeOp::kCosh, GiNaC::cosh_SERIAL::serial},
      {"tanh", 1, FRODE_READER1(GiNaC::tanh, "tanh"), TapeOp::kTanh, GiNaC::tanh_SERIAL::serial},
      {"atan2", 2,
       [](const GiNaC::exvector& a) -> GiNaC::ex {
         CheckArity(a, 2, "atan2");
         return GiNaC::atan2(a[0], a[1]);
       },
       TapeOp::kAtan2, GiNaC::atan2_SERIAL::serial},
      {"abs", 1, FRODE_READER1(frode_abs, "abs"), TapeOp::kAbs, frode_abs_SERIAL::serial},
      {"sign", 1, FRODE_READER1(frode_sign, "sign"), TapeOp::kSign, frode_sign_SERIAL::serial},
      {"gamma", 1, FRODE_READER1(frode_gamma, "gamma"), TapeOp::kGamma, frode_gamma_SERIAL::serial},
      {"ml", 3,
       [](const GiNaC::exvector& a) -> GiNaC::ex {
         CheckArity(a, 3, "ml");
         return frode_ml(a[0], a[1], a[2]);
       },
       TapeOp::kMl, frode_ml_SERIAL::serial},
      {"ml3", 4,
       [](const GiNaC::exvector& a) -> GiNaC::ex {
         CheckArity(a, 4, "ml3");
         return frode_ml3(a[0], a[1], a[2], a[3]);
       },
       TapeOp::kMl3, frode_ml3_SERIAL::serial},
  };
  return table;
}
#undef FRODE_READER1

const GiNaC::prototype_table& FunctionTable() {
  static const GiNaC::prototype_table table = [] {
    GiNaC::prototype_table t;
    for (const KnownFunction& f : KnownFunctions()) t[{f.name, f.arity}] = f.reader;
    for (int n = 1; n <= 6; ++n) t[{kDelayedName, n}] = ReadDelayed;
    return t;
  }();
  return table;
}

// Words GiNaC's parser reads as constants or that name a function: not usable as names.
const std::set<std::string>& ReservedNames() {
  static const std::set<std::string> names = [] {
    std::set<std::string> n = {"t", "pi", "Pi", "I", "Euler", "Catalan", "pow", "power",
                               kDelayedName};
    for (const KnownFunction& f : KnownFunctions()) n.insert(f.name);
    return n;
  }();
  return names;
}

bool IsIdentifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

// The 1-based column of the first whole-word occurrence of word in text (0 if none).
int WordColumn(const std::string& text, const std::string& word) {
  for (std::size_t pos = text.find(word); pos != std::string::npos;
       pos = text.find(word, pos + 1)) {
    const auto is_word = [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    };
    const bool left = pos == 0 || !is_word(text[pos - 1]);
    const bool right = pos + word.size() >= text.size() || !is_word(text[pos + word.size()]);
    if (left && right) return static_cast<int>(pos) + 1;
  }
  return 0;
}

// GiNaC's "GiNaC: parse error at line 0, column 0: <what>\n[<function>]" -> "<what>".
std::string ParseErrorText(const std::string& what) {
  std::string s = what;
  const std::size_t colon = s.find(": ", s.find("column"));
  if (s.rfind("GiNaC: parse error", 0) == 0 && colon != std::string::npos) s = s.substr(colon + 2);
  const std::size_t newline = s.find('\n');
  if (newline != std::string::npos) s = s.substr(0, newline);
  return s;
}

// Every number literal rewritten as a double ("2" -> "2", "1e400" refused): GiNaC evaluates
// exact integers and rationals eagerly while it parses, so 10^(10^10) would compute a
// ten-billion-digit integer and never finish; floats are evaluated in bounded time. Each
// literal keeps its double value (%.17g), which is also what the C++ code it mirrors uses.
// A literal without '.' or exponent gets ".0" so that GiNaC reads it as a float too. The
// digits of an identifier (u2) are not a literal. False with the offending literal's
// 1-based column when a literal is outside the double range.
bool FloatifyNumbers(const std::string& text, std::string* out, int* bad_column) {
  out->clear();
  const auto is_word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    const bool starts_number = std::isdigit(static_cast<unsigned char>(c)) ||
                               (c == '.' && i + 1 < text.size() &&
                                std::isdigit(static_cast<unsigned char>(text[i + 1])));
    if (!starts_number || (i > 0 && is_word(text[i - 1]))) {
      // Copy an identifier whole, so its digits stay part of it.
      std::size_t j = i + 1;
      if (is_word(c)) while (j < text.size() && is_word(text[j])) ++j;
      out->append(text, i, j - i);
      i = j;
      continue;
    }
    char* end = nullptr;
    const double value = std::strtod(text.c_str() + i, &end);
    std::size_t j = static_cast<std::size_t>(end - text.c_str());
    // strtod also reads hex and "inf"/"nan" spellings; a literal here is decimal only.
    if (j <= i || !std::isfinite(value) ||
        text.find_first_of("xXpP", i) < j) {
      *bad_column = static_cast<int>(i) + 1;
      return false;
    }
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", value);
    std::string literal = buf;
    if (literal.find_first_of(".e") == std::string::npos) literal += ".0";
    out->append(literal);
    i = j;
  }
  return true;
}

bool IsWordChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Every call x(...) of a state x rewritten as frode_delayed(x, column, ...), the column being
// that of x in text, so that GiNaC's parser reads a lagged state as a function call and the
// messages about it point at it. Identifiers are matched whole (a state y does not match
// inside y2 or my); x() becomes frode_delayed(x, column), refused by its reader.
std::string RewriteLaggedCalls(const std::string& text, const std::vector<std::string>& states) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const bool starts_word = (std::isalpha(static_cast<unsigned char>(text[i])) || text[i] == '_') &&
                             (i == 0 || !IsWordChar(text[i - 1]));
    if (!starts_word) {
      out += text[i++];
      continue;
    }
    std::size_t end = i;
    while (end < text.size() && IsWordChar(text[end])) ++end;
    const std::string word = text.substr(i, end - i);
    std::size_t open = end;
    while (open < text.size() && std::isspace(static_cast<unsigned char>(text[open]))) ++open;
    if (open < text.size() && text[open] == '(' &&
        std::find(states.begin(), states.end(), word) != states.end()) {
      std::size_t next = open + 1;
      while (next < text.size() && std::isspace(static_cast<unsigned char>(text[next]))) ++next;
      out += std::string(kDelayedName) + "(" + word + ", " + std::to_string(i + 1) +
             (next < text.size() && text[next] == ')' ? "" : ", ");
      i = open + 1;
    } else {
      out += word;
      i = end;
    }
  }
  return out;
}

// What GiNaC's parser reads: lagged calls rewritten, then every literal a double.
bool Preprocess(const std::string& text, const std::vector<std::string>& states,
                std::string* out, int* bad_column) {
  // The rewriting comes first, so that its columns are those of the text as written; a bad
  // literal is looked for in the text as written, so that its column is too.
  std::string unused;
  if (!FloatifyNumbers(text, &unused, bad_column)) return false;
  return FloatifyNumbers(RewriteLaggedCalls(text, states), out, bad_column);
}

// GiNaC's lexer does not track columns (it reports column 0), so the column of a syntax
// error is found as the shortest prefix of the text that fails for a reason other than
// running out of input. Quadratic in the length; long texts get no column.
constexpr std::size_t kMaxColumnSearchLength = 2000;
int SyntaxErrorColumn(const std::string& text, const std::vector<std::string>& states,
                      const GiNaC::symtab& symbols) {
  if (text.size() > kMaxColumnSearchLength) return 0;
  for (std::size_t k = 1; k <= text.size(); ++k) {
    try {
      std::string prefix;
      int ignored = 0;
      if (!Preprocess(text.substr(0, k), states, &prefix, &ignored)) return static_cast<int>(k);
      GiNaC::parser parser(symbols, false, FunctionTable());
      parser(prefix);
    } catch (const GiNaC::parse_error& e) {
      if (std::string(e.what()).find("EOF") == std::string::npos) return static_cast<int>(k);
    } catch (const std::exception&) {
    }
  }
  return static_cast<int>(text.size()) + 1;  // the text ends too early
}

}  // namespace

struct Expression::Impl {
  GiNaC::ex e;
};
Expression::Expression() : impl_(std::make_unique<Impl>()) {}
Expression::~Expression() = default;
Expression::Expression(const Expression& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
Expression& Expression::operator=(const Expression& o) {
  *impl_ = *o.impl_;
  return *this;
}
std::string Expression::ToString() const {
  std::ostringstream s;
  s << impl_->e;
  return s.str();
}
bool Expression::IsZero() const { return impl_->e.is_zero(); }

struct SymbolTable::Impl {
  GiNaC::realsymbol t{"t"};
  std::vector<std::string> state_names;
  std::vector<GiNaC::realsymbol> states;
  std::vector<std::string> parameter_names;
  std::map<std::string, std::pair<GiNaC::realsymbol, double>> parameters;
  // The lagged states of the rhs, as inputs (ResolveLags): (state, lag index) -> symbol.
  std::map<std::pair<int, int>, GiNaC::realsymbol> lagged;

  std::string UnknownFunctionMessage(const std::string& what, const std::string& name,
                                     bool allow_states) const;

  bool CheckNewName(const std::string& name, std::string* why) const {
    if (!IsIdentifier(name)) {
      *why = "'" + name + "' is not a name (letters, digits and _, not starting with a digit)";
      return false;
    }
    if (ReservedNames().count(name)) {
      *why = "'" + name + "' is reserved (t, pi and the function names)";
      return false;
    }
    for (const std::string& s : state_names)
      if (s == name) return *why = "'" + name + "' is already a state", false;
    if (parameters.count(name)) return *why = "'" + name + "' is already a parameter", false;
    return true;
  }

  GiNaC::symtab Symbols(bool allow_t, bool allow_states) const {
    GiNaC::symtab table;
    table["pi"] = GiNaC::Pi;
    if (allow_t) table["t"] = t;
    if (allow_states)
      for (std::size_t i = 0; i < states.size(); ++i) table[state_names[i]] = states[i];
    for (const auto& [name, p] : parameters) table[name] = p.first;
    return table;
  }
};

SymbolTable::SymbolTable() : impl_(std::make_unique<Impl>()) {}
SymbolTable::~SymbolTable() = default;

bool SymbolTable::AddState(const std::string& name, std::string* why) {
  if (!impl_->CheckNewName(name, why)) return false;
  impl_->state_names.push_back(name);
  impl_->states.emplace_back(name);
  return true;
}

bool SymbolTable::AddParameter(const std::string& name, double value, std::string* why) {
  if (!impl_->CheckNewName(name, why)) return false;
  impl_->parameter_names.push_back(name);
  impl_->parameters.emplace(name, std::make_pair(GiNaC::realsymbol(name), value));
  return true;
}

bool SymbolTable::SetParameter(const std::string& name, double value) {
  auto it = impl_->parameters.find(name);
  if (it == impl_->parameters.end()) return false;
  it->second.second = value;
  return true;
}

bool SymbolTable::HasParameter(const std::string& name) const {
  return impl_->parameters.count(name) > 0;
}

int SymbolTable::num_states() const { return static_cast<int>(impl_->states.size()); }
const std::vector<std::string>& SymbolTable::state_names() const { return impl_->state_names; }

std::string SymbolTable::KnownNames(bool allow_t, bool allow_states) const {
  std::vector<std::string> names;
  if (allow_t) names.push_back("t");
  if (allow_states) names.insert(names.end(), impl_->state_names.begin(), impl_->state_names.end());
  names.insert(names.end(), impl_->parameter_names.begin(), impl_->parameter_names.end());
  names.push_back("pi");
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

std::string ShortNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string KnownFunctionList() {
  std::string list;
  for (const KnownFunction& f : KnownFunctions())
    list += (list.empty() ? "" : ", ") + std::string(f.name) + "/" + std::to_string(f.arity);
  return list;
}

std::string SymbolTable::Impl::UnknownFunctionMessage(const std::string& what,
                                                      const std::string& name,
                                                      bool allow_states) const {
  if (name == kDelayedName)
    return "a lagged state takes one argument, the delayed time, as in x(t - 0.5)";
  std::string message = "unknown function: " + what + " (known: " + KnownFunctionList() + ")";
  if (!allow_states) return message;
  std::string states;
  for (const std::string& s : state_names) states += (states.empty() ? "" : ", ") + s;
  if (parameters.count(name) || name == "t")
    return "'" + name + "(...)': only a state has lagged values, written x(t - tau) (states: " +
           states + ")";
  return message + "; a lagged state is written x(t - tau) with x one of the states " + states;
}

std::optional<Expression> SymbolTable::Parse(const std::string& text, bool allow_t,
                                             bool allow_states, ExpressionError* error,
                                             const std::string& t_alone) const {
  const GiNaC::symtab symbols = impl_->Symbols(allow_t, allow_states);
  Expression result;
  GiNaC::symtab after;
  std::string floats;
  int bad_column = 0;
  if (!Preprocess(text, impl_->state_names, &floats, &bad_column)) {
    error->message = "a number outside the double range (or not a decimal number)";
    error->column = bad_column;
    return std::nullopt;
  }
  try {
    GiNaC::parser parser(symbols, false, FunctionTable());
    result.impl().e = parser(floats);
    after = parser.get_syms();
  } catch (const GiNaC::parse_error& e) {
    const std::string what = ParseErrorText(e.what());
    error->message = "syntax error: " + what;
    const std::size_t quote = what.find("no function \"");
    if (quote != std::string::npos) {
      const std::string name = what.substr(quote + 13, what.find('"', quote + 13) - quote - 13);
      error->message = impl_->UnknownFunctionMessage(what, name, allow_states);
      error->column = WordColumn(text, name);
    } else {
      error->column = SyntaxErrorColumn(text, impl_->state_names, symbols);
    }
    return std::nullopt;
  } catch (const ArityError& e) {
    error->message = e.what();
    error->column = e.column > 0 ? e.column : WordColumn(text, e.name);
    return std::nullopt;
  } catch (const std::exception& e) {
    // GiNaC evaluates while it parses: 1/0 throws here.
    error->message = std::string("cannot be evaluated: ") + e.what();
    error->column = 0;
    return std::nullopt;
  }
  for (const auto& [name, value] : after) {
    if (symbols.count(name)) continue;
    error->column = WordColumn(text, name);
    const bool is_state = std::find(impl_->state_names.begin(), impl_->state_names.end(),
                                    name) != impl_->state_names.end();
    if ((name == "t" && !allow_t) || (is_state && !allow_states))
      error->message = "'" + name + "' cannot be used here: " +
                       (allow_t ? t_alone + " is a function of t alone"
                                : std::string("this value must be a constant")) +
                       " (known: " + KnownNames(allow_t, allow_states) + ")";
    else
      error->message = "unknown symbol '" + name + "' (known: " + KnownNames(allow_t, allow_states) +
                       ")";
    return std::nullopt;
  }
  return result;
}

namespace {
std::optional<Expression> Diff(const GiNaC::ex& e, const GiNaC::symbol& s,
                               ExpressionError* error) {
  Expression d;
  try {
    d.impl().e = e.diff(s);
  } catch (const std::exception& x) {
    error->message = std::string("cannot be differentiated: ") + x.what();
    return std::nullopt;
  }
  return d;
}
}  // namespace

std::optional<Expression> SymbolTable::DiffState(const Expression& e, int j,
                                                 ExpressionError* error) const {
  return Diff(e.impl().e, impl_->states[j], error);
}

std::optional<Expression> SymbolTable::DiffTime(const Expression& e, ExpressionError* error) const {
  return Diff(e.impl().e, impl_->t, error);
}

namespace {

// GiNaC keeps the operands of a sum or a product in the order of its hashes, which mix in
// the addresses of type names and the serial numbers of symbols: they change from one
// process (address-space layout) and from one load to the next, and so did the rounding of
// f's sums: `frode solve --problem-file` gave results differing in the last bits from run
// to run. The tape takes the operands in the order of this key, built from names and
// printed numbers only (state, time and parameter names are unique in a file).
std::string OrderKey(const GiNaC::ex& e) {
  using GiNaC::is_a;
  std::ostringstream key;
  if (is_a<GiNaC::add>(e) || is_a<GiNaC::mul>(e)) {
    std::vector<std::string> operands;
    for (std::size_t i = 0; i < e.nops(); ++i) operands.push_back(OrderKey(e.op(i)));
    std::sort(operands.begin(), operands.end());
    key << (is_a<GiNaC::add>(e) ? "+(" : "*(");
    for (const std::string& operand : operands) key << operand << ',';
    key << ')';
  } else if (is_a<GiNaC::power>(e)) {
    key << "^(" << OrderKey(e.op(0)) << ',' << OrderKey(e.op(1)) << ')';
  } else if (is_a<GiNaC::function>(e)) {
    key << GiNaC::ex_to<GiNaC::function>(e).get_name() << '(';
    for (std::size_t i = 0; i < e.nops(); ++i) key << OrderKey(e.op(i)) << ',';
    key << ')';
  } else {
    key << e;  // numbers, constants and symbols print alike in every process
  }
  return key.str();
}

// The operands of a sum or product in OrderKey's order.
std::vector<GiNaC::ex> OrderedOperands(const GiNaC::ex& e) {
  std::vector<std::pair<std::string, GiNaC::ex>> keyed;
  for (std::size_t i = 0; i < e.nops(); ++i) keyed.emplace_back(OrderKey(e.op(i)), e.op(i));
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<GiNaC::ex> operands;
  for (auto& [key, operand] : keyed) operands.push_back(std::move(operand));
  return operands;
}

// Compiles GiNaC trees into a tape, one register per distinct subtree.
class Compiler {
 public:
  Compiler(const SymbolTable::Impl& symbols, Tape* tape) : symbols_(symbols), tape_(tape) {}

  int Compile(const GiNaC::ex& e) {
    auto it = memo_.find(e);
    if (it != memo_.end()) return it->second;
    const int reg = CompileNew(e);
    memo_.emplace(e, reg);
    return reg;
  }

 private:
  int CompileNew(const GiNaC::ex& e) {
    using GiNaC::is_a;
    if (is_a<GiNaC::numeric>(e)) return Number(GiNaC::ex_to<GiNaC::numeric>(e));
    if (is_a<GiNaC::constant>(e))
      return Number(GiNaC::ex_to<GiNaC::numeric>(GiNaC::ex_to<GiNaC::constant>(e).evalf()));
    if (is_a<GiNaC::symbol>(e)) return Symbol(GiNaC::ex_to<GiNaC::symbol>(e));
    if (is_a<GiNaC::add>(e)) {
      const std::vector<GiNaC::ex> terms = OrderedOperands(e);
      int r = Compile(terms[0]);
      for (std::size_t i = 1; i < terms.size(); ++i) r = tape_->Apply(TapeOp::kAdd, {r, Compile(terms[i])});
      return r;
    }
    if (is_a<GiNaC::mul>(e)) return Product(e);
    if (is_a<GiNaC::power>(e)) return Power(e.op(0), e.op(1));
    if (is_a<GiNaC::function>(e)) return Function(GiNaC::ex_to<GiNaC::function>(e));
    std::ostringstream s;
    s << "cannot evaluate '" << e << "'";
    throw std::runtime_error(s.str());
  }

  int Number(const GiNaC::numeric& n) {
    if (!n.is_real()) {
      std::ostringstream s;
      s << "complex constant " << n << " (expressions are real)";
      throw std::runtime_error(s.str());
    }
    return tape_->Constant(n.to_double());
  }

  int Symbol(const GiNaC::symbol& s) {
    if (s.is_equal(symbols_.t)) return tape_->Time();
    for (std::size_t i = 0; i < symbols_.states.size(); ++i)
      if (s.is_equal(symbols_.states[i])) return tape_->State(static_cast<int>(i));
    for (const auto& [name, p] : symbols_.parameters)
      if (s.is_equal(p.first)) return tape_->Constant(p.second);
    // Input d + j d + i is y_i(t - tau_j): the column-major layout of DelayProblem's
    // d x k matrix of lagged states, behind y.
    const int d = static_cast<int>(symbols_.states.size());
    for (const auto& [key, symbol] : symbols_.lagged)
      if (s.is_equal(symbol)) return tape_->State(d + key.second * d + key.first);
    throw std::runtime_error("unknown symbol '" + s.get_name() + "'");
  }

  // Factors with negative exponents go to a denominator, so x/y is one division (and a
  // zero y gives the same Inf a C++ x / y would).
  int Product(const GiNaC::ex& e) {
    int numerator = -1, denominator = -1;
    const auto times = [&](int acc, int r) { return acc < 0 ? r : tape_->Apply(TapeOp::kMul, {acc, r}); };
    bool negate = false;
    for (const GiNaC::ex& f : OrderedOperands(e)) {
      if (GiNaC::is_a<GiNaC::numeric>(f) && GiNaC::ex_to<GiNaC::numeric>(f).is_real() &&
          GiNaC::ex_to<GiNaC::numeric>(f).to_double() == -1.0) {
        negate = !negate;
      } else if (GiNaC::is_a<GiNaC::power>(f) && GiNaC::is_a<GiNaC::numeric>(f.op(1)) &&
                 GiNaC::ex_to<GiNaC::numeric>(f.op(1)).is_real() &&
                 GiNaC::ex_to<GiNaC::numeric>(f.op(1)).is_negative()) {
        denominator = times(denominator, Power(f.op(0), -f.op(1)));
      } else {
        numerator = times(numerator, Compile(f));
      }
    }
    if (numerator < 0) numerator = tape_->Constant(1.0);
    int r = denominator < 0 ? numerator : tape_->Apply(TapeOp::kDiv, {numerator, denominator});
    return negate ? tape_->Apply(TapeOp::kNeg, {r}) : r;
  }

  int Power(const GiNaC::ex& base, const GiNaC::ex& exponent) {
    if (GiNaC::is_a<GiNaC::numeric>(exponent) && GiNaC::ex_to<GiNaC::numeric>(exponent).is_real()) {
      // Literals are floats (FloatifyNumbers): 2.0 is an integer exponent here.
      const double n = GiNaC::ex_to<GiNaC::numeric>(exponent).to_double();
      if (n < 0.0)
        return tape_->Apply(TapeOp::kDiv, {tape_->Constant(1.0), Power(base, -exponent)});
      if (n == std::floor(n) && n <= 64) {
        const int k = static_cast<int>(n);
        if (k == 0) return tape_->Constant(1.0);
        if (k == 1) return Compile(base);
        if (k == 2) return tape_->Apply(TapeOp::kSquare, {Compile(base)});
        return tape_->Apply(TapeOp::kIntPow, {Compile(base)}, k);
      }
      if (n == 0.5) return tape_->Apply(TapeOp::kSqrt, {Compile(base)});
    }
    return tape_->Apply(TapeOp::kPow, {Compile(base), Compile(exponent)});
  }

  int Function(const GiNaC::function& f) {
    for (const KnownFunction& k : KnownFunctions()) {
      if (k.serial == 0 || k.serial != f.get_serial()) continue;
      std::vector<int> args;
      for (std::size_t i = 0; i < f.nops(); ++i) args.push_back(Compile(f.op(i)));
      return tape_->Apply(k.op, std::move(args));
    }
    throw std::runtime_error("cannot evaluate the function '" + f.get_name() + "'");
  }

  const SymbolTable::Impl& symbols_;
  Tape* tape_;
  std::map<GiNaC::ex, int, GiNaC::ex_is_less> memo_;
};

}  // namespace

std::optional<std::vector<int>> SymbolTable::Compile(
    const std::vector<const Expression*>& expressions, Tape* tape, ExpressionError* error,
    std::size_t* failed) const {
  Compiler compiler(*impl_, tape);
  std::vector<int> registers;
  for (std::size_t i = 0; i < expressions.size(); ++i) {
    try {
      registers.push_back(compiler.Compile(expressions[i]->impl().e));
    } catch (const std::exception& e) {
      error->message = e.what();
      error->column = 0;
      *failed = i;
      return std::nullopt;
    }
  }
  return registers;
}

std::optional<double> SymbolTable::EvaluateConstant(const Expression& e,
                                                    ExpressionError* error) const {
  Tape tape;
  std::size_t failed = 0;
  const auto reg = Compile({&e}, &tape, error, &failed);
  if (!reg) return std::nullopt;
  if (!tape.IsConstant((*reg)[0])) {
    error->message = "is not a constant";
    return std::nullopt;
  }
  return tape.ConstantValue((*reg)[0]);
}

}  // namespace frode::problems

namespace frode::problems {
namespace {

// The call x(...) starting at the 1-based column of text, as written (to its closing
// parenthesis, or to the end).
std::string CallText(const std::string& text, int column) {
  if (column <= 0 || static_cast<std::size_t>(column) > text.size()) return "a lagged state";
  const std::size_t start = static_cast<std::size_t>(column) - 1;
  int depth = 0;
  for (std::size_t k = start; k < text.size(); ++k) {
    if (text[k] == '(') ++depth;
    if (text[k] == ')' && --depth == 0) return text.substr(start, k + 1 - start);
  }
  return text.substr(start);
}

// The lagged calls of e in the order they are written (by column).
std::vector<GiNaC::ex> LaggedCalls(const GiNaC::ex& e) {
  GiNaC::exset found;
  e.find(frode_delayed(GiNaC::wild(0), GiNaC::wild(1), GiNaC::wild(2)), found);
  std::vector<GiNaC::ex> calls(found.begin(), found.end());
  std::stable_sort(calls.begin(), calls.end(), [](const GiNaC::ex& a, const GiNaC::ex& b) {
    return CallColumn(a.op(1)) < CallColumn(b.op(1));
  });
  return calls;
}

}  // namespace

bool SymbolTable::ResolveLags(Expression* e, const std::string& text, std::vector<double>* lags,
                              ExpressionError* error) {
  GiNaC::exmap inputs;
  for (const GiNaC::ex& call : LaggedCalls(e->impl().e)) {
    const GiNaC::ex state = call.op(0), time = call.op(2);
    error->column = CallColumn(call.op(1));
    const auto fail = [&](const std::string& why) {
      error->message = CallText(text, error->column) + ": " + why;
      return false;
    };
    const auto is_state = [&](const GiNaC::realsymbol& s) { return state.is_equal(s); };
    const auto it = std::find_if(impl_->states.begin(), impl_->states.end(), is_state);
    // A call the rewriting made starts with its state's name at its column.
    const int i = static_cast<int>(it - impl_->states.begin());
    if (it == impl_->states.end() || error->column <= 0 ||
        static_cast<std::size_t>(error->column) > text.size() ||
        text.compare(error->column - 1, impl_->state_names[i].size(), impl_->state_names[i]) != 0) {
      error->column = WordColumn(text, kDelayedName);
      error->message = std::string(kDelayedName) + " is frode's own name for a lagged state";
      return false;
    }
    const std::string& name = impl_->state_names[i];
    if (!LaggedCalls(time).empty())
      return fail("nested lags (a lagged state inside the delayed time) are not supported: the "
                  "delayed time is t - tau with a constant tau");
    // tau = t - (delayed time), which must be a constant: no t, no state.
    const GiNaC::ex lag = (impl_->t - time).expand();
    for (std::size_t s = 0; s < impl_->states.size(); ++s)
      if (lag.has(impl_->states[s]))
        return fail("the lag depends on the state " + impl_->state_names[s] + "; frode's lags are "
                    "constants tau (state-dependent lags are not supported)");
    if (lag.has(impl_->t))
      return fail("the lag depends on t; frode's lags are constants tau, as in " + name +
                  "(t - tau) (time-dependent lags are not supported)");
    Expression lag_expression;
    lag_expression.impl().e = lag;
    ExpressionError why;
    const auto tau = EvaluateConstant(lag_expression, &why);
    if (!tau) return fail("its lag cannot be evaluated: " + why.message);
    if (!std::isfinite(*tau)) return fail("the lag is not finite (" + ShortNumber(*tau) + ")");
    if (!(*tau > 0.0))
      return fail("the lag is " + ShortNumber(*tau) + ", and a lag must be > 0 (" + name +
                  "(t) is the current state: write " + name + "; a later time t + a is not known)");
    const int j = static_cast<int>(std::find(lags->begin(), lags->end(), *tau) - lags->begin());
    if (j == static_cast<int>(lags->size())) lags->push_back(*tau);
    auto symbol = impl_->lagged.find({i, j});
    if (symbol == impl_->lagged.end())
      symbol = impl_->lagged
                   .emplace(std::make_pair(i, j), GiNaC::realsymbol(name + "(t - " +
                                                                    ShortNumber(*tau) + ")"))
                   .first;
    inputs[call] = symbol->second;
  }
  error->column = 0;
  e->impl().e = e->impl().e.subs(inputs);
  return true;
}

}  // namespace frode::problems
