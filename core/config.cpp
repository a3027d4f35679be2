#include "core/config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>

#include <opencv2/core.hpp>

#include "core/error.h"

namespace mimic::core {

// One file of the chain: the opened file first, then its base, the base's base, ...
struct ConfigLayer {
  std::string file;
  cv::FileStorage storage;
};

struct ConfigState {
  std::vector<ConfigLayer> layers;  // layers[0] is the opened file
  std::set<std::string> used;  // dotted key paths that a getter has read
  std::map<std::string, ConfigKeyUse> keys;  // what the getters were given and found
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

// True for a dotted path (no list indices) that `root` holds as something other than a map: a
// value that replaces whatever a base has there.
bool HoldsValueAt(const cv::FileNode& root, const std::string& path) {
  cv::FileNode node = root;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    if (!node.isMap()) return false;
    node = node[path.substr(start, dot == std::string::npos ? std::string::npos : dot - start)];
    if (node.isNone()) return false;
    if (dot == std::string::npos) return !node.isMap();
    start = dot + 1;
  }
}

// Walks the tree and returns the first leaf key path not in `used` ("" when all are used);
// subtrees `shadowed` (replaced by a file higher in the chain) count as used.
std::string FirstUnused(const cv::FileNode& node, const std::string& path,
                        const std::set<std::string>& used,
                        const std::function<bool(const std::string&)>& shadowed) {
  if (!path.empty() && used.count(path)) return "";
  if (!path.empty() && path.find('[') == std::string::npos && shadowed(path)) return "";
  if (node.isMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      const cv::FileNode child = *it;
      const std::string child_path = path.empty() ? child.name() : path + "." + child.name();
      const std::string unused = FirstUnused(child, child_path, used, shadowed);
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
          FirstUnused(*it, path + "[" + std::to_string(index) + "]", used, shadowed);
      if (!unused.empty()) return unused;
    }
    return "";
  }
  return path;
}

}  // namespace

ConfigNode::ConfigNode(std::shared_ptr<ConfigState> state, std::vector<cv::FileNode> nodes,
                       std::string path)
    : state_(std::move(state)), nodes_(std::move(nodes)), path_(std::move(path)) {}

const std::string& ConfigNode::file() const { return state_->layers.front().file; }

std::vector<cv::FileNode> ConfigNode::OnlyIn(int layer, const cv::FileNode& node) const {
  std::vector<cv::FileNode> nodes(nodes_.size());
  nodes[layer] = node;
  return nodes;
}

int ConfigNode::LayerOf(const std::string& key) const {
  for (size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].isMap() && !nodes_[i][key].isNone()) return static_cast<int>(i);
  }
  // Absent everywhere: the first file that holds this section at all.
  for (size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].isMap()) return static_cast<int>(i);
  }
  return 0;
}

std::string ConfigNode::KeyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void ConfigNode::Fail(const std::string& key, const std::string& message) const {
  // An element key ("list[2]") lives where its list does.
  const std::string base_key = key.substr(0, key.find('['));
  ThrowFileError(state_->layers[LayerOf(base_key)].file, "key '" + KeyPath(key) + "': " + message);
}

bool ConfigNode::Has(const std::string& key) const {
  for (const cv::FileNode& node : nodes_) {
    if (node.isMap() && !node[key].isNone()) return true;
  }
  state_->keys.try_emplace(KeyPath(key));  // asked about, absent
  return false;
}

template <typename T>
T ConfigNode::Default(const std::string& key, const T& default_value) const {
  ConfigKeyUse& use = state_->keys[KeyPath(key)];
  use.read = true;
  use.default_value = default_value;
  return default_value;
}

template <typename T>
T ConfigNode::Found(const std::string& key, const T& value) const {
  ConfigKeyUse& use = state_->keys[KeyPath(key)];
  use.read = true;
  use.file_value = value;
  return value;
}

