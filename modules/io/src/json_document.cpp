#include "facemap/io/json_document.hpp"

#include <cmath>

#include "facemap/core/error.hpp"
#include "facemap/io/files.hpp"

namespace fm::io {

nlohmann::json parseJsonDocument(const std::string& text, const std::string& origin,
                                 const DocumentType& type) {
    nlohmann::json document;
    try {
        document = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& error) {
        // nlohmann reports a 1-based byte position; turn it into the line a user can open.
        const std::size_t offset = error.byte > 0 ? error.byte - 1 : 0;
        std::string reason = error.what();
        if (const auto colon = reason.rfind(": "); colon != std::string::npos) {
            reason = reason.substr(colon + 2);
        }
        throw Error::atLine(origin, lineOfOffset(text, offset), "malformed JSON: " + reason);
    }
    if (!document.is_object()) {
        throw Error::atLine(origin, 1, "expected a JSON object with \"format\" and \"version\"");
    }
    const JsonReader root(document, origin);
    const std::string format = root.at("format").string();
    if (format != type.format) {
        throw Error::atField(origin, "/format",
                             "is '" + format + "', expected '" + type.format + "'");
    }
    const int version = root.at("version").integer();
    if (version < 1 || version > type.version) {
        throw Error::atField(origin, "/version",
                             "version " + std::to_string(version) + " of " + type.format +
                                 " is not supported (this build reads 1.." +
                                 std::to_string(type.version) + "); a newer FaceMap wrote it?");
    }
    return document;
}

nlohmann::json readJsonDocument(const std::filesystem::path& path, const DocumentType& type) {
    return parseJsonDocument(readFile(path), path.string(), type);
}

void writeJsonDocument(const std::filesystem::path& path, const DocumentType& type,
                       nlohmann::json body) {
    nlohmann::json document = nlohmann::json::object();
    document["format"] = type.format;
    document["version"] = type.version;
    for (auto& [key, value] : body.items()) {
        document[key] = std::move(value);
    }
    writeFileAtomically(path, document.dump(1) + "\n");
}

JsonReader::JsonReader(const nlohmann::json& value, std::string origin, std::string pointer)
    : value_(value), origin_(std::move(origin)), pointer_(std::move(pointer)) {}

void JsonReader::fail(const std::string& message) const {
    throw Error::atField(origin_, pointer_.empty() ? "/" : pointer_, message);
}

JsonReader JsonReader::at(const std::string& key) const {
    if (!value_.is_object()) {
        fail("expected an object");
    }
    const auto found = value_.find(key);
    if (found == value_.end()) {
        JsonReader(value_, origin_, pointer_ + "/" + key).fail("is missing");
    }
    return JsonReader(*found, origin_, pointer_ + "/" + key);
}

JsonReader JsonReader::at(std::size_t index) const {
    if (!value_.is_array()) {
        fail("expected an array");
    }
    if (index >= value_.size()) {
        fail("has " + std::to_string(value_.size()) + " entries, wanted entry " +
             std::to_string(index));
    }
    return JsonReader(value_[index], origin_, pointer_ + "/" + std::to_string(index));
}

bool JsonReader::has(const std::string& key) const {
    return value_.is_object() && value_.contains(key);
}

std::size_t JsonReader::size() const {
    if (!value_.is_array()) {
        fail("expected an array");
    }
    return value_.size();
}

std::string JsonReader::string() const {
    if (!value_.is_string()) {
        fail("expected a string");
    }
    return value_.get<std::string>();
}

double JsonReader::number() const {
    if (!value_.is_number()) {
        fail("expected a number");
    }
    const double number = value_.get<double>();
    if (!std::isfinite(number)) {
        fail("expected a finite number");
    }
    return number;
}

int JsonReader::integer() const {
    if (!value_.is_number_integer()) {
        fail("expected an integer");
    }
    return value_.get<int>();
}

bool JsonReader::boolean() const {
    if (!value_.is_boolean()) {
        fail("expected true or false");
    }
    return value_.get<bool>();
}

}  // namespace fm::io
