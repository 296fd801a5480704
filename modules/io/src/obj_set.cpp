#include "facemap/io/obj_set.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>
#include <string_view>

#include "facemap/core/error.hpp"
#include "facemap/core/text.hpp"
#include "facemap/io/files.hpp"
#include "openmesh_obj.hpp"

namespace fm::io {

namespace {

// What the line scan finds in one OBJ file.
struct ObjScan {
    std::vector<Eigen::Vector3d> vertices;
    std::vector<std::vector<int>> polygons;  // 0-based vertex ids, file corner order
    std::vector<int> polygonLines;
};

class ObjScanner {
  public:
    ObjScanner(std::string origin, std::string_view text)
        : origin_(std::move(origin)), text_(text) {}

    ObjScan scan() {
        std::size_t position = 0;
        while (position <= text_.size()) {
            const std::size_t end = std::min(text_.find('\n', position), text_.size());
            std::string_view line = text_.substr(position, end - position);
            ++line_;
            if (!line.empty() && line.back() == '\r') {
                line.remove_suffix(1);
            }
            scanLine(line);
            if (end == text_.size()) {
                break;
            }
            position = end + 1;
        }
        return std::move(result_);
    }

  private:
    [[noreturn]] void fail(const std::string& message) const {
        throw Error::atLine(origin_, line_, message);
    }

    double number(std::string_view word) const {
        double value = 0.0;
        const char* first = word.data();
        const char* last = word.data() + word.size();
        if (!word.empty() && word.front() == '+') {
            ++first;  // from_chars does not take a leading '+', OBJ writers sometimes do
        }
        const auto [ptr, error] = std::from_chars(first, last, value);
        if (error != std::errc() || ptr != last) {
            fail("'" + std::string(word) + "' is not a number");
        }
        if (!std::isfinite(value)) {
            fail("'" + std::string(word) + "' is not a finite number");
        }
        return value;
    }

    // A 1-based or negative (relative) index into `count` elements, as a 0-based id.
    int index(std::string_view word, std::size_t count, const char* what) const {
        long value = 0;
        const auto [ptr, error] = std::from_chars(word.data(), word.data() + word.size(), value);
        if (error != std::errc() || ptr != word.data() + word.size() || word.empty()) {
            fail("'" + std::string(word) + "' is not a " + what + " index");
        }
        const auto size = static_cast<long>(count);
        if (value == 0 || value > size || value < -size) {
            fail(std::string(what) + " index " + std::to_string(value) + " does not exist (" +
                 std::to_string(count) + " " + what + (count == 1 ? "" : "s") + " defined so far)");
        }
        return static_cast<int>(value > 0 ? value - 1 : size + value);
    }

    void expectNumbers(const std::vector<std::string_view>& words, std::size_t least,
                       std::size_t most, const char* statement) const {
        const std::size_t count = words.size() - 1;
        if (count < least || count > most) {
            fail(std::string("'") + statement + "' needs " + std::to_string(least) +
                 (least == most ? "" : " to " + std::to_string(most)) + " numbers, found " +
                 std::to_string(count));
        }
        for (std::size_t i = 1; i < words.size(); ++i) {
            (void)number(words[i]);
        }
    }

