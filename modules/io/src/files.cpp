#include "facemap/io/files.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "facemap/core/error.hpp"

namespace fm::io {

std::string readFile(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw Error::inFile(path.string(), "cannot open file: " + std::string(std::strerror(errno)));
    }
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad()) {
        throw Error::inFile(path.string(), "read error");
    }
    return buffer.str();
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view contents) {
    const std::filesystem::path directory =
        path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
    std::random_device entropy;
    const std::filesystem::path temporary =
        directory / ("." + path.filename().string() + ".tmp" + std::to_string(entropy()));
    const auto fail = [&](const std::string& what) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw Error::inFile(path.string(), what + ": " + std::strerror(errno));
    };
    std::FILE* file = std::fopen(temporary.c_str(), "wb");
    if (file == nullptr) {
        fail("cannot create a temporary file to write");
    }
    const bool written = std::fwrite(contents.data(), 1, contents.size(), file) == contents.size();
    const bool flushed = std::fflush(file) == 0 && ::fsync(fileno(file)) == 0;
    const bool closed = std::fclose(file) == 0;
    if (!written || !flushed || !closed) {
        fail("cannot write");
    }
    if (std::rename(temporary.c_str(), path.c_str()) != 0) {
        fail("cannot replace");
    }
}

long lineOfOffset(std::string_view text, std::size_t offset) {
    long line = 1;
    const std::size_t end = std::min(offset, text.size());
    for (std::size_t i = 0; i < end; ++i) {
        if (text[i] == '\n') {
            ++line;
        }
    }
    return line;
}

}  // namespace fm::io
