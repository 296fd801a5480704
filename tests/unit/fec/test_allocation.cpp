// RegionProblem::fitness allocates nothing once its Workspace has grown (the PSO calls it
// millions of times from several threads). Global operator new is counted in this program.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "facemap/fec/region_problem.hpp"
#include "synthetic_faces.hpp"

namespace {
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
    allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(size == 0 ? 1 : size)) {
        return p;
    }
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
    std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
    std::free(p);
}

namespace {

TEST(FitnessAllocation, NoneOnceTheWorkspaceHasGrown) {
    const auto grid = fm::test::gridFace();
    const fm::Region all = fm::test::makeRegion("mouth", {0, 1, 2, 3, 4, 5, 6, 7, 8});
    fm::Positions neutral(5, 3);
    neutral << 0, 0, 0, 1, 0.2, 0, 2, 0.1, 0, 0.5, 1, 0, 1.5, 1.2, 0;
    using V = Eigen::Vector3d;
    const auto other =
        fm::test::makeExpressionSet("other", neutral,
                                    {{"a", {{0, V(0, 0.3, 0)}, {1, V(0.1, 0.2, 0)}}},
                                     {"b", {{2, V(0.4, 0, 0)}, {3, V(0, -0.3, 0)}}},
                                     {"c", {{4, V(-0.2, 0.2, 0)}, {1, V(0, -0.1, 0)}}}});
    const fm::Region some = fm::test::makeRegion("mouth", {0, 1, 2, 3, 4});
    const fm::fec::RegionProblem problem(grid, all, other, some);
    std::vector<std::array<double, 32>> positions;
    for (double radius : {0.0, 0.3, 1.0, 2.5}) {
        fm::fec::MappingParameters p = fm::fec::MappingParameters::manualDefaults();
        p.forward.staticRadius = radius;
        p.backward.dynamicRadius = radius / 2;
        p.backward.weights[3] = -0.5;
        positions.push_back(p.position());
    }
    fm::fec::Workspace scratch;
    double warm = 0.0;
    for (const auto& p : positions) {  // grow to the largest shapes
        warm += problem.fitness(p, scratch);
    }
    const long before = allocations.load();
    EXPECT_GT(before, 0);  // the counting works: building the problem and growing allocated
    double again = 0.0;
    for (int repeat = 0; repeat < 3; ++repeat) {
        for (const auto& p : positions) {
            again += problem.fitness(p, scratch);
        }
    }
    EXPECT_EQ(allocations.load() - before, 0);
    EXPECT_EQ(again, 3 * warm);
}

}  // namespace
