#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>

#include "facemap/core/error.hpp"
#include "facemap/io/files.hpp"
#include "facemap/retarget/clip.hpp"

namespace fm::retarget {
namespace {

std::string lower(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

std::string trimmed(const std::string& text) {
    const auto first = text.find_first_not_of(" \t");
    if (first == std::string::npos) {
        return {};
    }
    return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

// Splits one CSV line (no line break inside) into fields; quotes may hold commas.
std::vector<std::string> splitFields(const std::string& line, const std::string& origin,
                                     long lineNumber) {
    std::vector<std::string> fields;
    std::string field;
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
                field += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                field += c;
            }
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            fields.push_back(trimmed(field));
            field.clear();
        } else {
            field += c;
        }
    }
    if (quoted) {
        throw Error::atLine(origin, lineNumber, "a quoted field is not closed");
    }
    fields.push_back(trimmed(field));
    return fields;
}

std::string where(std::size_t column, const std::string& name) {
    return "column " + std::to_string(column + 1) + " ('" + name + "')";
}

bool parseNumber(const std::string& text, double& value) {
    if (text.empty()) {
        return false;
    }
    const char* begin = text.data();
    if (*begin == '+') {
        ++begin;
    }
    const auto [end, error] = std::from_chars(begin, text.data() + text.size(), value);
    return error == std::errc() && end == text.data() + text.size() && std::isfinite(value);
}

// HH:MM:SS:FF or HH:MM:SS:FF.fff (frame plus a fraction of a frame) -> seconds.
bool parseTimecode(const std::string& text, double framesPerSecond, double& seconds) {
    int parts[3] = {0, 0, 0};
    std::size_t pos = 0;
    for (int& part : parts) {
        const std::size_t colon = text.find(':', pos);
        if (colon == std::string::npos || colon == pos) {
            return false;
        }
        const auto [end, error] = std::from_chars(text.data() + pos, text.data() + colon, part);
        if (error != std::errc() || end != text.data() + colon || part < 0) {
            return false;
        }
        pos = colon + 1;
    }
    double frame = 0.0;
    if (!parseNumber(text.substr(pos), frame) || frame < 0.0 || parts[1] > 59 || parts[2] > 59) {
        return false;
    }
    seconds = parts[0] * 3600.0 + parts[1] * 60.0 + parts[2] + frame / framesPerSecond;
    return true;
}

std::string shortest(double x) {
    char buffer[32];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, x).ptr;
    return std::string(buffer, end);
}

}  // namespace

int Clip::channelIndex(const std::string& name) const {
    const auto found = std::find(channels.begin(), channels.end(), name);
    return found == channels.end() ? -1 : static_cast<int>(found - channels.begin());
}

