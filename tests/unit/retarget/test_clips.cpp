// Clips: CSV (our layout and Live Link Face's), glTF morph-weight animations, errors.

#include <gtest/gtest.h>

#include <filesystem>

#include "facemap/core/error.hpp"
#include "facemap/io/files.hpp"
#include "facemap/retarget/clip.hpp"

namespace {

using fm::retarget::Clip;

std::filesystem::path scratch(const std::string& name) {
    const auto dir = std::filesystem::path(FACEMAP_BINARY_DIR) / "test-scratch" / "retarget";
    std::filesystem::create_directories(dir);
    return dir / name;
}

// The fm::Error of parsing `text`, or fails the test.
fm::Error errorOf(const std::string& text) {
    try {
        (void)fm::retarget::parseClipCsv(text, "clip.csv");
    } catch (const fm::Error& e) {
        return e;
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return fm::Error("none");
}

TEST(ClipCsv, RoundTripIsExact) {
    Clip clip;
    clip.channels = {"AUV11_jaw_drop", "AUV0_upper_lip_raiser"};
    clip.times = {0.0, 1.0 / 3.0, 0.7, 1.25};
    clip.values.resize(4, 2);
    clip.values << 0.0, 0.1, 1.0 / 7.0, -0.0, 0.9999999999999999, 1e-300, 0.5, 2.0 / 3.0;
    const auto path = scratch("roundtrip.csv");
    fm::retarget::writeClipCsv(path, clip);
    const Clip back = fm::retarget::readClipCsv(path);
    EXPECT_EQ(back.channels, clip.channels);
    EXPECT_EQ(back.times, clip.times);
    EXPECT_EQ(back.values, clip.values);
    EXPECT_EQ(fm::io::readFile(path).substr(0, 37), "time,AUV11_jaw_drop,AUV0_upper_lip_ra");
}

TEST(ClipCsv, ReadsLiveLinkFaceLayoutWithTimecodes) {
    // Live Link Face: Timecode HH:MM:SS:FF.fff, BlendShapeCount, then the ARKit curves.
    const std::string text =
        "Timecode,BlendShapeCount,EyeBlinkLeft,JawOpen\r\n"
        "17:53:24:29.500,61,0.25,0.0\r\n"
        "17:53:24:30.500,61,0.5,0.125\r\n"
        "\r\n"
        "17:53:25:01.000,61,0.75,0.25\r\n";
    const Clip clip = fm::retarget::parseClipCsv(text, "live.csv");  // 60 fps by default
    EXPECT_EQ(clip.channels, (std::vector<std::string>{"EyeBlinkLeft", "JawOpen"}));
    ASSERT_EQ(clip.frameCount(), 3);
    EXPECT_EQ(clip.times[0], 0.0);
    EXPECT_NEAR(clip.times[1], 1.0 / 60.0, 1e-9);
    // 17:53:25:01.0 - 17:53:24:29.5 = 1 s + 1/60 - 29.5/60 = 31.5 / 60.
    EXPECT_NEAR(clip.times[2], 31.5 / 60.0, 1e-9);
    EXPECT_EQ(clip.values(2, 1), 0.25);
    // Channel names match parameters ignoring case; a missing one stays at its neutral.
    std::vector<std::string> unmatched;
    const Eigen::MatrixXd m = fm::retarget::channelsFor(
        clip, {"jawOpen", "mouthClose", "eyeBlinkLeft"}, Eigen::Vector3d(0, 0.5, 0), &unmatched);
    EXPECT_TRUE(unmatched.empty());
    EXPECT_EQ(m(1, 0), 0.125);
    EXPECT_EQ(m(1, 1), 0.5);
    EXPECT_EQ(m(2, 2), 0.75);
    // At 30 fps the frames are twice as far apart.
    fm::retarget::CsvClipOptions thirty;
    thirty.framesPerSecond = 30.0;
    EXPECT_NEAR(fm::retarget::parseClipCsv(text, "live.csv", thirty).times[1], 1.0 / 30.0, 1e-9);
}

TEST(ClipCsv, BadClipsNameFileLineAndColumn) {
    fm::Error e = errorOf("time,a,b\n0,1,2\n0.1,1,x\n");
    EXPECT_EQ(e.where().file, "clip.csv");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_NE(e.message().find("column 3 ('b')"), std::string::npos) << e.what();
    e = errorOf("time,a\n0,1\n0.5,1,3\n");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_NE(e.message().find("expected 2 fields"), std::string::npos) << e.what();
    e = errorOf("time,a\n0,1\n\n0,2\n");  // not after the previous frame
    EXPECT_EQ(e.where().line, 4);
    EXPECT_NE(e.message().find("column 1 ('time')"), std::string::npos) << e.what();
    e = errorOf("Timecode,a\n10:00:00:01,1\n10:00:61:01,1\n");
    EXPECT_EQ(e.where().line, 3);
    e = errorOf("time,a,A\n0,1,2\n");
    EXPECT_EQ(e.where().line, 1);
    EXPECT_NE(e.message().find("repeats"), std::string::npos) << e.what();
    e = errorOf("");
    EXPECT_EQ(e.where().line, 1);
    e = errorOf("time,a\n");
    EXPECT_NE(e.message().find("no frame"), std::string::npos) << e.what();
    e = errorOf("time,a\n0,inf\n");
    EXPECT_EQ(e.where().line, 2);
    e = errorOf("time,a\n0,\"1\n");
    EXPECT_EQ(e.where().line, 2);
    EXPECT_THROW((void)fm::retarget::readClipCsv(scratch("does-not-exist.csv")), fm::Error);
}

}  // namespace
