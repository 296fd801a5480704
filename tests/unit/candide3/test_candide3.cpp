// The CANDIDE-3 face read from the shipped WFM file: counts, names, FAPU, units reproduce
// the file's vectors, canonical frame, default region labels, and malformed files.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "facemap/core/error.hpp"
#include "facemap/core/expression.hpp"
#include "facemap/core/region.hpp"
#include "facemap/io/documents.hpp"
#include "facemap/io/files.hpp"
#include "facemap/io/wfm.hpp"

namespace {

const std::filesystem::path kFaceDir =
    std::filesystem::path(FACEMAP_RESOURCES) / "faces" / "candide3";
const std::filesystem::path kWfm = kFaceDir / "candide3.wfm";
const std::filesystem::path kRegions = kFaceDir / "candide3.regions.json";

const fm::FaceModel& candide() {
    static const fm::FaceModel model = fm::io::readWfm(kWfm);
    return model;
}

const fm::Parameter& parameter(const std::string& name) {
    const int index = candide().parameterIndex(name);
    if (index < 0) {
        throw std::runtime_error("no parameter " + name);
    }
    return candide().parameters[static_cast<std::size_t>(index)];
}

Eigen::VectorXd unitVector(int index, double value) {
    Eigen::VectorXd values = candide().neutralValues();
    values[index] = value;
    return values;
}

std::vector<std::string> fileLines(const std::filesystem::path& path) {
    std::vector<std::string> lines;
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);) {
        lines.push_back(line);
    }
    return lines;
}

// 1-based number of the first line equal to `text`, searching from line `from`.
long lineOf(const std::vector<std::string>& lines, const std::string& text, long from = 1) {
    for (long i = from; i <= static_cast<long>(lines.size()); ++i) {
        if (lines[static_cast<std::size_t>(i - 1)] == text) {
            return i;
        }
    }
    throw std::runtime_error("no line '" + text + "'");
}

// A unit as the file states it, read here independently of the reader under test.
struct FileUnit {
    std::string header;
    std::string fapu;  // "" for AUVs and shape units
    std::vector<std::pair<int, Eigen::Vector3d>> rows;
};

std::vector<FileUnit> fileUnits(const std::string& listHeader) {
    const auto lines = fileLines(kWfm);
    std::size_t i = static_cast<std::size_t>(lineOf(lines, listHeader));  // 0-based next line
    const int count = std::stoi(lines[i++]);
    std::vector<FileUnit> units;
    FileUnit current;
    while (static_cast<int>(units.size()) < count) {
        const std::string& line = lines[i++];
        if (line.empty()) {
            continue;
        }
        if (line[0] == '#') {
            const std::string text = line.substr(line.find_first_not_of("# "));
            if (text == "ES" || text == "IRISD" || text == "ENS" || text == "MNS" || text == "MW") {
                current.fapu = text;
            } else {
                current.header = text;
            }
            continue;
        }
        const int rows = std::stoi(line);
        for (int r = 0; r < rows; ++r) {
            std::istringstream row(lines[i++]);
            int vertex = 0;
            Eigen::Vector3d d;
            row >> vertex >> d.x() >> d.y() >> d.z();
            current.rows.emplace_back(vertex, d);
        }
        units.push_back(current);
        current = {};
    }
    return units;
}

std::filesystem::path scratch(const std::string& name) {
    // Inside this build folder, so test runs of other builds never share the files.
    const auto dir = std::filesystem::path(FACEMAP_BINARY_DIR) / "test-scratch" / "candide3";
    std::filesystem::create_directories(dir);
    return dir / name;
}

std::filesystem::path writeLines(const std::string& name, const std::vector<std::string>& lines) {
    const auto path = scratch(name);
    std::ofstream out(path);
    for (const std::string& line : lines) {
        out << line << "\n";
    }
    return path;
}

// Reads `path` expecting an fm::Error at `line`; returns its message.
std::string expectErrorAt(const std::filesystem::path& path, long line) {
    try {
        (void)fm::io::readWfm(path);
    } catch (const fm::Error& error) {
        EXPECT_EQ(error.where().file, path.string());
        EXPECT_EQ(error.where().line, line) << error.what();
        EXPECT_NE(std::string(error.what()).find(path.string() + ":" + std::to_string(line)),
                  std::string::npos)
            << error.what();
        return error.message();
    }
    ADD_FAILURE() << path << " was read without an error";
    return {};
}

