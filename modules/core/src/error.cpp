#include "facemap/core/error.hpp"

namespace fm {

std::string SourceLocation::describe() const {
    std::string text = file.empty() ? std::string("<input>") : file;
    if (line >= 0) {
        text += ":" + std::to_string(line);
    } else if (byteOffset >= 0) {
        text += " at byte " + std::to_string(byteOffset);
    }
    if (!field.empty()) {
        text += " (field " + field + ")";
    }
    return text;
}

namespace {
std::string compose(const std::string& message, const SourceLocation& where) {
    const bool located = !where.file.empty() || where.line >= 0 || where.byteOffset >= 0 ||
                         !where.field.empty();
    return located ? where.describe() + ": " + message : message;
}
}  // namespace

Error::Error(const std::string& message, SourceLocation where)
    : std::runtime_error(compose(message, where)), where_(std::move(where)), message_(message) {}

Error Error::inFile(const std::string& file, const std::string& message) {
    return Error(message, SourceLocation{file, -1, -1, {}});
}
Error Error::atLine(const std::string& file, std::int64_t line, const std::string& message) {
    return Error(message, SourceLocation{file, line, -1, {}});
}
Error Error::atByte(const std::string& file, std::int64_t offset, const std::string& message) {
    return Error(message, SourceLocation{file, -1, offset, {}});
}
Error Error::atField(const std::string& file, const std::string& field,
                     const std::string& message) {
    return Error(message, SourceLocation{file, -1, -1, field});
}

}  // namespace fm
