#pragma once
// The two-servo Maestro set-up the serial-servo tests drive: the jaw on channel 0, a lip
// corner on channel 3.

#include <string>

#include <nlohmann/json.hpp>

inline nlohmann::json twoServoConfig(const std::string& port) {
    return {{"port", port},
            {"timeout_ms", 1000},  // generous: the machine may be busy
            {"channels",
             {{{"channel", 0},
               {"name", "jaw_open"},
               {"min_us", 1200},
               {"max_us", 1800},
               {"neutral_us", 1500},
               {"max_speed_us_per_s", 2000}},
              {{"channel", 3},
               {"name", "lip_corner_left"},
               {"min_us", 1000},
               {"max_us", 2000},
               {"neutral_us", 1500},
               {"max_speed_us_per_s", 4000}}}}};
}
