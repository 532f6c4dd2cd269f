#include "model/world_override.h"

namespace tocsim::model {

bool KeyIsUnder(const std::string& key, const std::string& prefix) {
  if (prefix.empty() || key.compare(0, prefix.size(), prefix) != 0) return false;
  return key.size() == prefix.size() || key[prefix.size()] == '.' || key[prefix.size()] == '[';
}

core::Diagnostic Relocate(core::Diagnostic d, const WorldOverrides& overrides) {
  for (auto it = overrides.rbegin(); it != overrides.rend(); ++it) {
    if (!KeyIsUnder(d.key, it->key)) continue;
    d.file = it->origin.empty() && it->origin_key.empty() ? "--set " + it->key + "=" + it->value
                                                          : it->origin;
    d.line = it->origin_line;
    if (!it->origin_key.empty()) {
      if (it->world_key_in_message) d.message = d.key + ": " + d.message;
      d.key = it->origin_key;
    }
    return d;
  }
  return d;
}

}  // namespace tocsim::model
