#include "src/solver/expression.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <optional>

namespace synth {
namespace {

bool IsCommutative(OpCode op) { return op == OpCode::kAdd || op == OpCode::kMul; }

std::string FormatComplex(Complex value) {
  char re[40];
  char im[40];
  std::snprintf(re, sizeof re, "%.17g", value.real());
  std::snprintf(im, sizeof im, "%.17g", std::abs(value.imag()));
  if (value.imag() == 0.0) {
    return value.real() < 0 ? "(" + std::string(re) + ")" : std::string(re);
  }
  if (value.real() == 0.0) {
    return std::string("(") + (value.imag() < 0 ? "-" : "") + im + "*I)";
  }
  return std::string("(") + re + (value.imag() < 0 ? " - " : " + ") + im + "*I)";
}

}  // namespace

std::size_t ExpressionPool::NodeHash::operator()(const ExprNode& n) const {
  std::size_t h = static_cast<std::size_t>(n.op);
  auto mix = [&h](std::size_t v) { h ^= v + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2); };
  mix(std::hash<int>()(n.a));
  mix(std::hash<int>()(n.b));
  mix(std::hash<int>()(n.index));
  if (n.op == OpCode::kConstant) {
    mix(std::hash<double>()(n.value.real()));
    mix(std::hash<double>()(n.value.imag()));
  }
  return h;
}

bool ExpressionPool::NodeEqual::operator()(const ExprNode& x, const ExprNode& y) const {
  if (x.op != y.op || x.a != y.a || x.b != y.b || x.index != y.index) return false;
  if (x.op != OpCode::kConstant) return true;
  // Bitwise equality of the value, so that 0.0 and -0.0 are distinct and NaN is itself.
  return std::memcmp(&x.value, &y.value, sizeof(Complex)) == 0;
}

ExpressionPool::ExpressionPool() {
  zero_ = Constant(0.0);
  one_ = Constant(1.0);
}

ExprId ExpressionPool::Intern(const ExprNode& node) {
  ExprNode key = node;
  if (IsCommutative(key.op) && key.a > key.b) std::swap(key.a, key.b);
  if (key.op == OpCode::kConstant && key.value == Complex(0.0)) key.value = Complex(0.0);
  auto it = index_.find(key);
  if (it != index_.end()) return it->second;
  const ExprId id = static_cast<ExprId>(nodes_.size());
  nodes_.push_back(key);
  index_.emplace(key, id);
  return id;
}

bool ExpressionPool::IsZero(ExprId id) const {
  return IsConstant(id) && node(id).value == Complex(0.0);
}

ExprId ExpressionPool::Constant(Complex value) {
  ExprNode n;
  n.op = OpCode::kConstant;
  n.value = value;
  return Intern(n);
}

ExprId ExpressionPool::Variable(int index) {
  ExprNode n;
  n.op = OpCode::kVariable;
  n.index = index;
  return Intern(n);
}

ExprId ExpressionPool::Parameter(int index) {
  ExprNode n;
  n.op = OpCode::kParameter;
  n.index = index;
  return Intern(n);
}

ExprId ExpressionPool::Add(ExprId a, ExprId b) {
  if (IsZero(a)) return b;
  if (IsZero(b)) return a;
  if (IsConstant(a) && IsConstant(b)) return Constant(node(a).value + node(b).value);
  if (node(b).op == OpCode::kNeg) return Sub(a, node(b).a);
  if (node(a).op == OpCode::kNeg) return Sub(b, node(a).a);
  return Intern({OpCode::kAdd, a, b, 0, {}});
}

ExprId ExpressionPool::Sub(ExprId a, ExprId b) {
  if (IsZero(b)) return a;
  if (a == b) return zero_;
  if (IsZero(a)) return Neg(b);
  if (IsConstant(a) && IsConstant(b)) return Constant(node(a).value - node(b).value);
  if (node(b).op == OpCode::kNeg) return Add(a, node(b).a);
  return Intern({OpCode::kSub, a, b, 0, {}});
}

