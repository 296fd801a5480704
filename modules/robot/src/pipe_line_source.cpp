#include "facemap/robot/pipe_line_source.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

namespace fm::robot {
namespace {

constexpr std::size_t kLongestLine = 1 << 20;

class PipeLineSource final : public LineSource {
  public:
    explicit PipeLineSource(std::string path) : path_(std::move(path)) {}
    ~PipeLineSource() override { close(); }

    [[nodiscard]] std::string address() const override { return "pipe:" + path_; }

    void open(double) override {
        close();
        // Non-blocking: opening a pipe nobody writes to yet must not hang.
        descriptor_ = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
        if (descriptor_ < 0) {
            throw Error::inFile("marker tracker " + address(),
                                std::string("cannot open: ") + std::strerror(errno));
        }
        buffer_.clear();
    }

    void close() override {
        if (descriptor_ >= 0) {
            ::close(descriptor_);
        }
        descriptor_ = -1;
    }

    [[nodiscard]] bool isOpen() const override { return descriptor_ >= 0; }

    [[nodiscard]] std::optional<std::string> readLine(double timeoutSeconds) override {
        using Steady = std::chrono::steady_clock;
        const Steady::time_point deadline =
            Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                std::chrono::duration<double>(std::max(0.0, timeoutSeconds)));
        bool looked = false;
        while (descriptor_ >= 0) {
            if (const std::size_t end = buffer_.find('\n'); end != std::string::npos) {
                std::string line = buffer_.substr(0, end);
                buffer_.erase(0, end + 1);
                return line;
            }
            if (buffer_.size() > kLongestLine) {
                throw Error::inFile("marker tracker " + address(),
                                    "sent more than 1 MiB without a line break: is this the "
                                    "marker protocol?");
            }
            const double left = std::chrono::duration<double>(deadline - Steady::now()).count();
            if (left <= 0.0 && looked) {
                return std::nullopt;
            }
            looked = true;
            pollfd wanted{descriptor_, POLLIN, 0};
            const int ready =
                ::poll(&wanted, 1, static_cast<int>(std::ceil(std::max(0.0, left) * 1000.0)));
            if (ready <= 0) {
                continue;
            }
            char chunk[4096];
            const ssize_t count = ::read(descriptor_, chunk, sizeof chunk);
            if (count > 0) {
                buffer_.append(chunk, static_cast<std::size_t>(count));
            } else if (count == 0 || errno == EAGAIN) {
                // No writer just now (a pipe reports that at once, again and again): wait a
                // little rather than spin; a writer that comes back is read on.
                std::this_thread::sleep_for(std::chrono::milliseconds(5));
            } else if (errno != EINTR) {
                throw Error::inFile("marker tracker " + address(),
                                    std::string("cannot read: ") + std::strerror(errno));
            }
        }
        return std::nullopt;
    }

  private:
    std::string path_;
    int descriptor_ = -1;
    std::string buffer_;
};

}  // namespace

std::unique_ptr<LineSource> makePipeLineSource(const std::string& path) {
    return std::make_unique<PipeLineSource>(path);
}

}  // namespace fm::robot
