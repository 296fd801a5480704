#include "facemap/io/wfm.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <utility>
#include <vector>

#include "facemap/core/error.hpp"
#include "facemap/io/files.hpp"

namespace fm::io {

namespace {

std::string_view trim(std::string_view text) {
    const auto first = text.find_first_not_of(" \t\r\n");
    if (first == std::string_view::npos) {
        return {};
    }
    const auto last = text.find_last_not_of(" \t\r\n");
    return text.substr(first, last - first + 1);
}

std::string upper(std::string_view text) {
    std::string result(text);
    for (char& c : result) {
        c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    }
    return result;
}

std::vector<std::string_view> tokens(std::string_view text) {
    std::vector<std::string_view> result;
    std::size_t position = 0;
    while (position < text.size()) {
        const auto start = text.find_first_not_of(" \t", position);
        if (start == std::string_view::npos) {
            break;
        }
        auto end = text.find_first_of(" \t", start);
        if (end == std::string_view::npos) {
            end = text.size();
        }
        result.push_back(text.substr(start, end - start));
        position = end;
    }
    return result;
}

// One non-blank line of the file.
struct Line {
    long number = 0;  // 1-based
    bool comment = false;
    std::string_view body;  // after '#' for comments, trimmed
};

enum class Section {
    None,
    Vertices,
    Faces,
    AnimationUnits,
    ShapeUnits,
    Other,  // a known section this reader does not need
};

Section sectionOf(const Line& line) {
    if (!line.comment) {
        return Section::None;
    }
    std::string name = upper(line.body);
    if (!name.empty() && name.back() == ':') {
        name.pop_back();
    }
    name = std::string(trim(name));
    if (name == "VERTEX LIST") {
        return Section::Vertices;
    }
    if (name == "FACE LIST") {
        return Section::Faces;
    }
    if (name == "ANIMATION UNITS LIST") {
        return Section::AnimationUnits;
    }
    if (name == "SHAPE UNITS LIST") {
        return Section::ShapeUnits;
    }
    if (name == "ANIMATION PARAMETERS" || name == "SHAPE PARAMETERS" || name == "TEXTURE" ||
        name == "GLOBAL MOTION" || name == "END OF FILE") {
        return Section::Other;
    }
    return Section::None;
}

std::string sectionTitle(Section section) {
    switch (section) {
        case Section::Vertices:
            return "'# VERTEX LIST:'";
        case Section::Faces:
            return "'# FACE LIST:'";
        case Section::AnimationUnits:
            return "'# ANIMATION UNITS LIST:'";
        case Section::ShapeUnits:
            return "'# SHAPE UNITS LIST:'";
        case Section::Other:
        case Section::None:
            break;
    }
    return "a section";
}

enum class Fapu { None, ES, IRISD, ENS, MNS, MW };

std::optional<Fapu> fapuOf(std::string_view text) {
    const std::string name = upper(trim(text));
    if (name == "ES") {
        return Fapu::ES;
    }
    if (name == "IRISD") {
        return Fapu::IRISD;
    }
    if (name == "ENS") {
        return Fapu::ENS;
    }
    if (name == "MNS") {
        return Fapu::MNS;
    }
    if (name == "MW") {
        return Fapu::MW;
    }
    return std::nullopt;
}

const char* fapuName(Fapu unit) {
    switch (unit) {
        case Fapu::ES:
            return "ES";
        case Fapu::IRISD:
            return "IRISD";
        case Fapu::ENS:
            return "ENS";
        case Fapu::MNS:
            return "MNS";
        case Fapu::MW:
            return "MW";
        case Fapu::None:
            break;
    }
    return "model units";
}

// Lowercase words joined by '_': "Eyes, width" -> "eyes_width".
std::string identifier(std::string_view text) {
    std::string result;
    bool pendingSeparator = false;
    for (const char c : text) {
        const auto u = static_cast<unsigned char>(c);
        if (std::isalnum(u) != 0) {
            if (pendingSeparator && !result.empty()) {
                result += '_';
            }
            pendingSeparator = false;
            result += static_cast<char>(std::tolower(u));
        } else {
            pendingSeparator = true;
        }
    }
    return result;
}

std::string fixKnownMisspellings(std::string text) {
    const std::string wrong = "strecth";
    for (auto at = text.find(wrong); at != std::string::npos; at = text.find(wrong, at)) {
        text.replace(at, wrong.size(), "stretch");
    }
    return text;
}

// "AUV11 Jaw drop (AU26/27)" -> 11, "Jaw drop (AU26/27)"; "FAP 3 open_jaw" -> 3, "open_jaw".
std::optional<std::pair<int, std::string_view>> numbered(std::string_view header,
                                                         std::string_view prefix) {
    if (header.size() <= prefix.size() || upper(header.substr(0, prefix.size())) != prefix) {
        return std::nullopt;
    }
    std::string_view rest = trim(header.substr(prefix.size()));
    int number = 0;
    const auto [end, error] = std::from_chars(rest.data(), rest.data() + rest.size(), number);
    if (error != std::errc() || end == rest.data()) {
        return std::nullopt;
    }
    rest.remove_prefix(static_cast<std::size_t>(end - rest.data()));
    return std::make_pair(number, trim(rest));
}

// Parameter ranges; the rule is in wfm.hpp.
std::pair<double, double> auvRange(int number) {
    switch (number) {
        case 0:   // upper lip raiser: lowering would push the upper lip through the lower
        case 6:   // eyes closed: 1 closes the lids; opening is AUV10's job
        case 7:   // lid tightener: 1 closes the lids
        case 8:   // nose wrinkler
        case 9:   // lip presser
        case 11:  // jaw drop: closing beyond neutral would push the chin into the lips
            return {0.0, 1.0};
        default:
            return {-1.0, 1.0};
    }
}

// In units of 1024 FAPU (the whole feature distance); the rule is in wfm.hpp.
std::pair<double, double> fapRange(int number, Fapu unit) {
    const auto in = [number](int first, int last) { return number >= first && number <= last; };
    if (number == 3) {
        return {0.0, 1.0};  // open_jaw: the chin drops one MNS, like AUV11
    }
    if (in(6, 7) || in(53, 54)) {
        return {-0.08, 0.08};  // mouth corners: 0.039, the inner corner stays inside the outer
    }
    if (in(4, 13) || in(16, 17) || in(51, 60)) {
        return {-0.2, 0.2};  // lips: 0.039, under the upper lip's thickness (v7 - v87 = 0.044)
    }
    if (in(14, 15)) {
        return {-0.5, 0.5};  // jaw thrust and shift: 0.098
    }
    if (number == 18) {
        return {-0.3, 0.3};  // depress_chin: the chin boss stays below the lower lip
    }
    if (in(19, 22)) {
        return {-0.5, 1.0};  // eyelids: 1 closes the eye (IRISD is the lid opening)
    }
    if (in(23, 24)) {
        return {-1.0, 1.0};  // eyeball yaw: the iris stays between the eye corners
    }
    if (in(25, 28)) {
        return {-0.5, 0.5};  // eyeball pitch and thrust
    }
    if (in(29, 30)) {
        return {-0.25, 0.25};  // pupils: the iris grows or shrinks by half
    }
    if (in(31, 36)) {
        return {-0.25, 0.25};  // eyebrows: 0.106, like AUV3 and AUV5 (0.13, 0.17)
    }
    if (in(37, 40)) {
        return {-0.15, 0.15};  // brow squeeze, cheek puff: 0.092, the inner brow keeps its side
    }
    if (in(41, 42)) {
        return {0.0, 0.25};  // cheek lifts: cheeks are lifted, not pulled down
    }
    if (in(61, 64)) {
        return {-0.15, 0.15};  // nose: 0.063
    }
    // FAPs CANDIDE-3 does not have: about 0.1 model units.
    switch (unit) {
        case Fapu::MNS:
            return {-0.5, 0.5};
        case Fapu::MW:
            return {-0.2, 0.2};
        case Fapu::ENS:
            return {-0.25, 0.25};
        case Fapu::ES:
            return {-0.15, 0.15};
        case Fapu::IRISD:
        case Fapu::None:
            break;
    }
    return {-1.0, 1.0};
}

std::string formatNumber(double value) {
    std::ostringstream out;
    out.precision(6);
    out << value;
    return out.str();
}

class WfmReader {
  public:
    WfmReader(const std::string& text, std::string origin, const ProgressCallback& progress)
        : origin_(std::move(origin)), progress_(progress) {
        std::string_view rest(text);
        if (rest.starts_with("\xEF\xBB\xBF")) {
            rest.remove_prefix(3);  // UTF-8 byte order mark
        }
        long number = 0;
        while (!rest.empty()) {
            ++number;
            const auto end = rest.find('\n');
            const std::string_view raw = rest.substr(0, end);
            rest = end == std::string_view::npos ? std::string_view{} : rest.substr(end + 1);
            const std::string_view content = trim(raw);
            if (content.empty()) {
                continue;
            }
            Line line;
            line.number = number;
            line.comment = content.front() == '#';
            line.body = line.comment ? trim(content.substr(1)) : content;
            lines_.push_back(line);
        }
        lastLine_ = std::max(1L, number);
    }

