#include "io/text_file.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace tocsim::io {
namespace {

using core::BadInput;

std::string KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string CapText() {
  return std::to_string(kMaxInputFileBytes >> 20) + " MB (" + std::to_string(kMaxInputFileBytes) +
         " bytes)";
}

/// Closes a file descriptor on scope exit.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// the length of the UTF-8 sequence starting at s[i], or 0 when it is not valid (RFC 3629)
std::size_t Utf8Length(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = byte(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;  // overlong
    if (c == 0xED) hi = 0x9F;  // surrogates
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;  // overlong
    if (c == 0xF4) hi = 0x8F;  // above U+10FFFF
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return n;
}

}  // namespace

int LineOf(std::string_view text, std::size_t offset) {
  int line = 1;
  for (std::size_t k = 0; k < offset && k < text.size(); ++k) line += text[k] == '\n';
  return line;
}

bool HasControlCharacter(std::string_view s) {
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7F) return true;
  }
  return false;
}

core::Status CheckUtf8(std::string_view text, const std::string& file) {
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] == '\0') {
      return BadInput(file, LineOf(text, i), "", "NUL byte in the text: this is not a text file");
    }
    const std::size_t n = Utf8Length(text, i);
    if (n == 0) {
      const std::size_t line_start = text.rfind('\n', i == 0 ? 0 : i - 1);
      const std::size_t column =
          line_start == std::string_view::npos || i == 0 ? i + 1 : i - line_start;
      char hex[8];
      std::snprintf(hex, sizeof(hex), "0x%02X", static_cast<unsigned char>(text[i]));
      return BadInput(file, LineOf(text, i), "",
                      "invalid UTF-8 (byte " + std::string(hex) + " at column " +
                          std::to_string(column) +
                          "): save the file as UTF-8 (latin-1 text is not accepted)");
    }
    i += n;
  }
  return core::Ok{};
}

core::Result<std::string> ReadInputFile(const std::string& path, const std::string& display_path,
                                        const std::string& what) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it
  Fd file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0) {
    return BadInput(display_path, 0, "",
                    "cannot read the " + what + " file: " + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(file.fd, &st) != 0) {
    return BadInput(display_path, 0, "",
                    "cannot read the " + what + " file: " + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) {
    return BadInput(display_path, 0, "",
                    "the " + what + " file is " + KindOf(st.st_mode) +
                        ", not a regular file; tocsim reads only regular files");
  }
  if (static_cast<std::uint64_t>(st.st_size) > kMaxInputFileBytes) {
    return BadInput(display_path, 0, "",
                    "the " + what + " file is " + std::to_string(st.st_size) +
                        " bytes, more than the " + CapText() + " a " + what + " file may have");
  }
  // read at most one byte past the cap: a file that grows while we read is refused too
  std::string text;
  text.resize(static_cast<std::size_t>(st.st_size) + 1);
  std::size_t got = 0;
  for (;;) {
    if (got == text.size()) {
      if (text.size() > kMaxInputFileBytes) break;
      text.resize(std::min<std::size_t>(text.size() * 2, kMaxInputFileBytes + 1));
    }
    const ssize_t r = ::read(file.fd, text.data() + got, text.size() - got);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      return BadInput(display_path, 0, "",
                      "cannot read the " + what + " file: " + std::strerror(errno));
    }
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  if (got > kMaxInputFileBytes) {
    return BadInput(
        display_path, 0, "",
        "the " + what + " file is more than the " + CapText() + " a " + what + " file may have");
  }
  text.resize(got);
  if (auto s = CheckUtf8(text, display_path); !s) return s.error();
  return text;
}

core::Status CheckXmlShape(std::string_view xml, const std::string& file) {
  int depth = 0;
  std::size_t i = 0;
  const auto skip_past = [&](std::string_view end) {
    const std::size_t k = xml.find(end, i);
    i = k == std::string_view::npos ? xml.size() : k + end.size();
  };
  while ((i = xml.find('<', i)) != std::string_view::npos) {
    const std::string_view rest = xml.substr(i);
    if (rest.starts_with("<!--")) {
      skip_past("-->");
    } else if (rest.starts_with("<![CDATA[")) {
      skip_past("]]>");
    } else if (rest.starts_with("<?")) {
      skip_past("?>");
    } else if (rest.starts_with("<!")) {
      return BadInput(file, LineOf(xml, i), "",
                      "<!DOCTYPE> and other declarations are not accepted: a URDF needs no DTD or "
                      "entity definitions (remove the declaration)");
    } else if (rest.starts_with("</")) {
      --depth;
      skip_past(">");
    } else {
      // a start tag: skip its attributes (quoted values may hold '>'), note a self-closing end
      const std::size_t start = i;
      char quote = 0;
      ++i;
      while (i < xml.size() && (quote != 0 || xml[i] != '>')) {
        if (quote == 0 && (xml[i] == '"' || xml[i] == '\'')) {
          quote = xml[i];
        } else if (quote != 0 && xml[i] == quote) {
          quote = 0;
        }
        ++i;
      }
      const bool self_closing = i < xml.size() && xml[i - 1] == '/';
      if (!self_closing && ++depth > kMaxNestingDepth) {
        return BadInput(file, LineOf(xml, start), "",
                        "elements nested more than " + std::to_string(kMaxNestingDepth) +
                            " deep; a URDF needs a handful of levels");
      }
      if (i < xml.size()) ++i;
    }
  }
  return core::Ok{};
}

bool IsRegularFile(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

}  // namespace tocsim::io