TEST(Candide3, CountsMatchTheFile) {
    const fm::FaceModel& face = candide();
    EXPECT_EQ(face.name, "candide3");
    EXPECT_EQ(face.title, "Candide-3.1.6");
    EXPECT_EQ(face.kind, fm::FaceKind::Shape);
    EXPECT_EQ(face.vertexCount(), 113);
    EXPECT_EQ(face.neutral.triangleCount(), 184);
    ASSERT_EQ(face.parameterCount(), 65 + 14);
    ASSERT_EQ(face.deformers.size(), 79u);
    int animation = 0;
    int shape = 0;
    for (const fm::Parameter& p : face.parameters) {
        if (p.group == "animation unit") {
            ++animation;
            EXPECT_TRUE(p.expressive) << p.name;
        } else if (p.group == "shape unit") {
            ++shape;
            EXPECT_FALSE(p.expressive) << p.name;
        }
    }
    EXPECT_EQ(animation, 65);
    EXPECT_EQ(shape, 14);
    for (int k = 0; k < face.parameterCount(); ++k) {
        const auto* linear =
            dynamic_cast<const fm::LinearShapeDeformer*>(face.deformers[std::size_t(k)].get());
        ASSERT_NE(linear, nullptr);
        EXPECT_EQ(linear->parameter(), k);
    }
    // The nine duplicate midline vertices are used by no triangle.
    std::set<int> used;
    for (const fm::Triangle& t : face.neutral.triangles) {
        used.insert(t.begin(), t.end());
    }
    EXPECT_EQ(used.size(), 113u - 9u);
}

TEST(Candide3, UnitsAreNamedInFileOrderWithTheFileTextAsDescription) {
    const fm::FaceModel& face = candide();
    EXPECT_EQ(face.parameters[0].name, "AUV0_upper_lip_raiser");
    EXPECT_EQ(face.parameters[1].name, "AUV11_jaw_drop");
    EXPECT_EQ(face.parameters[2].name, "AUV2_lip_stretcher");
    EXPECT_EQ(face.parameters[11].name, "FAP3_open_jaw");
    EXPECT_EQ(face.parameters[64].name, "FAP64_bend_nose");
    EXPECT_EQ(face.parameters[65].name, "SU0_head_height");
    EXPECT_EQ(face.parameters[78].name, "SU13_chin_width");
    EXPECT_EQ(parameter("AUV11_jaw_drop").description, "Jaw drop (AU26/27)");
    EXPECT_EQ(parameter("AUV6_eyes_closed").description, "Eyes closed (AU42/43/44/45)");
    EXPECT_EQ(parameter("FAP3_open_jaw").description.rfind("open_jaw (1.0 = 1024 MNS", 0), 0u);
    EXPECT_EQ(parameter("SU3_eyes_width").description, "Eyes, width");
    for (const char* name :
         {"AUV3_brow_lowerer", "AUV5_outer_brow_raiser", "AUV14_lip_corner_depressor",
          "FAP18_depress_chin", "FAP15_shift_jaw", "FAP14_thrust_jaw", "FAP31_raise_l_i_eyebrow",
          "FAP19_close_t_l_eyelid", "FAP23_yaw_l_eyeball", "FAP61_stretch_l_nose",
          "SU5_eye_separation_distance", "SU9_nose_pointing_up"}) {
        EXPECT_GE(face.parameterIndex(name), 0) << name;
    }
    // The file's "strecth" is fixed in the name only.
    EXPECT_EQ(parameter("FAP62_stretch_r_nose").description.rfind("strecth_r_nose", 0), 0u);
    std::set<std::string> names;
    for (const fm::Parameter& p : face.parameters) {
        EXPECT_TRUE(names.insert(p.name).second) << p.name;
        EXPECT_EQ(p.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_AUVFPS"),
                  std::string::npos)
            << p.name;
    }
    int auvs = 0;
    int faps = 0;
    for (const fm::Parameter& p : face.parameters) {
        auvs += fm::globMatch("AUV*", p.name) ? 1 : 0;
        faps += fm::globMatch("FAP*", p.name) ? 1 : 0;
    }
    EXPECT_EQ(auvs, 11);
    EXPECT_EQ(faps, 54);
}

