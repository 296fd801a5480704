#pragma once
// OBJ sets: a blendshape rig as a neutral OBJ plus one OBJ per target with the same topology,
// read with OpenMesh into a shape-based fm::FaceModel (one fm::LinearShapeDeformer per
// target, delta = target - neutral, vertices with a zero delta left out).
//
// Two ways to name the files:
//  - a folder holding `neutral.obj` and `targets/*.obj`: one parameter per target file, named
//    by its stem (`targets/jawOpen.obj` -> "jawOpen"), in byte-wise order of the file names,
//    range [0, 1];
//  - a manifest `<name>.fmrig`, a FaceMap JSON document (paths relative to the manifest):
//      {"format": "facemap.obj-set", "version": 1,
//       "title": "My rig",                                  (optional)
//       "neutral": "neutral.obj",
//       "targets": ["targets/smile.obj",                    (name = stem, range [0, 1])
//                   {"name": "jawOpen", "file": "jaw.obj",  (min/max optional: [0, 1])
//                    "min": 0, "max": 1}]}
//
// Reading one OBJ. The file is first scanned line by line, so that a malformed line throws
// fm::Error naming the file and the 1-based line: statements v, vt, vn, vp, f, l, p, o, g, s,
// usemtl, mtllib and comments are accepted; v needs three finite numbers (a fourth w or
// three colour values may follow), f needs three or more corners `v`, `v/vt`, `v//vn` or
// `v/vt/vn` whose indices (1-based, or negative = relative) name existing elements; anything
// else (unknown or free-form statements, '\' continuations) is an error. Then OpenMesh reads
// the file into a polygon mesh. Its vertices are the file's, in file order (checked); OpenMesh
// parses coordinates in single precision, so positions are the file's values rounded to float
// and deltas are exact differences of those. OpenMesh cannot keep every file's faces: it drops
// faces with a repeated vertex and, for a face that would break its halfedge structure (a
// "complex edge" or vertex), appends duplicated vertices. The scan detects this (vertex and
// face counts differ) and the reader then takes the faces as the file writes them instead,
// recording it in FaceModel::metadata["obj.topology"]. Polygons become triangle fans
// (a,b,c), (a,c,d), ... in the file's corner order; degenerate triangles are dropped.
//
// Targets: a different vertex count is an fm::Error naming the target file; a target may omit
// faces, but faces it has must equal the neutral's (else an error naming the line).

#include <filesystem>
#include <string>
#include <vector>

#include "facemap/core/face_model.hpp"
#include "facemap/core/progress.hpp"
#include "facemap/io/json_document.hpp"

namespace fm::io {

inline const DocumentType kObjSetDocument{"facemap.obj-set", 1};

struct ObjTarget {
    std::string name;
    std::filesystem::path file;
    double minimum = 0.0;
    double maximum = 1.0;
};

struct ObjSetManifest {
    std::string title;
    std::filesystem::path neutral;
    std::vector<ObjTarget> targets;
};

// One OBJ file as FaceMap reads it.
struct ObjMesh {
    Mesh mesh;
    bool hasFaces = false;
    std::vector<int> faceLines;  // the 1-based line of each triangle's polygon
    std::string topologyNote;    // non-empty if OpenMesh's topology was not the file's
};

// True for a `.fmrig` file or a folder holding `neutral.obj`.
[[nodiscard]] bool isObjSet(const std::filesystem::path& path);

// The manifest of a `.fmrig` file or of a folder (see above); errors name the file and field.
[[nodiscard]] ObjSetManifest readObjSetManifest(const std::filesystem::path& path);

// Reads one OBJ file (see above).
[[nodiscard]] ObjMesh readObjMesh(const std::filesystem::path& path);

// Reads a whole set; the model's name is the folder's or manifest's stem.
// Throws fm::Cancelled if `progress` asks to stop.
[[nodiscard]] FaceModel readObjSetFace(const std::filesystem::path& path,
                                       const ProgressCallback& progress = {});

}  // namespace fm::io
