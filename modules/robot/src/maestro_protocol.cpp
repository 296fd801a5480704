#include "facemap/robot/maestro_protocol.hpp"

#include <cmath>

#include "facemap/core/error.hpp"

namespace fm::robot::maestro {
namespace {

void checkChannel(int channel) {
    if (channel < 0 || channel > kMaxChannel) {
        throw Error("Maestro channel " + std::to_string(channel) + " is outside 0.." +
                    std::to_string(kMaxChannel));
    }
}

void checkValue(int value, const char* what) {
    if (value < 0 || value > kMaxValue) {
        throw Error(std::string("Maestro ") + what + " " + std::to_string(value) +
                    " does not fit in 14 bits (0.." + std::to_string(kMaxValue) + ")");
    }
}

std::array<std::uint8_t, 4> sevenBitCommand(std::uint8_t command, int channel, int value) {
    return {command, static_cast<std::uint8_t>(channel), static_cast<std::uint8_t>(value & 0x7F),
            static_cast<std::uint8_t>((value >> 7) & 0x7F)};
}

}  // namespace

std::array<std::uint8_t, 4> setTarget(int channel, int quarterMicroseconds) {
    checkChannel(channel);
    checkValue(quarterMicroseconds, "target");
    return sevenBitCommand(kSetTarget, channel, quarterMicroseconds);
}

std::array<std::uint8_t, 4> setSpeed(int channel, int speed) {
    checkChannel(channel);
    checkValue(speed, "speed");
    return sevenBitCommand(kSetSpeed, channel, speed);
}

std::array<std::uint8_t, 2> getPosition(int channel) {
    checkChannel(channel);
    return {kGetPosition, static_cast<std::uint8_t>(channel)};
}

std::vector<std::string> describeErrors(std::uint16_t bits) {
    static const char* const names[] = {
        "serial signal error", "serial overrun error",    "serial RX buffer full",
        "serial CRC error",    "serial protocol error",   "serial time-out error",
        "script stack error",  "script call stack error", "script program counter error"};
    std::vector<std::string> errors;
    for (int bit = 0; bit < 16; ++bit) {
        if ((bits & (1u << bit)) != 0) {
            errors.push_back(bit < 9 ? names[bit] : "unknown error bit " + std::to_string(bit));
        }
    }
    return errors;
}

int toQuarterMicroseconds(double microseconds) {
    return static_cast<int>(std::lround(microseconds * 4.0));
}

int speedUnits(double microsecondsPerSecond) {
    // us/s -> quarter-us per 10 ms: * 4 quarters / 100 ticks per second.
    const int units = static_cast<int>(std::floor(microsecondsPerSecond * 4.0 / 100.0));
    return units < 1 ? 1 : (units > kMaxValue ? kMaxValue : units);
}

}  // namespace fm::robot::maestro
