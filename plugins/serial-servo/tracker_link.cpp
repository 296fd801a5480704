#include "tracker_link.hpp"

#include <QSerialPort>
#include <QTcpSocket>
#include <chrono>
#include <cmath>

#include "facemap/robot/pipe_line_source.hpp"

namespace fm::robot {
namespace {

// A line longer than this is not the marker protocol (a wrong program on the port).
constexpr qint64 kLongestLine = 1 << 20;

class QtDeviceLink final : public LineSource {
  public:
    explicit QtDeviceLink(TrackerLinkConfig config)
        : config_(std::move(config)), address_(config_.address()) {}
    ~QtDeviceLink() override { close(); }

    [[nodiscard]] std::string address() const override { return address_; }

    void open(double timeoutSeconds) override {
        close();
        const std::string origin = "marker tracker " + address_;
        if (config_.kind == TrackerLinkConfig::Kind::Tcp) {
            auto socket = std::make_unique<QTcpSocket>();
            socket->connectToHost(QString::fromStdString(config_.host),
                                  static_cast<quint16>(config_.port));
            if (!socket->waitForConnected(toMilliseconds(timeoutSeconds))) {
                throw Error::inFile(origin,
                                    "cannot connect: " + socket->errorString().toStdString() +
                                        " (is the tracking program running?)");
            }
            socket_ = socket.get();
            device_ = std::move(socket);
        } else {
            auto port = std::make_unique<QSerialPort>();
            port->setPortName(QString::fromStdString(config_.device));
            port->setBaudRate(config_.baud);
            if (!port->open(QIODevice::ReadOnly)) {
                throw Error::inFile(
                    origin, "cannot open the serial port: " + port->errorString().toStdString());
            }
            device_ = std::move(port);
        }
    }

    void close() override {
        if (device_) {
            device_->close();
        }
        socket_ = nullptr;
        device_.reset();
    }

    [[nodiscard]] bool isOpen() const override {
        if (!device_ || !device_->isOpen()) {
            return false;
        }
        // Lines that came before the other side closed can still be read.
        return socket_ == nullptr || socket_->state() == QAbstractSocket::ConnectedState ||
               device_->canReadLine();
    }

    [[nodiscard]] std::optional<std::string> readLine(double timeoutSeconds) override {
        using Steady = std::chrono::steady_clock;
        const Steady::time_point deadline =
            Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                std::chrono::duration<double>(std::max(0.0, timeoutSeconds)));
        bool polled = false;
        while (device_) {
            if (device_->canReadLine()) {
                QByteArray line = device_->readLine();
                if (line.endsWith('\n')) {
                    line.chop(1);
                }
                return line.toStdString();
            }
            if (device_->bytesAvailable() > kLongestLine) {
                throw Error::inFile("marker tracker " + address_,
                                    "sent more than 1 MiB without a line break: is this the "
                                    "marker protocol?");
            }
            if (!isOpen()) {
                return std::nullopt;
            }
            const double left = std::chrono::duration<double>(deadline - Steady::now()).count();
            if (left <= 0.0) {
                if (polled) {
                    return std::nullopt;
                }
                polled = true;  // one look even with no time left: what has arrived counts
            }
            (void)device_->waitForReadyRead(toMilliseconds(left));
        }
        return std::nullopt;
    }

  private:
    static int toMilliseconds(double seconds) {
        return static_cast<int>(std::ceil(std::max(0.0, seconds) * 1000.0));
    }

    TrackerLinkConfig config_;
    std::string address_;
    std::unique_ptr<QIODevice> device_;
    QTcpSocket* socket_ = nullptr;  // device_ when it is a socket
};

}  // namespace

std::string TrackerLinkConfig::address() const {
    switch (kind) {
        case Kind::Tcp:
            return "tcp://" + host + ":" + std::to_string(port);
        case Kind::Serial:
            return "serial:" + device;
        case Kind::Pipe:
            break;
    }
    return "pipe:" + device;
}

TrackerLinkConfig trackerLinkFromJson(const nlohmann::json& setting, const std::string& origin,
                                      const std::string& field) {
    TrackerLinkConfig config;
    std::string text;
    std::string textField = field;
    if (setting.is_string()) {
        text = setting.get<std::string>();
    } else if (setting.is_object()) {
        for (const auto& [key, value] : setting.items()) {
            if (key == "address" && value.is_string()) {
                text = value.get<std::string>();
            } else if ((key == "timeout_ms" || key == "baud") && value.is_number() &&
                       value.get<double>() > 0 && std::isfinite(value.get<double>())) {
                (key == "baud" ? config.baud : config.timeoutMs) =
                    static_cast<int>(value.get<double>());
            } else {
                throw Error::atField(origin, field + "/" + key,
                                     key == "address" || key == "timeout_ms" || key == "baud"
                                         ? "has the wrong type (address: text; timeout_ms, "
                                           "baud: positive numbers)"
                                         : "unknown (known: address, timeout_ms, baud)");
            }
        }
        textField = field + "/address";
    } else {
        throw Error::atField(origin, field,
                             "must be the tracker's address (\"tcp://127.0.0.1:5555\") or "
                             "{\"address\": ..., \"timeout_ms\": ...}");
    }
    const bool serial = text.rfind("serial:", 0) == 0;
    if (serial || text.rfind("pipe:", 0) == 0) {
        config.kind = serial ? TrackerLinkConfig::Kind::Serial : TrackerLinkConfig::Kind::Pipe;
        config.device = text.substr(serial ? 7 : 5);
        if (config.device.empty()) {
            throw Error::atField(
                origin, textField,
                "needs a path, e.g. serial:/dev/ttyUSB0 or pipe:/tmp/markers.fifo");
        }
        return config;
    }
    std::string rest = text.rfind("tcp://", 0) == 0 ? text.substr(6) : text;
    const std::size_t colon = rest.rfind(':');
    std::size_t used = 0;
    int port = 0;
    if (colon != std::string::npos && colon > 0 && colon + 1 < rest.size()) {
        try {
            port = std::stoi(rest.substr(colon + 1), &used);
        } catch (const std::exception&) {
            used = 0;
        }
    }
    if (colon == std::string::npos || colon == 0 || used != rest.size() - colon - 1 || port < 1 ||
        port > 65535) {
        throw Error::atField(origin, textField,
                             "'" + text +
                                 "' is not a tracker address: use tcp://HOST:PORT "
                                 "(port 1-65535), serial:/dev/DEVICE or pipe:/PATH");
    }
    config.host = rest.substr(0, colon);
    config.port = port;
    return config;
}

std::unique_ptr<LineSource> makeTrackerLink(const TrackerLinkConfig& config) {
    if (config.kind == TrackerLinkConfig::Kind::Pipe) {
        return makePipeLineSource(config.device);
    }
    return std::make_unique<QtDeviceLink>(config);
}

std::unique_ptr<StreamMarkerTracker> makeStreamTracker(const TrackerLinkConfig& config) {
    return std::make_unique<StreamMarkerTracker>(makeTrackerLink(config),
                                                 config.timeoutMs / 1000.0);
}

}  // namespace fm::robot
