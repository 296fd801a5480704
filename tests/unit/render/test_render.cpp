#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "facemap/core/error.hpp"
#include "facemap/render/colour.hpp"
#include "facemap/render/face_scene.hpp"
#include "facemap/render/image.hpp"
#include "facemap/render/offscreen.hpp"
#include "facemap/render/orientation.hpp"
#include "grid_mesh.hpp"

namespace {

using fm::render::Colour;

using fm::test::gridMesh;

// Interior edges whose two triangles walk them in the same direction.
int inconsistentEdges(const std::vector<fm::Triangle>& triangles) {
    std::map<std::pair<int, int>, int> directed;
    for (const fm::Triangle& t : triangles) {
        for (int c = 0; c < 3; ++c) {
            ++directed[{t[c], t[(c + 1) % 3]}];
        }
    }
    int bad = 0;
    for (const auto& [edge, uses] : directed) {
        bad += uses > 1 ? 1 : 0;
    }
    return bad;
}

int vertexId(int n, int i, int j) {
    return j * (n + 1) + i;
}

int colourDistance(Colour a, Colour b) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
        worst = std::max(worst, std::abs(int(a[c]) - int(b[c])));
    }
    return worst;
}

fm::render::SurfaceStyle unlit() {
    fm::render::SurfaceStyle style;
    style.lit = false;
    return style;
}

constexpr Colour kMeshColour{200, 100, 50};
constexpr Colour kBackground{10, 20, 30};

TEST(Orientation, LeavesAConsistentMeshAlone) {
    const fm::Mesh grid = gridMesh(4);
    const fm::render::OrientedTriangles oriented =
        fm::render::orientTriangles(grid.vertices, grid.triangles);
    EXPECT_EQ(oriented.flipped, 0);
    EXPECT_EQ(oriented.components, 1);
    EXPECT_EQ(oriented.conflicts, 0);
    EXPECT_EQ(oriented.triangles, grid.triangles);
}

TEST(Orientation, FlipsTheMinorityOfMixedWindings) {
    const fm::Mesh grid = gridMesh(4, true);  // 8 of 32 triangles wound the other way
    const fm::render::OrientedTriangles oriented =
        fm::render::orientTriangles(grid.vertices, grid.triangles);
    EXPECT_EQ(oriented.flipped, 8);
    EXPECT_EQ(oriented.conflicts, 0);
    const fm::Positions normals = fm::render::vertexNormals(grid.vertices, oriented.triangles);
    for (Eigen::Index i = 0; i < normals.rows(); ++i) {
        EXPECT_NEAR(normals(i, 2), 1.0, 1e-12) << "vertex " << i;
    }
    EXPECT_GT(inconsistentEdges(grid.triangles), 0);
    EXPECT_EQ(inconsistentEdges(oriented.triangles), 0);
}

TEST(Orientation, OrientsSeparatePatchesIndependentlyAndCountsNonManifoldEdges) {
    // Two disjoint triangles, and a fan of three triangles on one edge (0-1).
    const std::vector<fm::Triangle> triangles{{0, 1, 2}, {0, 1, 3}, {1, 0, 4}, {5, 6, 7}};
    fm::Positions positions(8, 3);
    positions << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 5, 0, 0, 6, 0, 0, 5, 1, 0;
    const fm::render::OrientedTriangles oriented =
        fm::render::orientTriangles(positions, triangles);
    EXPECT_EQ(oriented.nonManifoldEdges, 1);
    EXPECT_EQ(oriented.components, 4);  // the fan's edge is not crossed
    // Each flat triangle on its own faces +Z: {0,1,2} and {5,6,7} already do, {1,0,4} does
    // ((0,-1,0) is below the edge, wound 1->0->4 it is counter-clockwise from +Z), {0,1,3}
    // stands in the y = 0 plane: flat for z, left as it is.
    EXPECT_EQ(oriented.flipped, 0);
}

