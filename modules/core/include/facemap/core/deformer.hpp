#pragma once
// Deformers turn parameter values into vertex displacements (thesis Appendix 1:
// AbstractDeformer and its LinearShape, LinearMuscle and JawMuscle subclasses).
// Each deformer reads some of the face's parameters and adds its displacement,
// computed on the neutral mesh, so deformers are independent of their order.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "facemap/core/mesh.hpp"

namespace fm {

class Deformer {
public:
    virtual ~Deformer() = default;
    [[nodiscard]] virtual std::string kind() const = 0;
    // Indices into the face's parameter list that this deformer reads.
    [[nodiscard]] virtual std::vector<int> parameters() const = 0;
    // Adds the displacement for parameter values `values` (the whole face's vector)
    // to `displacement` (same shape as `neutral`).
    virtual void accumulate(const Positions& neutral, const Eigen::VectorXd& values,
                            Positions& displacement) const = 0;
};

struct VertexOffset {
    int vertex = 0;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
};

// Blendshape / CANDIDE unit: displacement = value * offset for each listed vertex.
class LinearShapeDeformer final : public Deformer {
public:
    LinearShapeDeformer(int parameter, std::vector<VertexOffset> offsets);
    [[nodiscard]] std::string kind() const override { return "linear-shape"; }
    [[nodiscard]] std::vector<int> parameters() const override { return {parameter_}; }
    void accumulate(const Positions& neutral, const Eigen::VectorXd& values,
                    Positions& displacement) const override;
    [[nodiscard]] const std::vector<VertexOffset>& offsets() const { return offsets_; }
    [[nodiscard]] int parameter() const { return parameter_; }

private:
    int parameter_;
    std::vector<VertexOffset> offsets_;
};

// Waters' linear muscle (SIGGRAPH 1987; Parke & Waters, Computer Facial Animation).
// The muscle runs from its skin insertion to its bone attachment; vertices inside the
// cone of half-angle `zoneAngleDegrees` around the axis at the attachment, and closer than
// `fallEnd` to the attachment, are pulled towards the attachment.
struct WatersMuscleShape {
    std::string name;
    Eigen::Vector3d insertion = Eigen::Vector3d::Zero();   // first point in muscle.dat
    Eigen::Vector3d attachment = Eigen::Vector3d::Zero();  // second point: where the pull goes
    double fallStart = 0.0;
    double fallEnd = 0.0;
    double zoneAngleDegrees = 0.0;
    double clamp = 1.0;  // kept from the file; unused by Waters' own program
};

enum class WatersVariant {
    // Waters' SimpleFace program, for which the data were tuned: the pull grows with the
    // distance from the attachment and fades to 0 at the zone's edge (default).
    SimpleFace,
    // The 1987 formula as published: radial fall-off rising to 1 at fallStart and back to 0
    // at fallEnd, times the cosine of the angle to the axis.
    Published1987,
};

class WatersMuscleDeformer final : public Deformer {
public:
    WatersMuscleDeformer(int parameter, WatersMuscleShape shape,
                         WatersVariant variant = WatersVariant::SimpleFace);
    [[nodiscard]] std::string kind() const override { return "waters-linear-muscle"; }
    [[nodiscard]] std::vector<int> parameters() const override { return {parameter_}; }
    void accumulate(const Positions& neutral, const Eigen::VectorXd& values,
                    Positions& displacement) const override;
    // Displacement of one point at contraction `value` (exposed for hand-computed tests).
    [[nodiscard]] Eigen::Vector3d displacementOf(const Eigen::Vector3d& point,
                                                 double value) const;
    [[nodiscard]] const WatersMuscleShape& shape() const { return shape_; }
    [[nodiscard]] WatersVariant variant() const { return variant_; }

private:
    int parameter_;
    WatersMuscleShape shape_;
    WatersVariant variant_;
};

// Rigid rotation about an axis, blended per vertex by a weight in [0, 1].
// value 1 rotates a weight-1 vertex by `maxAngleRadians` (positive opens a jaw).
class JawRotationDeformer final : public Deformer {
public:
    JawRotationDeformer(int parameter, Eigen::Vector3d pivot, Eigen::Vector3d axis,
                        double maxAngleRadians, std::vector<double> weights);
    [[nodiscard]] std::string kind() const override { return "jaw-rotation"; }
    [[nodiscard]] std::vector<int> parameters() const override { return {parameter_}; }
    void accumulate(const Positions& neutral, const Eigen::VectorXd& values,
                    Positions& displacement) const override;
    [[nodiscard]] const std::vector<double>& weights() const { return weights_; }

private:
    int parameter_;
    Eigen::Vector3d pivot_;
    Eigen::Vector3d axis_;
    double maxAngle_;
    std::vector<double> weights_;
};

}  // namespace fm
