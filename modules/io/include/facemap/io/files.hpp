#pragma once
// Reading and atomically writing whole files.

#include <filesystem>
#include <string>
#include <string_view>

namespace fm::io {

// Throws fm::Error naming the file if it cannot be read.
[[nodiscard]] std::string readFile(const std::filesystem::path& path);

// Writes to a temporary file beside `path`, flushes it, then renames it over `path`, so a
// crash leaves either the old file or the new one, never half of one.
void writeFileAtomically(const std::filesystem::path& path, std::string_view contents);

// 1-based line number of a byte offset in `text` (for parsers that report offsets).
[[nodiscard]] long lineOfOffset(std::string_view text, std::size_t offset);

}  // namespace fm::io
