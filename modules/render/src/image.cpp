#include "facemap/render/image.hpp"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include <string>
#include <string_view>

#include "facemap/core/error.hpp"
#include "facemap/io/files.hpp"

namespace fm::render {

Image::Image(int imageWidth, int imageHeight, Colour fill) {
    if (imageWidth < 0 || imageHeight < 0) {
        throw Error("image size " + std::to_string(imageWidth) + "x" + std::to_string(imageHeight) +
                    " is negative");
    }
    width = imageWidth;
    height = imageHeight;
    rgb.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
    for (std::size_t i = 0; i < rgb.size(); i += 3) {
        rgb[i] = fill[0];
        rgb[i + 1] = fill[1];
        rgb[i + 2] = fill[2];
    }
}

Colour Image::pixel(int x, int y) const {
    if (x < 0 || y < 0 || x >= width || y >= height) {
        throw Error("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                    std::to_string(width) + "x" + std::to_string(height) + " image");
    }
    const std::size_t at = (static_cast<std::size_t>(y) * width + x) * 3;
    return {rgb[at], rgb[at + 1], rgb[at + 2]};
}

void Image::setPixel(int x, int y, Colour colour) {
    if (x < 0 || y < 0 || x >= width || y >= height) {
        throw Error("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                    std::to_string(width) + "x" + std::to_string(height) + " image");
    }
    const std::size_t at = (static_cast<std::size_t>(y) * width + x) * 3;
    rgb[at] = colour[0];
    rgb[at + 1] = colour[1];
    rgb[at + 2] = colour[2];
}

void writePng(const Image& image, const std::filesystem::path& path) {
    if (image.empty()) {
        throw Error::inFile(path.string(), "cannot write an empty image");
    }
    vtkNew<vtkImageData> data;
    data->SetDimensions(image.width, image.height, 1);
    data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* out = static_cast<unsigned char*>(data->GetScalarPointer());
    // vtkImageData rows start at the bottom.
    const std::size_t rowBytes = static_cast<std::size_t>(image.width) * 3;
    for (int y = 0; y < image.height; ++y) {
        std::copy_n(image.rgb.data() + static_cast<std::size_t>(image.height - 1 - y) * rowBytes,
                    rowBytes, out + static_cast<std::size_t>(y) * rowBytes);
    }
    vtkNew<vtkPNGWriter> writer;
    writer->WriteToMemoryOn();
    writer->SetInputData(data);
    writer->Write();
    vtkUnsignedCharArray* bytes = writer->GetResult();
    if (writer->GetErrorCode() != 0 || bytes == nullptr || bytes->GetNumberOfTuples() == 0) {
        throw Error::inFile(path.string(), "PNG encoding failed");
    }
    io::writeFileAtomically(
        path, std::string_view(reinterpret_cast<const char*>(bytes->GetPointer(0)),
                               static_cast<std::size_t>(bytes->GetNumberOfTuples() *
                                                        bytes->GetNumberOfComponents())));
}

Image readPng(const std::filesystem::path& path) {
    const std::string bytes = io::readFile(path);
    static constexpr std::string_view kSignature{"\x89PNG\r\n\x1a\n", 8};
    if (bytes.size() < kSignature.size() || std::string_view(bytes).substr(0, 8) != kSignature) {
        throw Error::atByte(path.string(), 0, "not a PNG file (no PNG signature)");
    }
    vtkNew<vtkPNGReader> reader;
    reader->SetMemoryBuffer(bytes.data());
    reader->SetMemoryBufferLength(static_cast<vtkIdType>(bytes.size()));
    reader->Update();
    vtkImageData* data = reader->GetOutput();
    int dimensions[3] = {0, 0, 0};
    if (data != nullptr) {
        data->GetDimensions(dimensions);
    }
    if (reader->GetErrorCode() != 0 || data == nullptr || dimensions[0] < 1 || dimensions[1] < 1 ||
        data->GetScalarType() != VTK_UNSIGNED_CHAR) {
        throw Error::inFile(path.string(), "the PNG could not be decoded (8-bit images only)");
    }
    const int components = data->GetNumberOfScalarComponents();
    Image image(dimensions[0], dimensions[1]);
    const auto* in = static_cast<const unsigned char*>(data->GetScalarPointer());
    for (int y = 0; y < image.height; ++y) {
        const unsigned char* row =
            in + static_cast<std::size_t>(image.height - 1 - y) * image.width * components;
        for (int x = 0; x < image.width; ++x) {
            const unsigned char* p = row + static_cast<std::size_t>(x) * components;
            // Grey (1 or 2 components) repeats the grey level; alpha is dropped.
            image.setPixel(x, y,
                           components >= 3 ? Colour{p[0], p[1], p[2]} : Colour{p[0], p[0], p[0]});
        }
    }
    return image;
}

}  // namespace fm::render