ExprId ExpressionPool::Mul(ExprId a, ExprId b) {
  if (IsZero(a) || IsZero(b)) return zero_;
  if (a == one_) return b;
  if (b == one_) return a;
  if (IsConstant(a) && IsConstant(b)) return Constant(node(a).value * node(b).value);
  if (IsConstant(a) && node(a).value == Complex(-1.0)) return Neg(b);
  if (IsConstant(b) && node(b).value == Complex(-1.0)) return Neg(a);
  if (a == b) return Pow(a, 2);
  return Intern({OpCode::kMul, a, b, 0, {}});
}

ExprId ExpressionPool::Div(ExprId a, ExprId b) {
  if (b == one_) return a;
  if (IsZero(a)) return zero_;
  if (IsConstant(a) && IsConstant(b) && !IsZero(b)) {
    return Constant(node(a).value / node(b).value);
  }
  if (IsConstant(b) && !IsZero(b)) return Mul(Constant(1.0 / node(b).value), a);
  if (a == b) return one_;
  return Intern({OpCode::kDiv, a, b, 0, {}});
}

ExprId ExpressionPool::Neg(ExprId a) {
  if (IsConstant(a)) return Constant(-node(a).value);
  if (node(a).op == OpCode::kNeg) return node(a).a;
  return Intern({OpCode::kNeg, a, -1, 0, {}});
}

ExprId ExpressionPool::Pow(ExprId a, int exponent) {
  if (exponent == 0) return one_;
  if (exponent == 1) return a;
  if (IsConstant(a)) return Constant(std::pow(node(a).value, exponent));
  if (node(a).op == OpCode::kPow) return Pow(node(a).a, node(a).index * exponent);
  return Intern({OpCode::kPow, a, -1, exponent, {}});
}

ExprId ExpressionPool::DifferentiateByVariable(ExprId expr, int index) {
  std::unordered_map<ExprId, ExprId> memo;
  return Differentiate(expr, OpCode::kVariable, index, memo);
}

ExprId ExpressionPool::DifferentiateByParameter(ExprId expr, int index) {
  std::unordered_map<ExprId, ExprId> memo;
  return Differentiate(expr, OpCode::kParameter, index, memo);
}

ExprId ExpressionPool::Differentiate(ExprId expr, OpCode symbol_kind, int index,
                                     std::unordered_map<ExprId, ExprId>& memo) {
  if (auto it = memo.find(expr); it != memo.end()) return it->second;
  const ExprNode n = node(expr);  // copy: interning below may reallocate nodes_
  ExprId result = zero_;
  switch (n.op) {
    case OpCode::kConstant:
      break;
    case OpCode::kVariable:
    case OpCode::kParameter:
      result = (n.op == symbol_kind && n.index == index) ? one_ : zero_;
      break;
    case OpCode::kAdd:
      result = Add(Differentiate(n.a, symbol_kind, index, memo),
                   Differentiate(n.b, symbol_kind, index, memo));
      break;
    case OpCode::kSub:
      result = Sub(Differentiate(n.a, symbol_kind, index, memo),
                   Differentiate(n.b, symbol_kind, index, memo));
      break;
    case OpCode::kMul: {
      const ExprId da = Differentiate(n.a, symbol_kind, index, memo);
      const ExprId db = Differentiate(n.b, symbol_kind, index, memo);
      result = Add(Mul(da, n.b), Mul(n.a, db));
      break;
    }
    case OpCode::kDiv: {
      // (a/b)' = (a' - (a/b)·b') / b
      const ExprId da = Differentiate(n.a, symbol_kind, index, memo);
      const ExprId db = Differentiate(n.b, symbol_kind, index, memo);
      result = Div(Sub(da, Mul(expr, db)), n.b);
      break;
    }
    case OpCode::kNeg:
      result = Neg(Differentiate(n.a, symbol_kind, index, memo));
      break;
    case OpCode::kPow: {
      const ExprId da = Differentiate(n.a, symbol_kind, index, memo);
      result = Mul(Mul(Constant(static_cast<double>(n.index)), Pow(n.a, n.index - 1)), da);
      break;
    }
  }
  memo.emplace(expr, result);
  return result;
}