TEST(Candide3, FapuMeasuredOnTheNeutralMeshMatchHandValues) {
    // By hand from the file's coordinates:
    //   iris centres x = +-(0.348 + 0.265) / 2 = +-0.3065, y = (0.2 + 0.115) / 2 = 0.1575
    //   ES = 2 * 0.3065 = 0.613;  IRISD = 0.204 - 0.122 = 0.082 (v21, v22)
    //   ENS = 0.1575 - (-0.265) = 0.4225 (v6);  MNS = -0.265 - (-0.461) = 0.196 (v87, v40)
    //   MW = 2 * 0.246 = 0.492 (v31, v64)
    const fm::io::CandideFapu fapu = fm::io::measureCandideFapu(candide().neutral.vertices, "x");
    EXPECT_NEAR(fapu.eyeSeparation, 0.613, 1e-12);
    EXPECT_NEAR(fapu.irisDiameter, 0.082, 1e-12);
    EXPECT_NEAR(fapu.eyeNoseSeparation, 0.4225, 1e-12);
    EXPECT_NEAR(fapu.mouthNoseSeparation, 0.196, 1e-12);
    EXPECT_NEAR(fapu.mouthWidth, 0.492, 1e-12);
    const auto& metadata = candide().metadata;
    EXPECT_EQ(metadata.at("fapu.ES"), "0.613");
    EXPECT_EQ(metadata.at("fapu.IRISD"), "0.082");
    EXPECT_EQ(metadata.at("fapu.ENS"), "0.4225");
    EXPECT_EQ(metadata.at("fapu.MNS"), "0.196");
    EXPECT_EQ(metadata.at("fapu.MW"), "0.492");
    EXPECT_NE(metadata.at("fapu.MW.measure").find("v31"), std::string::npos);
    EXPECT_THROW((void)fm::io::measureCandideFapu(fm::Positions::Zero(50, 3), "tiny"), fm::Error);
}

TEST(Candide3, DeformingByAUnitReproducesTheFileVectors) {
    const fm::FaceModel& face = candide();
    const fm::io::CandideFapu fapu = fm::io::measureCandideFapu(face.neutral.vertices, "x");
    const std::map<std::string, double> scale{{"", 1.0},
                                              {"ES", fapu.eyeSeparation},
                                              {"IRISD", fapu.irisDiameter},
                                              {"ENS", fapu.eyeNoseSeparation},
                                              {"MNS", fapu.mouthNoseSeparation},
                                              {"MW", fapu.mouthWidth}};
    std::vector<FileUnit> units = fileUnits("# ANIMATION UNITS LIST:");
    const std::vector<FileUnit> shapeUnits = fileUnits("# SHAPE UNITS LIST:");
    ASSERT_EQ(units.size(), 65u);
    ASSERT_EQ(shapeUnits.size(), 14u);
    units.insert(units.end(), shapeUnits.begin(), shapeUnits.end());
    for (std::size_t k = 0; k < units.size(); ++k) {
        FileUnit unit = units[k];
        if (unit.header.rfind("FAP", 0) == 0 && unit.fapu.empty()) {
            unit.fapu = "IRISD";  // eyeball FAPs 23-30
        }
        const fm::Parameter& p = face.parameters[k];
        SCOPED_TRACE(p.name + " <- '" + unit.header + "'");
        for (const double value : {0.7, -0.35}) {
            const fm::Positions moved = face.deform(unitVector(static_cast<int>(k), value));
            fm::Positions expected = face.neutral.vertices;
            for (const auto& [vertex, d] : unit.rows) {
                expected.row(vertex) += value * (scale.at(unit.fapu) * d).transpose();
            }
            for (int v = 0; v < face.vertexCount(); ++v) {
                for (int c = 0; c < 3; ++c) {
                    ASSERT_DOUBLE_EQ(moved(v, c), expected(v, c)) << "vertex " << v;
                }
            }
        }
    }
    // Two rows checked against the file's text by eye: AUV11 moves vertex 9 by
    // (0, -0.26, -0.1); FAP3 row "10 0 -1 0" moves the chin down by one MNS.
    const int jawDrop = face.parameterIndex("AUV11_jaw_drop");
    const fm::Positions dropped = face.deform(unitVector(jawDrop, 1.0));
    EXPECT_NEAR(dropped(9, 1) - face.neutral.vertices(9, 1), -0.26, 1e-15);
    EXPECT_NEAR(dropped(9, 2) - face.neutral.vertices(9, 2), -0.1, 1e-15);
    const int openJaw = face.parameterIndex("FAP3_open_jaw");
    const fm::Positions opened = face.deform(unitVector(openJaw, 1.0));
    EXPECT_NEAR(opened(10, 1) - face.neutral.vertices(10, 1), -0.196, 1e-12);
}

