#pragma once
// Versioned JSON documents: {"format": "facemap.<kind>", "version": N, ...}.
// Newer versions than the reader knows are refused with a clear message.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace fm::io {

struct DocumentType {
    std::string format;  // e.g. "facemap.regions"
    int version = 1;     // the newest version this build reads and writes
};

// Parses and checks format and version; errors name the file and line.
[[nodiscard]] nlohmann::json readJsonDocument(const std::filesystem::path& path,
                                              const DocumentType& type);
// Same from text already in memory (`origin` names it in messages).
[[nodiscard]] nlohmann::json parseJsonDocument(const std::string& text, const std::string& origin,
                                               const DocumentType& type);
// Adds format and version and writes atomically, pretty-printed.
void writeJsonDocument(const std::filesystem::path& path, const DocumentType& type,
                       nlohmann::json body);

// Typed access that names the JSON pointer of a missing or mistyped field.
class JsonReader {
public:
    JsonReader(const nlohmann::json& value, std::string origin, std::string pointer = "");
    [[nodiscard]] JsonReader at(const std::string& key) const;
    [[nodiscard]] JsonReader at(std::size_t index) const;
    [[nodiscard]] bool has(const std::string& key) const;
    [[nodiscard]] std::size_t size() const;  // of an array
    [[nodiscard]] std::string string() const;
    [[nodiscard]] double number() const;  // finite, else an error
    [[nodiscard]] int integer() const;
    [[nodiscard]] bool boolean() const;
    [[nodiscard]] const nlohmann::json& raw() const { return value_; }
    [[nodiscard]] const std::string& pointer() const { return pointer_; }
    [[noreturn]] void fail(const std::string& message) const;

private:
    const nlohmann::json& value_;
    std::string origin_;
    std::string pointer_;
};

}  // namespace fm::io
