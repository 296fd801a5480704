// `facemap render` as a user runs it: the real binary, the shipped candide3 face, no display.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include "facemap/io/documents.hpp"
#include "facemap/render/image.hpp"
#include "facemap_cli.hpp"

namespace {

namespace fs = std::filesystem;
using fm::render::Colour;

using fm::test::CommandResult;

// Without a display: the renderer must work offscreen.
CommandResult facemap(const std::string& arguments) {
    return fm::test::runFacemap(arguments, "env -u DISPLAY -u WAYLAND_DISPLAY");
}

class CliRender : public ::testing::Test {
  protected:
    void SetUp() override {
        dir = fs::temp_directory_path() / ("facemap_cli_render_" + std::to_string(getpid()));
        fs::create_directories(dir);
    }
    void TearDown() override { fs::remove_all(dir); }
    fs::path dir;
};

// Where each exact colour occurs: count and mean position.
struct Spot {
    int count = 0;
    double x = 0.0;
    double y = 0.0;
};
std::map<Colour, Spot> colourSpots(const fm::render::Image& image) {
    std::map<Colour, Spot> spots;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            Spot& spot = spots[image.pixel(x, y)];
            ++spot.count;
            spot.x += x;
            spot.y += y;
        }
    }
    for (auto& [colour, spot] : spots) {
        spot.x /= spot.count;
        spot.y /= spot.count;
    }
    return spots;
}

TEST_F(CliRender, Candide3RegionsAppearWhereTheFaceHasThem) {
    const fs::path png = dir / "candide3.png";
    const CommandResult run = facemap("render candide3 --flat --size 400x480 -o " + png.string());
    ASSERT_EQ(run.exit, 0) << run.output;
    EXPECT_NE(run.output.find("6 regions"), std::string::npos) << run.output;
    const fm::render::Image image = fm::render::readPng(png);
    ASSERT_EQ(image.width, 400);
    ASSERT_EQ(image.height, 480);
    const Colour background{38, 41, 48};
    EXPECT_EQ(image.pixel(0, 0), background);
    EXPECT_EQ(image.pixel(399, 479), background);

    // Flat shading keeps labelled colours exact at and around labelled vertices.
    const fm::RegionSet regions =
        fm::io::loadRegions(fs::path(FACEMAP_RESOURCES) / "faces/candide3/candide3.regions.json");
    const std::map<Colour, Spot> spots = colourSpots(image);
    std::map<std::string, Spot> region;
    for (const fm::Region& r : regions.regions) {
        const auto found = spots.find(r.colour);
        ASSERT_NE(found, spots.end()) << r.name << " does not appear";
        EXPECT_GT(found->second.count, 20) << r.name;
        region[r.name] = found->second;
    }
    // Front view: the subject's left (+X) is the viewer's right; up is up.
    EXPECT_GT(region["left_eye"].x, 200);
    EXPECT_LT(region["right_eye"].x, 200);
    EXPECT_GT(region["left_eyebrow"].x, 200);
    EXPECT_LT(region["right_eyebrow"].x, 200);
    EXPECT_LT(region["left_eyebrow"].y, region["left_eye"].y);
    EXPECT_LT(region["left_eye"].y, region["mouth"].y);
    EXPECT_LT(region["mouth"].y, region["jaw"].y);
    EXPECT_NEAR(region["mouth"].x, 200, 10);
}

TEST_F(CliRender, ParametersDeformTheFace) {
    const fs::path neutral = dir / "neutral.png";
    const fs::path open = dir / "open.png";
    ASSERT_EQ(facemap("render candide3 --flat --size 200x240 -o " + neutral.string()).exit, 0);
    const CommandResult run = facemap(
        "render candide3 --flat --size 200x240 --param AUV11_jaw_drop=1 -o " + open.string());
    ASSERT_EQ(run.exit, 0) << run.output;
    // Dropping the jaw moves the jaw region down the image.
    const Colour jaw{0, 160, 0};
    const auto before = colourSpots(fm::render::readPng(neutral)).at(jaw);
    const auto after = colourSpots(fm::render::readPng(open)).at(jaw);
    EXPECT_GT(after.y, before.y + 2) << "jaw at " << before.y << " then " << after.y;
}

TEST_F(CliRender, BadParametersAreUsageErrorsThatNameThem) {
    const std::string out = " -o " + (dir / "x.png").string();
    CommandResult run = facemap("render candide3 --param NoSuchUnit=1" + out);
    EXPECT_EQ(run.exit, 2);
    EXPECT_NE(run.output.find("NoSuchUnit"), std::string::npos) << run.output;
    run = facemap("render candide3 --param AUV11_jaw_drop=wide" + out);
    EXPECT_EQ(run.exit, 2);
    EXPECT_NE(run.output.find("AUV11_jaw_drop"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("not a number"), std::string::npos) << run.output;
    run = facemap("render candide3 --param AUV11_jaw_drop=1000" + out);
    EXPECT_EQ(run.exit, 2);
    EXPECT_NE(run.output.find("outside its range"), std::string::npos) << run.output;
    run = facemap("render candide3 --size 10x" + out);
    EXPECT_EQ(run.exit, 2);
    EXPECT_NE(run.output.find("--size"), std::string::npos) << run.output;
    EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST_F(CliRender, MissingInputsFailWithTheirNames) {
    const std::string out = " -o " + (dir / "x.png").string();
    CommandResult run = facemap("render " + (dir / "nothing.wfm").string() + out);
    EXPECT_EQ(run.exit, 1);
    EXPECT_NE(run.output.find("nothing.wfm"), std::string::npos) << run.output;
    run = facemap("render candide3 --regions " + (dir / "none.json").string() + out);
    EXPECT_EQ(run.exit, 1);
    EXPECT_NE(run.output.find("none.json"), std::string::npos) << run.output;
    run = facemap("render candide3 -o " + (dir / "no/such/dir.png").string());
    EXPECT_EQ(run.exit, 1);
}

}  // namespace