TEST(Orientation, TurnsEachPatchOutwards) {
    // An octahedron wound inwards everywhere, and a flat square seen from behind.
    fm::Positions positions(10, 3);
    positions << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1,  //
        5, 0, 0, 6, 0, 0, 6, 1, 0, 5, 1, 0;
    std::vector<fm::Triangle> triangles;
    for (int top : {4, 5}) {
        for (auto [a, b] : {std::pair{0, 2}, {2, 1}, {1, 3}, {3, 0}}) {
            // Outwards on the top half is (a, b, top); (b, a, top) is inwards. The bottom half
            // gets the mirrored order, inwards too.
            triangles.push_back(top == 4 ? fm::Triangle{b, a, top} : fm::Triangle{a, b, top});
        }
    }
    triangles.push_back({6, 8, 7});  // clockwise from +Z
    triangles.push_back({6, 9, 8});
    const fm::render::OrientedTriangles oriented =
        fm::render::orientTriangles(positions, triangles);
    EXPECT_EQ(oriented.components, 2);
    EXPECT_EQ(oriented.flipped, 10);
    EXPECT_EQ(inconsistentEdges(oriented.triangles), 0);
    const fm::Positions normals = fm::render::vertexNormals(positions, oriented.triangles);
    for (int v = 0; v < 6; ++v) {
        EXPECT_GT(normals.row(v).dot(positions.row(v)), 0.99) << "vertex " << v;
    }
    for (int v = 6; v < 10; ++v) {
        EXPECT_NEAR(normals(v, 2), 1.0, 1e-12) << "vertex " << v;
    }
}

TEST(Orientation, UnusedVerticesGetAFrontFacingNormal) {
    fm::Mesh grid = gridMesh(1);
    grid.vertices.conservativeResize(5, 3);
    grid.vertices.row(4) << 3.0, 3.0, 3.0;
    const fm::Positions normals = fm::render::vertexNormals(grid.vertices, grid.triangles);
    EXPECT_EQ(normals.row(4), Eigen::RowVector3d(0, 0, 1));
}

TEST(Colours, RegionsColourTheirVerticesAndSkinTheRest) {
    fm::RegionSet regions;
    regions.vertexCount = 5;
    regions.regions.push_back({"mouth", {139, 0, 0}, {1, 2}});
    regions.regions.push_back({"jaw", {0, 160, 0}, {2, 4}});
    const std::vector<Colour> colours = fm::render::regionVertexColours(5, regions, {1, 2, 3});
    EXPECT_EQ(colours[0], (Colour{1, 2, 3}));
    EXPECT_EQ(colours[1], (Colour{139, 0, 0}));
    EXPECT_EQ(colours[2], (Colour{0, 160, 0}));  // the later region wins
    EXPECT_EQ(colours[4], (Colour{0, 160, 0}));
    EXPECT_THROW((void)fm::render::regionVertexColours(6, regions), fm::Error);
    regions.vertexCount = 0;
    regions.regions[0].vertices.push_back(7);
    EXPECT_THROW((void)fm::render::regionVertexColours(5, regions), fm::Error);
}

TEST(Colours, ScalarMapClampsAndHandlesADegenerateRange) {
    EXPECT_EQ(fm::render::scalarColour(0.0, 0.0, 1.0), (Colour{40, 50, 140}));
    EXPECT_EQ(fm::render::scalarColour(1.0, 0.0, 1.0), (Colour{200, 40, 30}));
    EXPECT_EQ(fm::render::scalarColour(7.0, 0.0, 1.0), (Colour{200, 40, 30}));
    EXPECT_EQ(fm::render::scalarColour(0.5, 0.0, 1.0), (Colour{120, 200, 90}));
    EXPECT_EQ(fm::render::scalarColour(0.125, 0.0, 1.0), (Colour{35, 95, 150}));
    EXPECT_EQ(fm::render::scalarColour(5.0, 2.0, 2.0), (Colour{40, 50, 140}));
    Eigen::VectorXd values(2);
    values << 0.0, std::nan("");
    const auto colours = fm::render::scalarVertexColours(values, 0.0, 1.0, {9, 9, 9});
    EXPECT_EQ(colours[1], (Colour{9, 9, 9}));
}

TEST(FaceScene, RefusesMismatchedSizes) {
    fm::render::FaceScene scene;
    const fm::Mesh grid = gridMesh(2);
    scene.setMesh(grid);
    EXPECT_EQ(scene.vertexCount(), 9);
    EXPECT_THROW(scene.setPositions(fm::Positions::Zero(4, 3)), fm::Error);
    EXPECT_THROW(scene.setVertexColours(std::vector<Colour>(3)), fm::Error);
    EXPECT_THROW(scene.setHighlightedVertices({9}), fm::Error);
    fm::Mesh broken = grid;
    broken.triangles.push_back({0, 1, 99});
    EXPECT_THROW(scene.setMesh(broken), fm::Error);
}

class Offscreen : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        // Prove that no X display is involved.
        unsetenv("DISPLAY");
        unsetenv("WAYLAND_DISPLAY");
        renderer = new fm::render::OffscreenRenderer();
    }
    static void TearDownTestSuite() {
        delete renderer;
        renderer = nullptr;
    }
    static fm::render::OffscreenRenderer* renderer;
};
fm::render::OffscreenRenderer* Offscreen::renderer = nullptr;

