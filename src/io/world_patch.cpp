#include "io/world_patch.h"

#include <optional>
#include <vector>

namespace tocsim::io {
namespace {

using core::BadInput;

// one step of a dotted key: a map key or a list index
struct KeyStep {
  std::string name;
  long long index = -1;  ///< >= 0: a list index
};

// `graph.pinned`, `robots[2].x` -> steps; nullopt when malformed
std::optional<std::vector<KeyStep>> SplitKey(const std::string& key) {
  std::vector<KeyStep> steps;
  std::size_t i = 0;
  while (i < key.size()) {
    if (key[i] == '[') {
      const std::size_t close = key.find(']', i);
      if (close == std::string::npos || close == i + 1 || steps.empty()) return std::nullopt;
      const std::string digits = key.substr(i + 1, close - i - 1);
      if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) {
        return std::nullopt;
      }
      steps.push_back({"", std::stoll(digits)});
      i = close + 1;
      if (i < key.size() && key[i] != '.' && key[i] != '[') return std::nullopt;
      if (i < key.size() && key[i] == '.') ++i;
      continue;
    }
    const std::size_t end = key.find_first_of(".[", i);
    const std::string name = key.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (name.empty()) return std::nullopt;
    steps.push_back({name, -1});
    i = end == std::string::npos ? key.size() : end;
    if (i < key.size() && key[i] == '.') {
      ++i;
      if (i == key.size()) return std::nullopt;
    }
  }
  if (steps.empty()) return std::nullopt;
  return steps;
}

std::string Describe(const YAML::Node& n) {
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "a single value";
}

}  // namespace

core::Status ApplyOverride(YAML::Node root, const model::WorldOverride& o) {
  const auto fail = [&](const std::string& msg) -> core::Status {
    return model::Relocate(BadInput("", 0, o.key, msg), {o});
  };
  const auto steps = SplitKey(o.key);
  if (!steps)
    return fail(
        "not a key path (expected names joined by '.', such as graph.topology or robots[2].x)");
  YAML::Node value;
  if (!o.erase) {
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::Exception& e) {
      return fail("the value is not valid YAML: " + e.msg);
    }
  }
  YAML::Node cur = root;
  std::string walked;
  for (std::size_t k = 0; k < steps->size(); ++k) {
    const KeyStep& step = (*steps)[k];
    const bool last = k + 1 == steps->size();
    YAML::Node next;
    if (step.index >= 0) {
      if (!cur.IsSequence()) {
        return fail(walked + " is " + Describe(cur) + " in the world, not a list");
      }
      if (static_cast<std::size_t>(step.index) >= cur.size()) {
        return fail("index " + std::to_string(step.index) + " is past the end of " + walked + " (" +
                    std::to_string(cur.size()) + " items)");
      }
      // appended piece by piece: "[" + std::string&& trips GCC 12's false -Wrestrict (bug 105329)
      walked += '[';
      walked += std::to_string(step.index);
      walked += ']';
      if (last && o.erase) return cur.remove(static_cast<std::size_t>(step.index)), core::Ok{};
      if (last) {
        cur[static_cast<std::size_t>(step.index)] = value;
        return core::Ok{};
      }
      next.reset(cur[static_cast<std::size_t>(step.index)]);
    } else {
      if (cur.IsSequence() || cur.IsScalar()) {
        return fail(walked + " is " + Describe(cur) + " in the world, so it has no key '" +
                    step.name + "'; set " + walked + " as a whole");
      }
      walked += (walked.empty() ? "" : ".") + step.name;
      // erasing what is not there is done already (and must not create the maps on the way)
      if (o.erase && (!cur.IsMap() || !static_cast<const YAML::Node&>(cur)[step.name])) {
        return core::Ok{};
      }
      if (last && o.erase) return cur.remove(step.name), core::Ok{};
      if (last) {
        cur[step.name] = value;
        return core::Ok{};
      }
      next.reset(cur[step.name]);
    }
    cur.reset(next);
  }
  return core::Ok{};
}

}  // namespace tocsim::io
