#pragma once
// A YAML document as a plain tree, for the config layer (core/config.h).
//
// Parsed by yaml-cpp's event parser, which bounds its nesting depth and cannot loop: a file
// either becomes a tree or a core::Error naming the file and the line. cv::FileStorage, which
// mimic used before, hangs on some malformed flow collections and throws std::length_error on
// an empty flow key (issue 23). EuRoC's first line `%YAML:1.0` is an unknown directive to
// yaml-cpp and ignored.
//
// Stricter than YAML on purpose, since every file here is a mimic config, scenario or
// sensor.yaml: a map key must be a scalar, a key twice in one map is an error (YAML leaves it
// undefined; readers silently took the first), and anchors and aliases are refused (they
// would let a few bytes expand into an exponential tree).

#include <string>
#include <vector>

namespace mimic::core {

struct YamlNode {
  enum class Kind { kNull, kScalar, kSequence, kMap };

  Kind kind = Kind::kNull;
  int line = 0;              // 1-based line of the node's first character
  std::string scalar;        // kScalar: the text as written (without quotes)
  bool quoted = false;       // kScalar: written in quotes (then never a number or a bool)
  std::vector<YamlNode> items;       // kSequence: the elements; kMap: the values
  std::vector<std::string> keys;     // kMap: the keys, in file order, parallel to items

  bool IsMap() const { return kind == Kind::kMap; }
  bool IsSequence() const { return kind == Kind::kSequence; }
  bool IsScalar() const { return kind == Kind::kScalar; }
  // kMap: the value of `key`, or nullptr when absent (or when this is not a map).
  const YamlNode* Find(const std::string& key) const;
};

// Parses `text`, the content of `file` (named in errors). An empty document is a kNull root.
// Throws core::Error "FILE:LINE: cannot parse as YAML: ..." on any problem.
YamlNode ParseYaml(const std::string& text, const std::string& file);

// Reads and parses `path`; throws core::Error naming it when it cannot be read.
YamlNode ReadYamlFile(const std::string& path);

}  // namespace mimic::core
