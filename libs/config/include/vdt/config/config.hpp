// Configuration files: YAML read through a checked accessor. Every error names the file, the line and column,
// the key path and the reason; keys present in a file but never read by the program are reported too, because
// a misspelt key that is silently ignored is how a flight test runs with the wrong gains.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace vdt::config {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, int column, std::string key, std::string reason);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based, 0 when unknown
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string reason_;
};

// Bookkeeping shared by every Node of one Document: the file name and which keys were read.
struct DocumentState {
  std::string source;
  std::set<std::string> used;
  std::set<std::string> accepted_subtrees;
};

class Node {
 public:
  Node(YAML::Node node, std::string path, std::shared_ptr<DocumentState> state);

  // Required child of a mapping; a missing key is an error.
  Node child(std::string_view key) const;
  // Optional child of a mapping.
  std::optional<Node> find(std::string_view key) const;
  bool has(std::string_view key) const;

  template <class T>
  T get(std::string_view key) const {
    return child(key).as<T>();
  }
  template <class T>
  T get(std::string_view key, const T& fallback) const {
    auto n = find(key);
    return n ? n->as<T>() : fallback;
  }
  // A number that must lie within [lo, hi].
  double get_in(std::string_view key, double lo, double hi) const;
  double get_in(std::string_view key, double lo, double hi, double fallback) const;
  // An angle written in degrees in the file (key ends in _deg by convention), returned in radians.
  double get_degrees(std::string_view key, double lo_deg, double hi_deg) const;
  double get_degrees(std::string_view key, double lo_deg, double hi_deg, double fallback_rad) const;
  // A file path; a relative one is taken relative to the directory of the config file it is written in.
  std::filesystem::path get_path(std::string_view key) const;
  // One of a fixed set of words.
  std::string get_choice(std::string_view key, const std::vector<std::string>& choices) const;
  std::string get_choice(std::string_view key, const std::vector<std::string>& choices,
                         const std::string& fallback) const;

  // Scalar conversion: bool, integers, double, std::string; and std::vector<double>.
  template <class T>
  T as() const;

  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  std::vector<Node> elements() const;  // of a sequence
  std::vector<std::string> keys() const;  // of a mapping

  // Marks the whole subtree as read (for free-form sections such as metadata).
  void accept_any() const;

  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& reason) const;

 private:
  std::string child_path(std::string_view key) const;

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<DocumentState> state_;
};

template <>
std::string Node::as<std::string>() const;
template <>
bool Node::as<bool>() const;
template <>
double Node::as<double>() const;
template <>
int Node::as<int>() const;
template <>
unsigned Node::as<unsigned>() const;
template <>
long Node::as<long>() const;
template <>
std::vector<double> Node::as<std::vector<double>>() const;
template <>
std::vector<std::string> Node::as<std::vector<std::string>>() const;

class Document {
 public:
  static Document load_file(const std::filesystem::path& file);
  static Document parse(const std::string& text, const std::string& source_name);

  Node root() const;
  // Keys of the file that the program never read, each as "key (line N)".
  std::vector<std::string> unknown_keys() const;
  // Throws a ConfigError listing every unknown key.
  void reject_unknown_keys() const;
  const std::string& source() const { return state_->source; }

 private:
  Document(YAML::Node root, std::shared_ptr<DocumentState> state);

  YAML::Node root_;
  std::shared_ptr<DocumentState> state_;
};

}  // namespace vdt::config