    void scanLine(std::string_view line) {
        if (const auto hash = line.find('#'); hash != std::string_view::npos) {
            line = line.substr(0, hash);
        }
        const std::vector<std::string_view> words = splitFields(line);
        if (words.empty()) {
            return;
        }
        if (words.back().back() == '\\') {
            fail("line continuations ('\\') are not supported");
        }
        const std::string_view keyword = words.front();
        if (keyword == "v") {
            if (words.size() != 4 && words.size() != 5 && words.size() != 7 && words.size() != 8) {
                fail("'v' needs x y z (optionally w, or r g b), found " +
                     std::to_string(words.size() - 1) + " values");
            }
            const Eigen::Vector3d p(number(words[1]), number(words[2]), number(words[3]));
            for (std::size_t i = 4; i < words.size(); ++i) {
                (void)number(words[i]);
            }
            result_.vertices.push_back(p);
        } else if (keyword == "vt") {
            expectNumbers(words, 1, 3, "vt");
            ++textureCount_;
        } else if (keyword == "vn") {
            expectNumbers(words, 3, 3, "vn");
            ++normalCount_;
        } else if (keyword == "vp") {
            expectNumbers(words, 1, 3, "vp");
        } else if (keyword == "f") {
            if (words.size() < 4) {
                fail("a face needs at least 3 corners, found " + std::to_string(words.size() - 1));
            }
            std::vector<int> polygon;
            for (std::size_t i = 1; i < words.size(); ++i) {
                polygon.push_back(corner(words[i]));
            }
            result_.polygons.push_back(std::move(polygon));
            result_.polygonLines.push_back(static_cast<int>(line_));
        } else if (keyword == "l" || keyword == "p") {
            if (words.size() < (keyword == "l" ? 3u : 2u)) {
                fail("'" + std::string(keyword) + "' has too few vertices");
            }
            for (std::size_t i = 1; i < words.size(); ++i) {
                const std::string_view word = words[i];
                (void)index(word.substr(0, word.find('/')), result_.vertices.size(), "vertex");
            }
        } else if (keyword == "o" || keyword == "g" || keyword == "s" || keyword == "usemtl" ||
                   keyword == "mtllib") {
            // Grouping and materials do not change the geometry.
        } else {
            fail("unknown or unsupported OBJ statement '" + std::string(keyword) + "'");
        }
    }

    int corner(std::string_view word) const {
        const std::size_t slash = word.find('/');
        if (slash == 0) {
            fail("malformed face corner '" + std::string(word) + "': no vertex index");
        }
        const int vertex = index(word.substr(0, slash), result_.vertices.size(), "vertex");
        if (slash == std::string_view::npos) {
            return vertex;
        }
        const std::string_view rest = word.substr(slash + 1);
        const std::size_t second = rest.find('/');
        const std::string_view texture = rest.substr(0, second);
        if (!texture.empty()) {
            (void)index(texture, textureCount_, "texture coordinate");
        }
        if (second != std::string_view::npos) {
            const std::string_view normal = rest.substr(second + 1);
            if (normal.empty() || normal.find('/') != std::string_view::npos) {
                fail("malformed face corner '" + std::string(word) + "'");
            }
            (void)index(normal, normalCount_, "normal");
        } else if (texture.empty()) {
            fail("malformed face corner '" + std::string(word) + "'");
        }
        return vertex;
    }

    std::string origin_;
    std::string_view text_;
    std::int64_t line_ = 0;
    std::size_t textureCount_ = 0;
    std::size_t normalCount_ = 0;
    ObjScan result_;
};

bool sameCycle(const std::vector<int>& a, const std::vector<int>& b) {
    if (a.size() != b.size() || a.empty()) {
        return a.size() == b.size();
    }
    for (std::size_t start = 0; start < b.size(); ++start) {
        bool same = true;
        for (std::size_t i = 0; i < a.size() && same; ++i) {
            same = a[i] == b[(start + i) % b.size()];
        }
        if (same) {
            return true;
        }
    }
    return false;
}

bool hasObjExtension(const std::filesystem::path& path) {
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return extension == ".obj";
}

}  // namespace

bool isObjSet(const std::filesystem::path& path) {
    std::error_code error;
    if (std::filesystem::is_directory(path, error)) {
        return std::filesystem::is_regular_file(path / "neutral.obj", error);
    }
    return path.extension() == ".fmrig";
}

ObjSetManifest readObjSetManifest(const std::filesystem::path& path) {
    ObjSetManifest manifest;
    std::error_code error;
    if (std::filesystem::is_directory(path, error)) {
        manifest.neutral = path / "neutral.obj";
        const std::filesystem::path folder = path / "targets";
        std::vector<std::filesystem::path> files;
        if (std::filesystem::is_directory(folder, error)) {
            for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
                if (entry.is_regular_file() && hasObjExtension(entry.path())) {
                    files.push_back(entry.path());
                }
            }
        }
        std::sort(files.begin(), files.end());
        for (const std::filesystem::path& file : files) {
            manifest.targets.push_back({file.stem().string(), file, 0.0, 1.0});
        }
        if (manifest.targets.empty()) {
            throw Error::inFile(path.string(),
                                "an OBJ set folder needs targets/*.obj beside "
                                "neutral.obj; found none");
        }
        return manifest;
    }

