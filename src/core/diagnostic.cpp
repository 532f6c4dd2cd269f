#include "core/diagnostic.h"

namespace tocsim::core {

std::string Diagnostic::ToString() const {
  std::string out;
  if (!file.empty()) {
    out += file;
    if (line > 0) {
      out += ':';
      out += std::to_string(line);
    }
    out += ": ";
  }
  out += "error: ";
  if (!key.empty()) out += key + ": ";
  out += message;
  return out;
}

Diagnostic BadInput(std::string file, int line, std::string key, std::string message) {
  return Diagnostic{ErrorKind::kBadInput, std::move(file), line, std::move(key),
                    std::move(message)};
}

Diagnostic Internal(std::string message) {
  return Diagnostic{ErrorKind::kInternal, "", 0, "", std::move(message)};
}

}  // namespace tocsim::core
