#include "io/yaml_document.h"

#include <string_view>
#include <utility>
#include <vector>

#include <yaml-cpp/depthguard.h>

#include "io/text_file.h"

namespace tocsim::io {
namespace {

int LineOf(const YAML::Mark& mark) { return mark.line >= 0 ? mark.line + 1 : 0; }

// walks the tree without recursion; fails past the depth cap or the node budget (aliases)
core::Status CheckShape(const YAML::Node& root, std::size_t text_bytes, const std::string& file) {
  // every node takes at least one byte of text unless an alias repeats it: a budget a few times
  // the text size lets ordinary anchors through and stops exponential alias expansion
  const std::size_t budget = 4 * text_bytes + 1024;
  std::size_t visited = 0;
  std::vector<std::pair<YAML::Node, int>> stack{{root, 1}};
  while (!stack.empty()) {
    auto [node, depth] = stack.back();
    stack.pop_back();
    if (++visited > budget) {
      return core::BadInput(file, LineOf(node.Mark()), "",
                            "aliases (*name) expand to more nodes than the file holds; write the "
                            "values out instead");
    }
    if (!node.IsMap() && !node.IsSequence()) continue;
    if (depth > kMaxNestingDepth) {
      return core::BadInput(file, LineOf(node.Mark()), "",
                            "collections nested more than " + std::to_string(kMaxNestingDepth) +
                                " deep; an input file needs a handful of levels");
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (node.IsMap()) {
        stack.emplace_back(it->first, depth + 1);
        stack.emplace_back(it->second, depth + 1);
      } else {
        stack.emplace_back(*it, depth + 1);
      }
    }
  }
  return core::Ok{};
}

// the line of a second document: a `---` or `...` marker at the start of a line after content
// (yaml-cpp 0.7's LoadAll loops forever on some inputs, such as ",star", so Load reads the first
// document and this finds the others)
int SecondDocumentLine(const std::string& text) {
  bool content = false;
  std::size_t start = 0;
  int line = 1;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string_view l(text.data() + start, end - start);
    const bool marker = (l.starts_with("---") || l.starts_with("...")) &&
                        (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    if (marker && content && l.starts_with("---")) return line;
    if (marker && l.starts_with("...")) {
      content = true;  // after an explicit end, any further document is a second one
    } else if (!marker) {
      const std::size_t first = l.find_first_not_of(" \t\r");
      if (first != std::string_view::npos && l[first] != '#') content = true;
    }
    start = end + 1;
    ++line;
  }
  return 0;
}

}  // namespace

core::Result<YAML::Node> LoadSingleYamlDocument(const std::string& text, const std::string& file) {
  std::vector<YAML::Node> docs;
  if (const int line = SecondDocumentLine(text); line > 0) {
    return core::BadInput(file, line, "",
                          "a second YAML document ('---'): the file must hold exactly one");
  }
  // yaml-cpp reports errors by exception; they become diagnostics here, at the boundary
  try {
    docs.push_back(YAML::Load(text));
  } catch (const YAML::DeepRecursion& e) {
    return core::BadInput(file, LineOf(e.mark), "",
                          "collections nested more than " + std::to_string(kMaxNestingDepth) +
                              " deep; an input file needs a handful of levels");
  } catch (const YAML::Exception& e) {
    return core::BadInput(file, LineOf(e.mark), "", "YAML syntax: " + e.msg);
  }
  if (docs.size() > 1) {
    return core::BadInput(file, LineOf(docs[1].Mark()), "",
                          "a second YAML document ('---'): the file must hold exactly one");
  }
  YAML::Node root = docs.empty() ? YAML::Node() : docs[0];
  if (auto s = CheckShape(root, text.size(), file); !s) return s.error();
  return root;
}

}  // namespace tocsim::io
