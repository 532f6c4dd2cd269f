#include "api/world_settings.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <vector>

#include "io/world_reader.h"

namespace tocsim::api {

namespace {

// writes `value` at the dotted `key` of `root`, making the maps on the way
core::Status SetKey(YAML::Node root, const std::string& key, const std::string& value) {
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    return core::BadInput("", 0, key, "set " + key + "=" + value + ": the value is not YAML (" +
                                          e.msg + ")");
  }
  std::vector<std::string> parts;
  std::stringstream in(key);
  for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
  if (key.empty() || key.back() == '.' ||
      std::find(parts.begin(), parts.end(), "") != parts.end()) {
    return core::BadInput("", 0, key, "set: '" + key + "' is not a dotted world key");
  }
  // Node::reset rebinds; operator= would overwrite the node it refers to
  YAML::Node node;
  node.reset(root);
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node child = node[parts[i]];
    if (child && !child.IsMap()) {
      return core::BadInput("", 0, key, "set " + key + ": " + parts[i] + " is not a map");
    }
    node.reset(child);
  }
  node[parts.back()] = parsed;
  return core::Ok{};
}

}  // namespace

core::Result<model::World> LoadWorldWithSettings(const std::string& path,
                                                 const Settings& settings) {
  if (settings.empty()) return io::LoadWorld(path);
  std::ifstream file(path, std::ios::binary);
  if (!file) return core::BadInput(path, 0, "", "cannot read the world file");
  std::ostringstream text;
  text << file.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    // the reader reports the syntax error with its line
    return io::LoadWorld(path);
  }
  if (!root.IsMap()) return io::LoadWorld(path);
  for (const auto& [key, value] : settings) {
    if (auto s = SetKey(root, key, value); !s) return s.error();
  }
  YAML::Emitter out;
  out << root;
  return io::LoadWorldFromText(std::string(out.c_str()) + "\n", path);
}

}  // namespace tocsim::api