Clip parseClipCsv(const std::string& text, const std::string& origin,
                  const CsvClipOptions& options) {
    if (!(options.framesPerSecond > 0.0) || !std::isfinite(options.framesPerSecond)) {
        throw Error::inFile(origin, "frames per second must be a positive number");
    }
    std::vector<std::pair<long, std::string>> lines;
    {
        std::size_t start = 0;
        if (text.rfind("\xEF\xBB\xBF", 0) == 0) {
            start = 3;  // UTF-8 byte order mark
        }
        long number = 1;
        while (start <= text.size()) {
            std::size_t end = text.find('\n', start);
            if (end == std::string::npos) {
                end = text.size();
            }
            std::string line = text.substr(start, end - start);
            if (!line.empty() && line.back() == '\r') {
                line.pop_back();
            }
            if (!trimmed(line).empty()) {
                lines.emplace_back(number, std::move(line));
            }
            ++number;
            start = end + 1;
        }
    }
    if (lines.empty()) {
        throw Error::atLine(origin, 1, "the clip is empty: expected a header line");
    }
    const std::vector<std::string> header = splitFields(lines[0].second, origin, lines[0].first);
    std::size_t timeColumn = 0;
    for (std::size_t c = 0; c < header.size(); ++c) {
        const std::string name = lower(header[c]);
        if (name == "time" || name == "t" || name == "seconds" || name == "timecode") {
            timeColumn = c;
            break;
        }
    }
    Clip clip;
    std::vector<std::size_t> channelColumns;
    std::set<std::string> seen;
    for (std::size_t c = 0; c < header.size(); ++c) {
        if (c == timeColumn || lower(header[c]) == "blendshapecount") {
            continue;
        }
        if (header[c].empty()) {
            throw Error::atLine(origin, lines[0].first, where(c, header[c]) + " has no name");
        }
        if (!seen.insert(lower(header[c])).second) {
            throw Error::atLine(origin, lines[0].first,
                                where(c, header[c]) + " repeats an earlier column name");
        }
        clip.channels.push_back(header[c]);
        channelColumns.push_back(c);
    }
    if (clip.channels.empty()) {
        throw Error::atLine(origin, lines[0].first,
                            "the header names no channel besides the time column");
    }
    const auto rows = static_cast<Eigen::Index>(lines.size() - 1);
    clip.values.resize(rows, static_cast<Eigen::Index>(clip.channels.size()));
    for (std::size_t i = 1; i < lines.size(); ++i) {
        const auto& [number, line] = lines[i];
        const std::vector<std::string> fields = splitFields(line, origin, number);
        if (fields.size() != header.size()) {
            throw Error::atLine(origin, number,
                                "expected " + std::to_string(header.size()) +
                                    " fields (as the "
                                    "header), found " +
                                    std::to_string(fields.size()));
        }
        double time = 0.0;
        const std::string& timeText = fields[timeColumn];
        if (!(timeText.find(':') != std::string::npos
                  ? parseTimecode(timeText, options.framesPerSecond, time)
                  : parseNumber(timeText, time))) {
            throw Error::atLine(origin, number,
                                where(timeColumn, header[timeColumn]) + ": '" + timeText +
                                    "' is neither seconds nor a timecode HH:MM:SS:FF[.fff]");
        }
        if (!clip.times.empty() && !(time > clip.times.back())) {
            throw Error::atLine(origin, number,
                                where(timeColumn, header[timeColumn]) + ": time " + timeText +
                                    " does not come after the previous frame's");
        }
        clip.times.push_back(time);
        for (std::size_t c = 0; c < channelColumns.size(); ++c) {
            const std::size_t column = channelColumns[c];
            double value = 0.0;
            if (!parseNumber(fields[column], value)) {
                throw Error::atLine(origin, number,
                                    where(column, header[column]) + ": '" + fields[column] +
                                        "' is not a finite number");
            }
            clip.values(static_cast<Eigen::Index>(i - 1), static_cast<Eigen::Index>(c)) = value;
        }
    }
    if (clip.times.empty()) {
        throw Error::atLine(origin, lines[0].first, "the clip has a header but no frame");
    }
    const double first = clip.times.front();
    for (double& t : clip.times) {
        t -= first;
    }
    return clip;
}

Clip readClipCsv(const std::filesystem::path& path, const CsvClipOptions& options) {
    return parseClipCsv(io::readFile(path), path.string(), options);
}

std::string clipToCsv(const Clip& clip) {
    std::ostringstream out;
    out << "time";
    for (const std::string& name : clip.channels) {
        out << ',' << name;
    }
    out << '\n';
    for (int f = 0; f < clip.frameCount(); ++f) {
        out << shortest(clip.times[static_cast<std::size_t>(f)]);
        for (Eigen::Index c = 0; c < clip.values.cols(); ++c) {
            out << ',' << shortest(clip.values(f, c));
        }
        out << '\n';
    }
    return out.str();
}

void writeClipCsv(const std::filesystem::path& path, const Clip& clip) {
    io::writeFileAtomically(path, clipToCsv(clip));
}

Eigen::MatrixXd channelsFor(const Clip& clip, const std::vector<std::string>& parameters,
                            const Eigen::VectorXd& neutral, std::vector<std::string>* unmatched) {
    Eigen::MatrixXd out(clip.frameCount(), static_cast<Eigen::Index>(parameters.size()));
    std::vector<bool> used(clip.channels.size(), false);
    for (std::size_t k = 0; k < parameters.size(); ++k) {
        const auto col = static_cast<Eigen::Index>(k);
        int found = clip.channelIndex(parameters[k]);
        for (std::size_t c = 0; found < 0 && c < clip.channels.size(); ++c) {
            if (lower(clip.channels[c]) == lower(parameters[k])) {
                found = static_cast<int>(c);
            }
        }
        if (found < 0) {
            out.col(col).setConstant(neutral[col]);
        } else {
            out.col(col) = clip.values.col(found);
            used[static_cast<std::size_t>(found)] = true;
        }
    }
    if (unmatched != nullptr) {
        unmatched->clear();
        for (std::size_t c = 0; c < used.size(); ++c) {
            if (!used[c]) {
                unmatched->push_back(clip.channels[c]);
            }
        }
    }
    return out;
}

Clip readClip(const std::filesystem::path& path, const CsvClipOptions& options) {
    const std::string extension = lower(path.extension().string());
    if (extension == ".gltf" || extension == ".glb") {
        return readClipGltf(path);
    }
    return readClipCsv(path, options);
}

}  // namespace fm::retarget
