#include "io/yaml_document.h"

#include <yaml-cpp/depthguard.h>

#include <utility>
#include <vector>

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
                                " deep; a world needs a handful of levels");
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

}  // namespace

core::Result<YAML::Node> LoadSingleYamlDocument(const std::string& text, const std::string& file) {
  std::vector<YAML::Node> docs;
  // yaml-cpp reports errors by exception; they become diagnostics here, at the boundary
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::DeepRecursion& e) {
    return core::BadInput(file, LineOf(e.mark), "",
                          "collections nested more than " + std::to_string(kMaxNestingDepth) +
                              " deep; a world needs a handful of levels");
  } catch (const YAML::Exception& e) {
    return core::BadInput(file, LineOf(e.mark), "", "YAML syntax: " + e.msg);
  }
  if (docs.size() > 1) {
    return core::BadInput(file, LineOf(docs[1].Mark()), "",
                          "a second YAML document ('---'): a world file holds exactly one");
  }
  YAML::Node root = docs.empty() ? YAML::Node() : docs[0];
  if (auto s = CheckShape(root, text.size(), file); !s) return s.error();
  return root;
}

}  // namespace tocsim::io
