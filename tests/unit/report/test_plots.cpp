#include <gtest/gtest.h>

#include <QImage>
#include <filesystem>

#include "facemap/core/error.hpp"
#include "facemap/report/plots.hpp"

namespace fm::report {
namespace {

std::filesystem::path scratch(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / "facemap-test-report";
    std::filesystem::create_directories(dir);
    return dir / name;
}

TEST(Histogram, CountsEveryFiniteValueInEqualBins) {
    const Bars bars = histogram({0.0, 0.1, 0.9, 1.0, 2.0, 4.0, std::nan("")}, 4, "speed");
    ASSERT_EQ(bars.heights.size(), 4u);
    EXPECT_DOUBLE_EQ(bars.width, 1.0);
    EXPECT_EQ(bars.heights, (std::vector<double>{3.0, 1.0, 1.0, 1.0}));  // 4.0 in the last bin
    EXPECT_DOUBLE_EQ(bars.centres[0], 0.5);
    EXPECT_EQ(bars.name, "speed");
    const Bars single = histogram({2.5, 2.5}, 10);
    EXPECT_EQ(single.heights, (std::vector<double>{2.0}));
    EXPECT_TRUE(histogram({}, 5).heights.empty());
}

int countNear(const QImage& image, QColor colour) {
    int count = 0;
    for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) {
            const QColor pixel = image.pixelColor(x, y);
            if (std::abs(pixel.red() - colour.red()) < 30 &&
                std::abs(pixel.green() - colour.green()) < 30 &&
                std::abs(pixel.blue() - colour.blue()) < 30) {
                ++count;
            }
        }
    }
    return count;
}

TEST(Plots, WritesAPngOfTheRequestedSizeWithTheSeriesInIt) {
    Figure figure;
    figure.title = "Median best fitness";
    figure.width = 640;
    figure.height = 400;
    figure.columns = 2;
    Panel left;
    left.xLabel = "iteration";
    left.yLabel = "fitness";
    left.series.push_back({"median", {1, 2, 3, 4}, {3.0, 2.5, 2.4, 2.0}, SeriesStyle::Steps, 0});
    left.references.push_back({"manual parameters", 2.7});
    Panel right;
    right.xLabel = "speed";
    right.bars.push_back(histogram({1, 2, 2, 3, 3, 3}, 3, "speed"));
    right.bars.back().colour = 1;
    figure.panels = {left, right};
    const auto path = scratch("figure.png");
    std::filesystem::remove(path);
    savePng(figure, path);
    QImage image(QString::fromStdString(path.string()));
    ASSERT_FALSE(image.isNull());
    EXPECT_EQ(image.width(), 640);
    EXPECT_EQ(image.height(), 400);
    // The step line (palette 0, blue) and the bars (palette 1, vermillion at alpha 200 over
    // white) were drawn.
    EXPECT_GT(countNear(image, QColor(0x00, 0x72, 0xb2)), 100);
    EXPECT_GT(countNear(image, QColor(222, 129, 55)), 1000);
}

TEST(Plots, UnwritablePathNamesTheFile) {
    Figure figure;
    figure.panels.push_back({});
    try {
        savePng(figure, "/nonexistent-dir/plot.png");
        FAIL();
    } catch (const Error& error) {
        EXPECT_EQ(error.where().file, "/nonexistent-dir/plot.png");
    }
}

}  // namespace
}  // namespace fm::report