ExprId ExpressionPool::Substitute(ExprId expr, std::span<const ExprId> variable_images,
                                  std::span<const ExprId> parameter_images) {
  std::unordered_map<ExprId, ExprId> memo;
  std::function<ExprId(ExprId)> visit = [&](ExprId id) -> ExprId {
    if (auto it = memo.find(id); it != memo.end()) return it->second;
    const ExprNode n = node(id);
    ExprId result = id;
    switch (n.op) {
      case OpCode::kConstant:
        break;
      case OpCode::kVariable:
        if (!variable_images.empty()) result = variable_images[static_cast<std::size_t>(n.index)];
        break;
      case OpCode::kParameter:
        if (!parameter_images.empty()) {
          result = parameter_images[static_cast<std::size_t>(n.index)];
        }
        break;
      case OpCode::kAdd:
        result = Add(visit(n.a), visit(n.b));
        break;
      case OpCode::kSub:
        result = Sub(visit(n.a), visit(n.b));
        break;
      case OpCode::kMul:
        result = Mul(visit(n.a), visit(n.b));
        break;
      case OpCode::kDiv:
        result = Div(visit(n.a), visit(n.b));
        break;
      case OpCode::kNeg:
        result = Neg(visit(n.a));
        break;
      case OpCode::kPow:
        result = Pow(visit(n.a), n.index);
        break;
    }
    memo.emplace(id, result);
    return result;
  };
  return visit(expr);
}

Complex ExpressionPool::Evaluate(ExprId expr, std::span<const Complex> variables,
                                 std::span<const Complex> parameters) const {
  // Children always have smaller ids than their parents, so one pass in id order over the
  // nodes reachable from expr evaluates the DAG.
  std::vector<char> needed(static_cast<std::size_t>(expr) + 1, 0);
  needed[static_cast<std::size_t>(expr)] = 1;
  for (ExprId id = expr; id >= 0; --id) {
    if (!needed[static_cast<std::size_t>(id)]) continue;
    const ExprNode& n = node(id);
    if (n.a >= 0) needed[static_cast<std::size_t>(n.a)] = 1;
    if (n.b >= 0) needed[static_cast<std::size_t>(n.b)] = 1;
  }
  std::vector<Complex> value(needed.size());
  for (ExprId id = 0; id <= expr; ++id) {
    if (!needed[static_cast<std::size_t>(id)]) continue;
    const ExprNode& n = node(id);
    Complex& v = value[static_cast<std::size_t>(id)];
    auto at = [&value](ExprId i) { return value[static_cast<std::size_t>(i)]; };
    switch (n.op) {
      case OpCode::kConstant: v = n.value; break;
      case OpCode::kVariable: v = variables[static_cast<std::size_t>(n.index)]; break;
      case OpCode::kParameter: v = parameters[static_cast<std::size_t>(n.index)]; break;
      case OpCode::kAdd: v = at(n.a) + at(n.b); break;
      case OpCode::kSub: v = at(n.a) - at(n.b); break;
      case OpCode::kMul: v = at(n.a) * at(n.b); break;
      case OpCode::kDiv: v = at(n.a) / at(n.b); break;
      case OpCode::kNeg: v = -at(n.a); break;
      case OpCode::kPow: {
        Complex base = at(n.a);
        Complex acc = 1.0;
        for (int e = n.index; e > 0; e >>= 1) {
          if (e & 1) acc *= base;
          base *= base;
        }
        v = acc;
        break;
      }
    }
  }
  return value[static_cast<std::size_t>(expr)];
}

int ExpressionPool::Degree(ExprId expr, OpCode symbol_kind) const {
  std::vector<int> degree(static_cast<std::size_t>(expr) + 1, 0);
  for (ExprId id = 0; id <= expr; ++id) {
    const ExprNode& n = node(id);
    auto at = [&degree](ExprId i) { return degree[static_cast<std::size_t>(i)]; };
    int d = 0;
    switch (n.op) {
      case OpCode::kConstant: d = 0; break;
      case OpCode::kVariable:
      case OpCode::kParameter: d = n.op == symbol_kind ? 1 : 0; break;
      case OpCode::kAdd:
      case OpCode::kSub: d = (at(n.a) < 0 || at(n.b) < 0) ? -1 : std::max(at(n.a), at(n.b)); break;
      case OpCode::kMul: d = (at(n.a) < 0 || at(n.b) < 0) ? -1 : at(n.a) + at(n.b); break;
      case OpCode::kDiv: d = (at(n.b) != 0) ? -1 : at(n.a); break;
      case OpCode::kNeg: d = at(n.a); break;
      case OpCode::kPow: d = at(n.a) < 0 ? -1 : at(n.a) * n.index; break;
    }
    degree[static_cast<std::size_t>(id)] = d;
  }
  return degree[static_cast<std::size_t>(expr)];
}

