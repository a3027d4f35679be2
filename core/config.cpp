#include "core/config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <opencv2/core.hpp>

#include "core/error.h"

namespace mimic::core {

struct ConfigState {
  std::string file;
  cv::FileStorage storage;
  std::set<std::string> used;  // dotted key paths that a getter has read
};

namespace {

std::string TypeName(const cv::FileNode& node) {
  if (node.isNone()) return "nothing";
  if (node.isInt()) return "an integer";
  if (node.isReal()) return "a number";
  if (node.isString()) return "a string";
  if (node.isSeq()) return "a list";
  if (node.isMap()) return "a map";
  return "an unknown type";
}

std::string FormatNumber(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// cv::FileStorage keeps a trailing comment as part of an unquoted string scalar
// ("true    # c" for `a: true    # c`); YAML says a comment starts at " #", so cut it there.
std::string ScalarText(const cv::FileNode& node) {
  std::string text = static_cast<std::string>(node);
  const auto comment = text.find(" #");
  if (comment != std::string::npos) text.erase(comment);
  const auto end = text.find_last_not_of(" \t");
  return end == std::string::npos ? std::string() : text.substr(0, end + 1);
}

std::string JoinAllowed(const std::vector<std::string>& allowed) {
  std::string out;
  for (const auto& a : allowed) out += (out.empty() ? "'" : ", '") + a + "'";
  return out;
}

// Walks the tree and returns the first leaf key path not in `used` ("" when all are used).
std::string FirstUnused(const cv::FileNode& node, const std::string& path,
                        const std::set<std::string>& used) {
  if (!path.empty() && used.count(path)) return "";
  if (node.isMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      const cv::FileNode child = *it;
      const std::string child_path = path.empty() ? child.name() : path + "." + child.name();
      const std::string unused = FirstUnused(child, child_path, used);
      if (!unused.empty()) return unused;
    }
    return "";
  }
  if (node.isSeq() && !path.empty()) {
    // A sequence of maps is read element by element; a list of numbers is read whole. An
    // empty list nobody read is as unknown as any other key.
    if (node.size() == 0) return path;
    int index = 0;
    for (auto it = node.begin(); it != node.end(); ++it, ++index) {
      if (!(*it).isMap()) return path;
      const std::string unused =
          FirstUnused(*it, path + "[" + std::to_string(index) + "]", used);
      if (!unused.empty()) return unused;
    }
    return "";
  }
  return path;
}

}  // namespace

ConfigNode::ConfigNode(std::shared_ptr<ConfigState> state, cv::FileNode node, std::string path)
    : state_(std::move(state)), node_(std::move(node)), path_(std::move(path)) {}

const std::string& ConfigNode::file() const { return state_->file; }

std::string ConfigNode::KeyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void ConfigNode::Fail(const std::string& key, const std::string& message) const {
  ThrowFileError(state_->file, "key '" + KeyPath(key) + "': " + message);
}

bool ConfigNode::Has(const std::string& key) const {
  return node_.isMap() && !node_[key].isNone();
}

cv::FileNode ConfigNode::Child(const std::string& key, bool mark_used) const {
  if (!node_.isMap()) ThrowFileError(state_->file, "'" + path_ + "' is not a map");
  cv::FileNode child = node_[key];
  if (mark_used && !child.isNone()) state_->used.insert(KeyPath(key));
  return child;
}

cv::FileNode ConfigNode::RequireChild(const std::string& key) const {
  cv::FileNode child = Child(key);
  if (child.isNone()) Fail(key, "missing (required)");
  return child;
}

ConfigNode ConfigNode::Section(const std::string& key) const {
  const cv::FileNode child = Child(key, /*mark_used=*/false);
  if (child.isNone()) Fail(key, "missing section (required)");
  if (!child.isMap()) Fail(key, "expected a map, got " + TypeName(child));
  return ConfigNode(state_, child, KeyPath(key));
}

std::vector<ConfigNode> ConfigNode::Sequence(const std::string& key) const {
  const cv::FileNode child = Child(key, /*mark_used=*/false);
  if (child.isNone()) Fail(key, "missing list (required)");
  if (!child.isSeq()) Fail(key, "expected a list of maps, got " + TypeName(child));
  std::vector<ConfigNode> out;
  int index = 0;
  for (auto it = child.begin(); it != child.end(); ++it, ++index) {
    const std::string element_key = key + "[" + std::to_string(index) + "]";
    if (!(*it).isMap()) Fail(element_key, "expected a map, got " + TypeName(*it));
    out.push_back(ConfigNode(state_, *it, KeyPath(element_key)));
  }
  if (out.empty()) state_->used.insert(KeyPath(key));
  return out;
}

double ConfigNode::ReadNumber(const std::string& key, const cv::FileNode& node,
                              Range range) const {
  if (!node.isInt() && !node.isReal()) Fail(key, "expected a number, got " + TypeName(node));
  const double value = node.isInt() ? static_cast<double>(static_cast<int>(node))
                                    : static_cast<double>(node);
  if (!std::isfinite(value)) Fail(key, "expected a finite number");
  if (value < range.min || value > range.max) {
    Fail(key, "value " + FormatNumber(value) + " is out of range [" + FormatNumber(range.min) +
                  ", " + FormatNumber(range.max) + "]");
  }
  return value;
}

Eigen::VectorXd ConfigNode::ReadVector(const std::string& key, const cv::FileNode& node,
                                       int size, Range range) const {
  if (!node.isSeq()) Fail(key, "expected a list of " + std::to_string(size) + " numbers, got " +
                                   TypeName(node));
  if (static_cast<int>(node.size()) != size) {
    Fail(key, "expected " + std::to_string(size) + " numbers, got " +
                  std::to_string(node.size()));
  }
  Eigen::VectorXd out(size);
  int i = 0;
  for (auto it = node.begin(); it != node.end(); ++it, ++i) {
    out[i] = ReadNumber(key + "[" + std::to_string(i) + "]", *it, range);
  }
  return out;
}

double ConfigNode::GetDouble(const std::string& key, double default_value, Range range) const {
  const cv::FileNode child = Child(key);
  if (child.isNone()) return default_value;
  return ReadNumber(key, child, range);
}

double ConfigNode::RequireDouble(const std::string& key, Range range) const {
  return ReadNumber(key, RequireChild(key), range);
}

int ConfigNode::GetInt(const std::string& key, int default_value, Range range) const {
  const cv::FileNode child = Child(key);
  if (child.isNone()) return default_value;
  return RequireInt(key, range);
}

int ConfigNode::RequireInt(const std::string& key, Range range) const {
  const cv::FileNode child = RequireChild(key);
  if (!child.isInt()) Fail(key, "expected an integer, got " + TypeName(child));
  return static_cast<int>(ReadNumber(key, child, range));
}

bool ConfigNode::GetBool(const std::string& key, bool default_value) const {
  const cv::FileNode child = Child(key);
  if (child.isNone()) return default_value;
  // cv::FileStorage reads YAML's true/false as strings; accept those and 0/1.
  if (child.isString()) {
    const std::string text = ScalarText(child);
    if (text == "true") return true;
    if (text == "false") return false;
  } else if (child.isInt()) {
    const int value = static_cast<int>(child);
    if (value == 0 || value == 1) return value == 1;
  }
  Fail(key, "expected true or false, got " + TypeName(child));
}

std::string ConfigNode::GetString(const std::string& key, const std::string& default_value,
                                  const std::vector<std::string>& allowed) const {
  if (Child(key, /*mark_used=*/false).isNone()) return default_value;
  return RequireString(key, allowed);
}

std::string ConfigNode::RequireString(const std::string& key,
                                      const std::vector<std::string>& allowed) const {
  const cv::FileNode child = RequireChild(key);
  if (!child.isString()) Fail(key, "expected a string, got " + TypeName(child));
  const std::string value = ScalarText(child);
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
    Fail(key, "value '" + value + "' is not one of " + JoinAllowed(allowed));
  }
  return value;
}

