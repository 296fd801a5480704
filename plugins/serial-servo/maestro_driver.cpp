#include "maestro_driver.hpp"

#include <QSerialPort>
#include <cmath>
#include <cstdio>
#include <optional>

#include "facemap/robot/maestro_protocol.hpp"

namespace fm::robot {
namespace {

const char* const kOrigin = "serial-servo config";

double number(const nlohmann::json& object, const char* key, const std::string& field,
              std::optional<double> fallback = std::nullopt) {
    if (!object.contains(key)) {
        if (fallback) {
            return *fallback;
        }
        throw Error::atField(kOrigin, field + "/" + key, "is missing");
    }
    const nlohmann::json& value = object.at(key);
    if (!value.is_number() || !std::isfinite(value.get<double>())) {
        throw Error::atField(kOrigin, field + "/" + key, "must be a number");
    }
    return value.get<double>();
}

std::string hex(std::uint8_t byte) {
    char text[8];
    std::snprintf(text, sizeof text, "0x%02X", byte);
    return text;
}

}  // namespace

MaestroConfig maestroConfigFromJson(const nlohmann::json& config) {
    if (!config.is_object()) {
        throw Error::atField(kOrigin, "/", "must be a JSON object");
    }
    MaestroConfig result;
    if (!config.contains("port") || !config.at("port").is_string() ||
        config.at("port").get<std::string>().empty()) {
        throw Error::atField(kOrigin, "/port", "must name the serial port, e.g. /dev/ttyACM0");
    }
    result.port = config.at("port").get<std::string>();
    result.baud = static_cast<int>(number(config, "baud", "", 115200.0));
    result.timeoutMs = static_cast<int>(number(config, "timeout_ms", "", 200.0));
    if (result.timeoutMs <= 0 || result.baud <= 0) {
        throw Error::atField(kOrigin, "/timeout_ms", "baud and timeout_ms must be positive");
    }
    if (config.contains("tracker") && !config.at("tracker").is_null() &&
        config.at("tracker") != "") {
        result.tracker = trackerLinkFromJson(config.at("tracker"), kOrigin, "/tracker");
    }
    if (config.contains("device_speed_limit")) {
        result.deviceSpeedLimit = config.at("device_speed_limit").get<bool>();
    }
    if (!config.contains("channels") || !config.at("channels").is_array() ||
        config.at("channels").empty()) {
        throw Error::atField(kOrigin, "/channels", "must list at least one channel");
    }
    const nlohmann::json& channels = config.at("channels");
    for (std::size_t i = 0; i < channels.size(); ++i) {
        const std::string field = "/channels/" + std::to_string(i);
        const nlohmann::json& entry = channels[i];
        if (!entry.is_object()) {
            throw Error::atField(kOrigin, field, "must be an object");
        }
        MaestroChannel channel;
        channel.channel = static_cast<int>(number(entry, "channel", field));
        if (channel.channel < 0 || channel.channel > maestro::kMaxChannel) {
            throw Error::atField(kOrigin, field + "/channel", "must be 0..23");
        }
        if (!entry.contains("name") || !entry.at("name").is_string()) {
            throw Error::atField(kOrigin, field + "/name", "must be the actuator's name");
        }
        Actuator& a = channel.actuator;
        a.name = entry.at("name").get<std::string>();
        a.minimum = number(entry, "min_us", field);
        a.maximum = number(entry, "max_us", field);
        a.neutral = number(entry, "neutral_us", field, (a.minimum + a.maximum) / 2.0);
        a.maxSpeed = number(entry, "max_speed_us_per_s", field);
        a.unit = "us";
        // The device takes 0 .. 4095.75 us; 0 itself means "off", so targets stay above it.
        if (!(a.minimum > 0 && a.minimum <= a.neutral && a.neutral <= a.maximum &&
              a.maximum <= maestro::kMaxValue / 4.0 && a.maxSpeed > 0)) {
            throw Error::atField(kOrigin, field,
                                 "needs 0 < min_us <= neutral_us <= max_us <= 4095 and "
                                 "max_speed_us_per_s > 0");
        }
        result.channels.push_back(std::move(channel));
    }
    return result;
}

MaestroDriver::MaestroDriver(MaestroConfig config) : config_(std::move(config)) {
    if (config_.tracker) {
        tracker_ = makeStreamTracker(*config_.tracker);
    }
}

MaestroDriver::~MaestroDriver() {
    disconnect();
}

std::vector<Actuator> MaestroDriver::actuators() const {
    std::vector<Actuator> list;
    for (const MaestroChannel& c : config_.channels) {
        list.push_back(c.actuator);
    }
    return list;
}

bool MaestroDriver::connected() const {
    return port_ && port_->isOpen();
}

void MaestroDriver::connect() {
    if (connected()) {
        return;
    }
    port_ = std::make_unique<QSerialPort>();
    port_->setPortName(QString::fromStdString(config_.port));
    port_->setBaudRate(config_.baud);
    port_->setDataBits(QSerialPort::Data8);
    port_->setParity(QSerialPort::NoParity);
    port_->setStopBits(QSerialPort::OneStop);
    port_->setFlowControl(QSerialPort::NoFlowControl);
    if (!port_->open(QIODevice::ReadWrite)) {
        const std::string reason = port_->errorString().toStdString();
        port_.reset();
        throw Error::inFile(config_.port, "cannot open the serial port: " + reason);
    }
    if (config_.deviceSpeedLimit) {
        for (const MaestroChannel& c : config_.channels) {
            const auto bytes =
                maestro::setSpeed(c.channel, maestro::speedUnits(c.actuator.maxSpeed));
            write(bytes.data(), bytes.size(), "set speed");
        }
    }
}

void MaestroDriver::disconnect() {
    if (tracker_) {
        tracker_->disconnect();
    }
    if (port_) {
        port_->close();
        port_.reset();
    }
}

void MaestroDriver::requireOpen(const std::string& what) const {
    if (!connected()) {
        throw Error::inFile(config_.port, "serial-servo is not connected (" + what + ")");
    }
}

void MaestroDriver::write(const std::uint8_t* bytes, std::size_t size, const std::string& what) {
    requireOpen(what);
    const auto written =
        port_->write(reinterpret_cast<const char*>(bytes), static_cast<qint64>(size));
    if (written != static_cast<qint64>(size)) {
        throw Error::inFile(config_.port,
                            "writing '" + what + "' failed: " + port_->errorString().toStdString());
    }
    while (port_->bytesToWrite() > 0) {
        if (!port_->waitForBytesWritten(config_.timeoutMs)) {
            throw DriverTimeout("serial port " + config_.port + " took more than " +
                                std::to_string(config_.timeoutMs) + " ms to send '" + what + "'");
        }
    }
}

std::vector<std::uint8_t> MaestroDriver::read(std::size_t size, const std::string& what) {
    requireOpen(what);
    QByteArray answer;
    while (static_cast<std::size_t>(answer.size()) < size) {
        if (port_->bytesAvailable() == 0 && !port_->waitForReadyRead(config_.timeoutMs)) {
            throw DriverTimeout("no answer on " + config_.port + " within " +
                                std::to_string(config_.timeoutMs) + " ms to '" + what + "'");
        }
        answer += port_->read(static_cast<qint64>(size) - answer.size());
    }
    return {answer.begin(), answer.end()};
}

void MaestroDriver::sendTargets(const Eigen::VectorXd& targets) {
    if (targets.size() != static_cast<Eigen::Index>(config_.channels.size())) {
        throw Error("serial-servo: expected " + std::to_string(config_.channels.size()) +
                    " targets");
    }
    std::vector<std::uint8_t> bytes;
    for (std::size_t i = 0; i < config_.channels.size(); ++i) {
        const auto command = maestro::setTarget(
            config_.channels[i].channel,
            maestro::toQuarterMicroseconds(targets[static_cast<Eigen::Index>(i)]));
        bytes.insert(bytes.end(), command.begin(), command.end());
    }
    write(bytes.data(), bytes.size(), "set target (0x84)");
}

Eigen::VectorXd MaestroDriver::readPositions() {
    requireOpen("get position");
    port_->readAll();  // drop late answers to an earlier, timed-out query
    Eigen::VectorXd positions(static_cast<Eigen::Index>(config_.channels.size()));
    for (std::size_t i = 0; i < config_.channels.size(); ++i) {
        const int channel = config_.channels[i].channel;
        const auto query = maestro::getPosition(channel);
        const std::string what =
            "get position (" + hex(query[0]) + ") of channel " + std::to_string(channel);
        write(query.data(), query.size(), what);
        const auto reply = read(2, what);
        positions[static_cast<Eigen::Index>(i)] = maestro::decodeWord(reply[0], reply[1]) / 4.0;
    }
    return positions;
}

bool MaestroDriver::moving() {
    requireOpen("get moving state");
    port_->readAll();
    const std::uint8_t query = maestro::kGetMovingState;
    write(&query, 1, "get moving state (0x93)");
    const auto reply = read(1, "get moving state (0x93)");
    if (reply[0] > 1) {
        throw Error::inFile(config_.port, "the moving state answer was " + hex(reply[0]) +
                                              ", not 0x00 or 0x01: is this a Maestro?");
    }
    return reply[0] == 1;
}

std::vector<std::string> MaestroDriver::readErrors() {
    requireOpen("get errors");
    port_->readAll();
    const std::uint8_t query = maestro::kGetErrors;
    write(&query, 1, "get errors (0xA1)");
    const auto reply = read(2, "get errors (0xA1)");
    return maestro::describeErrors(
        static_cast<std::uint16_t>(maestro::decodeWord(reply[0], reply[1])));
}

Positions MaestroDriver::measureMarkers() {
    if (tracker_) {
        return tracker_->measure().positions;
    }
    throw Error::inFile(config_.port,
                        "serial-servo drives servos and has no marker tracker: it cannot "
                        "measure a face (set \"tracker\" to the address of a marker stream)");
}

}  // namespace fm::robot
