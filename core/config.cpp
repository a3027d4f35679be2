#include "core/config.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "core/yaml_tree.h"

namespace mimic::core {

// One file of the chain: the opened file first, then its base, the base's base, ...
struct ConfigLayer {
  std::string file;
  YamlNode root;
};

struct ConfigState {
  std::deque<ConfigLayer> layers;  // layers[0] is the opened file; a deque keeps nodes in place
  std::set<std::string> used;  // dotted key paths that a getter has read
  std::map<std::string, ConfigKeyUse> keys;  // what the getters were given and found
};

namespace {

// YAML's plain scalars typed as mimic reads them: digits with an optional sign are an integer
// ("20"), a decimal number with a point or an exponent is a real ("20.0", "1e-3"), anything
// else (and anything quoted) is a string; YAML's .inf and .nan are reals (never finite). No
// hex or octal: a config value is written as a person writes a number.
bool IsInteger(const YamlNode& node) {
  if (!node.IsScalar() || node.quoted) return false;
  const std::string& t = node.scalar;
  const std::size_t start = (!t.empty() && (t[0] == '-' || t[0] == '+')) ? 1 : 0;
  if (start == t.size()) return false;
  return std::all_of(t.begin() + start, t.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// YAML's infinities and not-a-number (.inf, -.Inf, .NAN, ...): numbers, refused later as not
// finite by name.
bool IsSpecialReal(const std::string& text) {
  const std::size_t start = (!text.empty() && (text[0] == '-' || text[0] == '+')) ? 1 : 0;
  const std::string rest = text.substr(start);
  if (rest == ".inf" || rest == ".Inf" || rest == ".INF") return true;
  return start == 0 && (rest == ".nan" || rest == ".NaN" || rest == ".NAN");
}

bool IsReal(const YamlNode& node) {
  if (!node.IsScalar() || node.quoted || IsInteger(node)) return false;
  const std::string& t = node.scalar;
  if (IsSpecialReal(t)) return true;
  if (t.empty() || t.find_first_not_of("0123456789+-.eE") != std::string::npos) return false;
  if (t.find_first_of("0123456789") == std::string::npos) return false;
  char* end = nullptr;
  std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size();
}

bool IsString(const YamlNode& node) { return node.IsScalar() && !IsInteger(node) && !IsReal(node); }

std::string TypeName(const YamlNode* node) {
  if (node == nullptr || node->kind == YamlNode::Kind::kNull) return "nothing";
  if (IsInteger(*node)) return "an integer";
  if (IsReal(*node)) return "a number";
  if (node->IsScalar()) return "a string";
  if (node->IsSequence()) return "a list";
  return "a map";
}

std::string FormatNumber(double x) {
  std::ostringstream out;
  out << std::setprecision(15) << x;  // integers up to 2^31 in full
  return out.str();
}

std::string JoinAllowed(const std::vector<std::string>& allowed) {
  std::string out;
  for (const auto& a : allowed) out += (out.empty() ? "'" : ", '") + a + "'";
  return out;
}

// True for a dotted path (no list indices) that `root` holds as something other than a map: a
// value that replaces whatever a base has there.
bool HoldsValueAt(const YamlNode& root, const std::string& path) {
  const YamlNode* node = &root;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    node = node->Find(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (node == nullptr) return false;
    if (dot == std::string::npos) return !node->IsMap();
    start = dot + 1;
  }
}

// Walks the tree and returns the first leaf key path not in `used` ("" when all are used);
// subtrees `shadowed` (replaced by a file higher in the chain) count as used.
std::string FirstUnused(const YamlNode& node, const std::string& path,
                        const std::set<std::string>& used,
                        const std::function<bool(const std::string&)>& shadowed) {
  if (!path.empty() && used.count(path)) return "";
  if (!path.empty() && path.find('[') == std::string::npos && shadowed(path)) return "";
  if (node.IsMap()) {
    for (std::size_t i = 0; i < node.keys.size(); ++i) {
      const std::string child_path = path.empty() ? node.keys[i] : path + "." + node.keys[i];
      const std::string unused = FirstUnused(node.items[i], child_path, used, shadowed);
      if (!unused.empty()) return unused;
    }
    return "";
  }
  if (node.IsSequence() && !path.empty()) {
    // A sequence of maps is read element by element; a list of numbers is read whole. An
    // empty list nobody read is as unknown as any other key.
    if (node.items.empty()) return path;
    for (std::size_t i = 0; i < node.items.size(); ++i) {
      if (!node.items[i].IsMap()) return path;
      const std::string unused =
          FirstUnused(node.items[i], path + "[" + std::to_string(i) + "]", used, shadowed);
      if (!unused.empty()) return unused;
    }
    return "";
  }
  return path;
}

}  // namespace

ConfigNode::ConfigNode(std::shared_ptr<ConfigState> state, std::vector<const YamlNode*> nodes,
                       std::string path)
    : state_(std::move(state)), nodes_(std::move(nodes)), path_(std::move(path)) {}

const std::string& ConfigNode::file() const { return state_->layers.front().file; }

std::vector<const YamlNode*> ConfigNode::OnlyIn(int layer, const YamlNode* node) const {
  std::vector<const YamlNode*> nodes(nodes_.size(), nullptr);
  nodes[layer] = node;
  return nodes;
}

int ConfigNode::LayerOf(const std::string& key) const {
  for (size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i] != nullptr && nodes_[i]->Find(key) != nullptr) return static_cast<int>(i);
  }
  // Absent everywhere: the first file that holds this section at all.
  for (size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i] != nullptr && nodes_[i]->IsMap()) return static_cast<int>(i);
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
  for (const YamlNode* node : nodes_) {
    if (node != nullptr && node->Find(key) != nullptr) return true;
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

const YamlNode* ConfigNode::Child(const std::string& key, bool mark_used) const {
  bool any_map = false;
  for (const YamlNode* node : nodes_) {
    if (node == nullptr || !node->IsMap()) continue;
    any_map = true;
    const YamlNode* child = node->Find(key);
    if (child == nullptr) continue;
    if (mark_used) state_->used.insert(KeyPath(key));
    return child;
  }
  if (!any_map) ThrowFileError(file(), "'" + path_ + "' is not a map");
  return nullptr;
}

const YamlNode& ConfigNode::RequireChild(const std::string& key) const {
  const YamlNode* child = Child(key);
  if (child == nullptr) Fail(key, "missing (required)");
  return *child;
}

void ConfigNode::PassOver(const std::string& key) const { Child(key, /*mark_used=*/true); }

ConfigNode ConfigNode::Section(const std::string& key) const {
  const YamlNode* child = Child(key, /*mark_used=*/false);
  if (child == nullptr) Fail(key, "missing section (required)");
  if (!child->IsMap()) Fail(key, "expected a map, got " + TypeName(child));
  // The section of every file that has it, in the chain's order (a file's later value for the
  // same key wins over its base's because Child looks in order).
  std::vector<const YamlNode*> children;
  for (const YamlNode* node : nodes_) {
    const YamlNode* c = node != nullptr ? node->Find(key) : nullptr;
    if (c != nullptr && !c->IsMap()) Fail(key, "expected a map, got " + TypeName(c));
    children.push_back(c);
  }
  return ConfigNode(state_, std::move(children), KeyPath(key));
}

std::vector<ConfigNode> ConfigNode::Sequence(const std::string& key) const {
  const YamlNode* child = Child(key, /*mark_used=*/false);
  if (child == nullptr) Fail(key, "missing list (required)");
  if (!child->IsSequence()) Fail(key, "expected a list of maps, got " + TypeName(child));
  std::vector<ConfigNode> out;
  for (std::size_t index = 0; index < child->items.size(); ++index) {
    const YamlNode& element = child->items[index];
    const std::string element_key = key + "[" + std::to_string(index) + "]";
    if (!element.IsMap()) Fail(element_key, "expected a map, got " + TypeName(&element));
    out.push_back(ConfigNode(state_, OnlyIn(LayerOf(key), &element), KeyPath(element_key)));
  }
  if (out.empty()) state_->used.insert(KeyPath(key));
  return out;
}

double ConfigNode::ReadNumber(const std::string& key, const YamlNode& node, Range range) const {
  if (!IsInteger(node) && !IsReal(node)) Fail(key, "expected a number, got " + TypeName(&node));
  // Parsed whole (strtod reads integers exactly up to 2^53): an integer too large for an int is
  // its real value here, so the range check below sees it, instead of a wrapped int.
  const double value = IsSpecialReal(node.scalar) ? std::numeric_limits<double>::infinity()
                                                  : std::strtod(node.scalar.c_str(), nullptr);
  if (!std::isfinite(value)) Fail(key, "expected a finite number, got " + node.scalar);
  if (value < range.min || value > range.max) {
    Fail(key, "value " + FormatNumber(value) + " is out of range [" + FormatNumber(range.min) +
                  ", " + FormatNumber(range.max) + "]");
  }
  return value;
}

Eigen::VectorXd ConfigNode::ReadVector(const std::string& key, const YamlNode& node, int size,
                                       Range range) const {
  if (!node.IsSequence()) {
    Fail(key, "expected a list of " + std::to_string(size) + " numbers, got " + TypeName(&node));
  }
  if (node.items.size() != static_cast<std::size_t>(size)) {
    Fail(key, "expected " + std::to_string(size) + " numbers, got " +
                  std::to_string(node.items.size()));
  }
  Eigen::VectorXd out(size);
  for (int i = 0; i < size; ++i) {
    out[i] = ReadNumber(key + "[" + std::to_string(i) + "]", node.items[i], range);
  }
  return out;
}

double ConfigNode::GetDouble(const std::string& key, double default_value, Range range) const {
  Default(key, default_value);
  if (Child(key) == nullptr) return default_value;
  return RequireDouble(key, range);
}

double ConfigNode::RequireDouble(const std::string& key, Range range) const {
  return Found(key, ReadNumber(key, RequireChild(key), range));
}

int ConfigNode::GetInt(const std::string& key, int default_value, Range range) const {
  Default(key, default_value);
  if (Child(key) == nullptr) return default_value;
  return RequireInt(key, range);
}

int ConfigNode::RequireInt(const std::string& key, Range range) const {
  const YamlNode& child = RequireChild(key);
  if (!IsInteger(child)) Fail(key, "expected an integer, got " + TypeName(&child));
  // The range is checked on the number as written, in the type it ends up in: an int.
  const Range in_int{std::max(range.min, static_cast<double>(std::numeric_limits<int>::min())),
                     std::min(range.max, static_cast<double>(std::numeric_limits<int>::max()))};
  return Found(key, static_cast<int>(ReadNumber(key, child, in_int)));
}

bool ConfigNode::GetBool(const std::string& key, bool default_value) const {
  Default(key, default_value);
  const YamlNode* child = Child(key);
  if (child == nullptr) return default_value;
  // YAML's true/false, and 0/1.
  if (IsString(*child)) {
    if (child->scalar == "true") return Found(key, true);
    if (child->scalar == "false") return Found(key, false);
  } else if (IsInteger(*child)) {
    if (child->scalar == "0" || child->scalar == "1") return Found(key, child->scalar == "1");
  }
  Fail(key, "expected true or false, got " + TypeName(child));
}

std::string ConfigNode::GetString(const std::string& key, const std::string& default_value,
                                  const std::vector<std::string>& allowed) const {
  Default(key, default_value);
  if (Child(key, /*mark_used=*/false) == nullptr) return default_value;
  return RequireString(key, allowed);
}

std::string ConfigNode::RequireString(const std::string& key,
                                      const std::vector<std::string>& allowed) const {
  const YamlNode& child = RequireChild(key);
  if (!IsString(child)) Fail(key, "expected a string, got " + TypeName(&child));
  const std::string& value = child.scalar;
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
  if (Child(key) == nullptr) return default_value;
  return RequireVector(key, static_cast<int>(default_value.size()), range);
}

Eigen::VectorXd ConfigNode::RequireVector(const std::string& key, int size, Range range) const {
  const Eigen::VectorXd value = ReadVector(key, RequireChild(key), size, range);
  Found(key, ToStd(value));
  return value;
}

Eigen::MatrixXd ConfigNode::RequireMatrix(const std::string& key, int rows, int cols) const {
  const YamlNode& child = RequireChild(key);
  const YamlNode* data = &child;
  if (child.IsMap()) {
    // EuRoC's {cols, rows, data} form.
    const ConfigNode matrix(state_, OnlyIn(LayerOf(key), &child), KeyPath(key));
    const int file_rows = matrix.RequireInt("rows");
    const int file_cols = matrix.RequireInt("cols");
    if (file_rows != rows || file_cols != cols) {
      Fail(key, "expected a " + std::to_string(rows) + "x" + std::to_string(cols) +
                    " matrix, got " + std::to_string(file_rows) + "x" + std::to_string(file_cols));
    }
    data = &matrix.RequireChild("data");
  }
  const Eigen::VectorXd flat = ReadVector(key, *data, rows * cols, Range{});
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
  layer->root = ReadYamlFile(path);
  if (!layer->root.IsMap()) ThrowFileError(path, "expected a YAML map at the top level");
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
    const YamlNode* base = state->layers.back().root.Find("base");
    from = next;
    next.clear();
    if (base == nullptr) break;
    if (!IsString(*base)) ThrowFileError(from, "key 'base': expected a file name, got " + TypeName(base));
    const std::string& name = base->scalar;
    if (name.empty()) ThrowFileError(from, "key 'base': expected a file name, got an empty string");
    const std::filesystem::path base_path(name);
    next = base_path.is_absolute() ? name : (std::filesystem::path(from).parent_path() / base_path).string();
  }
  state->used.insert("base");
  return ConfigFile(std::move(state));
}

ConfigNode ConfigFile::Root() const {
  std::vector<const YamlNode*> roots;
  for (const ConfigLayer& layer : state_->layers) roots.push_back(&layer.root);
  return ConfigNode(state_, std::move(roots), "");
}

const std::string& ConfigFile::file() const { return state_->layers.front().file; }

const std::map<std::string, ConfigKeyUse>& ConfigFile::Keys() const { return state_->keys; }

void ConfigFile::CheckAllKeysUsed() const {
  const std::deque<ConfigLayer>& layers = state_->layers;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const auto shadowed = [&](const std::string& path) {
      for (std::size_t upper = 0; upper < i; ++upper) {
        if (HoldsValueAt(layers[upper].root, path)) return true;
      }
      return false;
    };
    const std::string unused = FirstUnused(layers[i].root, "", state_->used, shadowed);
    if (!unused.empty()) ThrowFileError(layers[i].file, "unknown key '" + unused + "'");
  }
}

}  // namespace mimic::core
