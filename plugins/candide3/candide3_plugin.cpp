#include "candide3_plugin.hpp"

#include <algorithm>
#include <cctype>

#include "facemap/io/wfm.hpp"

namespace fm {

bool Candide3Plugin::canLoad(const std::filesystem::path& path) const {
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return extension == ".wfm" && !std::filesystem::is_directory(path);
}

std::unique_ptr<FaceModel> Candide3Plugin::load(const std::filesystem::path& path,
                                                const ProgressCallback& progress) const {
    return std::make_unique<FaceModel>(io::readWfm(path, progress));
}

std::vector<std::string> Candide3Plugin::filePatterns() const { return {"*.wfm", "*.WFM"}; }

}  // namespace fm
