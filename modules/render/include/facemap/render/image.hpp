#pragma once
// An RGB image in memory (top row first) and PNG files.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "facemap/render/colour.hpp"

namespace fm::render {

struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;  // width * height * 3, row 0 at the top

    Image() = default;
    Image(int imageWidth, int imageHeight, Colour fill = {0, 0, 0});
    // (x, y) with y counted from the top; throws fm::Error outside the image.
    [[nodiscard]] Colour pixel(int x, int y) const;
    void setPixel(int x, int y, Colour colour);
    [[nodiscard]] bool empty() const { return width == 0 || height == 0; }
};

// Written atomically (io::writeFileAtomically); throws fm::Error naming the file on failure.
void writePng(const Image& image, const std::filesystem::path& path);
// Throws fm::Error naming the file if it is missing or not a PNG.
[[nodiscard]] Image readPng(const std::filesystem::path& path);

}  // namespace fm::render
