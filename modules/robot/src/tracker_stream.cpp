#include "facemap/robot/tracker_stream.hpp"

#include <charconv>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "facemap/core/text.hpp"

namespace fm::robot {
namespace {

std::optional<double> numberOf(std::string_view text) {
    double value = 0.0;
    const char* end = text.data() + text.size();
    const auto [stop, error] = std::from_chars(text.data(), end, value);
    if (error != std::errc() || stop != end) {
        return std::nullopt;
    }
    return value;
}

std::string quoted(std::string_view text) {
    constexpr std::size_t kShown = 40;
    return "'" + std::string(text.substr(0, kShown)) + (text.size() > kShown ? "...'" : "'");
}

}  // namespace

MarkerStreamParser::MarkerStreamParser(std::string origin) : origin_(std::move(origin)) {}

void MarkerStreamParser::restart() {
    line_ = 0;
    hasHeader_ = false;
    names_.clear();
    triangles_.clear();
    lastTime_.reset();
}

Error MarkerStreamParser::errorAt(int field, const std::string& message) const {
    return Error(message,
                 SourceLocation{origin_, line_, -1, field > 0 ? std::to_string(field) : ""});
}

std::optional<MarkerFrame> MarkerStreamParser::parseLine(std::string_view line) {
    ++line_;
    if (!line.empty() && line.back() == '\r') {
        line.remove_suffix(1);
    }
    const std::vector<std::string_view> fields = splitFields(line);
    if (fields.empty() || fields[0].front() == '#') {
        return std::nullopt;
    }
    if (fields[0] == "markers") {
        if (fields.size() < 2) {
            throw errorAt(1, "the 'markers' header names no marker");
        }
        std::vector<std::string> names;
        for (std::size_t i = 1; i < fields.size(); ++i) {
            const std::string name(fields[i]);
            for (const std::string& earlier : names) {
                if (earlier == name) {
                    throw errorAt(static_cast<int>(i + 1), "marker '" + name + "' is named twice");
                }
            }
            names.push_back(name);
        }
        if (hasHeader_ && names != names_) {
            throw errorAt(1, "the 'markers' header changed within one connection");
        }
        names_ = std::move(names);
        hasHeader_ = true;
        lastTime_.reset();  // a header again: a restarted tracker whose clock starts again
        return std::nullopt;
    }
    if (fields[0] == "triangles") {
        if (!hasHeader_) {
            throw errorAt(1, "'triangles' before the 'markers' header");
        }
        if ((fields.size() - 1) % 3 != 0) {
            throw errorAt(static_cast<int>(fields.size()),
                          "'triangles' needs three marker indices per triangle, got " +
                              std::to_string(fields.size() - 1) + " indices");
        }
        std::vector<Triangle> triangles;
        for (std::size_t i = 1; i + 2 < fields.size(); i += 3) {
            Triangle triangle{};
            for (std::size_t k = 0; k < 3; ++k) {
                const int field = static_cast<int>(i + k + 1);
                const std::optional<double> index = numberOf(fields[i + k]);
                if (!index || *index != std::floor(*index) || *index < 0 ||
                    *index >= static_cast<double>(names_.size())) {
                    throw errorAt(field, "triangle corner " + quoted(fields[i + k]) +
                                             " is not a marker index 0.." +
                                             std::to_string(names_.size() - 1));
                }
                triangle[k] = static_cast<int>(*index);
            }
            triangles.push_back(triangle);
        }
        triangles_ = std::move(triangles);
        return std::nullopt;
    }
    if (!hasHeader_) {
        throw errorAt(1,
                      "a line before the 'markers' header (the stream must start with "
                      "'markers NAME1 NAME2 ...'): " +
                          quoted(fields[0]));
    }
    const std::size_t expected = 1 + 3 * names_.size();
    if (fields.size() != expected) {
        throw errorAt(static_cast<int>(std::min(fields.size(), expected) + 1),
                      "a frame has " + std::to_string(fields.size()) + " fields, expected " +
                          std::to_string(expected) + " (the time, then x y z of each of the " +
                          std::to_string(names_.size()) + " markers): " +
                          (fields.size() > expected ? "too many" : "too few") + " markers");
    }
    MarkerFrame frame;
    frame.line = line_;
    const std::optional<double> time = numberOf(fields[0]);
    if (!time || !std::isfinite(*time)) {
        throw errorAt(1, "the frame's time " + quoted(fields[0]) + " is not a number");
    }
    if (lastTime_ && *time < *lastTime_) {
        throw errorAt(1, "the frame's time " + quoted(fields[0]) + " is before the previous " +
                             "frame's time");
    }
    frame.time = *time;
    frame.positions.resize(static_cast<Eigen::Index>(names_.size()), 3);
    for (std::size_t i = 1; i < fields.size(); ++i) {
        const int field = static_cast<int>(i + 1);
        const std::optional<double> value = numberOf(fields[i]);
        const std::size_t marker = (i - 1) / 3;
        const std::string what = "coordinate " + std::string(1, "xyz"[(i - 1) % 3]) +
                                 " of marker '" + names_[marker] + "'";
        if (!value) {
            throw errorAt(field, what + " " + quoted(fields[i]) + " is not a number");
        }
        if (std::isinf(*value)) {
            throw errorAt(field, what + " is infinite (write nan for a lost marker)");
        }
        frame.positions(static_cast<Eigen::Index>(marker), static_cast<Eigen::Index>((i - 1) % 3)) =
            *value;
    }
    lastTime_ = frame.time;
    return frame;
}

std::string formatMarkerHeader(const std::vector<std::string>& names) {
    std::string line = "markers";
    for (const std::string& name : names) {
        line += " " + name;
    }
    return line + "\n";
}

std::string formatMarkerFrame(double time, const Positions& positions) {
    std::ostringstream line;
    line << std::setprecision(17) << time;
    for (Eigen::Index v = 0; v < positions.rows(); ++v) {
        for (Eigen::Index k = 0; k < 3; ++k) {
            if (std::isnan(positions(v, k))) {
                line << " nan";
            } else {
                line << " " << positions(v, k);
            }
        }
    }
    line << "\n";
    return line.str();
}

StreamMarkerTracker::StreamMarkerTracker(std::unique_ptr<LineSource> source, double timeoutSeconds)
    : source_(std::move(source)),
      address_(source_->address()),
      timeout_(timeoutSeconds),
      parser_("marker tracker " + address_) {
    if (!(timeout_ > 0.0) || !std::isfinite(timeout_)) {
        throw Error("marker tracker " + address_ + ": the time-out must be positive");
    }
}

StreamMarkerTracker::~StreamMarkerTracker() {
    disconnect();
}

bool StreamMarkerTracker::connected() const {
    return open_ && source_->isOpen();
}

double StreamMarkerTracker::secondsLeft(Steady::time_point deadline) const {
    return std::chrono::duration<double>(deadline - Steady::now()).count();
}

std::string StreamMarkerTracker::milliseconds() const {
    return std::to_string(static_cast<long long>(std::lround(timeout_ * 1000.0))) + " ms";
}

std::optional<MarkerFrame> StreamMarkerTracker::parse(const std::string& line) {
    try {
        return parser_.parseLine(line);
    } catch (const Error& error) {
        lastProblem_ = error.what();
        throw;
    }
}

void StreamMarkerTracker::connect() {
    if (connected()) {
        return;
    }
    source_->close();
    open_ = false;
    parser_.restart();
    try {
        source_->open(timeout_);
    } catch (const Error& error) {
        lastProblem_ = error.what();
        throw;
    }
    ++connections_;
    const Steady::time_point deadline =
        Steady::now() +
        std::chrono::duration_cast<Steady::duration>(std::chrono::duration<double>(timeout_));
    // The header comes first; a frame line before it is an error the parser reports.
    while (!parser_.hasHeader()) {
        const double left = secondsLeft(deadline);
        std::optional<std::string> line;
        if (left > 0.0 && source_->isOpen()) {
            line = source_->readLine(left);
        }
        if (!line) {
            const std::string message =
                !source_->isOpen() ? "closed the connection before sending its 'markers' header"
                                   : "sent no 'markers' header within " + milliseconds();
            source_->close();
            lastProblem_ = "marker tracker " + address_ + " " + message;
            throw TrackerTimeout(message, SourceLocation{"marker tracker " + address_, -1, -1, {}});
        }
        (void)parse(*line);
    }
    if (!names_.empty() && parser_.markerNames() != names_) {
        source_->close();
        std::string before;
        for (const std::string& name : names_) {
            before += " " + name;
        }
        throw Error::atLine(
            "marker tracker " + address_, parser_.lineNumber(),
            "the tracker came back with other markers than before (they were:" + before + ")");
    }
    names_ = parser_.markerNames();
    open_ = true;
    lastProblem_.clear();
}

void StreamMarkerTracker::disconnect() {
    source_->close();
    open_ = false;
}

MarkerFrame StreamMarkerTracker::measure() {
    if (!connected()) {
        connect();
    }
    const Steady::time_point deadline =
        Steady::now() +
        std::chrono::duration_cast<Steady::duration>(std::chrono::duration<double>(timeout_));
    std::optional<MarkerFrame> newest;
    auto keep = [&](const std::string& line) {
        if (std::optional<MarkerFrame> frame = parse(line)) {
            newest = std::move(frame);
        }
        // A header line may add the triangles.
        triangles_ = parser_.triangles();
    };
    // Everything that arrived since the last call: only the newest frame counts.
    while (std::optional<std::string> line = source_->readLine(0.0)) {
        keep(*line);
    }
    while (!newest && source_->isOpen()) {
        const double left = secondsLeft(deadline);
        if (left <= 0.0) {
            break;
        }
        if (std::optional<std::string> line = source_->readLine(left)) {
            keep(*line);
            while (std::optional<std::string> more = source_->readLine(0.0)) {
                keep(*more);
            }
        }
    }
    if (!newest) {
        const std::string origin = "marker tracker " + address_;
        const std::string last = lastFrameLine_ >= 0 ? " (the last frame was line " +
                                                           std::to_string(lastFrameLine_) + ")"
                                                     : "";
        if (!source_->isOpen()) {
            open_ = false;
            lastProblem_ = origin + " closed the connection" + last;
            throw TrackerTimeout(
                "closed the connection" + last + "; it is reconnected at the next measurement",
                SourceLocation{origin, -1, -1, {}});
        }
        lastProblem_ = origin + " sent no frame within " + milliseconds() + last;
        throw TrackerTimeout("sent no frame within " + milliseconds() + last,
                             SourceLocation{origin, -1, -1, {}});
    }
    ++frames_;
    lastFrameLine_ = newest->line;
    lastProblem_.clear();
    return *newest;
}

std::string StreamMarkerTracker::status() const {
    if (!lastProblem_.empty()) {
        return lastProblem_;
    }
    if (!connected()) {
        return "marker tracker " + address_ + ": not connected";
    }
    return "marker tracker " + address_ + ": connected, " + std::to_string(names_.size()) +
           " markers, " + std::to_string(frames_) + " frames";
}

}  // namespace fm::robot