    const std::string origin = path.string();
    const nlohmann::json document = readJsonDocument(path, kObjSetDocument);
    const JsonReader root(document, origin);
    const std::filesystem::path base = path.parent_path();
    manifest.title = root.has("title") ? root.at("title").string() : "";
    manifest.neutral = base / root.at("neutral").string();
    const JsonReader targets = root.at("targets");
    if (targets.size() == 0) {
        targets.fail("an OBJ set needs at least one target");
    }
    std::set<std::string> names;
    for (std::size_t i = 0; i < targets.size(); ++i) {
        const JsonReader entry = targets.at(i);
        ObjTarget target;
        if (entry.raw().is_string()) {
            target.file = base / entry.string();
            target.name = target.file.stem().string();
        } else {
            target.file = base / entry.at("file").string();
            target.name =
                entry.has("name") ? entry.at("name").string() : target.file.stem().string();
            if (entry.has("min")) {
                target.minimum = entry.at("min").number();
            }
            if (entry.has("max")) {
                target.maximum = entry.at("max").number();
            }
            if (!(target.minimum <= 0.0 && 0.0 <= target.maximum &&
                  target.minimum < target.maximum)) {
                entry.fail("the range [min, max] must hold the neutral value 0 and not be empty");
            }
        }
        if (target.name.empty()) {
            entry.fail("a target has no name");
        }
        if (!names.insert(target.name).second) {
            entry.fail("two targets are named '" + target.name + "'");
        }
        manifest.targets.push_back(std::move(target));
    }
    return manifest;
}

ObjMesh readObjMesh(const std::filesystem::path& path) {
    const std::string origin = path.string();
    const std::string text = readFile(path);
    const ObjScan scan = ObjScanner(origin, text).scan();
    if (scan.vertices.empty()) {
        throw Error::inFile(origin, "the OBJ file has no vertices");
    }

    detail::OpenMeshObj polygons;
    if (!detail::readObjWithOpenMesh(origin, polygons)) {
        throw Error::inFile(origin, "OpenMesh cannot read the OBJ file");
    }
    const std::size_t count = scan.vertices.size();
    if (polygons.vertices.size() < count) {
        throw Error::inFile(origin, "OpenMesh read " + std::to_string(polygons.vertices.size()) +
                                        " vertices, the file has " + std::to_string(count));
    }

    ObjMesh result;
    result.mesh.vertices.resize(static_cast<Eigen::Index>(count), 3);
    for (std::size_t v = 0; v < count; ++v) {
        const Eigen::Vector3d& p = polygons.vertices[v];
        // OpenMesh keeps the file's vertex order: vertex v must be the file's v-th, as parsed
        // in single precision.
        for (int c = 0; c < 3; ++c) {
            if (static_cast<float>(p[c]) != static_cast<float>(scan.vertices[v][c])) {
                throw Error::atField(origin, "vertex " + std::to_string(v + 1),
                                     "OpenMesh's vertex differs from the file's; its vertex "
                                     "order is not the file's");
            }
        }
        result.mesh.vertices.row(static_cast<Eigen::Index>(v)) = p.transpose();
    }

    bool kept = polygons.vertices.size() == count && polygons.faces.size() == scan.polygons.size();
    for (std::size_t f = 0; kept && f < scan.polygons.size(); ++f) {
        kept = sameCycle(scan.polygons[f], polygons.faces[f]);
    }
    if (!kept) {
        result.topologyNote =
            "OpenMesh could not keep this file's faces as a manifold halfedge mesh (it read " +
            std::to_string(polygons.faces.size()) + " of " + std::to_string(scan.polygons.size()) +
            " faces and " + std::to_string(polygons.vertices.size()) + " of " +
            std::to_string(count) +
            " vertices, duplicating or dropping some); the faces are taken as the file writes "
            "them";
    }

    // Triangles always follow the file's polygons, so neutral and targets agree whatever
    // OpenMesh had to do.
    result.hasFaces = !scan.polygons.empty();
    for (std::size_t f = 0; f < scan.polygons.size(); ++f) {
        const std::vector<int>& polygon = scan.polygons[f];
        for (std::size_t c = 1; c + 1 < polygon.size(); ++c) {
            const Triangle triangle{polygon[0], polygon[c], polygon[c + 1]};
            if (triangle[0] == triangle[1] || triangle[1] == triangle[2] ||
                triangle[0] == triangle[2]) {
                continue;  // degenerate: no surface
            }
            result.mesh.triangles.push_back(triangle);
            result.faceLines.push_back(scan.polygonLines[f]);
        }
    }
    result.mesh.validate(origin);
    return result;
}