TEST(Candide3, StoredInTheCanonicalFrame) {
    const fm::Positions& v = candide().neutral.vertices;
    Eigen::Index noseTip = 0;
    v.col(2).maxCoeff(&noseTip);
    EXPECT_EQ(noseTip, 5);          // the nose tip is nearest the viewer (+Z)
    EXPECT_GT(v(0, 1), v(10, 1));   // forehead top above chin: +Y up
    EXPECT_GT(v(17, 1), v(87, 1));  // eyebrow above mouth
    EXPECT_GT(v(5, 2), v(15, 2));   // nose tip in front of the brow's outer end
    // Symmetric about x = 0, and the `_l_` FAPs move vertices with x > 0 (subject's left).
    for (int i = 0; i < v.rows(); ++i) {
        bool mirrored = false;
        for (int j = 0; j < v.rows() && !mirrored; ++j) {
            mirrored = std::abs(v(i, 0) + v(j, 0)) < 1e-9 && std::abs(v(i, 1) - v(j, 1)) < 1e-9 &&
                       std::abs(v(i, 2) - v(j, 2)) < 1e-9;
        }
        EXPECT_TRUE(mirrored) << "vertex " << i;
    }
    const fm::FaceModel& face = candide();
    for (const fm::Parameter& p : face.parameters) {
        const bool left = p.name.find("_l_") != std::string::npos;
        const bool right = p.name.find("_r_") != std::string::npos;
        if (!left && !right) {
            continue;
        }
        const auto& deformer = dynamic_cast<const fm::LinearShapeDeformer&>(
            *face.deformers[std::size_t(face.parameterIndex(p.name))]);
        for (const fm::VertexOffset& offset : deformer.offsets()) {
            EXPECT_EQ(v(offset.vertex, 0) > 0, left) << p.name << " vertex " << offset.vertex;
        }
    }
}

TEST(Candide3, RangesFollowTheDocumentedRule) {
    const fm::FaceModel& face = candide();
    for (const fm::Parameter& p : face.parameters) {
        EXPECT_EQ(p.neutral, 0.0) << p.name;
        EXPECT_LE(p.minimum, 0.0) << p.name;
        EXPECT_GT(p.maximum, 0.0) << p.name;
        if (p.group == "shape unit") {
            EXPECT_EQ(p.minimum, -1.0) << p.name;
            EXPECT_EQ(p.maximum, 1.0) << p.name;
        }
    }
    EXPECT_EQ(parameter("AUV11_jaw_drop").minimum, 0.0);
    EXPECT_EQ(parameter("AUV11_jaw_drop").maximum, 1.0);
    EXPECT_EQ(parameter("AUV3_brow_lowerer").minimum, -1.0);
    EXPECT_EQ(parameter("FAP3_open_jaw").minimum, 0.0);
    EXPECT_EQ(parameter("FAP19_close_t_l_eyelid").maximum, 1.0);
    EXPECT_EQ(parameter("FAP19_close_t_l_eyelid").minimum, -0.5);

    // At the top of their ranges, closing units close the eye exactly: the upper lid (v21)
    // meets the lower lid (v22). This also checks that IRISD is the lid opening.
    for (const char* closing : {"AUV6_eyes_closed", "AUV7_lid_tightener"}) {
        const fm::Positions closed = face.deform(unitVector(face.parameterIndex(closing), 1.0));
        EXPECT_NEAR(closed(21, 1), closed(22, 1), 1e-12) << closing;
        EXPECT_NEAR(closed(54, 1), closed(55, 1), 1e-12) << closing;
    }
    const fm::Positions lid =
        face.deform(unitVector(face.parameterIndex("FAP19_close_t_l_eyelid"), 1.0));
    EXPECT_NEAR(lid(21, 1), face.neutral.vertices(22, 1), 1e-12);
}

