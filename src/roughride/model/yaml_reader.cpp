// The reading machinery of the model files (yaml_reader.hpp): the tree's
// checks, the parameters and their expressions (muparser) with the --set
// overrides, and the field readers.
#include "yaml_reader.hpp"

#include <deque>
#include <muParser.h>

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdlib>

namespace roughride::detail {

namespace {

bool valid_utf8(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    const int extra = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xE ? 2 : (c >> 3) == 0x1E ? 3 : -1;
    if (extra < 0 || i + std::size_t(extra) >= s.size()) return false;
    for (int k = 1; k <= extra; ++k)
      if ((static_cast<unsigned char>(s[i + std::size_t(k)]) >> 6) != 0x2) return false;
    i += std::size_t(extra) + 1;
  }
  return true;
}

bool hexadecimal(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '+' || s[i] == '-')) ++i;
  return i + 1 < s.size() && s[i] == '0' && (s[i + 1] == 'x' || s[i + 1] == 'X');
}

bool valid_parameter_name(const std::string& n) {
  if (n.empty() || !(std::isalpha(static_cast<unsigned char>(n[0])))) return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

bool parse_plain_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  while (end && *end == ' ') ++end;
  return end && *end == '\0';
}

}  // namespace

// Before anything reads the tree: every key is a plain scalar and appears
// once per mapping, and all text is UTF-8 (it goes into JSON output).
void YamlReader::check_tree(const YAML::Node& n, const std::string& path) {
  if (n.IsScalar() && !valid_utf8(n.Scalar())) fail(n, path, "text is not valid UTF-8");
  if (n.IsSequence())
    for (std::size_t i = 0; i < n.size(); ++i) check_tree(n[i], fmt::format("{}[{}]", path, i));
  if (!n.IsMap()) return;
  std::map<std::string, int> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    if (!it->first.IsScalar())
      fail(it->first, path.empty() ? "(key)" : path + ".(key)", "a key must be a plain name, not a list or a mapping");
    const std::string key = it->first.Scalar();
    const std::string field = path.empty() ? key : path + "." + key;
    if (!valid_utf8(key)) fail(it->first, path, "a key is not valid UTF-8");
    if (const auto prev = seen.find(key); prev != seen.end())
      fail(it->first, field, fmt::format("duplicate key: '{}' is used twice in this mapping (first on line {})", key, prev->second));
    seen.emplace(key, line(it->first));
    check_tree(it->second, field);
  }
}

void YamlReader::check_overrides_used(const std::string& model) {
  std::set<std::string> used = field_uses_;
  std::vector<std::string> todo(used.begin(), used.end());
  while (!todo.empty()) {
    const std::string p = todo.back();
    todo.pop_back();
    if (const auto it = parameter_uses_.find(p); it != parameter_uses_.end())
      for (const auto& q : it->second)
        if (used.insert(q).second) todo.push_back(q);
  }
  for (const auto& [name, value] : overrides_)
    if (!used.count(name))
      throw InputError(file_, 0, "--set " + name,
                       fmt::format("parameter '{}' of model '{}' is used by no field, so setting it would change "
                                   "nothing", name, model));
}

// The file's own text with the --set values written over the parameters'
// values (expressions and comments elsewhere untouched).
std::string YamlReader::apply_overrides_to_text(std::string text) const {
  std::map<std::size_t, std::pair<std::size_t, std::string>> edits;  // begin -> end, replacement (last --set wins)
  for (const auto& [node, value] : overridden_nodes_) {
    if (node.Mark().pos < 0 || std::size_t(node.Mark().pos) > text.size() || !node.IsScalar())
      fail(node, "parameters", "--set cannot rewrite this value in the file's text");
    const std::size_t begin = std::size_t(node.Mark().pos);
    std::size_t end = std::string::npos;
    const char q = begin < text.size() ? text[begin] : '\0';
    if (q == '"' || q == '\'') {
      for (std::size_t i = begin + 1; i < text.size() && text[i] != '\n'; ++i) {
        if (q == '"' && text[i] == '\\') {
          ++i;
        } else if (text[i] == q) {
          if (q == '\'' && i + 1 < text.size() && text[i + 1] == q) {
            ++i;
            continue;
          }
          end = i + 1;
          break;
        }
      }
    } else if (text.compare(begin, node.Scalar().size(), node.Scalar()) == 0) {
      end = begin + node.Scalar().size();
    }
    if (end == std::string::npos)
      fail(node, "parameters", "--set cannot rewrite this value in the file's text (write it on one line)");
    edits[begin] = {end, fmt::format("{}", value)};
  }
  for (auto it = edits.rbegin(); it != edits.rend(); ++it)
    text.replace(it->first, it->second.first - it->first, it->second.second);
  if (!text.empty() && text.back() != '\n') text += '\n';
  return text;
}

void YamlReader::check_keys(const YAML::Node& map, const std::string& path,
                            std::initializer_list<const char*> allowed) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      fail(it->first, path.empty() ? key : path + "." + key, fmt::format("unknown key {} (allowed: {})", excerpt(key), list));
    }
  }
}

