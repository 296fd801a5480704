#include "openmesh_obj.hpp"

// OpenMesh's property containers trip GCC 12's -Wmaybe-uninitialized when inlined under the
// sanitizers (a false positive on a value-initialised VectorT). The pragma spans the file
// because templates are instantiated at its end; only OpenMesh code lives here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

namespace fm::io::detail {

namespace {

struct DoubleTraits : public OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
};
using PolygonMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;

// OpenMesh reports through its own streams; FaceMap reports what matters itself.
class QuietOpenMesh {
  public:
    QuietOpenMesh() : errors_(omerr().is_enabled()), log_(omlog().is_enabled()) {
        omerr().disable();
        omlog().disable();
    }
    ~QuietOpenMesh() {
        if (errors_) {
            omerr().enable();
        }
        if (log_) {
            omlog().enable();
        }
    }
    QuietOpenMesh(const QuietOpenMesh&) = delete;
    QuietOpenMesh& operator=(const QuietOpenMesh&) = delete;

  private:
    bool errors_;
    bool log_;
};

}  // namespace

bool readObjWithOpenMesh(const std::string& path, OpenMeshObj& out) {
    PolygonMesh mesh;
    {
        const QuietOpenMesh quiet;
        OpenMesh::IO::Options options;
        if (!OpenMesh::IO::read_mesh(mesh, path, options)) {
            return false;
        }
    }
    out.vertices.clear();
    out.faces.clear();
    for (const auto vertex : mesh.vertices()) {
        const OpenMesh::Vec3d& p = mesh.point(vertex);
        out.vertices.emplace_back(p[0], p[1], p[2]);
    }
    for (const auto face : mesh.faces()) {
        std::vector<int> corners;
        for (const auto vertex : mesh.fv_range(face)) {
            corners.push_back(vertex.idx());
        }
        out.faces.push_back(std::move(corners));
    }
    return true;
}

}  // namespace fm::io::detail

#pragma GCC diagnostic pop
