#include "facemap/io/waters.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string_view>

#include "facemap/core/error.hpp"
#include "facemap/io/files.hpp"

namespace fm::io {

namespace {

// A non-blank line of a .dat file, split on blanks.
struct Record {
    long line = 0;
    std::vector<std::string_view> tokens;
};

// Walks the non-blank lines of one file and turns what it finds into numbers, reporting
// every problem at the file and 1-based line where it is.
class DatFile {
  public:
    explicit DatFile(const std::filesystem::path& path)
        : name_(path.string()), text_(readFile(path)) {
        // A final newline ends the last line rather than starting an empty one.
        std::string_view rest(text_);
        long line = 0;
        while (!rest.empty()) {
            ++line;
            const std::size_t end = rest.find('\n');
            Record record{line, split(rest.substr(0, end))};
            if (!record.tokens.empty()) {
                records_.push_back(std::move(record));
            }
            rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
        }
        lastLine_ = line;
    }

    [[nodiscard]] const std::string& name() const { return name_; }
    [[nodiscard]] bool atEnd() const { return next_ >= records_.size(); }
    [[nodiscard]] const Record& peek() const { return records_[next_]; }

    // The next non-blank line; `what` says what was expected if the file ends first.
    const Record& next(const std::string& what) {
        if (atEnd()) {
            throw Error::atLine(name_, lastLine_ + 1, "file ends before " + what);
        }
        return records_[next_++];
    }

    // The next line, which must hold exactly `count` values.
    const Record& nextWith(std::size_t count, const std::string& what) {
        const Record& record = next(what);
        if (record.tokens.size() != count) {
            fail(record, "expected " + what + " (" + std::to_string(count) + " value" +
                             (count == 1 ? "" : "s") + "), found " +
                             std::to_string(record.tokens.size()) + " values");
        }
        return record;
    }

    [[noreturn]] void fail(const Record& record, const std::string& message) const {
        throw Error::atLine(name_, record.line, message);
    }

    [[nodiscard]] double number(const Record& record, std::size_t index,
                                const std::string& what) const {
        const std::string_view token = record.tokens[index];
        double value = 0.0;
        const char* end = token.data() + token.size();
        // from_chars does not take a leading '+'; Waters' files never write one, but allow it.
        const char* begin = token.data() + (token.starts_with('+') ? 1 : 0);
        const auto [stop, status] = std::from_chars(begin, end, value);
        if (status != std::errc() || stop != end || !std::isfinite(value)) {
            fail(record, what + ": '" + std::string(token) + "' is not a finite number");
        }
        return value;
    }

    [[nodiscard]] long integer(const Record& record, std::size_t index,
                               const std::string& what) const {
        const std::string_view token = record.tokens[index];
        long value = 0;
        const char* end = token.data() + token.size();
        const auto [stop, status] = std::from_chars(token.data(), end, value);
        if (status != std::errc() || stop != end) {
            fail(record, what + ": '" + std::string(token) + "' is not a whole number");
        }
        return value;
    }

    // A leading count line: one whole number in [1, limit].
    long count(const std::string& what, long limit) {
        const Record& record = nextWith(1, "the number of " + what);
        const long value = integer(record, 0, "number of " + what);
        if (value < 1 || value > limit) {
            fail(record, "number of " + what + " " + std::to_string(value) + " is outside 1.." +
                             std::to_string(limit));
        }
        return value;
    }

    // Nothing may follow the declared records.
    void expectEnd(const std::string& what) const {
        if (!atEnd()) {
            fail(peek(), "unexpected content after the declared " + what);
        }
    }

    [[nodiscard]] std::size_t remaining() const { return records_.size() - next_; }

  private:
    static std::vector<std::string_view> split(std::string_view line) {
        std::vector<std::string_view> tokens;
        std::size_t at = 0;
        while (at < line.size()) {
            while (at < line.size() && std::isspace(static_cast<unsigned char>(line[at]))) {
                ++at;
            }
            const std::size_t begin = at;
            while (at < line.size() && !std::isspace(static_cast<unsigned char>(line[at]))) {
                ++at;
            }
            if (at > begin) {
                tokens.push_back(line.substr(begin, at - begin));
            }
        }
        return tokens;
    }