    FaceModel read() {
        FaceModel model;
        model.name = std::filesystem::path(origin_).stem().string();
        model.title = model.name;
        model.kind = FaceKind::Shape;
        model.sourcePath = origin_;
        if (!lines_.empty() && lines_.front().comment &&
            sectionOf(lines_.front()) == Section::None) {
            model.title = std::string(lines_.front().body);
        }
        step(0.0, "reading vertices");
        readVertices(model.neutral);
        step(0.2, "reading triangles");
        readTriangles(model.neutral);
        step(0.4, "reading animation units");
        readUnits(Section::AnimationUnits, model);
        step(0.8, "reading shape units");
        readUnits(Section::ShapeUnits, model);
        describe(model);
        model.validate();
        step(1.0, "done");
        return model;
    }

  private:
    [[noreturn]] void fail(long line, const std::string& message) const {
        throw Error::atLine(origin_, line, message);
    }

    void step(double fraction, std::string_view message) const {
        if (!reportProgress(progress_, fraction, message)) {
            throw Cancelled{};
        }
    }

    [[nodiscard]] bool atEnd() const { return next_ >= lines_.size(); }
    [[nodiscard]] const Line& peek() const { return lines_[next_]; }

    // Skips comments that are not section headers, then expects `section`'s header.
    void expectSection(Section section, const std::string& after) {
        while (!atEnd()) {
            const Line& line = peek();
            if (!line.comment) {
                fail(line.number, "expected " + sectionTitle(section) + " " + after +
                                      ", found data '" + std::string(line.body) + "'");
            }
            const Section found = sectionOf(line);
            ++next_;
            if (found == section) {
                return;
            }
            if (found != Section::None) {
                fail(line.number, "expected " + sectionTitle(section) + " " + after +
                                      ", found '# " + std::string(line.body) + "'");
            }
        }
        fail(lastLine_, "the file ends here, without the section " + sectionTitle(section));
    }

