// The Maestro compact protocol's bytes, against the examples of Pololu's user's guide.

#include <gtest/gtest.h>

#include "facemap/core/error.hpp"
#include "facemap/robot/maestro_protocol.hpp"

namespace maestro = fm::robot::maestro;

TEST(MaestroProtocol, SetTargetSplitsQuarterMicrosecondsIntoSevenBitBytes) {
    // 1500 us = 6000 quarter-us = 0x1770: low 7 bits 0x70, next 7 bits 0x2E.
    const auto bytes = maestro::setTarget(0, maestro::toQuarterMicroseconds(1500.0));
    EXPECT_EQ(bytes, (std::array<std::uint8_t, 4>{0x84, 0x00, 0x70, 0x2E}));
    EXPECT_EQ(maestro::decodeSevenBitPair(bytes[2], bytes[3]), 6000);
    EXPECT_EQ(maestro::setTarget(23, 0x3FFF), (std::array<std::uint8_t, 4>{0x84, 23, 0x7F, 0x7F}));
    EXPECT_THROW((void)maestro::setTarget(24, 6000), fm::Error);
    EXPECT_THROW((void)maestro::setTarget(0, 0x4000), fm::Error);
    EXPECT_THROW((void)maestro::setTarget(0, -1), fm::Error);
}

TEST(MaestroProtocol, QueriesAndReplies) {
    EXPECT_EQ(maestro::getPosition(5), (std::array<std::uint8_t, 2>{0x90, 0x05}));
    EXPECT_EQ(maestro::kGetMovingState, 0x93);
    EXPECT_EQ(maestro::kGetErrors, 0xA1);
    // Replies are plain little-endian words: 0x70 0x17 = 6000.
    EXPECT_EQ(maestro::decodeWord(0x70, 0x17), 6000);
    EXPECT_EQ(maestro::describeErrors(0x0011),
              (std::vector<std::string>{"serial signal error", "serial protocol error"}));
    EXPECT_TRUE(maestro::describeErrors(0).empty());
    EXPECT_EQ(maestro::describeErrors(0x8000).front(), "unknown error bit 15");
}

TEST(MaestroProtocol, SpeedUnitsNeverExceedTheLimit) {
    // 500 us/s = 20 quarter-us per 10 ms; 510 us/s rounds down to 20 as well.
    EXPECT_EQ(maestro::speedUnits(500.0), 20);
    EXPECT_EQ(maestro::speedUnits(510.0), 20);
    EXPECT_EQ(maestro::speedUnits(1.0), 1);  // never 0, which would mean unlimited
    EXPECT_EQ(maestro::setSpeed(2, 20), (std::array<std::uint8_t, 4>{0x87, 2, 20, 0}));
}
