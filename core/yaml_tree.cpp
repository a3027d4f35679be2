#include "core/yaml_tree.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/parser.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <new>
#include <sstream>

#include "core/error.h"

namespace mimic::core {

const YamlNode* YamlNode::Find(const std::string& key) const {
  if (kind != Kind::kMap) return nullptr;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i] == key) return &items[i];
  }
  return nullptr;
}

namespace {

// Builds the tree from yaml-cpp's events with an explicit stack, so that the tree's depth
// costs no recursion here. Problems are thrown as YAML::ParserException with the event's mark
// and turned into core::Error with the file by ParseYaml.
class TreeBuilder : public YAML::EventHandler {
 public:
  explicit TreeBuilder(YamlNode* root) : root_(root) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    RefuseAnchor(mark, anchor);
    if (ExpectingKey()) Fail(mark, "a map key is empty");
    Add(mark, YamlNode::Kind::kNull);
  }

  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    Fail(mark, "aliases (*name) are not supported");
  }

  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    RefuseAnchor(mark, anchor);
    const bool quoted = tag == "!";
    if (ExpectingKey()) {
      Frame& frame = stack_.back();
      if (value.empty()) Fail(mark, "a map key is empty");
      if (frame.node->Find(value) != nullptr) {
        Fail(mark, "key '" + value + "' appears twice in one map");
      }
      frame.pending_key = value;
      frame.expect_key = false;
      return;
    }
    YamlNode* node = Add(mark, YamlNode::Kind::kScalar);
    node->scalar = value;
    node->quoted = quoted;
  }

  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    RefuseAnchor(mark, anchor);
    if (ExpectingKey()) Fail(mark, "a map key must be a scalar, not a list");
    stack_.push_back(Frame{Add(mark, YamlNode::Kind::kSequence), true, std::string()});
  }
  void OnSequenceEnd() override { stack_.pop_back(); }

  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    RefuseAnchor(mark, anchor);
    if (ExpectingKey()) Fail(mark, "a map key must be a scalar, not a map");
    stack_.push_back(Frame{Add(mark, YamlNode::Kind::kMap), true, std::string()});
  }
  void OnMapEnd() override { stack_.pop_back(); }

 private:
  struct Frame {
    YamlNode* node;
    bool expect_key = true;  // kMap: the next event is a key
    std::string pending_key;
  };

  [[noreturn]] static void Fail(const YAML::Mark& mark, const std::string& message) {
    throw YAML::ParserException(mark, message);
  }
  static void RefuseAnchor(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (anchor != YAML::NullAnchor) Fail(mark, "anchors (&name) are not supported");
  }

  bool ExpectingKey() const {
    return !stack_.empty() && stack_.back().node->IsMap() && stack_.back().expect_key;
  }

  // Appends a node where the document is (the root, a list's next element or a map's value
  // for the pending key). A pointer into a parent's vector stays valid while it is on the
  // stack: only the top node's vector grows.
  YamlNode* Add(const YAML::Mark& mark, YamlNode::Kind kind) {
    YamlNode* node = nullptr;
    if (stack_.empty()) {
      if (root_set_) Fail(mark, "more than one value at the top level");
      root_set_ = true;
      node = root_;
    } else {
      Frame& frame = stack_.back();
      if (frame.node->IsMap()) {
        frame.node->keys.push_back(frame.pending_key);
        frame.expect_key = true;
      }
      frame.node->items.emplace_back();
      node = &frame.node->items.back();
    }
    node->kind = kind;
    node->line = mark.line + 1;
    return node;
  }

  YamlNode* root_;
  bool root_set_ = false;
  std::vector<Frame> stack_;
};

}  // namespace

YamlNode ParseYaml(const std::string& text, const std::string& file) {
  YamlNode root;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    TreeBuilder builder(&root);
    if (parser.HandleNextDocument(builder)) {
      YamlNode ignored;
      TreeBuilder second(&ignored);
      if (parser.HandleNextDocument(second)) {
        ThrowFileError(file, "cannot parse as YAML: more than one document");
      }
    }
  } catch (const YAML::Exception& e) {
    // yaml-cpp's mark is 0-based; e.what() repeats it, so pass only the message.
    if (e.mark.is_null()) ThrowFileError(file, "cannot parse as YAML: " + e.msg);
    ThrowFileLineError(file, e.mark.line + 1, "cannot parse as YAML: " + e.msg);
  } catch (const std::bad_alloc&) {
    ThrowFileError(file, "cannot parse as YAML: out of memory");
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    // Whatever else the parser may throw is still this file's fault, not the program's.
    ThrowFileError(file, std::string("cannot parse as YAML: ") + e.what());
  }
  return root;
}

YamlNode ReadYamlFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowFileError(path, "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) ThrowFileError(path, "cannot read file");
  return ParseYaml(text.str(), path);
}

}  // namespace mimic::core
