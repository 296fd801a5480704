#include "waters_plugin.hpp"

#include "facemap/io/waters.hpp"

namespace fm {

bool WatersPlugin::canLoad(const std::filesystem::path& path) const {
    std::error_code error;
    if (std::filesystem::is_directory(path, error)) {
        return std::filesystem::is_regular_file(path / "faceline.dat", error);
    }
    return path.filename() == "faceline.dat" && std::filesystem::is_regular_file(path, error);
}

std::unique_ptr<FaceModel> WatersPlugin::load(const std::filesystem::path& path,
                                              const ProgressCallback& progress) const {
    return std::make_unique<FaceModel>(io::readWatersFace(path, {}, progress).model);
}

std::vector<std::string> WatersPlugin::filePatterns() const {
    return {"faceline.dat"};
}

}  // namespace fm
