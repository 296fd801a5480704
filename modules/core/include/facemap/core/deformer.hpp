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
// The muscle runs from its skin insertion to its bone attachment. Its zone of influence is
// the cone of half-angle `zoneAngleDegrees` around the axis attachment -> insertion, with its
// apex at the attachment, cut off at distance `fallEnd` from the attachment. Vertices in the
// zone are pulled towards the attachment; the two variants differ in how much.
struct WatersMuscleShape {
    std::string name;
    Eigen::Vector3d insertion = Eigen::Vector3d::Zero();   // first point in muscle.dat
    Eigen::Vector3d attachment = Eigen::Vector3d::Zero();  // second point: where the pull goes
    double fallStart = 0.0;
    double fallEnd = 0.0;
    double zoneAngleDegrees = 0.0;
    double clamp = 1.0;  // kept from the file; unused by Waters' own program
};

// Notation for both variants: A attachment, I insertion, L = |I - A| the muscle's length,
// P a vertex, D = |P - A|, theta the angle between P - A and I - A, Omega the zone angle,
// Rs = fallStart, Rf = fallEnd, v the contraction (parameter value).
enum class WatersVariant {
    // Default. The variant Waters' SimpleFace data were tuned for, in FaceMap's own
    // formulation: a muscle fixed at the bone that shortens uniformly moves the skin over it
    // in proportion to the distance from the bone, so the insertion end moves most.
    //   displacement = v * kSimpleFaceShortening * a(theta) * g(D) * (A - P) / D
    //   a(theta) = cos(theta / Omega * pi/2)            (1 on the axis, 0 at the cone's edge)
    //   g(D) = D * sin(D / Rs * pi/2)                   for D < Rs  (released from the bone)
    //        = D                                         for Rs <= D <= L (uniform shortening)
    //        = L * cos((D - L) / (Rf - L) * pi/2)        for L < D < Rf (dragged, fading out)
    //        = 0                                         outside the zone
    // (If the zone ends before the insertion, Rf <= L, the plateau ends at Rs instead of L.)
    // At v = 1 a vertex on the axis at the insertion moves by kSimpleFaceShortening * L, and
    // no vertex moves by more than that fraction of its distance to the bone, so none passes
    // the attachment; the pull fades to 0 at both edges of the zone, so it never jumps.
    // Why the default: Waters' face rendered with each muscle at 1 in both variants. Here the
    // zygomatic major lifts the mouth corner up and out by 0.99 (a half smile), the angular
    // depressor pulls it down by 0.88, the frontalis muscles raise the brow by about 0.68 and
    // the labii nasi raise the upper lip, each largest at the insertion. The published form,
    // with muscle.dat's small fallStart (0.1 .. 0.5), moves the skin next to the bone most
    // (0.79 .. 0.96): the mouth corner moves only 0.24 while the cheek under the cheekbone
    // moves 0.89, the forehead rises instead of the brow, and the corrugator and secondary
    // frontalis pinch the skin into a point at the nasal bridge.
    SimpleFace,
    // The 1987 formula as published: unit pull towards the attachment, times cos(theta),
    // times a radial fall-off rising to 1 at Rs and back to 0 at Rf:
    //   displacement = v * cos(theta) * r(D) * (A - P) / D
    //   r(D) = cos((1 - D / Rs) * pi/2) for D < Rs, cos((D - Rs) / (Rf - Rs) * pi/2) up to Rf.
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
    [[nodiscard]] Eigen::Vector3d displacementOf(const Eigen::Vector3d& point, double value) const;
    [[nodiscard]] const WatersMuscleShape& shape() const { return shape_; }
    [[nodiscard]] WatersVariant variant() const { return variant_; }
    // SimpleFace: the fraction by which full contraction (v = 1) shortens the muscle.
    static constexpr double kSimpleFaceShortening = 0.25;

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