TEST_F(Offscreen, FrontViewShowsTheMeshColourInTheMiddleAndBackgroundInTheCorners) {
    fm::render::FaceScene scene;
    const fm::Mesh grid = gridMesh(8);
    scene.setMesh(grid);
    scene.setVertexColours(std::vector<Colour>(grid.vertices.rows(), kMeshColour));
    scene.setSurfaceStyle(unlit());
    scene.setBackground(kBackground);
    const fm::render::Image image = renderer->renderFront(scene, 160, 120);
    ASSERT_EQ(image.width, 160);
    ASSERT_EQ(image.height, 120);
    EXPECT_EQ(image.pixel(80, 60), kMeshColour);
    EXPECT_EQ(image.pixel(0, 0), kBackground);
    EXPECT_EQ(image.pixel(159, 0), kBackground);
    EXPECT_EQ(image.pixel(0, 119), kBackground);
    EXPECT_EQ(image.pixel(159, 119), kBackground);
    // A 2 x 2 square fitted to the height with an 8% margin: it spans about 110 of 120 rows.
    int rows = 0;
    for (int y = 0; y < 120; ++y) {
        rows += image.pixel(80, y) == kMeshColour ? 1 : 0;
    }
    EXPECT_NEAR(rows, 120 / 1.08, 3);
    EXPECT_NE(renderer->rendererName().find("EGL"), std::string::npos);
}

TEST_F(Offscreen, RegionColoursLandOnTheirSideOfTheFace) {
    fm::render::FaceScene scene;
    const int n = 8;
    const fm::Mesh grid = gridMesh(n);
    scene.setMesh(grid);
    fm::RegionSet regions;
    regions.vertexCount = grid.vertexCount();
    fm::Region left{"left", {230, 30, 30}, {}};
    fm::Region right{"right", {30, 30, 230}, {}};
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            // Skin on columns 3..5, so the middle two cells are skin from edge to edge.
            if (i <= 2) {
                left.vertices.push_back(vertexId(n, i, j));
            } else if (i >= 6) {
                right.vertices.push_back(vertexId(n, i, j));
            }
        }
    }
    regions.regions = {left, right};
    scene.setRegionColours(regions);
    scene.setSurfaceStyle(unlit());
    scene.setBackground(kBackground);
    const fm::render::Image image = renderer->renderFront(scene, 200, 200);
    // +X is the viewer's right: x < 0 is the left half of the image.
    EXPECT_EQ(image.pixel(45, 100), (Colour{230, 30, 30}));
    EXPECT_EQ(image.pixel(155, 100), (Colour{30, 30, 230}));
    EXPECT_EQ(image.pixel(100, 100), fm::render::kSkinColour);
}

TEST_F(Offscreen, MixedWindingIsLitEvenly) {
    fm::render::FaceScene scene;
    const fm::Mesh grid = gridMesh(8, true);
    scene.setMesh(grid);
    scene.setVertexColours(std::vector<Colour>(grid.vertices.rows(), kMeshColour));
    scene.setBackground(kBackground);
    const fm::render::Image image = renderer->renderFront(scene, 120, 120);
    const Colour centre = image.pixel(60, 60);
    EXPECT_LT(colourDistance(centre, kMeshColour), 60);  // lit, but still the mesh colour
    for (int y = 20; y < 100; y += 7) {
        for (int x = 20; x < 100; x += 7) {
            EXPECT_LE(colourDistance(image.pixel(x, y), centre), 6) << x << ", " << y;
        }
    }
}

TEST_F(Offscreen, PositionsUpdateMovesTheSurface) {
    fm::render::FaceScene scene;
    const fm::Mesh grid = gridMesh(4);
    scene.setMesh(grid);
    scene.setVertexColours(std::vector<Colour>(grid.vertices.rows(), kMeshColour));
    scene.setSurfaceStyle(unlit());
    scene.setBackground(kBackground);
    scene.resetCamera(1.0);
    const fm::render::Image before = renderer->render(scene, 100, 100);
    EXPECT_EQ(before.pixel(20, 50), kMeshColour);
    // Shrink the square to a quarter of its width about the centre; keep the camera.
    fm::Positions shrunk = grid.vertices;
    shrunk.col(0) *= 0.25;
    scene.setPositions(shrunk);
    const fm::render::Image after = renderer->render(scene, 100, 100);
    EXPECT_EQ(after.pixel(20, 50), kBackground);
    EXPECT_EQ(after.pixel(50, 50), kMeshColour);
}

