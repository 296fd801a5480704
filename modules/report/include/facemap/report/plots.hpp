#pragma once
// Charts of the experiments as PNG files, drawn with QCustomPlot without a display.
// The interface is plain C++ so that callers (the CLI) need no Qt headers; only this library
// links Qt Widgets, and it exists only in GUI builds (FACEMAP_BUILD_GUI).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fm::report {

enum class SeriesStyle { Line, Steps, Points };

struct Series {
    std::string name;  // legend text; empty = not in the legend
    std::vector<double> x;
    std::vector<double> y;
    SeriesStyle style = SeriesStyle::Line;
    int colour = -1;    // index into the palette; -1 = the series' position
    bool thin = false;  // a faint line, for the many per-swarm curves under a median
};

struct Bars {
    std::string name;
    std::vector<double> centres;
    std::vector<double> heights;
    double width = 1.0;
    int colour = -1;
};

struct ReferenceLine {
    std::string name;
    double y = 0.0;
};

struct Panel {
    std::string title;
    std::string xLabel;
    std::string yLabel;
    std::vector<Series> series;
    std::vector<Bars> bars;
    std::vector<ReferenceLine> references;  // horizontal, dashed (e.g. the goal fitness)
    bool logX = false;
    bool logY = false;
    bool integerX = false;                         // whole-number ticks only (iterations)
    std::optional<double> xMin, xMax, yMin, yMax;  // unset: fitted to the data
};

struct Figure {
    std::string title;
    int columns = 1;  // panels fill rows of this many
    std::vector<Panel> panels;
    int width = 1000;  // pixels
    int height = 650;
};

// Equal-width bins over [min, max] of `values` (a single value gets one bin of width 1).
[[nodiscard]] Bars histogram(const std::vector<double>& values, int bins, std::string name = {});

// Throws fm::Error naming `path` if the image cannot be written. Creates a QApplication on
// the offscreen platform when the process has none (QT_QPA_PLATFORM is respected if set).
void savePng(const Figure& figure, const std::filesystem::path& path);

}  // namespace fm::report