cv::FileNode ConfigNode::Child(const std::string& key, bool mark_used) const {
  bool any_map = false;
  for (const cv::FileNode& node : nodes_) {
    if (!node.isMap()) continue;
    any_map = true;
    cv::FileNode child = node[key];
    if (child.isNone()) continue;
    if (mark_used) state_->used.insert(KeyPath(key));
    return child;
  }
  if (!any_map) ThrowFileError(file(), "'" + path_ + "' is not a map");
  return cv::FileNode();
}

cv::FileNode ConfigNode::RequireChild(const std::string& key) const {
  cv::FileNode child = Child(key);
  if (child.isNone()) Fail(key, "missing (required)");
  return child;
}

void ConfigNode::PassOver(const std::string& key) const { Child(key, /*mark_used=*/true); }

ConfigNode ConfigNode::Section(const std::string& key) const {
  const cv::FileNode child = Child(key, /*mark_used=*/false);
  if (child.isNone()) Fail(key, "missing section (required)");
  if (!child.isMap()) Fail(key, "expected a map, got " + TypeName(child));
  // The section of every file that has it, in the chain's order (a file's later value for the
  // same key wins over its base's because Child looks in order).
  std::vector<cv::FileNode> children;
  for (const cv::FileNode& node : nodes_) {
    cv::FileNode c = node.isMap() ? node[key] : cv::FileNode();
    if (!c.isNone() && !c.isMap()) Fail(key, "expected a map, got " + TypeName(c));
    children.push_back(c);
  }
  return ConfigNode(state_, std::move(children), KeyPath(key));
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
    out.push_back(ConfigNode(state_, OnlyIn(LayerOf(key), *it), KeyPath(element_key)));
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
  Default(key, default_value);
  const cv::FileNode child = Child(key);
  if (child.isNone()) return default_value;
  return RequireDouble(key, range);
}

double ConfigNode::RequireDouble(const std::string& key, Range range) const {
  return Found(key, ReadNumber(key, RequireChild(key), range));
}

int ConfigNode::GetInt(const std::string& key, int default_value, Range range) const {
  Default(key, default_value);
  const cv::FileNode child = Child(key);
  if (child.isNone()) return default_value;
  return RequireInt(key, range);
}

int ConfigNode::RequireInt(const std::string& key, Range range) const {
  const cv::FileNode child = RequireChild(key);
  if (!child.isInt()) Fail(key, "expected an integer, got " + TypeName(child));
  return Found(key, static_cast<int>(ReadNumber(key, child, range)));
}

bool ConfigNode::GetBool(const std::string& key, bool default_value) const {
  Default(key, default_value);
  const cv::FileNode child = Child(key);
  if (child.isNone()) return default_value;
  // cv::FileStorage reads YAML's true/false as strings; accept those and 0/1.
  if (child.isString()) {
    const std::string text = ScalarText(child);
    if (text == "true") return Found(key, true);
    if (text == "false") return Found(key, false);
  } else if (child.isInt()) {
    const int value = static_cast<int>(child);
    if (value == 0 || value == 1) return Found(key, value == 1);
  }
  Fail(key, "expected true or false, got " + TypeName(child));
}

std::string ConfigNode::GetString(const std::string& key, const std::string& default_value,
                                  const std::vector<std::string>& allowed) const {
  Default(key, default_value);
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
  return Found(key, value);
}

