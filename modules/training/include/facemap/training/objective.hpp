#pragma once
// What a swarm optimises: a function of a position in a box, independent of the mapping
// engine. Implementations are const and thread-safe; scratch memory lives in a workspace
// that each worker thread owns, so evaluating never allocates per call or shares state.

#include <memory>
#include <span>
#include <vector>

namespace fm::training {

struct Interval {
    double lower = 0.0;
    double upper = 0.0;
    [[nodiscard]] double width() const { return upper - lower; }
    friend bool operator==(const Interval&, const Interval&) = default;
};

// Per-thread scratch space of one objective. The result of evaluate() must not depend on
// which workspace it was given or on what that workspace evaluated before.
class ObjectiveWorkspace {
  public:
    virtual ~ObjectiveWorkspace() = default;
};

class Objective {
  public:
    virtual ~Objective() = default;

    [[nodiscard]] virtual int dimensions() const = 0;
    // One interval per dimension: where the constrained PSO keeps its particles.
    [[nodiscard]] virtual std::vector<Interval> bounds() const = 0;
    // Lower is better. A non-finite result counts as +infinity (never a best).
    [[nodiscard]] virtual double evaluate(std::span<const double> position,
                                          ObjectiveWorkspace& workspace) const = 0;
    [[nodiscard]] virtual std::unique_ptr<ObjectiveWorkspace> makeWorkspace() const {
        return std::make_unique<ObjectiveWorkspace>();
    }
};

}  // namespace fm::training
