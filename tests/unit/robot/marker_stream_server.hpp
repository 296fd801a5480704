#pragma once
// A simulated marker tracker: a TCP server on 127.0.0.1 that streams the marker protocol
// (facemap/robot/tracker_stream.hpp) as a tracking program would, one frame per period, with
// positions from a function the test gives (for example computed from a simulated servo
// controller's positions). It can fall silent, send bad lines, drop its clients, and stop
// and start listening on the same port, like a tracking program that is restarted.

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "facemap/core/mesh.hpp"

class MarkerStreamServer {
  public:
    // Called once per period on the server's thread with the seconds since the last call.
    using FrameFunction = std::function<fm::Positions(double elapsed)>;

    MarkerStreamServer(std::vector<std::string> names, FrameFunction frame, double period = 0.01);
    ~MarkerStreamServer();
    MarkerStreamServer(const MarkerStreamServer&) = delete;
    MarkerStreamServer& operator=(const MarkerStreamServer&) = delete;

    [[nodiscard]] int port() const { return port_; }
    [[nodiscard]] std::string address() const;  // "tcp://127.0.0.1:PORT"
    void setSending(bool sending) { sending_ = sending; }
    // Frames sent to clients before the stream falls silent (negative: never).
    void silenceAfter(int frames) { silenceAfter_ = frames; }
    // What a new client gets first (default: the header naming the markers).
    void setGreeting(std::string text);
    // Sent as is to every client before the next frame.
    void inject(std::string text);
    void dropClients();
    void stopListening();
    void listenAgain();
    [[nodiscard]] int accepted() const { return accepted_; }
    [[nodiscard]] int framesSent() const { return framesSent_; }

  private:
    void serve();
    void openListener();
    void sendToAll(const std::string& text);

    std::vector<std::string> names_;
    FrameFunction frame_;
    double period_;
    int port_ = 0;
    int listener_ = -1;
    std::vector<int> clients_;
    std::mutex mutex_;
    std::string greeting_;
    std::string injected_;
    bool dropRequested_ = false;
    bool stopRequested_ = false;
    bool listenRequested_ = false;
    std::atomic<bool> sending_{true};
    std::atomic<int> silenceAfter_{-1};
    std::atomic<int> accepted_{0};
    std::atomic<int> framesSent_{0};
    std::atomic<bool> stop_{false};
    std::thread thread_;
};