    std::string name_;
    std::string text_;
    std::vector<Record> records_;
    std::size_t next_ = 0;
    long lastLine_ = 0;
};

// Index.dat's marker that a polygon line is a triangle.
constexpr long kTriangleMarker = 1000;
// |x| below this is the midline (the file writes 0.000 there).
constexpr double kMidlineTolerance = 1e-6;

void checkProgress(const ProgressCallback& progress, double fraction, std::string_view message) {
    if (!reportProgress(progress, fraction, message)) {
        throw Cancelled{};
    }
}

Positions readHalfVertices(const std::filesystem::path& path) {
    DatFile file(path);
    const long count = file.count("vertices", 1'000'000);
    Positions vertices(count, 3);
    for (long v = 0; v < count; ++v) {
        const std::string what =
            "vertex " + std::to_string(v + 1) + " of " + std::to_string(count) + " (x y z)";
        const Record& record = file.nextWith(3, what);
        for (std::size_t c = 0; c < 3; ++c) {
            vertices(v, static_cast<Eigen::Index>(c)) = file.number(record, c, what);
        }
        if (vertices(v, 0) > kMidlineTolerance) {
            file.fail(record, "vertex " + std::to_string(v + 1) +
                                  " has x > 0, but the file must hold the half face x <= 0 "
                                  "(it is mirrored in X)");
        }
    }
    file.expectEnd("vertices");
    return vertices;
}

struct HalfPolygons {
    std::vector<Triangle> triangles;  // 0-based ids of the half face
    std::size_t ignoredLines = 0;
};

HalfPolygons readHalfPolygons(const std::filesystem::path& path, int vertexCount) {
    DatFile file(path);
    const long count = file.count("polygons", 1'000'000);
    HalfPolygons result;
    for (long p = 0; p < count; ++p) {
        const std::string what = "polygon " + std::to_string(p + 1) + " of " +
                                 std::to_string(count) + " ('a b c d' or '1000 a b c')";
        const Record& record = file.nextWith(4, what);
        std::vector<int> corners;
        for (std::size_t c = 0; c < 4; ++c) {
            const long id = file.integer(record, c, what);
            if (c == 0 && id == kTriangleMarker) {
                continue;
            }
            if (id < 1 || id > vertexCount) {
                file.fail(record, "vertex id " + std::to_string(id) + " is outside 1.." +
                                      std::to_string(vertexCount) + " (faceline.dat)");
            }
            corners.push_back(static_cast<int>(id - 1));
        }
        if (std::set<int>(corners.begin(), corners.end()).size() != corners.size()) {
            file.fail(record, "polygon " + std::to_string(p + 1) + " repeats a vertex");
        }
        result.triangles.push_back({corners[0], corners[1], corners[2]});
        if (corners.size() == 4) {
            result.triangles.push_back({corners[0], corners[2], corners[3]});
        }
    }
    // Waters' index.dat carries a stray polygon after the declared ones; the count wins.
    result.ignoredLines = file.remaining();
    return result;
}

std::vector<WatersMuscleShape> readMuscles(const std::filesystem::path& path) {
    DatFile file(path);
    const long count = file.count("muscles", 10'000);
    std::vector<WatersMuscleShape> muscles;
    std::set<std::string> names;
    for (long m = 0; m < count; ++m) {
        const std::string ordinal =
            "muscle " + std::to_string(m + 1) + " of " + std::to_string(count);
        WatersMuscleShape muscle;
        const Record& nameRecord = file.nextWith(1, "the name of " + ordinal);
        muscle.name = std::string(nameRecord.tokens[0]);
        if (!names.insert(muscle.name).second) {
            file.fail(nameRecord, "a second muscle is named '" + muscle.name + "'");
        }
        const auto point = [&](const std::string& which) {
            const std::string what = which + " of " + muscle.name + " (x y z)";
            const Record& record = file.nextWith(3, what);
            return Eigen::Vector3d(file.number(record, 0, what), file.number(record, 1, what),
                                   file.number(record, 2, what));
        };
        muscle.insertion = point("the insertion (skin end)");
        muscle.attachment = point("the attachment (bone end)");
        const std::string what =
            "the fall-off of " + muscle.name + " (fallStart fallEnd zoneAngle clamp)";
        const Record& fallOff = file.nextWith(4, what);
        muscle.fallStart = file.number(fallOff, 0, what);
        muscle.fallEnd = file.number(fallOff, 1, what);
        muscle.zoneAngleDegrees = file.number(fallOff, 2, what);
        muscle.clamp = file.number(fallOff, 3, what);
        if (muscle.fallStart < 0.0 || muscle.fallEnd <= muscle.fallStart) {
            file.fail(fallOff, muscle.name + ": need 0 <= fallStart < fallEnd");
        }
        if (muscle.zoneAngleDegrees <= 0.0 || muscle.zoneAngleDegrees > 180.0) {
            file.fail(fallOff, muscle.name + ": zone angle must be in (0, 180] degrees");
        }
        if (muscle.insertion == muscle.attachment) {
            file.fail(nameRecord, muscle.name + ": insertion and attachment are the same point");
        }
        muscles.push_back(std::move(muscle));
    }
    file.expectEnd("muscles");
    return muscles;
}

std::vector<WatersExpressionMacro> readMacros(const std::filesystem::path& path,
                                              const std::set<std::string>& muscleNames) {
    DatFile file(path);
    const long count = file.count("expression macros", 10'000);
    std::vector<WatersExpressionMacro> macros;
    for (long m = 0; m < count; ++m) {
        const std::string ordinal =
            "macro " + std::to_string(m + 1) + " of " + std::to_string(count);
        const Record& nameRecord = file.nextWith(1, "the name of " + ordinal);
        WatersExpressionMacro macro;
        macro.name = std::string(nameRecord.tokens[0]);
        if (muscleNames.contains(macro.name)) {
            file.fail(nameRecord, "expected the name of " + ordinal + ", found the muscle '" +
                                      macro.name + "' without an activation");
        }
        // Activation lines run until the next single-word line (the next macro's name).
        while (!file.atEnd() && file.peek().tokens.size() != 1) {
            const Record& record = file.next("activations");
            if (record.tokens.size() % 2 != 0) {
                file.fail(record, "expected 'Muscle value' pairs, found " +
                                      std::to_string(record.tokens.size()) + " values");
            }
            for (std::size_t t = 0; t < record.tokens.size(); t += 2) {
                const std::string muscle(record.tokens[t]);
                if (!muscleNames.contains(muscle)) {
                    file.fail(record, "macro " + macro.name + " names '" + muscle +
                                          "', which muscle.dat does not define");
                }
                macro.activations.emplace_back(
                    muscle, file.number(record, t + 1, "activation of " + muscle));
            }
        }
        if (macro.activations.empty()) {
            file.fail(nameRecord, "macro " + macro.name + " lists no muscle activations");
        }
        macros.push_back(std::move(macro));
    }
    file.expectEnd("expression macros");
    return macros;
}

// The parameter description: the muscle and the subject's side it is on (+X is the
// subject's left), since Waters' Left_/Right_ prefixes name the viewer's side.
std::string describeMuscle(const WatersMuscleShape& muscle) {
    std::string text = muscle.name;
    std::string prefix;
    for (const char* side : {"Left_", "Right_"}) {
        if (text.starts_with(side)) {
            prefix = side;
            text.erase(0, prefix.size());
        }
    }
    std::replace(text.begin(), text.end(), '_', ' ');
    const double x = muscle.insertion.x();
    if (std::abs(x) <= kMidlineTolerance) {
        return text + " on the midline";
    }
    text += x > 0.0 ? " on the subject's left (x > 0" : " on the subject's right (x < 0";
    if (!prefix.empty()) {
        text += "; the file's '" + prefix.substr(0, prefix.size() - 1) + "' is the viewer's";
    }
    return text + ")";
}

double smoothStep(double edge0, double edge1, double x) {
    const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

std::string formatNumber(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
}

// The jaw is placed by Waters' vertex ids; refuse a face where they are not the lip rows.
void checkJawRows(const Positions& half, const std::filesystem::path& faceline) {
    constexpr double kRowsMeet = 0.05;
    const auto check = [&](int lower, int upper) {
        const bool present = std::max(lower, upper) < half.rows();
        if (!present || (half.row(lower) - half.row(upper)).norm() > kRowsMeet) {
            throw Error::inFile(faceline.string(),
                                "vertices " + std::to_string(lower + 1) + " and " +
                                    std::to_string(upper + 1) +
                                    " are not the lower and upper lip of Waters' face, "
                                    "where the jaw is attached");
        }
    };
    for (std::size_t i = 0; i < WatersJaw::kLowerLipRow.size(); ++i) {
        check(WatersJaw::kLowerLipRow[i], WatersJaw::kUpperLipRow[i]);
    }
    check(WatersJaw::kMouthCorner[0], WatersJaw::kMouthCorner[1]);
}

}  // namespace

std::filesystem::path watersFolder(const std::filesystem::path& path) {
    std::error_code error;
    if (std::filesystem::is_directory(path, error)) {
        return path;
    }
    return path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
}

// Weight of the jaw rotation, the product of three smooth factors (all 1 on the chin):
//  below the mouth line: smoothstep over a band under the mouth corners' height that is
//    0.15 deep at the corners and deepens by 1 per unit of |x| beyond them, so the lower
//    lip and chin move fully and the cheeks beside the mouth blend;
//  above the neck: 1 down to y = -5.7 (the underside of the chin, file vertices 49-51 and
//    62-64), 0 from y = -7 (the front of the neck, file vertex 65);
//  in front of the hinge: 0 at z <= 2.5 (the sides of the neck behind the jaw), 1 from z = 4.
// The lip rows override it: the lower row 1, the upper row 0, the corners kCornerWeight.
std::vector<double> watersJawWeights(const Positions& vertices, const std::vector<int>& mirrorOf) {
    constexpr double kCornerBand = 0.15;
    constexpr double kBandGrowth = 1.0;
    constexpr double kNeckTop = -5.7;
    constexpr double kNeckBottom = -7.0;
    constexpr double kHingeRear = 2.5;
    constexpr double kHingeFront = 4.0;
    const int corner = WatersJaw::kMouthCorner[0];
    const double mouthHeight = vertices(corner, 1);
    const double cornerX = std::abs(vertices(corner, 0));

    std::vector<double> weights(static_cast<std::size_t>(vertices.rows()), 0.0);
    for (Eigen::Index v = 0; v < vertices.rows(); ++v) {
        const double x = std::abs(vertices(v, 0));
        const double y = vertices(v, 1);
        const double z = vertices(v, 2);
        const double beyondCorner = std::max(0.0, x - cornerX);
        const double below =
            smoothStep(0.0, kCornerBand + kBandGrowth * beyondCorner, mouthHeight - y);
        const double aboveNeck = smoothStep(kNeckBottom, kNeckTop, y);
        const double inFront = smoothStep(kHingeRear, kHingeFront, z);
        weights[static_cast<std::size_t>(v)] = below * aboveNeck * inFront;
    }
    const auto set = [&](int halfId, double weight) {
        weights[static_cast<std::size_t>(halfId)] = weight;
        weights[static_cast<std::size_t>(mirrorOf[static_cast<std::size_t>(halfId)])] = weight;
    };
    for (int id : WatersJaw::kLowerLipRow) {
        set(id, 1.0);
    }
    for (int id : WatersJaw::kUpperLipRow) {
        set(id, 0.0);
    }
    for (int id : WatersJaw::kMouthCorner) {
        set(id, WatersJaw::kCornerWeight);
    }
    return weights;
}

WatersFace readWatersFace(const std::filesystem::path& path, const WatersReadOptions& options,
                          const ProgressCallback& progress) {
    const std::filesystem::path folder = watersFolder(path);
    checkProgress(progress, 0.0, "reading faceline.dat");
    const Positions half = readHalfVertices(folder / "faceline.dat");
    const int halfCount = static_cast<int>(half.rows());
    checkProgress(progress, 0.3, "reading index.dat");
    const HalfPolygons polygons = readHalfPolygons(folder / "index.dat", halfCount);
    checkProgress(progress, 0.5, "reading muscle.dat");
    const std::vector<WatersMuscleShape> muscles = readMuscles(folder / "muscle.dat");
    std::set<std::string> muscleNames;
    for (const WatersMuscleShape& muscle : muscles) {
        muscleNames.insert(muscle.name);
    }

    WatersFace face;
    const std::filesystem::path macroFile = folder / "expression-macros.dat";
    std::error_code error;
    if (std::filesystem::exists(macroFile, error)) {
        checkProgress(progress, 0.7, "reading expression-macros.dat");
        face.macros = readMacros(macroFile, muscleNames);
    }
    checkProgress(progress, 0.8, "mirroring and welding");

    // Mirror: the file's vertices keep their ids; off-midline ones get an image appended.
    face.mirrorOf.resize(static_cast<std::size_t>(halfCount));
    int total = halfCount;
    for (int v = 0; v < halfCount; ++v) {
        face.mirrorOf[static_cast<std::size_t>(v)] =
            std::abs(half(v, 0)) <= kMidlineTolerance ? v : total++;
    }
    FaceModel& model = face.model;
    model.neutral.vertices.resize(total, 3);
    face.mirrorOf.resize(static_cast<std::size_t>(total));
    for (int v = 0; v < halfCount; ++v) {
        const int image = face.mirrorOf[static_cast<std::size_t>(v)];
        model.neutral.vertices.row(v) = half.row(v);
        if (image == v) {
            model.neutral.vertices(v, 0) = 0.0;  // exactly on the midline
        } else {
            model.neutral.vertices.row(image) = half.row(v);
            model.neutral.vertices(image, 0) = -half(v, 0);
            face.mirrorOf[static_cast<std::size_t>(image)] = v;
        }
    }
    model.neutral.triangles = polygons.triangles;
    for (const Triangle& triangle : polygons.triangles) {
        const auto image = [&](int v) { return face.mirrorOf[static_cast<std::size_t>(v)]; };
        // Mirroring flips orientation; swapping two corners keeps the halves facing alike.
        model.neutral.triangles.push_back(
            {image(triangle[0]), image(triangle[2]), image(triangle[1])});
    }

    model.name = "waters";
    model.title = "Keith Waters' muscle face (SimpleFace)";
    model.kind = FaceKind::Muscle;
    model.sourcePath = folder.string();

    const WatersVariant variant = options.variant;
    for (std::size_t m = 0; m < muscles.size(); ++m) {
        const WatersMuscleShape& muscle = muscles[m];
        Parameter parameter;
        parameter.name = muscle.name;
        parameter.minimum = 0.0;
        parameter.maximum = 1.0;
        parameter.group = "muscle";
        parameter.description = describeMuscle(muscle);
        model.parameters.push_back(parameter);
        model.deformers.push_back(
            std::make_unique<WatersMuscleDeformer>(static_cast<int>(m), muscle, variant));
    }

    checkJawRows(half, folder / "faceline.dat");
    Parameter jaw;
    jaw.name = "jaw_rotation";
    jaw.minimum = 0.0;
    jaw.maximum = 1.0;
    jaw.group = "jaw";
    jaw.description = "opens the jaw, up to " + formatNumber(WatersJaw::kMaxAngleDegrees) +
                      " degrees about an X-parallel axis near the ears (added by FaceMap)";
    model.parameters.push_back(jaw);
    const auto& pivot = WatersJaw::kPivot;
    model.deformers.push_back(std::make_unique<JawRotationDeformer>(
        model.parameterCount() - 1, Eigen::Vector3d(pivot[0], pivot[1], pivot[2]),
        Eigen::Vector3d::UnitX(), WatersJaw::kMaxAngleDegrees * std::numbers::pi / 180.0,
        watersJawWeights(model.neutral.vertices, face.mirrorOf)));

    const auto ids = [&](const auto& row) {
        std::string text;
        for (int id : row) {
            text += (text.empty() ? "" : " ") + std::to_string(id) + "," +
                    std::to_string(face.mirrorOf[static_cast<std::size_t>(id)]);
        }
        return text;
    };
    model.metadata["author"] = "Keith Waters";
    model.metadata["source"] =
        "Parke & Waters, Computer Facial Animation, Appendix 1 (GLUT 3.7 geoface data)";
    model.metadata["frame"] =
        "+Y up, +Z towards the viewer, +X the subject's left; the file's half (x < 0) is the "
        "subject's right and holds the Left_* muscles";
    model.metadata["mirror"] = std::to_string(halfCount) + " file vertices, " +
                               std::to_string(total - halfCount) +
                               " mirror images appended in file order";
    model.metadata["muscle-variant"] =
        variant == WatersVariant::SimpleFace ? "SimpleFace" : "Published1987";
    model.metadata["index.ignored-lines"] = std::to_string(polygons.ignoredLines);
    model.metadata["jaw.pivot"] =
        formatNumber(pivot[0]) + " " + formatNumber(pivot[1]) + " " + formatNumber(pivot[2]);
    model.metadata["jaw.max-angle-degrees"] = formatNumber(WatersJaw::kMaxAngleDegrees);
    model.metadata["jaw.lower-lip-row"] = ids(WatersJaw::kLowerLipRow);
    model.metadata["jaw.upper-lip-row"] = ids(WatersJaw::kUpperLipRow);
    model.metadata["jaw.mouth-corners"] = ids(WatersJaw::kMouthCorner);
    for (const WatersExpressionMacro& macro : face.macros) {
        std::string text;
        for (const auto& [muscle, value] : macro.activations) {
            text += (text.empty() ? "" : " ") + muscle + "=" + formatNumber(value);
        }
        model.metadata["macro." + macro.name] = text;
    }
    model.validate();
    checkProgress(progress, 1.0, "done");
    return face;
}

}  // namespace fm::io