int ExpressionPool::DegreeInVariables(ExprId expr) const { return Degree(expr, OpCode::kVariable); }
int ExpressionPool::DegreeInParameters(ExprId expr) const {
  return Degree(expr, OpCode::kParameter);
}

std::string ExpressionPool::ToString(ExprId expr, std::span<const std::string> variable_names,
                                     std::span<const std::string> parameter_names) const {
  const ExprNode& n = node(expr);
  auto wrap = [&](ExprId id) {
    const OpCode op = node(id).op;
    std::string s = ToString(id, variable_names, parameter_names);
    if (op == OpCode::kConstant || op == OpCode::kVariable || op == OpCode::kParameter) return s;
    return "(" + s + ")";
  };
  switch (n.op) {
    case OpCode::kConstant: return FormatComplex(n.value);
    case OpCode::kVariable: return variable_names[static_cast<std::size_t>(n.index)];
    case OpCode::kParameter: return parameter_names[static_cast<std::size_t>(n.index)];
    case OpCode::kAdd: return wrap(n.a) + " + " + wrap(n.b);
    case OpCode::kSub: return wrap(n.a) + " - " + wrap(n.b);
    case OpCode::kMul: return wrap(n.a) + "*" + wrap(n.b);
    case OpCode::kDiv: return wrap(n.a) + "/" + wrap(n.b);
    case OpCode::kNeg: return "-" + wrap(n.a);
    case OpCode::kPow: return wrap(n.a) + "^" + std::to_string(n.index);
  }
  return {};
}

// ---------------------------------------------------------------------------------------
// Parser: recursive descent over
//   expr  := term (('+' | '-') term)*
//   term  := unary (('*' | '/') unary)*
//   unary := ('-' | '+') unary | power
//   power := primary ('^' integer)?
//   primary := number | 'I' | identifier | '(' expr ')'
namespace {

class Parser {
 public:
  Parser(std::string_view text, std::span<const std::string> variables,
         std::span<const std::string> parameters, ExpressionPool& pool)
      : text_(text), variables_(variables), parameters_(parameters), pool_(pool) {}

  std::expected<ExprId, ParseError> Parse() {
    SkipSpace();
    if (pos_ == text_.size()) return Error(0, "empty expression");
    std::optional<ExprId> e = ParseSum();
    if (!e) return std::unexpected(error_);
    SkipSpace();
    if (pos_ != text_.size()) {
      if (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '(') {
        return Error(pos_, "expected an operator (write products with '*')");
      }
      return Error(pos_, std::string("unexpected '") + text_[pos_] + "'");
    }
    return *e;
  }

 private:
  std::unexpected<ParseError> Error(std::size_t position, std::string message) {
    error_ = ParseError{position, std::move(message)};
    return std::unexpected(error_);
  }
  std::optional<ExprId> Fail(std::size_t position, std::string message) {
    if (!failed_) error_ = ParseError{position, std::move(message)};
    failed_ = true;
    return std::nullopt;
  }
  void SkipSpace() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool Accept(char c) {
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }

  std::optional<ExprId> ParseSum() {
    std::optional<ExprId> left = ParseProduct();
    if (!left) return std::nullopt;
    while (true) {
      if (Accept('+')) {
        std::optional<ExprId> right = ParseProduct();
        if (!right) return std::nullopt;
        left = pool_.Add(*left, *right);
      } else if (Accept('-')) {
        std::optional<ExprId> right = ParseProduct();
        if (!right) return std::nullopt;
        left = pool_.Sub(*left, *right);
      } else {
        return left;
      }
    }
  }

