#pragma once
// A simulated Pololu Maestro on a pseudo-terminal: the test opens the master side, the driver
// opens the slave path as it would /dev/ttyACM0. It answers the compact protocol as the device
// does, moves its servos towards their targets at their speed limits, and can fall silent.

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

class MaestroSimulator {
  public:
    MaestroSimulator();  // throws std::runtime_error if no pseudo-terminal is available
    ~MaestroSimulator();
    MaestroSimulator(const MaestroSimulator&) = delete;
    MaestroSimulator& operator=(const MaestroSimulator&) = delete;

    [[nodiscard]] const std::string& path() const { return path_; }
    void setAnswering(bool answering) { answering_ = answering; }
    void setErrorBits(std::uint16_t bits);
    // Per channel, in quarter-microseconds.
    [[nodiscard]] int target(int channel);
    [[nodiscard]] int position(int channel);
    [[nodiscard]] int speed(int channel);
    [[nodiscard]] std::vector<std::uint8_t> received();  // every byte, in order
    [[nodiscard]] int commandsIgnored() const { return ignored_; }

  private:
    void serve();
    void handle(const std::vector<std::uint8_t>& command);
    void advance();
    [[nodiscard]] std::size_t lengthOf(std::uint8_t command) const;

    int master_ = -1;
    std::string path_;
    std::thread thread_;
    std::atomic<bool> stop_{false};
    std::atomic<bool> answering_{true};
    std::atomic<int> ignored_{0};
    std::mutex mutex_;
    std::vector<double> position_;  // quarter-us
    std::vector<int> target_;
    std::vector<int> speed_;  // quarter-us per 10 ms, 0 = unlimited
    std::uint16_t errors_ = 0;
    std::vector<std::uint8_t> received_;
    double lastAdvance_ = 0.0;
};
