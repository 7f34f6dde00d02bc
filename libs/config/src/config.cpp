#include "vdt/config/config.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

namespace vdt::config {
namespace {

std::string where(const std::string& file, int line, int column) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line) + ":" + std::to_string(column);
  return s;
}

// A mapping's key as text. YAML allows a list or a mapping as a key ("{[3, 0, 0]: 1}"); no configuration of
// ours has one, and yaml-cpp would throw its own BadConversion for it, so it is refused here, at its place.
std::string key_text(const YAML::Node& key, const std::string& source, const std::string& parent) {
  if (key.IsScalar()) return key.Scalar();
  const auto mark = key.Mark();
  const bool known = mark.line >= 0;
  throw ConfigError(source, known ? mark.line + 1 : 0, known ? mark.column + 1 : 0, parent,
                    "a key must be a plain word, not a list or a mapping");
}

std::string join(const std::vector<std::string>& words) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : ", ") + w;
  return s;
}

template <class Int>
Int parse_integer(const Node& n, const std::string& text) {
  if (text.empty()) n.fail("expected an integer, found an empty value");
  size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &used, 0);
  } catch (const std::exception&) {
    n.fail("expected an integer, found '" + text + "'");
  }
  if (used != text.size()) n.fail("expected an integer, found '" + text + "'");
  if (v < static_cast<long long>(std::numeric_limits<Int>::min()) ||
      (v > 0 && static_cast<unsigned long long>(v) > static_cast<unsigned long long>(std::numeric_limits<Int>::max())))
    n.fail("integer " + text + " is out of range");
  return static_cast<Int>(v);
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, int column, std::string key, std::string reason)
    : std::runtime_error(where(file, line, column) + ": " + (key.empty() ? std::string() : "key '" + key + "': ") +
                         reason),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      reason_(std::move(reason)) {}

Node::Node(YAML::Node node, std::string path, std::shared_ptr<DocumentState> state)
    : node_(std::move(node)), path_(std::move(path)), state_(std::move(state)) {}

std::string Node::child_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void Node::fail(const std::string& reason) const {
  const auto mark = node_.Mark();
  const bool known = mark.line >= 0;
  throw ConfigError(state_->source, known ? mark.line + 1 : 0, known ? mark.column + 1 : 0, path_, reason);
}

std::optional<Node> Node::find(std::string_view key) const {
  if (!node_.IsMap()) fail("expected a mapping with key '" + std::string(key) + "'");
  // Iterate instead of operator[]: operator[] on a const node can't insert, but iteration keeps the marks.
  for (const auto& kv : node_) {
    if (key_text(kv.first, state_->source, path_) == key) {
      state_->used.insert(child_path(key));
      return Node(kv.second, child_path(key), state_);
    }
  }
  return std::nullopt;
}

Node Node::child(std::string_view key) const {
  auto n = find(key);
  if (!n) fail("missing required key '" + std::string(key) + "'");
  return *n;
}

bool Node::has(std::string_view key) const { return node_.IsMap() && node_[std::string(key)].IsDefined(); }

template <>
std::string Node::as<std::string>() const {
  if (!node_.IsScalar()) fail("expected a scalar value");
  return node_.Scalar();
}

template <>
bool Node::as<bool>() const {
  if (!node_.IsScalar()) fail("expected true or false");
  const auto& s = node_.Scalar();
  if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "False" || s == "no" || s == "off") return false;
  fail("expected true or false, found '" + s + "'");
}

template <>
double Node::as<double>() const {
  if (!node_.IsScalar()) fail("expected a number");
  const auto& s = node_.Scalar();
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    fail("expected a number, found '" + s + "'");
  }
  if (used != s.size()) fail("expected a number, found '" + s + "'");
  if (!std::isfinite(v)) fail("expected a finite number, found '" + s + "'");
  return v;
}

template <>
int Node::as<int>() const {
  if (!node_.IsScalar()) fail("expected an integer");
  return parse_integer<int>(*this, node_.Scalar());
}

template <>
unsigned Node::as<unsigned>() const {
  if (!node_.IsScalar()) fail("expected an integer");
  return parse_integer<unsigned>(*this, node_.Scalar());
}

template <>
long Node::as<long>() const {
  if (!node_.IsScalar()) fail("expected an integer");
  return parse_integer<long>(*this, node_.Scalar());
}

template <>
std::vector<double> Node::as<std::vector<double>>() const {
  if (!node_.IsSequence()) fail("expected a list of numbers");
  std::vector<double> out;
  for (const auto& e : elements()) out.push_back(e.as<double>());
  return out;
}

