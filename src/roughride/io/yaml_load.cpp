#include "yaml_load.hpp"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include <sstream>
#include <unordered_map>
#include <vector>

#include "roughride/error.hpp"
#include "roughride/io/read_file.hpp"

namespace roughride::detail {
namespace {

// yaml-cpp's event interface; the tree is built afterwards by YAML::Load.
class Bounds final : public YAML::EventHandler {
 public:
  Bounds(const std::string& file, const std::string& what) : file_(file), what_(what) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor, nullptr); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string& value) override {
    leaf(mark, anchor, &value);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto it = anchors_.find(anchor);
    // An alias inside the collection its anchor names (`a: &a [*a]`) makes a
    // node that contains itself: a tree without end for every reader that walks it.
    if (it == anchors_.end())
      for (const Frame& f : stack_)
        if (f.anchor == anchor)
          throw InputError(file_, line(mark), enter(mark, nullptr, false),
                           "an alias inside the node its anchor names makes that node contain itself: refused");
    // yaml-cpp refuses an unknown alias itself; count it as one node here.
    const Anchored a = it == anchors_.end() ? Anchored{1, false, {}} : it->second;
    const std::string field = enter(mark, a.scalar ? &a.scalar_value : nullptr, a.scalar);
    add(mark, field, a.nodes);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, anchor, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Anchored {
    std::size_t nodes;
    bool scalar;
    std::string scalar_value;
  };
  struct Frame {
    bool map;
    std::string field;        // the collection's own dotted field
    std::size_t nodes = 1;    // expanded nodes so far, itself included
    std::size_t index = 0;    // sequence: the next item's index; map: events seen
    std::string key;          // map: the key of the value being read
    std::unordered_map<std::string, int> keys;  // map: key -> line
    YAML::anchor_t anchor = 0;
  };

  int line(const YAML::Mark& m) const { return m.line >= 0 ? m.line + 1 : 0; }

  // A node begins: checks it as a key where it is one, returns its field.
  std::string enter(const YAML::Mark& mark, const std::string* scalar, bool is_scalar) {
    if (stack_.empty()) return "";
    Frame& f = stack_.back();
    if (!f.map) return fmt::format("{}[{}]", f.field, f.index++);
    const bool is_key = f.index++ % 2 == 0;
    if (!is_key) return f.field.empty() ? f.key : f.field + "." + f.key;
    if (!is_scalar || scalar == nullptr)
      throw InputError(file_, line(mark), f.field.empty() ? "(key)" : f.field + ".(key)",
                       "a key must be a plain name, not a list, a mapping or empty");
    f.key = *scalar;
    const std::string field = f.field.empty() ? f.key : f.field + "." + f.key;
    const auto [prev, fresh] = f.keys.emplace(f.key, line(mark));
    if (!fresh)
      throw InputError(file_, line(mark), field,
                       fmt::format("duplicate key: '{}' is used twice in this mapping (first on line {})", f.key,
                                   prev->second));
    return field;
  }

  void add(const YAML::Mark& mark, const std::string& field, std::size_t nodes) {
    total_ += nodes;
    if (total_ > kMaxYamlNodes)
      throw InputError(file_, line(mark), field,
                       fmt::format("the {} expands to more than {} nodes (aliases count as what they stand for): "
                                   "nested anchors and aliases are refused beyond that bound",
                                   what_, kMaxYamlNodes));
    if (!stack_.empty()) stack_.back().nodes += nodes;
  }

  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string* value) {
    const std::string field = enter(mark, value, true);
    if (anchor != 0) anchors_[anchor] = Anchored{1, value != nullptr, value ? *value : std::string()};
    add(mark, field, 1);
  }

  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map) {
    std::string field = enter(mark, nullptr, false);
    total_ += 1;  // the collection itself; its children are added as they come
    if (total_ > kMaxYamlNodes) add(mark, field, 0);
    Frame f;
    f.map = map;
    f.field = std::move(field);
    f.anchor = anchor;
    stack_.push_back(std::move(f));
  }

  void close() {
    Frame f = std::move(stack_.back());
    stack_.pop_back();
    if (f.anchor != 0) anchors_[f.anchor] = Anchored{f.nodes, false, {}};
    if (!stack_.empty()) stack_.back().nodes += f.nodes;
  }

  const std::string& file_;
  const std::string& what_;
  std::vector<Frame> stack_;
  std::unordered_map<YAML::anchor_t, Anchored> anchors_;
  std::size_t total_ = 0;
};

[[noreturn]] void not_yaml(const YAML::Exception& e, const std::string& file) {
  const bool syntax = dynamic_cast<const YAML::ParserException*>(&e) != nullptr;
  throw InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                   (syntax ? "YAML syntax error: " : "unreadable YAML: ") + e.msg);
}

}  // namespace

YAML::Node load_yaml(const std::string& text, const std::string& file, const std::string& what) {
  // A text given in memory (not through read_text_file) meets the same rule:
  // a NUL would end a scalar inside yaml-cpp and cut a number short.
  check_text_only(text, file, what);
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    Bounds bounds(file, what);
    parser.HandleNextDocument(bounds);
  } catch (const YAML::Exception& e) {
    not_yaml(e, file);
  }
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    not_yaml(e, file);
  }
}

}  // namespace roughride::detail
