#pragma once
// Keith Waters' muscle face (the SimpleFace / GLUT "geoface" data of Parke & Waters,
// "Computer Facial Animation", Appendix 1), read from a folder into a muscle-based
// fm::FaceModel.
//
// Files (blank lines are skipped everywhere; line numbers in errors are 1-based):
//   faceline.dat           vertex count, then one `x y z` row per vertex: the half face x <= 0
//   index.dat              polygon count, then one polygon per line, 1-based vertex ids:
//                          `a b c d` (a quad) or `1000 a b c` (a triangle). Lines beyond the
//                          declared count are ignored (the shipped file has one, a duplicate
//                          of polygon 140).
//   muscle.dat             muscle count, then per muscle: a name line, the insertion `x y z`
//                          (skin end), the attachment `x y z` (bone end, where the pull goes),
//                          and `fallStart fallEnd zoneAngleDegrees clamp`.
//   expression-macros.dat  optional: macro count, then per macro a name line followed by
//                          lines of `MuscleName activation` pairs.
//
// Mesh. The half is mirrored in X and welded on the midline: vertices 0..N-1 are the
// file's rows (0-based id = file id - 1); each vertex with x != 0 gets a mirror image,
// appended in file order (so the shipped face has 256 + 222 = 478 vertices); vertices with
// x == 0 are shared by both halves. Quads split as (a,b,c), (a,c,d); each triangle is also
// mirrored with its winding reversed, so both halves face the same way (876 triangles).
//
// Sides. The file's half (x < 0) is the viewer's left, i.e. the subject's right; the file's
// `Left_*` muscles lie there. +X is the subject's left. muscle.dat holds both sides itself
// (9 left/right pairs, 18 muscles): they are taken as they are, not mirrored again.
//
// Parameters, in this order: one per muscle (file order, the file's name, group "muscle",
// range [0, 1], description naming the subject's side), one fm::WatersMuscleDeformer each;
// then "jaw_rotation" (group "jaw", range [0, 1]), an fm::JawRotationDeformer that Waters'
// face lacks and FaceMap adds (see WatersJaw below).
//
// Expression macros go into WatersFace::macros and into FaceModel::metadata as
// "macro.<Name>" = "Muscle=value Muscle=value ..." (values as in the file, Waters' scale,
// which may exceed the parameter range).
//
// Errors: a missing, truncated or malformed file (bad count, non-number, wrong number of
// values on a row, vertex id out of range, unknown muscle in a macro) throws fm::Error
// naming the file and the 1-based line.

#include <array>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "facemap/core/deformer.hpp"
#include "facemap/core/face_model.hpp"
#include "facemap/core/progress.hpp"

namespace fm::io {

struct WatersExpressionMacro {
    std::string name;
    std::vector<std::pair<std::string, double>> activations;  // muscle name, value
};

// The jaw FaceMap adds to Waters' face. Ids are 0-based ids of the file's half (file id - 1);
// their mirror images get the same weights. The lip rows lie only 0.002 .. 0.016 apart, so
// they are chosen by id, not by height: along the mouth slit (open between the rows; the
// file's polygons never join them except at the corner) the lower lip's top row is file
// vertices 1, 4, 7 and the upper lip's bottom row 78, 83, 86, from the midline outwards.
// The lips meet at the mouth corner, file vertices 10 (lower) and 88 (upper), 0.005 apart
// and joined by polygon 76: both take kCornerWeight, so the corner stays closed and the
// opening tapers towards it instead of tearing the corner open.
struct WatersJaw {
    static constexpr std::array<int, 3> kLowerLipRow{0, 3, 6};
    static constexpr std::array<int, 3> kUpperLipRow{77, 82, 85};
    static constexpr std::array<int, 2> kMouthCorner{9, 87};
    static constexpr double kCornerWeight = 0.4;
    // Axis parallel to X through this point: at the height of the base of the nose and at
    // the depth of the face's rear edge beside the ear (file vertex 58 is (-4.295, 0.021,
    // 2.17)), where the jaw's hinge sits.
    static constexpr std::array<double, 3> kPivot{0.0, -0.5, 2.3};
    // Rotation at parameter value 1: the lower lip then drops by about 1.3 units (the mouth
    // is 3.14 wide), a wide-open mouth.
    static constexpr double kMaxAngleDegrees = 12.0;
};

// The muscle variant the face is built with; SimpleFace is what Waters' data were tuned for.
struct WatersReadOptions {
    WatersVariant variant = WatersVariant::SimpleFace;
};

struct WatersFace {
    FaceModel model;
    std::vector<WatersExpressionMacro> macros;
    std::vector<int> mirrorOf;  // mirrorOf[v]: the vertex mirrored in X (itself on the midline)
};

// `path` is the folder holding the .dat files, or its faceline.dat. Throws fm::Cancelled if
// `progress` asks to stop.
[[nodiscard]] WatersFace readWatersFace(const std::filesystem::path& path,
                                        const WatersReadOptions& options = {},
                                        const ProgressCallback& progress = {});

// The folder a path names: itself if a folder, else the folder of a faceline.dat.
[[nodiscard]] std::filesystem::path watersFolder(const std::filesystem::path& path);

// Jaw weights for the welded mesh (1 for the lower-lip row, 0 for the upper-lip row,
// kCornerWeight at the mouth corners, a smooth weight below the mouth line elsewhere: see
// waters.cpp); `mirrorOf` as in WatersFace.
[[nodiscard]] std::vector<double> watersJawWeights(const Positions& vertices,
                                                   const std::vector<int>& mirrorOf);

}  // namespace fm::io
