#pragma once
/// \file The checks every input text passes before a parser sees it: a regular file of bounded
/// size, valid UTF-8, bounded nesting. Shared by the world, URDF and sweep readers.

#include <cstdint>
#include <string>
#include <string_view>

#include "core/diagnostic.h"

namespace tocsim::io {

/// The largest world or URDF file tocsim reads (bytes). A real one is a few kB; the cap keeps a
/// mistaken `/dev/zero` or a 200 MB file from eating memory and minutes.
inline constexpr std::uint64_t kMaxInputFileBytes = 64ull << 20;

/// The deepest nesting of YAML collections or XML elements accepted. Worlds nest 4 levels and
/// URDFs 5; the cap keeps the parsers' recursion bounded.
inline constexpr int kMaxNestingDepth = 64;

/// Reads a whole input file. Refuses what is not a regular file (a FIFO, a device, a folder)
/// without blocking on it, and files larger than kMaxInputFileBytes; `display_path` names the file
/// in the diagnostic, `what` says what it is ("world", "URDF"). The text is checked with CheckUtf8.
core::Result<std::string> ReadInputFile(const std::string& path, const std::string& display_path,
                                        const std::string& what);

/// True when `path` names a regular file (symlinks followed). A path the OS refuses (a name over
/// 255 bytes: ENAMETOOLONG) is not one; std::filesystem's throwing form would throw instead.
bool IsRegularFile(const std::string& path);

/// Fails with `file:line: error: ...` at the first byte that is not part of valid UTF-8
/// (overlong forms, surrogates and code points above U+10FFFF included) and at a NUL byte.
core::Status CheckUtf8(std::string_view text, const std::string& file);

/// The 1-based line of byte `offset` in `text`.
int LineOf(std::string_view text, std::size_t offset);

/// True when `s` holds a C0 control character or DEL (a newline in a name, an escape sequence).
bool HasControlCharacter(std::string_view s);

/// Checks an XML text before tinyxml parses it: no DOCTYPE (DTDs and entity definitions are not
/// accepted), elements nested at most kMaxNestingDepth deep; `file:line` of the offending tag.
core::Status CheckXmlShape(std::string_view xml, const std::string& file);

}  // namespace tocsim::io
