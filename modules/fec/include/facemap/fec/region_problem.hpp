#pragma once
// One region of one pair of faces, ready to be mapped many times (ALGORITHM.md §1-§6).
//
// Construction does everything that does not depend on the 16 + 16 controlled parameters:
// noise thresholds, active vertices, expression lists, normalised neutral positions, the 17
// memberships of every active vertex in every listed expression, their unions s_i, the
// per-vertex maxima and the 3D reconstruction errors of fit_map, for both directions.
// A mapping run then only weights, clusters, builds W, multiplies and selects.
//
// Thread safety: a RegionProblem is immutable; fitness() and evaluate() are const and may be
// called from any number of threads at once, each thread with its own Workspace.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "facemap/core/expression.hpp"
#include "facemap/core/region.hpp"
#include "facemap/fec/mapping_options.hpp"
#include "facemap/fec/subclust.hpp"

namespace fm::fec {

namespace detail {
struct ProblemData;
struct WorkspaceBuffers;
}  // namespace detail

// Scratch memory of one thread's mapping runs. Grows on first use, then a run allocates
// nothing. One Workspace may serve several problems (it grows to the largest).
class Workspace {
  public:
    Workspace();
    ~Workspace();
    Workspace(Workspace&&) noexcept;
    Workspace& operator=(Workspace&&) noexcept;
    Workspace(const Workspace&) = delete;
    Workspace& operator=(const Workspace&) = delete;

  private:
    friend class RegionProblem;
    std::unique_ptr<detail::WorkspaceBuffers> buffers_;
};

// Every part of the fitness of one reflexive mapping (§6).
struct FitnessParts {
    double fitness = 0.0;  // fit_map + fit_restored + 2 fit_lost, lower is better
    double fitMap = 0.0;
    double fitRestored = 0.0;
    double fitLost = 0.0;
    double fitLostLowerBound = 0.0;  // (M1 - N_eb) / M1 when the source has more expressions
    int m1 = 0;                      // source expressions of the region (every one attempted)
    int m2 = 0;                      // distinct targets of the successful forward mappings
    int nRestored = 0;               // g(f(ea)) == ea
    int nEb = 0;                     // target expressions of the region
    int failedForward = 0;
    int failedBackward = 0;        // over every target expression of the region
    double vertexErrorMean = 0.0;  // mean of the per-vertex errors (= fit_map up to round-off)
    double vertexErrorStd = 0.0;   // sample standard deviation (n - 1); 0 for one vertex
};

// The intermediate results of one direction, for review (--explain).
struct DirectionExplanation {
    RowMatrix sourceDescriptors;  // s_i of the direction's source, Sa x 17
    RowMatrix targetDescriptors;  // s_i of the direction's target, Sb x 17
    bool clusteredTarget = true;  // whose weighted descriptors v_i were clustered
    std::vector<int> centreRows;  // rows (active-vertex index) of that face
    RowMatrix centres;            // C x 17, the weighted descriptors of the centres
    RowMatrix sourceWeights;      // W_a, Sa x C
    RowMatrix targetWeights;      // W_b, Sb x C
    // Per source expression of the direction (in list order):
    struct Selection {
        RowMatrix errorPoints;          // EPTS, N_eb x 2: (A, M) / C
        Eigen::VectorXd addedMovement;  // A_added per row (not divided by C)
        // angle: a row fails if A_added > bound (theta_A * max(mass_a, mass_b));
        // neutral: a row fails if A + M >= bound (sum |WDYNa| / C, the same for every row).
        Eigen::VectorXd rejectionBound;
        std::vector<int> centreRows;  // EPTS rows that are dynamic cluster centres
        std::vector<int> cluster;     // centre index of each row (-1: no row passed)
        std::vector<bool> passed;     // the rejection criterion per row
        int chosenRow = -1;           // -1: the mapping failed
    };
    std::vector<Selection> selections;
};

// One direction's table: the k-th expression of the direction's source list maps to the
// `target[k]`-th expression of the target list, or -1 when the mapping failed. Use
// RegionProblem::sourceExpressions()/targetExpressions() to turn list positions into
// expression-set indices.
struct DirectionTable {
    std::vector<int> target;
    int failed = 0;
};

struct RegionEvaluation {
    FitnessParts parts;
    DirectionTable forward;           // source list -> target list
    DirectionTable backward;          // target list -> source list
    std::vector<int> reconstructed;   // per source list entry: g(f(ea)) in the source list, or -1
    std::vector<double> vertexError;  // per source active vertex (RegionProblem order)
    std::optional<DirectionExplanation> forwardExplanation;
    std::optional<DirectionExplanation> backwardExplanation;
};

// What a face contributes to one region, computed once.
struct FaceRegionSummary {
    std::string faceName;
    std::string regionName;
    int labelledVertices = 0;
    std::vector<int> activeVertices;  // face vertex ids, in the problem's canonical order
    std::vector<int> expressions;     // expression-set indices of the region's list, set order
    std::vector<std::string> expressionLabels;  // "AUV10@0.5", per list entry
    double noiseThreshold = 0.0;                // tau
};

enum class Side { Source, Target };

class RegionProblem {
  public:
    // Throws fm::Error with a clear message for an empty region, a vertex id outside the
    // face, expression sets whose vertex counts disagree with their neutral, a region without
    // an active vertex or without expressions, or bad options.
    RegionProblem(const ExpressionSet& source, const Region& sourceRegion,
                  const ExpressionSet& target, const Region& targetRegion,
                  MappingOptions options = {});
    ~RegionProblem();
    RegionProblem(const RegionProblem&);
    RegionProblem& operator=(const RegionProblem&);
    RegionProblem(RegionProblem&&) noexcept;
    RegionProblem& operator=(RegionProblem&&) noexcept;

    // The PSO's hot path: the fitness of `position` (32 values, §7 layout). Allocates
    // nothing once `scratch` has grown. Throws fm::Error for a wrong size or a non-finite
    // value.
    [[nodiscard]] double fitness(std::span<const double> position, Workspace& scratch) const;

    // Everything about one run: both tables, every fitness part, per-vertex errors, and with
    // `explain` the intermediate matrices of both directions. evaluate(p).parts.fitness ==
    // fitness(p) exactly.
    [[nodiscard]] RegionEvaluation evaluate(std::span<const double> position,
                                            bool explain = false) const;
    [[nodiscard]] RegionEvaluation evaluate(std::span<const double> position, Workspace& scratch,
                                            bool explain = false) const;

    [[nodiscard]] const std::string& regionName() const;
    [[nodiscard]] RejectionCriterion criterion() const;
    [[nodiscard]] const MappingOptions& options() const;
    [[nodiscard]] const FaceRegionSummary& source() const;
    [[nodiscard]] const FaceRegionSummary& target() const;
    // Parameter vectors of the listed expressions (for combining regions).
    [[nodiscard]] const std::vector<std::string>& sourceParameterNames() const;
    [[nodiscard]] const std::vector<std::string>& targetParameterNames() const;
    [[nodiscard]] const Eigen::VectorXd& sourceParameters(int listEntry) const;
    [[nodiscard]] const Eigen::VectorXd& targetParameters(int listEntry) const;

    // Groups of list entries (ascending, groups of two or more) that no parameters can tell
    // apart: their 11 movement memberships agree at every active vertex, up to exchanges
    // between vertices whose descriptors s_i are identical (those always share a row of W).
    // A face mapped onto itself loses all but the first of each group.
    [[nodiscard]] std::vector<std::vector<int>> indistinguishableExpressions(Side side) const;

  private:
    std::shared_ptr<const detail::ProblemData> data_;
};

}  // namespace fm::fec
