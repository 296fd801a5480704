// Precompiled for the engine libraries, plugins and tests (cmake/FaceMapPch.cmake): the
// third-party and standard headers most of their sources include.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>
