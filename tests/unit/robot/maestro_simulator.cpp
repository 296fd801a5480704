#include "maestro_simulator.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <stdexcept>

#include "facemap/robot/maestro_protocol.hpp"

namespace maestro = fm::robot::maestro;

namespace {
double seconds() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}
}  // namespace

MaestroSimulator::MaestroSimulator()
    : position_(24, 6000.0), target_(24, 6000), speed_(24, 0), lastAdvance_(seconds()) {
    master_ = posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) {
        throw std::runtime_error("no pseudo-terminal");
    }
    path_ = ptsname(master_);
    termios raw{};
    tcgetattr(master_, &raw);
    cfmakeraw(&raw);
    tcsetattr(master_, TCSANOW, &raw);
    thread_ = std::thread([this] { serve(); });
}

MaestroSimulator::~MaestroSimulator() {
    stop_ = true;
    thread_.join();
    close(master_);
}

void MaestroSimulator::setErrorBits(std::uint16_t bits) {
    std::lock_guard lock(mutex_);
    errors_ = bits;
}

int MaestroSimulator::target(int channel) {
    std::lock_guard lock(mutex_);
    return target_[static_cast<std::size_t>(channel)];
}

int MaestroSimulator::position(int channel) {
    std::lock_guard lock(mutex_);
    advance();
    return static_cast<int>(position_[static_cast<std::size_t>(channel)] + 0.5);
}

int MaestroSimulator::speed(int channel) {
    std::lock_guard lock(mutex_);
    return speed_[static_cast<std::size_t>(channel)];
}

std::vector<std::uint8_t> MaestroSimulator::received() {
    std::lock_guard lock(mutex_);
    return received_;
}

// Servos move at their speed limit (quarter-us per 10 ms) or, unlimited, at 4000 per second.
void MaestroSimulator::advance() {
    const double now = seconds();
    const double ticks = (now - lastAdvance_) * 100.0;
    lastAdvance_ = now;
    for (std::size_t c = 0; c < position_.size(); ++c) {
        const double step = (speed_[c] > 0 ? speed_[c] : 40) * ticks;
        position_[c] =
            std::clamp(static_cast<double>(target_[c]), position_[c] - step, position_[c] + step);
    }
}

std::size_t MaestroSimulator::lengthOf(std::uint8_t command) const {
    switch (command) {
        case maestro::kSetTarget:
        case maestro::kSetSpeed:
            return 4;
        case maestro::kGetPosition:
            return 2;
        default:
            return 1;  // get moving state, get errors, and anything unknown
    }
}

void MaestroSimulator::handle(const std::vector<std::uint8_t>& command) {
    std::vector<std::uint8_t> reply;
    {
        std::lock_guard lock(mutex_);
        advance();
        switch (command[0]) {
            case maestro::kSetTarget:
                target_[command[1]] = maestro::decodeSevenBitPair(command[2], command[3]);
                break;
            case maestro::kSetSpeed:
                speed_[command[1]] = maestro::decodeSevenBitPair(command[2], command[3]);
                break;
            case maestro::kGetPosition: {
                const int p = static_cast<int>(position_[command[1]] + 0.5);
                reply = {static_cast<std::uint8_t>(p & 0xFF), static_cast<std::uint8_t>(p >> 8)};
                break;
            }
            case maestro::kGetMovingState: {
                bool moving = false;
                for (std::size_t c = 0; c < position_.size(); ++c) {
                    moving = moving || std::abs(position_[c] - target_[c]) > 0.5;
                }
                reply = {static_cast<std::uint8_t>(moving ? 1 : 0)};
                break;
            }
            case maestro::kGetErrors:
                reply = {static_cast<std::uint8_t>(errors_ & 0xFF),
                         static_cast<std::uint8_t>(errors_ >> 8)};
                errors_ = 0;  // the device clears them once read
                break;
            default:
                errors_ |= 1u << 4;  // serial protocol error, as the device flags it
                break;
        }
    }
    if (!reply.empty()) {
        (void)!write(master_, reply.data(), reply.size());
    }
}

void MaestroSimulator::serve() {
    std::vector<std::uint8_t> pending;
    while (!stop_) {
        pollfd descriptor{master_, POLLIN, 0};
        const int ready = poll(&descriptor, 1, 20);
        if (ready <= 0 || (descriptor.revents & POLLIN) == 0) {
            if (ready > 0) {
                usleep(10000);  // POLLHUP while nobody has the slave side open
            }
            continue;
        }
        std::uint8_t buffer[256];
        const ssize_t count = read(master_, buffer, sizeof buffer);
        if (count <= 0) {
            usleep(10000);
            continue;
        }
        {
            std::lock_guard lock(mutex_);
            received_.insert(received_.end(), buffer, buffer + count);
        }
        if (!answering_) {
            ignored_ += static_cast<int>(count);
            continue;  // a device that is unplugged or hung: nothing comes back
        }
        pending.insert(pending.end(), buffer, buffer + count);
        while (!pending.empty() && pending.size() >= lengthOf(pending[0])) {
            const std::size_t length = lengthOf(pending[0]);
            handle({pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(length)});
            pending.erase(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(length));
        }
    }
}