    // The next line, which must be data; `what` names what was expected.
    const Line& dataLine(const std::string& what) {
        if (atEnd()) {
            fail(lastLine_, "the file ends here; expected " + what);
        }
        const Line& line = lines_[next_];
        if (line.comment) {
            fail(line.number, "expected " + what + ", found '# " + std::string(line.body) + "'");
        }
        ++next_;
        return line;
    }

    double number(const Line& line, std::string_view token, const std::string& what) const {
        std::string_view digits = token;
        if (digits.starts_with('+')) {
            digits.remove_prefix(1);
        }
        double value = 0.0;
        const auto [end, error] =
            std::from_chars(digits.data(), digits.data() + digits.size(), value);
        if (error != std::errc() || end != digits.data() + digits.size() || digits.empty() ||
            !std::isfinite(value)) {
            fail(line.number, "'" + std::string(token) + "' is not a number (" + what + ")");
        }
        return value;
    }

    int integer(const Line& line, std::string_view token, const std::string& what) const {
        int value = 0;
        const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (error != std::errc() || end != token.data() + token.size() || token.empty()) {
            fail(line.number, "'" + std::string(token) + "' is not a whole number (" + what + ")");
        }
        return value;
    }

    std::vector<std::string_view> fields(const Line& line, std::size_t expected,
                                         const std::string& what) const {
        auto values = tokens(line.body);
        if (values.size() != expected) {
            fail(line.number, "expected " + std::to_string(expected) + " values for " + what +
                                  ", found " + std::to_string(values.size()));
        }
        return values;
    }

    int count(const std::string& what) {
        const Line& line = dataLine("the number of " + what);
        const auto values = fields(line, 1, "the number of " + what);
        const int value = integer(line, values[0], "the number of " + what);
        if (value < 0) {
            fail(line.number, "the number of " + what + " is negative");
        }
        countLine_ = line.number;
        return value;
    }