template <>
std::vector<std::string> Node::as<std::vector<std::string>>() const {
  if (!node_.IsSequence()) fail("expected a list of strings");
  std::vector<std::string> out;
  for (const auto& e : elements()) out.push_back(e.as<std::string>());
  return out;
}

double Node::get_in(std::string_view key, double lo, double hi) const {
  Node n = child(key);
  double v = n.as<double>();
  if (v < lo || v > hi) {
    std::ostringstream r;
    r << "value " << v << " is outside [" << lo << ", " << hi << "]";
    n.fail(r.str());
  }
  return v;
}

double Node::get_in(std::string_view key, double lo, double hi, double fallback) const {
  return has(key) ? get_in(key, lo, hi) : fallback;
}

double Node::get_degrees(std::string_view key, double lo_deg, double hi_deg) const {
  return get_in(key, lo_deg, hi_deg) * std::numbers::pi / 180.0;
}

double Node::get_degrees(std::string_view key, double lo_deg, double hi_deg, double fallback_rad) const {
  return has(key) ? get_degrees(key, lo_deg, hi_deg) : fallback_rad;
}

std::filesystem::path Node::get_path(std::string_view key) const {
  std::filesystem::path p = get<std::string>(key);
  if (p.empty()) child(key).fail("expected a file path, found an empty value");
  if (p.is_relative() && state_->source.front() != '<') p = std::filesystem::path(state_->source).parent_path() / p;
  return p.lexically_normal();
}

std::string Node::get_choice(std::string_view key, const std::vector<std::string>& choices) const {
  Node n = child(key);
  auto v = n.as<std::string>();
  for (const auto& c : choices)
    if (c == v) return v;
  n.fail("'" + v + "' is not one of: " + join(choices));
}

std::string Node::get_choice(std::string_view key, const std::vector<std::string>& choices,
                             const std::string& fallback) const {
  return has(key) ? get_choice(key, choices) : fallback;
}

std::vector<Node> Node::elements() const {
  if (!node_.IsSequence()) fail("expected a list");
  std::vector<Node> out;
  size_t i = 0;
  for (const auto& e : node_) {
    std::string p = path_ + "[" + std::to_string(i++) + "]";
    state_->used.insert(p);
    out.emplace_back(e, p, state_);
  }
  return out;
}

std::vector<std::string> Node::keys() const {
  if (!node_.IsMap()) fail("expected a mapping");
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(key_text(kv.first, state_->source, path_));
  return out;
}

void Node::accept_any() const { state_->accepted_subtrees.insert(path_); }

Document::Document(YAML::Node root, std::shared_ptr<DocumentState> state)
    : root_(std::move(root)), state_(std::move(state)) {}

Document Document::parse(const std::string& text, const std::string& source_name) {
  auto state = std::make_shared<DocumentState>();
  state->source = source_name;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(source_name, 1, 1, "", "the top level must be a mapping of keys");
  return Document(root, state);
}

Document Document::load_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string(), 0, 0, "", "cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse(buffer.str(), file.string());
}

Node Document::root() const { return Node(root_, "", state_); }

namespace {
void collect_unknown(const YAML::Node& node, const std::string& path, const DocumentState& state,
                     std::vector<std::string>& out) {
  if (state.accepted_subtrees.count(path)) return;
  if (node.IsMap()) {
    for (const auto& kv : node) {
      std::string key = key_text(kv.first, state.source, path);
      std::string p = path.empty() ? key : path + "." + key;
      if (!state.used.count(p)) {
        out.push_back(p + " (line " + std::to_string(kv.first.Mark().line + 1) + ")");
        continue;
      }
      collect_unknown(kv.second, p, state, out);
    }
  } else if (node.IsSequence()) {
    size_t i = 0;
    for (const auto& e : node) {
      std::string p = path + "[" + std::to_string(i++) + "]";
      if (state.used.count(p)) collect_unknown(e, p, state, out);
    }
  }
}
}  // namespace

std::vector<std::string> Document::unknown_keys() const {
  std::vector<std::string> out;
  collect_unknown(root_, "", *state_, out);
  return out;
}

void Document::reject_unknown_keys() const {
  auto unknown = unknown_keys();
  if (unknown.empty()) return;
  throw ConfigError(state_->source, 0, 0, "", "unknown key(s), not used by this program: " + join(unknown));
}

}  // namespace vdt::config