FaceModel readObjSetFace(const std::filesystem::path& path, const ProgressCallback& progress) {
    const ObjSetManifest manifest = readObjSetManifest(path);
    const std::string origin = path.string();
    if (!reportProgress(progress, 0.0, "reading neutral OBJ")) {
        throw Cancelled{};
    }
    ObjMesh neutral = readObjMesh(manifest.neutral);
    if (!neutral.hasFaces) {
        throw Error::inFile(manifest.neutral.string(), "the neutral OBJ has no faces");
    }

    FaceModel model;
    std::filesystem::path named = path;
    if (!named.has_filename()) {
        named = named.parent_path();  // "folder/" names the folder
    }
    model.name =
        std::filesystem::is_directory(named) ? named.filename().string() : named.stem().string();
    model.title = manifest.title.empty() ? model.name : manifest.title;
    model.kind = FaceKind::Shape;
    model.sourcePath = origin;
    model.metadata["format"] = "OBJ set (neutral + one OBJ per target)";
    model.metadata["neutral"] = manifest.neutral.string();
    model.metadata["frame"] =
        "OBJ has no fixed axes; the set is taken as stored, assumed +Y up and facing +Z";
    model.metadata["units"] = "as stored in the files (not rescaled)";
    if (!neutral.topologyNote.empty()) {
        model.metadata["obj.topology"] = neutral.topologyNote;
    }

    const Eigen::Index vertices = neutral.mesh.vertices.rows();
    for (std::size_t t = 0; t < manifest.targets.size(); ++t) {
        const ObjTarget& target = manifest.targets[t];
        const std::string file = target.file.string();
        const ObjMesh shape = readObjMesh(target.file);
        if (shape.mesh.vertices.rows() != vertices) {
            throw Error::inFile(file, "target '" + target.name + "' has " +
                                          std::to_string(shape.mesh.vertices.rows()) +
                                          " vertices, the neutral " + manifest.neutral.string() +
                                          " has " + std::to_string(vertices));
        }
        if (shape.hasFaces) {
            const auto& mine = shape.mesh.triangles;
            const auto& theirs = neutral.mesh.triangles;
            const std::size_t common = std::min(mine.size(), theirs.size());
            for (std::size_t f = 0; f < common; ++f) {
                if (mine[f] != theirs[f]) {
                    throw Error::atLine(file, shape.faceLines[f],
                                        "this face differs from the neutral's: a target must "
                                        "have the neutral's topology");
                }
            }
            if (mine.size() != theirs.size()) {
                throw Error::inFile(
                    file, "target '" + target.name + "' has " + std::to_string(mine.size()) +
                              " triangles, the neutral has " + std::to_string(theirs.size()));
            }
        }
        std::vector<VertexOffset> offsets;
        for (Eigen::Index v = 0; v < vertices; ++v) {
            const Eigen::Vector3d delta =
                (shape.mesh.vertices.row(v) - neutral.mesh.vertices.row(v)).transpose();
            if (!delta.isZero(0.0)) {
                offsets.push_back({static_cast<int>(v), delta});
            }
        }
        Parameter parameter;
        parameter.name = target.name;
        parameter.minimum = target.minimum;
        parameter.maximum = target.maximum;
        parameter.neutral = 0.0;
        parameter.group = "morph target";
        parameter.description = "OBJ target " + target.file.filename().string();
        model.parameters.push_back(std::move(parameter));
        model.deformers.push_back(
            std::make_unique<LinearShapeDeformer>(static_cast<int>(t), std::move(offsets)));
        if (!reportProgress(
                progress, static_cast<double>(t + 1) / static_cast<double>(manifest.targets.size()),
                "reading OBJ targets")) {
            throw Cancelled{};
        }
    }
    model.neutral = std::move(neutral.mesh);
    model.validate();
    return model;
}

}  // namespace fm::io