YAML::Node YamlReader::required_map(const YAML::Node& parent, const char* key, const std::string& path) {
  const std::string field = path.empty() ? key : path + "." + key;
  if (!parent[key]) fail(parent, field, "missing required field");
  YAML::Node n = parent[key];
  if (!n.IsMap()) fail(n, field, "must be a mapping");
  return n;
}

// A scalar name (of a body, point, …) from a list entry.
std::string YamlReader::name_at(const YAML::Node& n, const std::string& field) {
  if (!n.IsScalar()) fail(n, field, "must be a name");
  return n.Scalar();
}

std::string YamlReader::text_field(const YAML::Node& parent, const char* key, const std::string& path, bool required) {
  const std::string field = path.empty() ? key : path + "." + key;
  if (!parent[key]) {
    if (required) fail(parent, field, "missing required field");
    return "";
  }
  if (!parent[key].IsScalar()) fail(parent[key], field, "must be a text value");
  return parent[key].as<std::string>();
}

// Evaluates an expression with the resolved parameters. Throws mu::Parser::exception_type.
// The names the expression uses are added to *used.
namespace {
// muparser asks for each name an expression uses (its variable factory), so
// an evaluation costs what the expression names, not what the file defines:
// defining every parameter for every expression made a file of n
// expressions over n parameters take n² steps.
struct ParameterLookup {
  const std::map<std::string, double>* params;
  std::deque<double> values;  // stable addresses for muparser
};
double* lookup_parameter(const char* name, void* data) {
  auto* lookup = static_cast<ParameterLookup*>(data);
  const auto it = lookup->params->find(name);
  if (it == lookup->params->end())
    throw mu::Parser::exception_type(fmt::format("unknown name \"{}\"", name));
  lookup->values.push_back(it->second);
  return &lookup->values.back();
}

double* any_name(const char*, void* data) { return static_cast<double*>(data); }

// The names an expression uses (muparser parses it without evaluating);
// empty when it does not parse, which evaluate() then reports.
std::vector<std::string> names_in(const std::string& expr) {
  std::vector<std::string> names;
  double dummy = 0;
  try {
    mu::Parser p;
    p.SetVarFactory(any_name, &dummy);
    p.SetExpr(expr);
    for (const auto& [name, ptr] : p.GetUsedVar()) names.push_back(name);
  } catch (const mu::Parser::exception_type&) {
  }
  return names;
}
}  // namespace

double YamlReader::evaluate(const std::string& expr, std::set<std::string>* used) const {
  mu::Parser p;
  ParameterLookup lookup{&params_, {}};
  p.SetVarFactory(lookup_parameter, &lookup);
  p.SetExpr(expr);
  const double v = p.Eval();
  if (used)
    for (const auto& [name, ptr] : p.GetUsedVar()) used->insert(name);
  return v;
}

// A numeric field. Replaces an expression by its value in the tree, so the
// emitted YAML shows resolved numbers.
double YamlReader::number(YAML::Node n, const std::string& field) {
  if (!n.IsScalar()) fail(n, field, "must be a number or an expression");
  const std::string s = n.Scalar();
  if (hexadecimal(s)) fail(n, field, fmt::format("'{}': hexadecimal numbers are not accepted (write it in decimal)", s));
  double v = 0;
  if (!parse_plain_number(s, v)) {
    try {
      v = evaluate(s, &field_uses_);
    } catch (const mu::Parser::exception_type& e) {
      fail(n, field, fmt::format("cannot evaluate '{}': {}", s, e.GetMsg()));
    }
    resolved_.emplace_back(n, v);
  }
  if (!std::isfinite(v)) fail(n, field, fmt::format("'{}' is not a finite number", s));
  return v;
}

double YamlReader::optional_number(const YAML::Node& parent, const char* key, const std::string& path,
                                   double fallback) {
  if (!parent[key]) return fallback;
  return number(parent[key], path + "." + key);
}

double YamlReader::required_number(const YAML::Node& parent, const char* key, const std::string& path) {
  if (!parent[key]) fail(parent, path + "." + key, "missing required field");
  return number(parent[key], path + "." + key);
}

Eigen::Vector3d YamlReader::vector3(const YAML::Node& n, const std::string& field) {
  if (!n.IsSequence() || n.size() != 3) fail(n, field, "must be a list of three numbers [x, y, z]");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = number(n[i], fmt::format("{}[{}]", field, i));
  return v;
}

// "x", "-z", or [ax, ay, az]; returned normalised.
Eigen::Vector3d YamlReader::axis(const YAML::Node& n, const std::string& field) {
  Eigen::Vector3d a;
  if (n.IsScalar()) {
    std::string s = n.Scalar();
    double sign = 1;
    if (!s.empty() && (s[0] == '-' || s[0] == '+')) {
      sign = s[0] == '-' ? -1 : 1;
      s = s.substr(1);
    }
    if (s == "x" || s == "roll") a = Eigen::Vector3d::UnitX();
    else if (s == "y") a = Eigen::Vector3d::UnitY();
    else if (s == "z" || s == "yaw") a = Eigen::Vector3d::UnitZ();
    else if (s == "pitch") a = -Eigen::Vector3d::UnitY();  // nose-up pitch is a rotation about −y
    else fail(n, field, fmt::format("unknown axis '{}' (use x, y, z, roll, pitch, yaw or [ax, ay, az])", n.Scalar()));
    a *= sign;
  } else {
    a = vector3(n, field);
  }
  if (a.norm() < 1e-12) fail(n, field, "axis must not be the zero vector");
  return a.normalized();
}