    int vertexIndex(const Line& line, std::string_view token, const std::string& what) const {
        const int index = integer(line, token, what);
        if (index < 0 || index >= vertexCount_) {
            fail(line.number, "vertex index " + std::to_string(index) + " is out of range 0.." +
                                  std::to_string(vertexCount_ - 1) + " (" + what + ")");
        }
        return index;
    }

    std::string ofCount(int k, int total) const {
        return std::to_string(k) + " of " + std::to_string(total) + " (count on line " +
               std::to_string(countLine_) + ")";
    }

    void readVertices(Mesh& mesh) {
        expectSection(Section::Vertices, "before any data");
        vertexCount_ = count("vertices");
        mesh.vertices.resize(vertexCount_, 3);
        for (int v = 0; v < vertexCount_; ++v) {
            const std::string what = "vertex " + ofCount(v + 1, vertexCount_);
            const Line& line = dataLine(what);
            const auto values = fields(line, 3, what + ": x y z");
            for (int c = 0; c < 3; ++c) {
                mesh.vertices(v, c) = number(line, values[static_cast<std::size_t>(c)], what);
            }
        }
    }

    void readTriangles(Mesh& mesh) {
        expectSection(Section::Faces, "after " + std::to_string(vertexCount_) +
                                          " vertices (count on line " + std::to_string(countLine_) +
                                          ")");
        const int triangles = count("triangles");
        mesh.triangles.reserve(static_cast<std::size_t>(triangles));
        for (int t = 0; t < triangles; ++t) {
            const std::string what = "triangle " + ofCount(t + 1, triangles);
            const Line& line = dataLine(what);
            const auto values = fields(line, 3, what);
            Triangle triangle{};
            for (std::size_t c = 0; c < 3; ++c) {
                triangle[c] = vertexIndex(line, values[c], what);
            }
            mesh.triangles.push_back(triangle);
        }
    }

    // Name comments of one unit: everything since the previous unit's last row.
    struct UnitHeader {
        long line = 0;
        std::string text;  // the name comment
        std::optional<Fapu> unit;
    };

    UnitHeader unitHeader(Section section, int k, int total) {
        UnitHeader header;
        const std::string what =
            (section == Section::AnimationUnits ? "animation unit " : "shape unit ") +
            ofCount(k, total);
        while (!atEnd() && peek().comment) {
            const Line& line = peek();
            if (sectionOf(line) != Section::None) {
                fail(line.number,
                     "expected " + what + ", found '# " + std::string(line.body) + "'");
            }
            if (const auto unit = fapuOf(line.body)) {
                header.unit = unit;
            } else {
                header.line = line.number;
                header.text = std::string(line.body);
            }
            ++next_;
        }
        if (atEnd()) {
            fail(lastLine_, "the file ends here; expected " + what);
        }
        if (header.text.empty()) {
            fail(peek().number, "expected a '# name' comment before " + what + ", found data '" +
                                    std::string(peek().body) +
                                    "' (does the unit before have more rows than its count?)");
        }
        return header;
    }