  std::optional<ExprId> ParseProduct() {
    std::optional<ExprId> left = ParseUnary();
    if (!left) return std::nullopt;
    while (true) {
      SkipSpace();
      if (pos_ + 1 < text_.size() && text_[pos_] == '*' && text_[pos_ + 1] == '*') {
        return left;  // "**" is a power; handled in ParsePower
      }
      if (Accept('*')) {
        std::optional<ExprId> right = ParseUnary();
        if (!right) return std::nullopt;
        left = pool_.Mul(*left, *right);
      } else if (Accept('/')) {
        const std::size_t at = pos_;
        std::optional<ExprId> right = ParseUnary();
        if (!right) return std::nullopt;
        if (pool_.IsZero(*right)) return Fail(at, "division by zero");
        left = pool_.Div(*left, *right);
      } else {
        return left;
      }
    }
  }

  std::optional<ExprId> ParseUnary() {
    if (Accept('-')) {
      std::optional<ExprId> operand = ParseUnary();
      if (!operand) return std::nullopt;
      return pool_.Neg(*operand);
    }
    if (Accept('+')) return ParseUnary();
    return ParsePower();
  }

  std::optional<ExprId> ParsePower() {
    std::optional<ExprId> base = ParsePrimary();
    if (!base) return std::nullopt;
    SkipSpace();
    bool power = false;
    if (pos_ < text_.size() && text_[pos_] == '^') {
      ++pos_;
      power = true;
    } else if (pos_ + 1 < text_.size() && text_[pos_] == '*' && text_[pos_ + 1] == '*') {
      pos_ += 2;
      power = true;
    }
    if (!power) return base;
    SkipSpace();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    if (start == pos_) return Fail(start, "expected a non-negative integer exponent");
    int exponent = 0;
    auto [ptr, ec] = std::from_chars(text_.data() + start, text_.data() + pos_, exponent);
    if (ec != std::errc() || exponent > 1000) return Fail(start, "exponent too large");
    (void)ptr;
    if (pos_ < text_.size() && (text_[pos_] == '.' || text_[pos_] == 'e')) {
      return Fail(start, "expected a non-negative integer exponent");
    }
    return pool_.Pow(*base, exponent);
  }

  std::optional<ExprId> ParsePrimary() {
    SkipSpace();
    if (pos_ == text_.size()) return Fail(pos_, "unexpected end of expression");
    const char c = text_[pos_];
    if (c == '(') {
      const std::size_t open = pos_;
      ++pos_;
      std::optional<ExprId> inner = ParseSum();
      if (!inner) return std::nullopt;
      if (!Accept(')')) {
        SkipSpace();
        return Fail(pos_ == text_.size() ? open : pos_,
                    pos_ == text_.size() ? "unclosed '('" : "expected ')'");
      }
      return inner;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return ParseNumber();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const std::size_t start = pos_;
      while (pos_ < text_.size() &&
             (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) {
        ++pos_;
      }
      const std::string name(text_.substr(start, pos_ - start));
      if (name == "I") return pool_.Constant(Complex(0.0, 1.0));
      for (std::size_t i = 0; i < variables_.size(); ++i) {
        if (variables_[i] == name) return pool_.Variable(static_cast<int>(i));
      }
      for (std::size_t i = 0; i < parameters_.size(); ++i) {
        if (parameters_[i] == name) return pool_.Parameter(static_cast<int>(i));
      }
      return Fail(start, "unknown name '" + name + "' (not a variable or parameter)");
    }
    return Fail(pos_, std::string("unexpected '") + c + "'");
  }

  std::optional<ExprId> ParseNumber() {
    const std::size_t start = pos_;
    double value = 0;
    auto [ptr, ec] = std::from_chars(text_.data() + pos_, text_.data() + text_.size(), value);
    if (ec != std::errc()) return Fail(start, "malformed number");
    pos_ = static_cast<std::size_t>(ptr - text_.data());
    if (pos_ < text_.size() &&
        (std::isalpha(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) {
      return Fail(pos_, "expected an operator after a number (write products with '*')");
    }
    return pool_.Constant(value);
  }

  std::string_view text_;
  std::span<const std::string> variables_;
  std::span<const std::string> parameters_;
  ExpressionPool& pool_;
  std::size_t pos_ = 0;
  bool failed_ = false;
  ParseError error_;
};

}  // namespace

std::expected<ExprId, ParseError> ParseExpression(std::string_view text,
                                                  std::span<const std::string> variables,
                                                  std::span<const std::string> parameters,
                                                  ExpressionPool& pool) {
  return Parser(text, variables, parameters, pool).Parse();
}

}  // namespace synth
