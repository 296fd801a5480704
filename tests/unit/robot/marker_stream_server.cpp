#include "marker_stream_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>

#include "facemap/robot/tracker_stream.hpp"

namespace {
double seconds() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}
}  // namespace

MarkerStreamServer::MarkerStreamServer(std::vector<std::string> names, FrameFunction frame,
                                       double period)
    : names_(std::move(names)), frame_(std::move(frame)), period_(period) {
    greeting_ = "# simulated marker tracker\n" + fm::robot::formatMarkerHeader(names_);
    openListener();
    thread_ = std::thread([this] { serve(); });
}

MarkerStreamServer::~MarkerStreamServer() {
    stop_ = true;
    thread_.join();
    for (int client : clients_) {
        close(client);
    }
    if (listener_ >= 0) {
        close(listener_);
    }
}

std::string MarkerStreamServer::address() const {
    return "tcp://127.0.0.1:" + std::to_string(port_);
}

void MarkerStreamServer::openListener() {
    listener_ = socket(AF_INET, SOCK_STREAM, 0);
    if (listener_ < 0) {
        throw std::runtime_error("no socket");
    }
    const int yes = 1;
    setsockopt(listener_, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = htons(static_cast<std::uint16_t>(port_));  // 0 the first time: any
    if (bind(listener_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
        listen(listener_, 4) != 0) {
        throw std::runtime_error("cannot listen on 127.0.0.1");
    }
    socklen_t length = sizeof address;
    getsockname(listener_, reinterpret_cast<sockaddr*>(&address), &length);
    port_ = ntohs(address.sin_port);
    fcntl(listener_, F_SETFL, O_NONBLOCK);
}

void MarkerStreamServer::setGreeting(std::string text) {
    std::lock_guard lock(mutex_);
    greeting_ = std::move(text);
}

void MarkerStreamServer::inject(std::string text) {
    std::lock_guard lock(mutex_);
    injected_ += text;
}

void MarkerStreamServer::dropClients() {
    std::lock_guard lock(mutex_);
    dropRequested_ = true;
}

void MarkerStreamServer::stopListening() {
    std::lock_guard lock(mutex_);
    stopRequested_ = true;
    dropRequested_ = true;
}

void MarkerStreamServer::listenAgain() {
    std::lock_guard lock(mutex_);
    listenRequested_ = true;
}

void MarkerStreamServer::sendToAll(const std::string& text) {
    for (int client : clients_) {
        (void)!send(client, text.data(), text.size(), MSG_NOSIGNAL);
    }
}

void MarkerStreamServer::serve() {
    double last = seconds();
    const double start = last;
    while (!stop_) {
        usleep(static_cast<useconds_t>(period_ * 1e6));
        const double now = seconds();
        const fm::Positions markers = frame_(now - last);
        last = now;
        std::string injected;
        std::string greeting;
        {
            std::lock_guard lock(mutex_);
            if (dropRequested_) {
                for (int client : clients_) {
                    close(client);
                }
                clients_.clear();
                dropRequested_ = false;
            }
            if (stopRequested_ && listener_ >= 0) {
                close(listener_);
                listener_ = -1;
                stopRequested_ = false;
            }
            if (listenRequested_ && listener_ < 0) {
                openListener();
                listenRequested_ = false;
            }
            injected.swap(injected_);
            greeting = greeting_;
        }
        if (listener_ >= 0) {
            const int client = accept(listener_, nullptr, nullptr);
            if (client >= 0) {
                ++accepted_;
                clients_.push_back(client);
                (void)!send(client, greeting.data(), greeting.size(), MSG_NOSIGNAL);
            }
        }
        if (!injected.empty()) {
            sendToAll(injected);
        }
        const bool silenced = silenceAfter_ >= 0 && framesSent_ >= silenceAfter_;
        if (sending_ && !silenced && !clients_.empty()) {
            sendToAll(fm::robot::formatMarkerFrame(now - start, markers));
            ++framesSent_;
        }
    }
}