// At both ends of every range the face stays a face: the claims of wfm.hpp's range rule.
TEST(Candide3, RangeEndsKeepFeaturesInPlace) {
    const fm::FaceModel& face = candide();
    const auto fapNumber = [](const std::string& name) {
        return name.rfind("FAP", 0) == 0 ? std::stoi(name.substr(3)) : -1;
    };
    const auto in = [](int n, int first, int last) { return n >= first && n <= last; };
    for (int k = 0; k < face.parameterCount(); ++k) {
        const fm::Parameter& p = face.parameters[std::size_t(k)];
        if (p.group != "animation unit") {
            continue;
        }
        const int fap = fapNumber(p.name);
        for (const double end : {p.minimum, p.maximum}) {
            if (end == 0.0) {
                continue;
            }
            SCOPED_TRACE(p.name + " at " + std::to_string(end));
            const fm::Positions x = face.deform(unitVector(k, end));
            Eigen::Index front = 0;
            x.col(2).maxCoeff(&front);
            EXPECT_EQ(front, 5);  // the nose tip stays nearest the viewer
            if (in(fap, 4, 17) || in(fap, 51, 60)) {
                // Outer lip contours stay outside the inner ones, corners stay in order.
                EXPECT_GT(x(7, 1), x(87, 1));
                EXPECT_GT(x(79, 1), x(81, 1));
                EXPECT_GT(x(80, 1), x(82, 1));
                EXPECT_LT(x(8, 1), x(40, 1));
                EXPECT_LT(x(85, 1), x(83, 1));
                EXPECT_LT(x(86, 1), x(84, 1));
                EXPECT_LT(x(88, 0), x(31, 0));
                EXPECT_GT(x(89, 0), x(64, 0));
            }
            if (fap == 18) {
                EXPECT_LT(x(9, 1), x(8, 1));  // chin boss below the lower lip
            }
            if (in(fap, 31, 38)) {
                EXPECT_GT(x(17, 0), 0.0);  // inner brows keep their side
                EXPECT_LT(x(50, 0), 0.0);
                for (const int brow : {15, 16, 17, 18, 48, 49, 50, 51}) {
                    EXPECT_GT(x(brow, 1), x(23, 1));  // above the eye corners
                }
            }
            if (in(fap, 23, 24)) {
                for (const int iris : {67, 68, 71, 72}) {
                    EXPECT_GT(x(iris, 0), x(23, 0));
                    EXPECT_LT(x(iris, 0), x(20, 0));
                }
                for (const int iris : {69, 70, 73, 74}) {
                    EXPECT_LT(x(iris, 0), x(56, 0));
                    EXPECT_GT(x(iris, 0), x(53, 0));
                }
            }
        }
    }
}

TEST(Candide3, DefaultExtractionTakesTheAnimationUnitsOnly) {
    const fm::ExpressionSet set = fm::extractExpressions(candide(), {});
    EXPECT_EQ(set.size(), 65 * 4);
    for (const fm::Expression& e : set.expressions) {
        EXPECT_EQ(candide().parameters[std::size_t(e.parameter)].group, "animation unit");
    }
}