    void readUnits(Section section, FaceModel& model) {
        const bool animation = section == Section::AnimationUnits;
        if (animation) {
            expectSection(section, "after the triangles");
        } else {
            expectSection(section, "after the animation units");
        }
        const std::string kind = animation ? "animation units" : "shape units";
        const int units = count(kind);
        const long unitsCountLine = countLine_;
        for (int k = 0; k < units; ++k) {
            countLine_ = unitsCountLine;
            const UnitHeader header = unitHeader(section, k + 1, units);
            Parameter parameter;
            parameter.group = animation ? "animation unit" : "shape unit";
            parameter.expressive = animation;
            parameter.minimum = -1.0;
            parameter.maximum = 1.0;
            double scale = 1.0;
            std::optional<Fapu> unit = header.unit;
            if (animation) {
                if (const auto auv = numbered(header.text, "AUV")) {
                    parameter.name = "AUV" + std::to_string(auv->first) + "_" +
                                     identifier(auv->second.substr(0, auv->second.find('(')));
                    parameter.description = std::string(auv->second);
                    std::tie(parameter.minimum, parameter.maximum) = auvRange(auv->first);
                } else if (const auto fap = numbered(header.text, "FAP")) {
                    if (!unit && fap->first >= 23 && fap->first <= 30) {
                        unit = Fapu::IRISD;  // eyeball FAPs carry no FAPU line
                    }
                    if (!unit) {
                        fail(header.line, "FAP " + std::to_string(fap->first) +
                                              " has no FAPU line (# ES, IRISD, ENS, MNS or MW)");
                    }
                    parameter.name = "FAP" + std::to_string(fap->first) + "_" +
                                     fixKnownMisspellings(identifier(fap->second));
                    std::tie(parameter.minimum, parameter.maximum) = fapRange(fap->first, *unit);
                    parameter.description = std::string(fap->second);
                } else {
                    parameter.name = identifier(header.text);
                    parameter.description = header.text;
                }
            } else {
                parameter.name = "SU" + std::to_string(k) + "_" + identifier(header.text);
                parameter.description = header.text;
            }
            if (parameter.name.empty() || parameter.name.back() == '_') {
                fail(header.line, "the unit name '" + header.text + "' has no letters or digits");
            }
            if (unit) {
                scale = fapuDistance(*unit, model.neutral.vertices, header.line);
                parameter.description += " (1.0 = 1024 " + std::string(fapuName(*unit)) + " = " +
                                         formatNumber(scale) + " model units)";
            }
            if (!names_.insert(parameter.name).second) {
                fail(header.line, "a second unit is named '" + parameter.name + "'");
            }

            const std::string what = "unit '" + parameter.name + "'";
            const int rows = count("rows of " + what);
            const long rowsCountLine = countLine_;
            std::vector<VertexOffset> offsets;
            offsets.reserve(static_cast<std::size_t>(rows));
            for (int r = 0; r < rows; ++r) {
                countLine_ = rowsCountLine;
                const std::string row = "row " + ofCount(r + 1, rows) + " of " + what;
                const Line& line = dataLine(row);
                const auto values = fields(line, 4, row + ": vertex dx dy dz");
                VertexOffset offset;
                offset.vertex = vertexIndex(line, values[0], row);
                for (int c = 0; c < 3; ++c) {
                    offset.offset[c] =
                        scale * number(line, values[static_cast<std::size_t>(c) + 1], row);
                }
                offsets.push_back(offset);
            }
            const int index = model.parameterCount();
            model.parameters.push_back(std::move(parameter));
            model.deformers.push_back(
                std::make_unique<LinearShapeDeformer>(index, std::move(offsets)));
        }
    }

    double fapuDistance(Fapu unit, const Positions& neutral, long line) {
        if (!fapu_) {
            try {
                fapu_ = measureCandideFapu(neutral, origin_);
            } catch (const Error& error) {
                fail(line, "this unit is in FAPU, which cannot be measured: " + error.message());
            }
        }
        switch (unit) {
            case Fapu::ES:
                return fapu_->eyeSeparation;
            case Fapu::IRISD:
                return fapu_->irisDiameter;
            case Fapu::ENS:
                return fapu_->eyeNoseSeparation;
            case Fapu::MNS:
                return fapu_->mouthNoseSeparation;
            case Fapu::MW:
                return fapu_->mouthWidth;
            case Fapu::None:
                break;
        }
        return 1.0;
    }

