#include "model/world_override.h"

namespace tocsim::model {

bool KeyIsUnder(const std::string& key, const std::string& prefix) {
  if (prefix.empty() || key.compare(0, prefix.size(), prefix) != 0) return false;
  return key.size() == prefix.size() || key[prefix.size()] == '.' || key[prefix.size()] == '[';
}

namespace {

// a check of two keys together (duration in whole ticks of dt, the tick cap) is reported under one
// of them; an override of the other one is as much its cause
std::string PartnerKey(const std::string& key) {
  if (key == "duration") return "dt";
  if (key == "dt") return "duration";
  return "";
}

// the last override that sets `key` or a key that holds it
WorldOverrides::const_reverse_iterator Covering(const std::string& key,
                                                const WorldOverrides& overrides) {
  for (auto it = overrides.rbegin(); it != overrides.rend(); ++it) {
    if (KeyIsUnder(key, it->key)) return it;
  }
  return overrides.rend();
}

}  // namespace

core::Diagnostic Relocate(core::Diagnostic d, const WorldOverrides& overrides) {
  auto found = Covering(d.key, overrides);
  if (found == overrides.rend() && !PartnerKey(d.key).empty())
    found = Covering(PartnerKey(d.key), overrides);
  if (found == overrides.rend()) return d;
  const WorldOverride& o = *found;
  d.file = o.origin.empty() && o.origin_key.empty() ? "--set " + o.key + "=" + o.value : o.origin;
  d.line = o.origin_line;
  if (!o.origin_key.empty()) {
    if (o.world_key_in_message) d.message = d.key + ": " + d.message;
    d.key = o.origin_key;
  }
  return d;
}

}  // namespace tocsim::model
