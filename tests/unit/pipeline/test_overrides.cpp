// The Review node's override syntax, read and written by one parser (mapping_values.hpp).

#include <gtest/gtest.h>

#include <string>

#include "facemap/core/error.hpp"
#include "facemap/pipeline/mapping_values.hpp"

namespace {

using fm::pipeline::Override;

std::string messageOf(const std::string& line) {
    try {
        (void)fm::pipeline::parseOverride(line, "node 'review'", "overrides/3");
    } catch (const fm::Error& error) {
        return error.what();
    }
    return "(no error)";
}

TEST(Overrides, FormatWritesTheShortestNumbersThatReadBack) {
    const Override entry{"AUV10_upper_lip_raiser@0.5", {{"m3", 0.1}, {"jaw_rotation", 1.0}}};
    const std::string line = fm::pipeline::formatOverride(entry);
    EXPECT_EQ(line, "AUV10_upper_lip_raiser@0.5 -> m3=0.1, jaw_rotation=1");
    const Override back = fm::pipeline::parseOverride(line, "node 'review'", "overrides/0");
    EXPECT_EQ(back.label, entry.label);
    EXPECT_EQ(back.values, entry.values);  // bit for bit
    const Override third{"a", {{"b", 1.0 / 3.0}}};
    EXPECT_EQ(fm::pipeline::parseOverride(fm::pipeline::formatOverride(third), "o", "f").values,
              third.values);
}

TEST(Overrides, NothingAfterTheArrowMapsToNeutral) {
    const Override entry = fm::pipeline::parseOverride("  FAP3_open_jaw@1 ->  ", "o", "f");
    EXPECT_EQ(entry.label, "FAP3_open_jaw@1");
    EXPECT_TRUE(entry.values.empty());
    EXPECT_EQ(fm::pipeline::formatOverride(entry), "FAP3_open_jaw@1 ->");
    EXPECT_EQ(fm::pipeline::overrideLabel(" a b -> c=1"), "a b");
}

TEST(Overrides, BadLinesNameTheFieldAndTheItem) {
    EXPECT_NE(messageOf("no arrow here").find("overrides/3"), std::string::npos);
    EXPECT_NE(messageOf("no arrow here").find("expected 'source label ->"), std::string::npos);
    EXPECT_NE(messageOf("x -> m3=abc").find("'m3=abc' is not parameter=number"), std::string::npos);
    EXPECT_NE(messageOf("x -> m3").find("'m3' is not parameter=number"), std::string::npos);
    EXPECT_NE(messageOf("x -> =1").find("'=1' is not parameter=number"), std::string::npos);
    EXPECT_NE(messageOf("x -> m3=nan").find("not parameter=number"), std::string::npos);
    EXPECT_NE(messageOf("x -> m3=1e999").find("not parameter=number"), std::string::npos);
    EXPECT_EQ(messageOf("x -> m3=0.5, , jaw=-1"), "(no error)");  // empty items are skipped
}

}  // namespace
