#pragma once
// The Pololu Maestro servo controller's compact serial protocol, as bytes (Pololu Maestro
// Servo Controller User's Guide, "Serial Servo Commands"). Every multi-byte value is little
// endian; values sent to the device are split into two 7-bit bytes because a byte with the
// top bit set starts a command.
//
//   Set target      0x84, channel, target & 0x7F, (target >> 7) & 0x7F
//                   target in quarter-microseconds (6000 = 1500 us), 0 = stop sending pulses
//   Set speed       0x87, channel, speed & 0x7F, (speed >> 7) & 0x7F
//                   speed in (0.25 us) / (10 ms), 0 = unlimited
//   Get position    0x90, channel          -> 2 bytes: position low, high (quarter-us)
//   Get moving state 0x93                  -> 1 byte: 0x00 no servo moving, 0x01 some moving
//   Get errors      0xA1                   -> 2 bytes: error bits low, high (then cleared)
//
// Error bits: 0 serial signal, 1 serial overrun, 2 serial RX buffer full, 3 serial CRC,
// 4 serial protocol, 5 serial time-out, 6 script stack, 7 script call stack, 8 script
// program counter.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fm::robot::maestro {

inline constexpr std::uint8_t kSetTarget = 0x84;
inline constexpr std::uint8_t kSetSpeed = 0x87;
inline constexpr std::uint8_t kGetPosition = 0x90;
inline constexpr std::uint8_t kGetMovingState = 0x93;
inline constexpr std::uint8_t kGetErrors = 0xA1;
inline constexpr int kMaxChannel = 23;    // the 24-channel Maestro
inline constexpr int kMaxValue = 0x3FFF;  // 14 bits

// Throw fm::Error for a channel outside [0, 23] or a value outside [0, 16383].
[[nodiscard]] std::array<std::uint8_t, 4> setTarget(int channel, int quarterMicroseconds);
[[nodiscard]] std::array<std::uint8_t, 4> setSpeed(int channel, int speed);
[[nodiscard]] std::array<std::uint8_t, 2> getPosition(int channel);

[[nodiscard]] inline int decodeWord(std::uint8_t low, std::uint8_t high) {
    return static_cast<int>(low) | (static_cast<int>(high) << 8);
}
// The 7-bit pairs of set target / set speed back into a value (the simulator's side).
[[nodiscard]] inline int decodeSevenBitPair(std::uint8_t low, std::uint8_t high) {
    return static_cast<int>(low & 0x7F) | (static_cast<int>(high & 0x7F) << 7);
}
[[nodiscard]] std::vector<std::string> describeErrors(std::uint16_t bits);

// Microseconds <-> the device's quarter-microseconds, rounded to the nearest.
[[nodiscard]] int toQuarterMicroseconds(double microseconds);
// A speed limit in us per second as the device's (0.25 us) / (10 ms) units, rounded down
// so the device's own limit is never above ours; at least 1 (0 would mean unlimited).
[[nodiscard]] int speedUnits(double microsecondsPerSecond);

}  // namespace fm::robot::maestro