Eigen::VectorXd ConfigNode::GetVector(const std::string& key,
                                      const Eigen::VectorXd& default_value, Range range) const {
  const cv::FileNode child = Child(key);
  if (child.isNone()) return default_value;
  return ReadVector(key, child, static_cast<int>(default_value.size()), range);
}

Eigen::VectorXd ConfigNode::RequireVector(const std::string& key, int size, Range range) const {
  return ReadVector(key, RequireChild(key), size, range);
}

Eigen::MatrixXd ConfigNode::RequireMatrix(const std::string& key, int rows, int cols) const {
  const cv::FileNode child = RequireChild(key);
  cv::FileNode data = child;
  if (child.isMap()) {
    // EuRoC's {cols, rows, data} form.
    const ConfigNode matrix(state_, child, KeyPath(key));
    const int file_rows = matrix.RequireInt("rows");
    const int file_cols = matrix.RequireInt("cols");
    if (file_rows != rows || file_cols != cols) {
      Fail(key, "expected a " + std::to_string(rows) + "x" + std::to_string(cols) +
                    " matrix, got " + std::to_string(file_rows) + "x" + std::to_string(file_cols));
    }
    data = matrix.RequireChild("data");
  }
  const Eigen::VectorXd flat = ReadVector(key, data, rows * cols, Range{});
  Eigen::MatrixXd out(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) out(r, c) = flat[r * cols + c];
  }
  return out;
}

ConfigFile ConfigFile::Open(const std::string& path) {
  if (!std::ifstream(path).good()) ThrowFileError(path, "cannot open file");
  auto state = std::make_shared<ConfigState>();
  state->file = path;
  try {
    if (!state->storage.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML)) {
      ThrowFileError(path, "cannot parse as YAML");
    }
  } catch (const cv::Exception& e) {
    // OpenCV's message carries the parser's line number.
    ThrowFileError(path, "cannot parse as YAML: " + e.msg);
  }
  if (!state->storage.root().isMap()) ThrowFileError(path, "expected a YAML map at the top level");
  return ConfigFile(std::move(state));
}

ConfigNode ConfigFile::Root() const { return ConfigNode(state_, state_->storage.root(), ""); }

const std::string& ConfigFile::file() const { return state_->file; }

void ConfigFile::CheckAllKeysUsed() const {
  const std::string unused = FirstUnused(state_->storage.root(), "", state_->used);
  if (!unused.empty()) ThrowFileError(state_->file, "unknown key '" + unused + "'");
}

}  // namespace mimic::core