    void describe(FaceModel& model) const {
        model.metadata["format"] = "WFM (CANDIDE)";
        model.metadata["frame"] =
            "canonical as stored: +Y up, +Z towards the viewer (the nose tip has the largest "
            "z), +X the subject's left";
        model.metadata["units"] =
            "AUVs and shape units: model units (value 1 = the file's vectors); FAPs: 1.0 = "
            "1024 MPEG-4 FAPU = the feature distance measured on the neutral mesh";
        model.metadata["ranges"] =
            "[-m, m] where both directions are facial actions, one-sided where the opposite "
            "would push through the face. AUVs m = 1 ([0, 1] for upper lip raiser, jaw drop, "
            "eyes closed, lid tightener, nose wrinkler, lip presser); FAPs so that the moved "
            "vertices stay within their feature: lips 0.2 MNS and mouth corners 0.08 MW (0.039, "
            "under the upper lip's thickness), depress_chin 0.3 MNS, jaw thrust/shift 0.5 MNS, "
            "eyebrows 0.25 ENS, brow squeeze and cheek puff 0.15 ES, nose 0.15 ENS, eyeball yaw "
            "1, pitch/thrust 0.5, pupils 0.25 IRISD; natural stops: open_jaw [0, 1], eyelids "
            "[-0.5, 1] (1 closes the eye), cheek lifts [0, 0.25]. Shape units [-1, 1]";
        if (fapu_) {
            model.metadata["fapu.ES"] = formatNumber(fapu_->eyeSeparation);
            model.metadata["fapu.ES.measure"] =
                "distance between the iris centres: mean of vertices 67,68,71,72 and of "
                "69,70,73,74";
            model.metadata["fapu.IRISD"] = formatNumber(fapu_->irisDiameter);
            model.metadata["fapu.IRISD.measure"] =
                "eyelid opening: mean of |v21 - v22| and |v54 - v55|; also used by the eyeball "
                "FAPs 23-30";
            model.metadata["fapu.ENS"] = formatNumber(fapu_->eyeNoseSeparation);
            model.metadata["fapu.ENS.measure"] =
                "y of the mean iris centre minus y of vertex 6 (base of the nose)";
            model.metadata["fapu.MNS"] = formatNumber(fapu_->mouthNoseSeparation);
            model.metadata["fapu.MNS.measure"] =
                "y of vertex 6 minus y of the mean of vertices 87 and 40 (inner-lip midpoints)";
            model.metadata["fapu.MW"] = formatNumber(fapu_->mouthWidth);
            model.metadata["fapu.MW.measure"] = "|v31 - v64|, the lip corners";
        }
    }

    std::string origin_;
    const ProgressCallback& progress_;
    std::vector<Line> lines_;
    std::size_t next_ = 0;
    long lastLine_ = 1;
    long countLine_ = 0;  // the line of the count the current rows belong to
    int vertexCount_ = 0;
    std::set<std::string> names_;
    std::optional<CandideFapu> fapu_;
};

}  // namespace

CandideFapu measureCandideFapu(const Positions& neutral, const std::string& origin) {
    constexpr int kHighestMeasuringVertex = 87;
    if (neutral.rows() <= kHighestMeasuringVertex) {
        throw Error::inFile(origin, "FAPU are measured on CANDIDE-3 vertices up to " +
                                        std::to_string(kHighestMeasuringVertex) +
                                        ", but the mesh has " + std::to_string(neutral.rows()));
    }
    const auto vertex = [&](int id) -> Eigen::Vector3d { return neutral.row(id).transpose(); };
    const auto mean = [&](std::initializer_list<int> ids) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (int id : ids) {
            sum += vertex(id);
        }
        return Eigen::Vector3d(sum / static_cast<double>(ids.size()));
    };
    const Eigen::Vector3d leftIris = mean({67, 68, 71, 72});
    const Eigen::Vector3d rightIris = mean({69, 70, 73, 74});
    const double noseBase = vertex(6).y();
    const double mouthMiddle = 0.5 * (vertex(87).y() + vertex(40).y());

    CandideFapu fapu;
    fapu.eyeSeparation = (leftIris - rightIris).norm();
    fapu.irisDiameter = 0.5 * ((vertex(21) - vertex(22)).norm() + (vertex(54) - vertex(55)).norm());
    fapu.eyeNoseSeparation = 0.5 * (leftIris.y() + rightIris.y()) - noseBase;
    fapu.mouthNoseSeparation = noseBase - mouthMiddle;
    fapu.mouthWidth = (vertex(31) - vertex(64)).norm();
    const std::array<std::pair<const char*, double>, 5> all{{{"ES", fapu.eyeSeparation},
                                                             {"IRISD", fapu.irisDiameter},
                                                             {"ENS", fapu.eyeNoseSeparation},
                                                             {"MNS", fapu.mouthNoseSeparation},
                                                             {"MW", fapu.mouthWidth}}};
    for (const auto& [name, value] : all) {
        if (!(value > 0.0)) {
            throw Error::inFile(
                origin, std::string("the FAPU ") + name + " measures " + formatNumber(value) +
                            " on this mesh; is it CANDIDE-3 in the canonical frame?");
        }
    }
    return fapu;
}

FaceModel parseWfm(const std::string& text, const std::string& origin,
                   const ProgressCallback& progress) {
    return WfmReader(text, origin, progress).read();
}

FaceModel readWfm(const std::filesystem::path& path, const ProgressCallback& progress) {
    return parseWfm(readFile(path), path.string(), progress);
}

}  // namespace fm::io