namespace {

std::vector<double> ToStd(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

}  // namespace

Eigen::VectorXd ConfigNode::GetVector(const std::string& key,
                                      const Eigen::VectorXd& default_value, Range range) const {
  Default(key, ToStd(default_value));
  const cv::FileNode child = Child(key);
  if (child.isNone()) return default_value;
  return RequireVector(key, static_cast<int>(default_value.size()), range);
}

Eigen::VectorXd ConfigNode::RequireVector(const std::string& key, int size, Range range) const {
  const Eigen::VectorXd value = ReadVector(key, RequireChild(key), size, range);
  Found(key, ToStd(value));
  return value;
}

Eigen::MatrixXd ConfigNode::RequireMatrix(const std::string& key, int rows, int cols) const {
  const cv::FileNode child = RequireChild(key);
  cv::FileNode data = child;
  if (child.isMap()) {
    // EuRoC's {cols, rows, data} form.
    const ConfigNode matrix(state_, OnlyIn(LayerOf(key), child), KeyPath(key));
    const int file_rows = matrix.RequireInt("rows");
    const int file_cols = matrix.RequireInt("cols");
    if (file_rows != rows || file_cols != cols) {
      Fail(key, "expected a " + std::to_string(rows) + "x" + std::to_string(cols) +
                    " matrix, got " + std::to_string(file_rows) + "x" + std::to_string(file_cols));
    }
    data = matrix.RequireChild("data");
  }
  const Eigen::VectorXd flat = ReadVector(key, data, rows * cols, Range{});
  Found(key, ToStd(flat));
  Eigen::MatrixXd out(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) out(r, c) = flat[r * cols + c];
  }
  return out;
}

namespace {

// Opens one file of the chain into `layer`; `from` names the file whose base it is ("" for the
// opened file), for the error message.
void OpenLayer(const std::string& path, const std::string& from, ConfigLayer* layer) {
  layer->file = path;
  if (!std::ifstream(path).good()) {
    ThrowFileError(path, from.empty() ? "cannot open file" : "cannot open file (the base of " + from + ")");
  }
  try {
    if (!layer->storage.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML)) {
      ThrowFileError(path, "cannot parse as YAML");
    }
  } catch (const cv::Exception& e) {
    // OpenCV's message carries the parser's line number.
    ThrowFileError(path, "cannot parse as YAML: " + e.msg);
  }
  if (!layer->storage.root().isMap()) ThrowFileError(path, "expected a YAML map at the top level");
}

}  // namespace

ConfigFile ConfigFile::Open(const std::string& path) {
  auto state = std::make_shared<ConfigState>();
  std::set<std::string> seen;
  std::string next = path, from;
  while (!next.empty()) {
    std::error_code ec;
    const std::string canonical = std::filesystem::weakly_canonical(next, ec).string();
    if (!seen.insert(ec ? next : canonical).second) {
      ThrowFileError(from, "key 'base': '" + next + "' is already in the chain of bases (a cycle)");
    }
    state->layers.emplace_back();
    OpenLayer(next, from, &state->layers.back());
    const cv::FileNode base = state->layers.back().storage.root()["base"];
    from = next;
    next.clear();
    if (base.isNone()) break;
    if (!base.isString()) ThrowFileError(from, "key 'base': expected a file name, got " + TypeName(base));
    const std::string name = ScalarText(base);
    if (name.empty()) ThrowFileError(from, "key 'base': expected a file name, got an empty string");
    const std::filesystem::path base_path(name);
    next = base_path.is_absolute() ? name : (std::filesystem::path(from).parent_path() / base_path).string();
  }
  state->used.insert("base");
  return ConfigFile(std::move(state));
}

ConfigNode ConfigFile::Root() const {
  std::vector<cv::FileNode> roots;
  for (const ConfigLayer& layer : state_->layers) roots.push_back(layer.storage.root());
  return ConfigNode(state_, std::move(roots), "");
}

const std::string& ConfigFile::file() const { return state_->layers.front().file; }

const std::map<std::string, ConfigKeyUse>& ConfigFile::Keys() const { return state_->keys; }

void ConfigFile::CheckAllKeysUsed() const {
  const std::vector<ConfigLayer>& layers = state_->layers;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const auto shadowed = [&](const std::string& path) {
      for (std::size_t upper = 0; upper < i; ++upper) {
        if (HoldsValueAt(layers[upper].storage.root(), path)) return true;
      }
      return false;
    };
    const std::string unused = FirstUnused(layers[i].storage.root(), "", state_->used, shadowed);
    if (!unused.empty()) ThrowFileError(layers[i].file, "unknown key '" + unused + "'");
  }
}

}  // namespace mimic::core