TEST(Candide3, DefaultRegionsLoadAndLieWhereTheirNamesSay) {
    const fm::RegionSet regions = fm::io::loadRegions(kRegions);
    const fm::FaceModel& face = candide();
    const fm::Positions& v = face.neutral.vertices;
    EXPECT_EQ(regions.faceName, "candide3");
    EXPECT_EQ(regions.vertexCount, face.vertexCount());
    const auto templates = fm::defaultRegionTemplates();
    ASSERT_EQ(regions.regions.size(), templates.size());
    for (const fm::Region& expected : templates) {
        const fm::Region* region = regions.find(expected.name);
        ASSERT_NE(region, nullptr) << expected.name;
        EXPECT_EQ(region->colour, expected.colour) << expected.name;
        EXPECT_FALSE(region->vertices.empty()) << expected.name;
    }
    std::set<int> used;
    for (const fm::Triangle& t : face.neutral.triangles) {
        used.insert(t.begin(), t.end());
    }
    std::set<int> labelled;
    for (const fm::Region& region : regions.regions) {
        for (const int id : region.vertices) {
            EXPECT_EQ(used.count(id), 1u) << region.name << " labels unused vertex " << id;
            EXPECT_TRUE(labelled.insert(id).second) << "vertex " << id << " in two regions";
            if (region.name.rfind("left_", 0) == 0) {
                EXPECT_GT(v(id, 0), 0.0) << region.name << " " << id;
            } else if (region.name.rfind("right_", 0) == 0) {
                EXPECT_LT(v(id, 0), 0.0) << region.name << " " << id;
            }
        }
    }
    const auto column = [&](const std::string& name, int axis) {
        std::vector<double> values;
        for (const int id : regions.find(name)->vertices) {
            values.push_back(v(id, axis));
        }
        return values;
    };
    const auto lowest = [&](const std::string& name) {
        const auto ys = column(name, 1);
        return *std::min_element(ys.begin(), ys.end());
    };
    const auto highest = [&](const std::string& name) {
        const auto ys = column(name, 1);
        return *std::max_element(ys.begin(), ys.end());
    };
    EXPECT_LT(highest("jaw"), lowest("mouth"));
    EXPECT_LT(highest("mouth"), lowest("left_eye"));
    EXPECT_LT(highest("left_eye"), lowest("left_eyebrow"));
    EXPECT_LT(highest("right_eye"), lowest("right_eyebrow"));
    // Mouth and jaw straddle the midline symmetrically.
    for (const char* name : {"mouth", "jaw"}) {
        const auto xs = column(name, 0);
        EXPECT_NEAR(*std::min_element(xs.begin(), xs.end()),
                    -*std::max_element(xs.begin(), xs.end()), 1e-12)
            << name;
    }
    // The feature's own units move every vertex the labels say they do.
    const std::map<std::string, std::vector<std::string>> movers{
        {"mouth", {"AUV0_upper_lip_raiser", "AUV2_lip_stretcher", "FAP5_raise_b_midlip"}},
        {"jaw", {"AUV11_jaw_drop", "FAP3_open_jaw"}},
        {"left_eye", {"AUV6_eyes_closed", "FAP19_close_t_l_eyelid", "FAP23_yaw_l_eyeball"}},
        {"right_eye", {"AUV6_eyes_closed", "FAP20_close_t_r_eyelid", "FAP24_yaw_r_eyeball"}},
        {"left_eyebrow", {"AUV5_outer_brow_raiser", "FAP31_raise_l_i_eyebrow"}},
        {"right_eyebrow", {"AUV5_outer_brow_raiser", "FAP32_raise_r_i_eyebrow"}},
    };
    for (const auto& [region, units] : movers) {
        std::set<int> moved;
        for (const std::string& unit : units) {
            const fm::Positions d =
                face.deform(unitVector(face.parameterIndex(unit), 0.5)) - face.neutral.vertices;
            for (int i = 0; i < face.vertexCount(); ++i) {
                if (d.row(i).norm() > 0) {
                    moved.insert(i);
                }
            }
        }
        const auto& ids = regions.find(region)->vertices;
        const auto inRegion =
            std::count_if(ids.begin(), ids.end(), [&](int id) { return moved.count(id) != 0; });
        EXPECT_GE(inRegion, 4) << region;
        // Every vertex such a unit moves near the feature belongs to it: nothing is left out.
        for (const int id : moved) {
            if (region == "mouth" && (id == 90 || id == 91)) {
                continue;  // cheek points that AUV2 also moves
            }
            if (region == "jaw" && std::find(regions.find("mouth")->vertices.begin(),
                                             regions.find("mouth")->vertices.end(),
                                             id) != regions.find("mouth")->vertices.end()) {
                continue;  // the jaw drop also carries the lower lip
            }
            if (region.find("eye") != std::string::npos &&
                region.find("brow") == std::string::npos) {
                const bool sameSide = (region == "left_eye") == (v(id, 0) > 0);
                if (!sameSide) {
                    continue;  // AUV6 closes both eyes
                }
            }
            if (region.find("eyebrow") != std::string::npos) {
                const bool sameSide = (region == "left_eyebrow") == (v(id, 0) > 0);
                if (!sameSide) {
                    continue;  // AUV5 raises both brows
                }
            }
            EXPECT_TRUE(std::binary_search(ids.begin(), ids.end(), id))
                << region << " lacks vertex " << id;
        }
    }
}