TEST_F(Offscreen, GridPutsEachSceneInItsCellWithACaption) {
    fm::render::FaceScene first;
    fm::render::FaceScene second;
    fm::render::FaceScene third;
    const fm::Mesh grid = gridMesh(4);
    const Colour colours[3] = {{220, 40, 40}, {40, 220, 40}, {40, 40, 220}};
    fm::render::FaceScene* scenes[3] = {&first, &second, &third};
    for (int i = 0; i < 3; ++i) {
        scenes[i]->setMesh(grid);
        scenes[i]->setVertexColours(std::vector<Colour>(grid.vertices.rows(), colours[i]));
        scenes[i]->setSurfaceStyle(unlit());
        scenes[i]->setBackground(kBackground);
    }
    first.setCaption("mouth: source", 14, {255, 255, 255});
    const fm::render::Image image =
        renderer->renderGrid({&first, &second, &third}, 2, 120, 100, {5, 5, 5});
    ASSERT_EQ(image.width, 240);
    ASSERT_EQ(image.height, 200);
    EXPECT_EQ(image.pixel(60, 50), colours[0]);
    EXPECT_EQ(image.pixel(180, 50), colours[1]);
    EXPECT_EQ(image.pixel(60, 150), colours[2]);
    EXPECT_EQ(image.pixel(180, 150), (Colour{5, 5, 5}));  // the empty cell
    EXPECT_EQ(image.pixel(2, 2), kBackground);
    // The caption: near-white text in the top strip of the first cell only.
    int captionPixels = 0;
    int otherCellPixels = 0;
    for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 120; ++x) {
            captionPixels += colourDistance(image.pixel(x, y), {255, 255, 255}) < 40 ? 1 : 0;
            otherCellPixels +=
                colourDistance(image.pixel(120 + x, y), {255, 255, 255}) < 40 ? 1 : 0;
        }
    }
    EXPECT_GT(captionPixels, 20);
    EXPECT_EQ(otherCellPixels, 0);
}

// Rows of column x that have the colour.
int rowsWith(const fm::render::Image& image, int x, Colour colour) {
    int rows = 0;
    for (int y = 0; y < image.height; ++y) {
        rows += image.pixel(x, y) == colour ? 1 : 0;
    }
    return rows;
}

TEST_F(Offscreen, GridFramesEachSceneAloneOrAllAlike) {
    fm::render::FaceScene large;
    fm::render::FaceScene small;
    const fm::Mesh grid = gridMesh(2);
    fm::Positions half = grid.vertices * 0.5;
    large.setMesh(grid);
    small.setMesh(half, grid.triangles);
    for (fm::render::FaceScene* scene : {&large, &small}) {
        scene->setVertexColours(std::vector<Colour>(grid.vertices.rows(), kMeshColour));
        scene->setSurfaceStyle(unlit());
        scene->setBackground(kBackground);
    }
    const fm::render::Image alone = renderer->renderGrid({&large, &small}, 2, 100, 100);
    EXPECT_NEAR(rowsWith(alone, 50, kMeshColour), rowsWith(alone, 150, kMeshColour), 1);
    const fm::render::Image alike =
        renderer->renderGrid({&large, &small}, 2, 100, 100, kBackground, true);
    EXPECT_NEAR(2 * rowsWith(alike, 150, kMeshColour), rowsWith(alike, 50, kMeshColour), 2);
}

TEST_F(Offscreen, RefusesBadSizes) {
    fm::render::FaceScene scene;
    scene.setMesh(gridMesh(1));
    EXPECT_THROW((void)renderer->renderFront(scene, 0, 10), fm::Error);
    EXPECT_THROW((void)renderer->renderGrid({}, 1, 10, 10), fm::Error);
}

TEST(Png, RoundTripsPixelsAndRefusesOtherFiles) {
    const auto dir = std::filesystem::temp_directory_path() / "facemap_test_render_png";
    std::filesystem::create_directories(dir);
    fm::render::Image image(7, 5, {1, 2, 3});
    image.setPixel(6, 0, {250, 0, 0});  // top right
    image.setPixel(0, 4, {0, 0, 250});  // bottom left
    writePng(image, dir / "tiny.png");
    const fm::render::Image back = fm::render::readPng(dir / "tiny.png");
    EXPECT_EQ(back.width, 7);
    EXPECT_EQ(back.height, 5);
    EXPECT_EQ(back.rgb, image.rgb);
    std::ofstream(dir / "not.png") << "hello";
    EXPECT_THROW((void)fm::render::readPng(dir / "not.png"), fm::Error);
    EXPECT_THROW((void)fm::render::readPng(dir / "missing.png"), fm::Error);
    EXPECT_THROW(writePng(image, dir / "no" / "such" / "dir.png"), fm::Error);
    std::filesystem::remove_all(dir);
}

}  // namespace
