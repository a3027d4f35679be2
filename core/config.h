#pragma once
// Typed, validated configuration read from YAML (parsed by core/yaml_tree.h).
//
// Modules never open files: a tool opens the file once (ConfigFile), hands each module its
// section (ConfigNode), and each module fills its own options struct from it. Every getter
// checks type and range and throws core::Error naming the file and the full key path
// ("configs/paper.yaml: key 'filter.sigma_jerk_mps3': expected a number, got a string").
// After all modules have read their sections, ConfigFile::CheckAllKeysUsed() rejects keys
// nobody read, so a misspelt key cannot silently fall back to its default.
//
// A file may start from another: a top-level `base: FILE` (relative to this file's folder)
// loads FILE first, and this file's keys replace FILE's, key by key within sections (a list
// is replaced whole). Bases may chain; a cycle is refused. Errors name the file the key came
// from (for a missing key, the file that was opened).

#include <Eigen/Core>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>


namespace mimic::core {

// Inclusive bounds for a numeric value.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  static Range AtLeast(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
  static Range Positive() { return {std::numeric_limits<double>::min(), std::numeric_limits<double>::infinity()}; }
  static Range Between(double lo, double hi) { return {lo, hi}; }
};

struct ConfigState;
struct YamlNode;

// A value as a getter returned it, typed by the getter (GetVector and the matrices: the numbers
// in order).
using ConfigValue = std::variant<bool, int, double, std::string, std::vector<double>>;

// What the getters did with one key (ConfigFile::Keys): the default a Get* getter was given
// (none when only Require* read it), and the value the file holds (none when it is absent).
// `read` is false for a key that was only asked about (Has) and that no file holds: a section
// or value the code can read, missing here.
struct ConfigKeyUse {
  bool read = false;
  std::optional<ConfigValue> default_value;
  std::optional<ConfigValue> file_value;
};

class ConfigNode {
 public:
  // True when the key is present (it counts as read only once a getter reads it).
  bool Has(const std::string& key) const;

  // A required nested map.
  ConfigNode Section(const std::string& key) const;
  // Marks the whole subtree under `key` (when present) as read without reading it: a section
  // that belongs to another tool, which validates it when it runs (tools/common/app_config.h).
  void PassOver(const std::string& key) const;
  // The elements of a required sequence of maps (e.g. the known features).
  std::vector<ConfigNode> Sequence(const std::string& key) const;

  // Values with a default used when the key is absent.
  double GetDouble(const std::string& key, double default_value, Range range = {}) const;
  int GetInt(const std::string& key, int default_value, Range range = {}) const;
  bool GetBool(const std::string& key, bool default_value) const;
  std::string GetString(const std::string& key, const std::string& default_value,
                        const std::vector<std::string>& allowed = {}) const;
  // A flat list of exactly `size` numbers.
  Eigen::VectorXd GetVector(const std::string& key, const Eigen::VectorXd& default_value,
                            Range range = {}) const;

  // Required values: absence is an error.
  double RequireDouble(const std::string& key, Range range = {}) const;
  int RequireInt(const std::string& key, Range range = {}) const;
  std::string RequireString(const std::string& key, const std::vector<std::string>& allowed = {}) const;
  Eigen::VectorXd RequireVector(const std::string& key, int size, Range range = {}) const;
  // A matrix written either as EuRoC does ({rows, cols, data: [...]}, row-major) or as a flat
  // list of rows*cols numbers.
  Eigen::MatrixXd RequireMatrix(const std::string& key, int rows, int cols) const;

  // "FILE: key 'PATH.KEY': MESSAGE"; for callers that validate relations between keys.
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;

  const std::string& path() const { return path_; }  // dotted path of this node, "" at root
  const std::string& file() const;

 private:
  friend class ConfigFile;
  // One node per file of the chain, by index (the opened file first, then its bases); a file
  // that does not have this section holds an empty node.
  ConfigNode(std::shared_ptr<ConfigState> state, std::vector<const YamlNode*> nodes,
             std::string path);
  // The child node from the first file that has it (nullptr: none has it); marks it read when
  // `mark_used`.
  const YamlNode* Child(const std::string& key, bool mark_used = true) const;
  // The index of the first file that has `key`; when none has it, of the first file that holds
  // this section (0, the opened file, at the top level).
  int LayerOf(const std::string& key) const;
  // A node list (one slot per file of the chain) holding `node` in slot `layer` only.
  std::vector<const YamlNode*> OnlyIn(int layer, const YamlNode* node) const;
  const YamlNode& RequireChild(const std::string& key) const;
  std::string KeyPath(const std::string& key) const;
  // Record what a getter was given as the default, and what it found in the file (returned).
  template <typename T>
  T Default(const std::string& key, const T& default_value) const;
  template <typename T>
  T Found(const std::string& key, const T& value) const;
  double ReadNumber(const std::string& key, const YamlNode& node, Range range) const;
  Eigen::VectorXd ReadVector(const std::string& key, const YamlNode& node, int size,
                             Range range) const;

  std::shared_ptr<ConfigState> state_;
  std::vector<const YamlNode*> nodes_;  // nullptr: this file lacks the section
  std::string path_;
};

class ConfigFile {
 public:
  // Throws core::Error naming `path` when it is missing or does not parse.
  static ConfigFile Open(const std::string& path);

  ConfigNode Root() const;
  const std::string& file() const;

  // Throws core::Error naming the first key that no getter has read.
  void CheckAllKeysUsed() const;

  // Every key the loaders asked for so far, by dotted path ("filter.map.min_success_ratio",
  // "filter.known_features[0].name"): for checking the code's defaults against a config file
  // (tests/tools/test_app_config.cpp).
  const std::map<std::string, ConfigKeyUse>& Keys() const;

 private:
  explicit ConfigFile(std::shared_ptr<ConfigState> state) : state_(std::move(state)) {}
  std::shared_ptr<ConfigState> state_;
};

}  // namespace mimic::core