// ---- malformed files ------------------------------------------------------------------

class MalformedWfm : public ::testing::Test {
  protected:
    std::vector<std::string> lines = fileLines(kWfm);
    long vertexList = lineOf(lines, "# VERTEX LIST:");
    long faceList = lineOf(lines, "# FACE LIST:");

    std::string& line(long number) { return lines[static_cast<std::size_t>(number - 1)]; }
};

TEST_F(MalformedWfm, TheShippedFileItselfReads) {
    EXPECT_NO_THROW((void)fm::io::readWfm(writeLines("copy.wfm", lines)));
}

TEST_F(MalformedWfm, CrLfLineEndingsReadTheSame) {
    const auto path = scratch("crlf.wfm");
    {
        std::ofstream out(path, std::ios::binary);
        for (const std::string& text : lines) {
            out << text << "\r\n";
        }
    }
    const fm::FaceModel crlf = fm::io::readWfm(path);
    EXPECT_EQ(crlf.vertexCount(), 113);
    EXPECT_EQ(crlf.parameters[1].name, "AUV11_jaw_drop");
    EXPECT_EQ(crlf.parameters[1].description, "Jaw drop (AU26/27)");
}

TEST_F(MalformedWfm, TruncatedAtALineBoundaryNamesTheLastLine) {
    const long keep = vertexList + 1 + 50;  // the header, the count and 50 vertices
    lines.resize(static_cast<std::size_t>(keep));
    const std::string message = expectErrorAt(writeLines("cut.wfm", lines), keep);
    EXPECT_NE(message.find("ends"), std::string::npos) << message;
    EXPECT_NE(message.find("vertex 51 of 113"), std::string::npos) << message;
}

TEST_F(MalformedWfm, TruncatedInsideARowNamesThatRow) {
    const long cut = faceList + 1 + 20;                     // triangle 20
    line(cut) = line(cut).substr(0, line(cut).rfind(' '));  // drop the third vertex id
    lines.resize(static_cast<std::size_t>(cut));
    const auto path = scratch("cut-row.wfm");
    {
        std::ofstream out(path);
        for (std::size_t i = 0; i < lines.size(); ++i) {
            out << lines[i] << (i + 1 < lines.size() ? "\n" : "");  // no final newline
        }
    }
    const std::string message = expectErrorAt(path, cut);
    EXPECT_NE(message.find("expected 3 values"), std::string::npos) << message;
}

TEST_F(MalformedWfm, TooHighAVertexCountIsCaughtAtTheNextSection) {
    line(vertexList + 1) = "114";
    const std::string message = expectErrorAt(writeLines("count.wfm", lines), faceList);
    EXPECT_NE(message.find("vertex 114 of 114"), std::string::npos) << message;
}

TEST_F(MalformedWfm, TooHighAUnitRowCountIsCaughtAtTheNextUnit) {
    const long auv0 = lineOf(lines, "# AUV0   Upper lip raiser (AU10)");
    ASSERT_EQ(line(auv0 + 1), "10");
    line(auv0 + 1) = "11";
    const std::string message = expectErrorAt(writeLines("unit-count.wfm", lines),
                                              lineOf(lines, "# AUV11 Jaw drop (AU26/27)"));
    EXPECT_NE(message.find("AUV0_upper_lip_raiser"), std::string::npos) << message;
}

