#pragma once
// glTF 2.0 meshes with morph targets (.glb and .gltf), read through assimp into a
// shape-based fm::FaceModel: a blendshape rig such as the ARKit-52 head.
//
// What is read:
//  - the neutral mesh: every triangle primitive of the file, vertices exactly as stored (no
//    post-processing: assimp neither joins nor splits vertices; several primitives are
//    concatenated in assimp's mesh order, points and lines are skipped);
//  - one parameter per morph target, range [0, 1], neutral 0, group "morph target", each with
//    an fm::LinearShapeDeformer holding the target's POSITION deltas (vertices whose delta is
//    exactly zero are left out). Normal and tangent targets are not read.
//  - names: assimp 5.2 carries `mesh.extras.targetNames` as the names of its anim meshes;
//    where a name is empty it is taken from the file's JSON (`extras.targetNames`), else it
//    becomes "target_<index>". Two targets with one name are an error.
//
// Deltas. assimp's anim meshes hold absolute positions (neutral + delta, added in single
// precision), not the file's deltas; the reader subtracts the neutral again in double. The
// result differs from the stored delta by the rounding of that float addition, at most half
// a float ulp of the coordinate (2.4e-7 on the ARKit head, whose coordinates are below 8.5).
//
// Frame. glTF 2.0 fixes +Y up and the front of an asset facing +Z, which is FaceMap's
// canonical frame (+Y up, +Z out of the face, +X the viewer's right), so no rotation is
// applied; on the ARKit head the nose tip (vertex 297) has the largest z of the skin and the
// *Left targets move vertices with x > 0 (the subject's left). Node transforms are applied
// (positions affinely, deltas by the linear part; a mesh shown by several nodes is read once,
// with the first node's transform); FaceMap itself never rescales.
//
// assimp accepts some broken files silently (a target accessor of the wrong count leaves the
// target at the neutral; an index out of range drops its triangle), so the vertex, triangle
// and target counts assimp read are compared with the JSON's accessors: a mismatch throws
// fm::Error naming the file and the JSON pointer (e.g. /meshes/0/primitives/0/indices).
//
// Errors. A .glb's container is checked before assimp sees it (magic "glTF", version 2, the
// header's total length against the file size, each chunk's 8-byte header, length, 4-byte
// alignment and type, JSON first); a truncated or corrupted container throws fm::Error naming
// the file and the byte offset where it goes wrong. Malformed JSON in a .glb names the byte
// offset in the file, in a .gltf the line. Any other assimp failure, a file without a
// triangle mesh, and targets whose vertex count differs from their mesh's throw fm::Error
// naming the file.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "facemap/core/face_model.hpp"
#include "facemap/core/progress.hpp"

namespace fm::io {

// The two chunks of a valid GLB container, as views into the caller's bytes.
struct GlbContainer {
    std::string_view json;
    std::uint64_t jsonOffset = 0;  // byte offset of the JSON text in the file
    std::string_view binary;       // empty if the file has no BIN chunk
    std::uint64_t binaryOffset = 0;
};

// Checks the GLB container in `bytes`; throws fm::Error naming `origin` and the byte offset.
[[nodiscard]] GlbContainer checkGlbContainer(std::string_view bytes, const std::string& origin);

// Reads a .glb or .gltf file. The model's name is the file's stem; its title the mesh's name.
// Throws fm::Cancelled if `progress` asks to stop.
[[nodiscard]] FaceModel readGltfMorphFace(const std::filesystem::path& path,
                                          const ProgressCallback& progress = {});

}  // namespace fm::io
