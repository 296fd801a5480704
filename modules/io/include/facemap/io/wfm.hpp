#pragma once
// WFM, the text format of the CANDIDE faces (J. Ahlberg, "CANDIDE-3 - an updated
// parameterised face", LiTH-ISY-R-2326, 2001), read into a shape-based fm::FaceModel.
//
// Layout: '#' starts a comment; the sections `# VERTEX LIST:` (count, then x y z rows),
// `# FACE LIST:` (count, then 0-based vertex triples), `# ANIMATION UNITS LIST:` and
// `# SHAPE UNITS LIST:` (count, then per unit: name comment(s), row count, then
// `vertex dx dy dz` rows) are required, in that order; what follows the shape units
// (animation/shape parameters, texture, global motion) is not read.
//
// Parameters, in file order, one fm::LinearShapeDeformer each:
//  - animation units, group "animation unit", expressive:
//      `# AUV11 Jaw drop (AU26/27)`  -> "AUV11_jaw_drop", description "Jaw drop (AU26/27)"
//      `# FAP 3 open_jaw` + `# MNS`  -> "FAP3_open_jaw",  description "open_jaw (...)"
//    (the file's misspelt "strecth" becomes "stretch" in the name, not in the description);
//  - shape units, group "shape unit", not expressive:  `# Head height` -> "SU0_head_height".
//
// Units. AUVs and shape units are in model units: value 1 moves a vertex by the file's
// vector. FAPs are in MPEG-4 FAPU: each FAP row is scaled by its feature distance measured
// on the neutral mesh, so value 1.0 means 1024 FAPU (one whole distance). Measured on
// CANDIDE-3's vertex ids (0-based, as in the file):
//   ES    eye separation: distance between the iris centres, the means of 67,68,71,72
//         (subject's left) and of 69,70,73,74 (right)                         = 0.613
//   IRISD iris diameter = eyelid opening: mean of |v21 - v22| and |v54 - v55| = 0.082
//   ENS   eye-nose separation: y(mean of both iris centres) - y(v6), where v6 is the
//         base of the nose (MPEG-4 point 9.15)                                = 0.4225
//   MNS   mouth-nose separation: y(v6) - y(mean of v87, v40), the inner-lip midpoints
//                                                                             = 0.196
//   MW    mouth width: |v31 - v64|, the lip corners                           = 0.492
// The eyeball FAPs 23-30 have no FAPU line in the file and use IRISD. ENS and MNS are
// vertical separations (as MPEG-4 defines them); the others are point distances.
// The values and the vertices are also recorded in FaceModel::metadata ("fapu.*").
//
// Ranges (neutral 0). Bidirectional [-m, m] where moving both ways is a facial action, one-
// sided where the opposite would push through the face.
//  - AUVs: m = 1, the file's scale (AUV6 eyes closed at 1 closes the lids exactly); [0, 1] for
//    upper lip raiser, jaw drop, eyes closed, lid tightener, nose wrinkler and lip presser.
//  - FAPs, in units of 1024 FAPU, so that the moved vertices stay within their feature:
//    lips (4-13, 16, 17, 51-60) +-0.2 MNS and mouth corners (6, 7, 53, 54) +-0.08 MW, both
//    0.039, under the upper lip's thickness (v7 - v87 = 0.044), so a lip contour does not pass
//    the next one and an inner corner stays inside the outer (the inner lips touch at
//    neutral, so one that moves towards the other goes through it); depress_chin +-0.3 MNS (the
//    chin boss stays below the lower lip); jaw thrust/shift +-0.5 MNS; eyebrows +-0.25 ENS
//    (0.106, like AUV3 and AUV5); brow squeeze and cheek puff +-0.15 ES (the inner brow keeps
//    its side); nose +-0.15 ENS; eyeball yaw +-1, pitch/thrust +-0.5 and pupils +-0.25 IRISD
//    (the iris stays between the eye corners). Natural stops: open_jaw [0, 1] (0.196, like
//    AUV11), eyelids [-0.5, 1] (1 closes the eye: IRISD is the lid opening), cheek lifts
//    [0, 0.25].
//  - Shape units: [-1, 1].
//
// Frame: CANDIDE-3 is stored in the canonical frame (+Y up, the nose tip, vertex 5, has the
// largest z, +X is the subject's left), so no transform is applied.
//
// Errors: a truncated or malformed file (missing section, wrong count, non-number, vertex
// index out of range, duplicate name) throws fm::Error naming the file and the 1-based line.

#include <filesystem>
#include <string>

#include "facemap/core/face_model.hpp"
#include "facemap/core/progress.hpp"

namespace fm::io {

// The MPEG-4 face animation parameter units of a CANDIDE-3 neutral mesh, in model units
// (the whole feature distance, i.e. 1024 FAPU).
struct CandideFapu {
    double eyeSeparation = 0.0;        // ES
    double irisDiameter = 0.0;         // IRISD
    double eyeNoseSeparation = 0.0;    // ENS
    double mouthNoseSeparation = 0.0;  // MNS
    double mouthWidth = 0.0;           // MW
};

// Throws fm::Error naming `origin` if the mesh lacks CANDIDE-3's measuring vertices or a
// distance is not positive.
[[nodiscard]] CandideFapu measureCandideFapu(const Positions& neutral, const std::string& origin);

// Reads a .wfm file. The model's name is the file's stem, its title the first comment line.
// Throws fm::Cancelled if `progress` asks to stop.
[[nodiscard]] FaceModel readWfm(const std::filesystem::path& path,
                                const ProgressCallback& progress = {});

// Same from text in memory; `origin` names it in errors and becomes FaceModel::sourcePath.
[[nodiscard]] FaceModel parseWfm(const std::string& text, const std::string& origin,
                                 const ProgressCallback& progress = {});

}  // namespace fm::io