TEST_F(MalformedWfm, TooLowAUnitRowCountIsCaughtAtTheExtraRow) {
    const long auv0 = lineOf(lines, "# AUV0   Upper lip raiser (AU10)");
    line(auv0 + 1) = "9";
    const long extraRow = auv0 + 1 + 10;  // now read as the next unit's header or count
    const std::string message = expectErrorAt(writeLines("unit-short.wfm", lines), extraRow);
    EXPECT_NE(message.find("found data '89 "), std::string::npos) << message;
}

TEST_F(MalformedWfm, TooManyAnimationUnitsDeclaredIsCaughtAtTheShapeUnits) {
    const long list = lineOf(lines, "# ANIMATION UNITS LIST:");
    line(list + 1) = "66";
    const std::string message =
        expectErrorAt(writeLines("units-count.wfm", lines), lineOf(lines, "# SHAPE UNITS LIST:"));
    EXPECT_NE(message.find("animation unit 66 of 66"), std::string::npos) << message;
}

TEST_F(MalformedWfm, NonNumberNamesTheLineAndTheText) {
    const long row = vertexList + 1 + 20;  // vertex 19 (0-based)
    ASSERT_EQ(line(row), "0.304000    0.225000    -0.002000");
    line(row) = "0.304000    0.22S000    -0.002000";
    const std::string message = expectErrorAt(writeLines("nan.wfm", lines), row);
    EXPECT_NE(message.find("'0.22S000' is not a number"), std::string::npos) << message;
    line(row) = "0.304000    nan    -0.002000";
    expectErrorAt(writeLines("nan2.wfm", lines), row);
}

TEST_F(MalformedWfm, TriangleVertexOutOfRange) {
    const long row = faceList + 1 + 5;
    line(row) = "1   13  113";
    const std::string message = expectErrorAt(writeLines("triangle.wfm", lines), row);
    EXPECT_NE(message.find("vertex index 113 is out of range 0..112"), std::string::npos)
        << message;
    line(row) = "1   -1  2";
    expectErrorAt(writeLines("triangle2.wfm", lines), row);
}

TEST_F(MalformedWfm, UnitVertexOutOfRange) {
    const long row = lineOf(lines, "# AUV11 Jaw drop (AU26/27)") + 2;
    line(row) = "200   0.000000   -0.260000   -0.050000";
    const std::string message = expectErrorAt(writeLines("unit-vertex.wfm", lines), row);
    EXPECT_NE(message.find("AUV11_jaw_drop"), std::string::npos) << message;
}

TEST_F(MalformedWfm, MissingSectionIsNamed) {
    const long shape = lineOf(lines, "# SHAPE UNITS LIST:");
    lines.erase(lines.begin() + (shape - 1));
    const std::string message = expectErrorAt(writeLines("no-shape.wfm", lines), shape);
    EXPECT_NE(message.find("'# SHAPE UNITS LIST:'"), std::string::npos) << message;

    std::vector<std::string> noFaces = fileLines(kWfm);
    noFaces.erase(noFaces.begin() + (faceList - 1));
    const std::string faces = expectErrorAt(writeLines("no-faces.wfm", noFaces), faceList);
    EXPECT_NE(faces.find("'# FACE LIST:'"), std::string::npos) << faces;

    const std::string empty = expectErrorAt(writeLines("empty.wfm", {}), 1);
    EXPECT_NE(empty.find("'# VERTEX LIST:'"), std::string::npos) << empty;
}

TEST_F(MalformedWfm, FapWithoutFapuLineIsRefused) {
    const long fap3 = lineOf(lines, "# FAP 3 open_jaw");
    ASSERT_EQ(line(fap3 + 1), "# MNS");
    lines.erase(lines.begin() + fap3);  // the "# MNS" line
    const std::string message = expectErrorAt(writeLines("no-fapu.wfm", lines), fap3);
    EXPECT_NE(message.find("FAPU"), std::string::npos) << message;
}

TEST(Candide3Progress, CancellingStopsTheRead) {
    int calls = 0;
    const fm::ProgressCallback stop = [&](double, std::string_view) { return ++calls < 2; };
    EXPECT_THROW((void)fm::io::readWfm(kWfm, stop), fm::Cancelled);
    EXPECT_EQ(calls, 2);
}

}  // namespace