Dof YamlReader::dof(const YAML::Node& n, const std::string& field) {
  if (n.IsScalar()) {
    const std::string s = n.Scalar();
    for (int i = 0; i < 6; ++i)
      if (s == dof_name(Dof(i))) return Dof(i);
  }
  fail(n, field, "must be one of x, y, z, roll, pitch, yaw");
}

std::vector<std::pair<double, double>> YamlReader::table(const YAML::Node& n, const std::string& field) {
  if (!n.IsSequence() || n.size() < 2) fail(n, field, "must be a list of at least two [x, F] pairs");
  std::vector<std::pair<double, double>> t;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string f = fmt::format("{}[{}]", field, i);
    if (!n[i].IsSequence() || n[i].size() != 2) fail(n[i], f, "must be a pair [x, F]");
    t.emplace_back(number(n[i][0], f + "[0]"), number(n[i][1], f + "[1]"));
    if (i > 0 && !(t[i].first > t[i - 1].first)) fail(n[i], f, "abscissae must increase strictly");
  }
  return t;
}

void YamlReader::resolve_parameters(YAML::Node params, ModelDescription& m) {
  std::set<std::string> overridden;
  for (const auto& [name, value] : overrides_) {
    if (!params || !params[name])
      throw InputError(file_, 0, "--set " + name, fmt::format("model '{}' has no parameter '{}'", m.name, name));
    params_[name] = value;
    overridden.insert(name);
    overridden_nodes_.emplace_back(params[name], value);
  }
  if (!params) return;
  if (!params.IsMap()) fail(params, "parameters", "must be a mapping of names to numbers or expressions");
  if (params.size() > kMaxModelParameters)
    fail(params, "parameters",
         fmt::format("{} parameters: a model file may define at most {}", params.size(), kMaxModelParameters));
  // Evaluate in dependency order (Kahn's): each expression is parsed once for
  // the names it uses, so a chain of n parameters written in any order costs
  // n evaluations, not n² sweeps.
  std::map<std::string, YAML::Node> pending;
  for (auto it = params.begin(); it != params.end(); ++it) {
    const std::string name = it->first.as<std::string>();
    if (!valid_parameter_name(name))
      fail(it->first, "parameters." + name,
           "a parameter name is a letter followed by letters, digits or underscores (and not _pi or _e)");
    if (overridden.count(name)) continue;
    const YAML::Node node = it->second;
    if (!node.IsScalar()) fail(node, "parameters." + name, "must be a number or an expression");
    if (hexadecimal(node.Scalar()))
      fail(node, "parameters." + name,
           fmt::format("'{}': hexadecimal numbers are not accepted (write it in decimal)", node.Scalar()));
    double v = 0;
    if (parse_plain_number(node.Scalar(), v))
      params_[name] = v;
    else
      pending.emplace(name, node);
  }
  std::map<std::string, std::vector<std::string>> dependents;  // a pending parameter -> the pending ones using it
  std::map<std::string, std::size_t> waiting;                   // a pending parameter -> how many it still needs
  std::vector<std::string> ready;
  for (const auto& [name, node] : pending) {
    std::size_t needs = 0;
    for (const std::string& used : names_in(node.Scalar()))
      if (pending.count(used) && used != name) {
        dependents[used].push_back(name);
        ++needs;
      } else if (used == name) {
        fail(node, "parameters." + name, fmt::format("'{}' uses itself", node.Scalar()));
      }
    waiting[name] = needs;
    if (needs == 0) ready.push_back(name);
  }
  while (!ready.empty()) {
    const std::string name = ready.back();
    ready.pop_back();
    const YAML::Node& node = pending.at(name);
    try {
      params_[name] = evaluate(node.Scalar(), &parameter_uses_[name]);
    } catch (const mu::Parser::exception_type& e) {
      fail(node, "parameters." + name, fmt::format("cannot evaluate '{}' ({})", node.Scalar(), e.GetMsg()));
    }
    for (const std::string& d : dependents[name])
      if (--waiting[d] == 0) ready.push_back(d);
  }
  for (const auto& [name, node] : pending)
    if (!params_.count(name))
      fail(node, "parameters." + name,
           fmt::format("cannot evaluate '{}': its parameters depend on one another in a cycle", node.Scalar()));
  for (auto it = params.begin(); it != params.end(); ++it) {
    const std::string name = it->first.as<std::string>();
    const double v = params_.at(name);
    if (!std::isfinite(v)) fail(it->second, "parameters." + name, "is not a finite number");
    double plain = 0;
    if (overridden.count(name) || !parse_plain_number(it->second.Scalar(), plain)) resolved_.emplace_back(it->second, v);
    m.parameters.emplace_back(name, v);
  }
}

}  // namespace roughride::detail
