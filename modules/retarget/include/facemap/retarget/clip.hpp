#pragma once
// Animation clips: a time per frame and one value per channel (a face parameter) per frame.
//
// CSV (readClipCsv / writeClipCsv). The first line names the columns. The time column is the
// first column named "time", "t", "seconds" or "timecode" (any case), else the first column.
// It holds seconds, or a timecode HH:MM:SS:FF[.fff] (frame FF plus a fraction of a frame, as
// Live Link Face writes it) read at `framesPerSecond`; times are shifted so the first frame is
// at 0. Every other column is a channel, except Live Link Face's "BlendShapeCount". So a Live
// Link Face recording (Timecode,BlendShapeCount,EyeBlinkLeft,...) reads as it is; its ARKit
// curve names match the ARKit-52 face's parameters ignoring case. Blank lines are skipped;
// fields may be quoted. A wrong field count, a value that is not a number, non-increasing
// times or a duplicate column name throw fm::Error naming the file, the line and the column.
//
// glTF (readClipGltf / writeClipGltf): see below.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "facemap/core/face_model.hpp"

namespace fm::retarget {

struct Clip {
    std::vector<std::string> channels;
    std::vector<double> times;  // seconds, strictly increasing
    Eigen::MatrixXd values;     // frames x channels

    [[nodiscard]] int frameCount() const { return static_cast<int>(times.size()); }
    [[nodiscard]] int channelIndex(const std::string& name) const;  // exact, else -1
};

struct CsvClipOptions {
    double framesPerSecond = 60.0;  // for timecodes
};

[[nodiscard]] Clip parseClipCsv(const std::string& text, const std::string& origin,
                                const CsvClipOptions& options = {});
[[nodiscard]] Clip readClipCsv(const std::filesystem::path& path,
                               const CsvClipOptions& options = {});
// "time,<channel>,..." with the shortest text that reads back as the same double.
[[nodiscard]] std::string clipToCsv(const Clip& clip);
void writeClipCsv(const std::filesystem::path& path, const Clip& clip);

// Reorders a clip's channels to `parameters` (names compared ignoring case): a parameter the
// clip lacks stays at its `neutral` value; `unmatched` receives the clip's channels that no
// parameter takes. Returns frames x parameters.
[[nodiscard]] Eigen::MatrixXd channelsFor(const Clip& clip,
                                          const std::vector<std::string>& parameters,
                                          const Eigen::VectorXd& neutral,
                                          std::vector<std::string>* unmatched = nullptr);

// glTF morph-weight animations.
// Reading (assimp): the first animation of the file that animates morph weights; its channels
// are the morph target names of the animated mesh (assimp's anim mesh names, which assimp 5.2
// takes from extras.targetNames), its frames the union of the key times (assimp's ticks
// converted to seconds), weights sampled linearly between keys. A file without such an
// animation, or one assimp cannot read, throws fm::Error naming the file.
// Writing: a .gltf (JSON with the buffer embedded as a base64 data URI) holding the face's
// neutral mesh, morph targets and one animation "retarget" on the node's morph weights:
//  - a face whose parameters all act linearly (a blendshape rig, CANDIDE-3's units) gets one
//    morph target per parameter (the displacement at neutral + 1) and the clip's values minus
//    the neutral as weights, so the file plays in any glTF viewer and reads back as the clip;
//  - a face with non-linear parameters (Waters' muscles, jaw rotation) cannot be expressed by
//    weights of fixed targets, so each frame is baked: one morph target per frame holding the
//    exact deformed mesh, weights 1 on that frame's target and 0 elsewhere (linear
//    interpolation between frames blends neighbouring poses). The CSV is the clip's
//    parameter-level record; the glTF is then a playback of the geometry only.
struct GltfClipInfo {
    bool baked = false;  // true: one morph target per frame
    int morphTargets = 0;
};
[[nodiscard]] Clip readClipGltf(const std::filesystem::path& path);
GltfClipInfo writeClipGltf(const std::filesystem::path& path, const FaceModel& face,
                           const Clip& clip);

// Either reader by extension (.csv, .gltf/.glb).
[[nodiscard]] Clip readClip(const std::filesystem::path& path, const CsvClipOptions& options = {});

}  // namespace fm::retarget
