#pragma once
// Errors that reach a user: they always say where (file, line or byte offset, field).

#include <cstdint>
#include <stdexcept>
#include <string>

namespace fm {

struct SourceLocation {
    std::string file;       // empty when the input is not a file
    std::int64_t line = -1;  // 1-based line, -1 when unknown
    std::int64_t byteOffset = -1;  // for binary formats, -1 when unknown
    std::string field;      // a JSON pointer or field name, empty when unknown

    [[nodiscard]] std::string describe() const;  // "file:12", "file@byte 40", "file: field /a/b"
};

// The one exception type of the engine: message plus where it happened.
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message, SourceLocation where = {});

    [[nodiscard]] const SourceLocation& where() const noexcept { return where_; }
    [[nodiscard]] const std::string& message() const noexcept { return message_; }

    static Error inFile(const std::string& file, const std::string& message);
    static Error atLine(const std::string& file, std::int64_t line, const std::string& message);
    static Error atByte(const std::string& file, std::int64_t offset, const std::string& message);
    static Error atField(const std::string& file, const std::string& field,
                         const std::string& message);

private:
    SourceLocation where_;
    std::string message_;
};

}  // namespace fm
