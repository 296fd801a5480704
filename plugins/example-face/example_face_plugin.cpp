#include "example_face_plugin.hpp"

#include <fstream>
#include <map>
#include <sstream>

#include "facemap/core/error.hpp"

namespace example {

bool ExampleFacePlugin::canLoad(const std::filesystem::path& path) const {
    return path.extension() == ".exface" && std::filesystem::is_regular_file(path);
}

std::vector<std::string> ExampleFacePlugin::filePatterns() const {
    return {"*.exface"};
}

std::unique_ptr<fm::FaceModel> ExampleFacePlugin::load(const std::filesystem::path& path,
                                                       const fm::ProgressCallback& progress) const {
    std::ifstream in(path);
    if (!in) {
        throw fm::Error::inFile(path.string(), "cannot open");
    }
    auto face = std::make_unique<fm::FaceModel>();
    face->name = path.stem().string();
    face->sourcePath = path.string();
    std::vector<Eigen::Vector3d> vertices;
    std::map<int, std::vector<fm::VertexOffset>> offsets;  // per parameter
    std::string line;
    std::int64_t number = 0;
    while (std::getline(in, line)) {
        ++number;
        if (const auto hash = line.find('#'); hash != std::string::npos) {
            line.erase(hash);
        }
        std::istringstream fields(line);
        std::string record;
        if (!(fields >> record)) {
            continue;  // blank or comment
        }
        auto fail = [&](const std::string& message) {
            throw fm::Error::atLine(path.string(), number, message);
        };
        auto vertexId = [&](int id) {
            if (id < 0 || id >= static_cast<int>(vertices.size())) {
                fail("vertex " + std::to_string(id) + " is not defined (yet)");
            }
            return id;
        };
        if (record == "name") {
            if (!(fields >> face->name)) {
                fail("'name' needs a short id");
            }
        } else if (record == "v") {
            Eigen::Vector3d p;
            if (!(fields >> p.x() >> p.y() >> p.z())) {
                fail("'v' needs three numbers");
            }
            vertices.push_back(p);
        } else if (record == "f") {
            int a = 0, b = 0, c = 0;
            if (!(fields >> a >> b >> c)) {
                fail("'f' needs three vertex ids");
            }
            face->neutral.triangles.push_back({vertexId(a), vertexId(b), vertexId(c)});
        } else if (record == "p") {
            fm::Parameter parameter;
            if (!(fields >> parameter.name >> parameter.minimum >> parameter.maximum >>
                  parameter.neutral)) {
                fail("'p' needs a name, min, max and neutral");
            }
            parameter.group = "morph target";
            face->parameters.push_back(parameter);
        } else if (record == "d") {
            std::string name;
            int vertex = 0;
            Eigen::Vector3d offset;
            if (!(fields >> name >> vertex >> offset.x() >> offset.y() >> offset.z())) {
                fail("'d' needs a parameter, a vertex id and three numbers");
            }
            const int parameter = face->parameterIndex(name);
            if (parameter < 0) {
                fail("parameter '" + name + "' is not defined (yet)");
            }
            offsets[parameter].push_back({vertexId(vertex), offset});
        } else {
            fail("unknown record '" + record + "' (name, v, f, p, d)");
        }
    }
    face->neutral.vertices.resize(static_cast<Eigen::Index>(vertices.size()), 3);
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        face->neutral.vertices.row(static_cast<Eigen::Index>(i)) = vertices[i].transpose();
    }
    for (auto& [parameter, list] : offsets) {
        face->deformers.push_back(
            std::make_unique<fm::LinearShapeDeformer>(parameter, std::move(list)));
    }
    fm::reportProgress(progress, 1.0, "read");
    face->validate();
    return face;
}

}  // namespace example
