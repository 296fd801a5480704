#include "sim_robot.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>

namespace fm::robot {
namespace {

enum Part {
    Shell,
    BrowLeft,
    BrowRight,
    LidLeft,
    LidRight,
    Chin,
    UpperLip,
    LowerLip,
    CornerLeft,
    CornerRight
};

enum ActuatorIndex {
    BrowRaiseLeft,
    BrowRaiseRight,
    BrowTiltLeft,
    BrowTiltRight,
    LidLeftAngle,
    LidRightAngle,
    JawOpen,
    LipCornerLeft,
    LipCornerRight,
    ActuatorCount
};

constexpr double kDegree = 3.14159265358979323846 / 180.0;

// The skull's surface: a gently curved shell facing +Z.
double surfaceZ(double x, double y) {
    return 45.0 - 0.006 * x * x - 0.002 * y * y;
}

const Eigen::Vector3d kEyeLeft(30.0, 14.0, surfaceZ(30.0, 14.0) - 6.0);
const Eigen::Vector3d kEyeRight(-30.0, 14.0, surfaceZ(-30.0, 14.0) - 6.0);
const Eigen::Vector3d kJawPivot(0.0, -10.0, -70.0);
const Eigen::Vector3d kLeverLeft(42.0, -58.0, surfaceZ(42.0, -58.0));
const Eigen::Vector3d kLeverRight(-42.0, -58.0, surfaceZ(-42.0, -58.0));
constexpr double kBrowOuterX = 48.0;
constexpr double kBrowY = 34.0;

Eigen::Vector3d rotated(const Eigen::Vector3d& p, const Eigen::Vector3d& pivot,
                        const Eigen::Vector3d& axis, double radians) {
    return pivot + Eigen::AngleAxisd(radians, axis) * (p - pivot);
}

std::vector<Actuator> defaultActuators() {
    return {{"brow_raise_left", -4.0, 8.0, 40.0, 0.0, "mm"},
            {"brow_raise_right", -4.0, 8.0, 40.0, 0.0, "mm"},
            {"brow_tilt_left", -15.0, 15.0, 60.0, 0.0, "deg"},
            {"brow_tilt_right", -15.0, 15.0, 60.0, 0.0, "deg"},
            {"lid_left", -10.0, 50.0, 120.0, 0.0, "deg"},
            {"lid_right", -10.0, 50.0, 120.0, 0.0, "deg"},
            {"jaw_open", 0.0, 20.0, 40.0, 0.0, "deg"},
            {"lip_corner_left", -25.0, 25.0, 90.0, 0.0, "deg"},
            {"lip_corner_right", -25.0, 25.0, 90.0, 0.0, "deg"}};
}

double number(const nlohmann::json& value, const std::string& field) {
    if (!value.is_number() || !std::isfinite(value.get<double>())) {
        throw Error::atField("sim-robot config", field, "must be a number");
    }
    return value.get<double>();
}

}  // namespace

SimRobotConfig simRobotConfigFromJson(const nlohmann::json& config) {
    SimRobotConfig result;
    if (config.is_null()) {
        return result;
    }
    if (!config.is_object()) {
        throw Error::atField("sim-robot config", "/", "must be a JSON object");
    }
    const std::vector<Actuator> known = defaultActuators();
    auto checkName = [&](const std::string& name, const std::string& field) {
        if (std::none_of(known.begin(), known.end(),
                         [&](const Actuator& a) { return a.name == name; })) {
            throw Error::atField("sim-robot config", field, "no actuator named '" + name + "'");
        }
    };
    for (const auto& [key, value] : config.items()) {
        const std::string field = "/" + key;
        if (key == "limits") {
            if (!value.is_object()) {
                throw Error::atField("sim-robot config", field,
                                     "must map actuator names to [min, max]");
            }
            for (const auto& [name, range] : value.items()) {
                checkName(name, field + "/" + name);
                if (!range.is_array() || range.size() != 2) {
                    throw Error::atField("sim-robot config", field + "/" + name,
                                         "must be [min, max]");
                }
                result.limits[name] = {number(range[0], field + "/" + name + "/0"),
                                       number(range[1], field + "/" + name + "/1")};
            }
        } else if (key == "max_speed") {
            if (!value.is_object()) {
                throw Error::atField("sim-robot config", field,
                                     "must map actuator names to speeds");
            }
            for (const auto& [name, speed] : value.items()) {
                checkName(name, field + "/" + name);
                result.maxSpeed[name] = number(speed, field + "/" + name);
            }
        } else if (key == "servo_speed_factor") {
            result.servoSpeedFactor = number(value, field);
        } else if (key == "latency") {
            result.latency = number(value, field);
        } else if (key == "noise") {
            result.noise = number(value, field);
        } else if (key == "seed") {
            result.seed = static_cast<unsigned>(number(value, field));
        } else if (key == "timeout") {
            result.timeout = number(value, field);
        } else if (key == "silent_from") {
            result.silentFrom = number(value, field);
        } else if (key == "silent_for") {
            result.silentFor = number(value, field);
        } else if (key == "real_time") {
            if (!value.is_boolean()) {
                throw Error::atField("sim-robot config", field, "must be true or false");
            }
            result.realTime = value.get<bool>();
        } else {
            throw Error::atField("sim-robot config", field,
                                 "unknown setting (known: limits, max_speed, servo_speed_factor, "
                                 "latency, noise, seed, timeout, real_time, silent_from, "
                                 "silent_for)");
        }
    }
    if (result.latency < 0 || result.noise < 0 || result.timeout <= 0 ||
        result.servoSpeedFactor <= 0) {
        throw Error::atField("sim-robot config", "/",
                             "latency and noise must be >= 0, timeout and servo_speed_factor > 0");
    }
    return result;
}

SimRobot::SimRobot(SimRobotConfig config) : config_(std::move(config)), random_(config_.seed) {
    if (config_.realTime) {
        clock_ = std::make_unique<SteadyClock>();
    } else {
        clock_ = std::make_unique<ManualClock>();
    }
    createdAt_ = clock_->now();
    actuators_ = defaultActuators();
    for (Actuator& a : actuators_) {
        if (const auto found = config_.limits.find(a.name); found != config_.limits.end()) {
            a.minimum = found->second.first;
            a.maximum = found->second.second;
            if (!(a.minimum <= a.maximum)) {
                throw Error::atField("sim-robot config", "/limits/" + a.name, "needs min <= max");
            }
            a.neutral = std::clamp(a.neutral, a.minimum, a.maximum);
        }
        if (const auto found = config_.maxSpeed.find(a.name); found != config_.maxSpeed.end()) {
            if (!(found->second > 0)) {
                throw Error::atField("sim-robot config", "/max_speed/" + a.name, "must be > 0");
            }
            a.maxSpeed = found->second;
        }
    }

    // Markers: one grid per rigid part, rows of lip skin between the levers.
    auto addGrid = [&](Part part, int columns, int rows,
                       const std::function<Eigen::Vector3d(double, double)>& at) {
        const int first = mesh_.vertexCount();
        mesh_.vertices.conservativeResize(first + columns * rows, 3);
        for (int r = 0; r < rows; ++r) {
            for (int c = 0; c < columns; ++c) {
                const double u = columns > 1 ? c / (columns - 1.0) : 0.5;
                const double v = rows > 1 ? r / (rows - 1.0) : 0.5;
                mesh_.vertices.row(first + r * columns + c) = at(u, v).transpose();
                part_.push_back(part);
            }
        }
        for (int r = 0; r + 1 < rows; ++r) {
            for (int c = 0; c + 1 < columns; ++c) {
                const int a = first + r * columns + c;
                mesh_.triangles.push_back({a, a + 1, a + columns + 1});
                mesh_.triangles.push_back({a, a + columns + 1, a + columns});
            }
        }
        return first;
    };
    auto onSurface = [](double x, double y, double lift = 0.0) {
        return Eigen::Vector3d(x, y, surfaceZ(x, y) + lift);
    };
    auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };

    addGrid(Shell, 14, 5,
            [&](double u, double v) { return onSurface(lerp(-55, 55, u), lerp(45, 75, v)); });
    addGrid(Shell, 6, 6,
            [&](double u, double v) { return onSurface(lerp(22, 58, u), lerp(-30, 5, v)); });
    addGrid(Shell, 6, 6,
            [&](double u, double v) { return onSurface(lerp(-58, -22, u), lerp(-30, 5, v)); });
    addGrid(Shell, 3, 6, [&](double u, double v) {
        const double x = lerp(-9, 9, u);
        return Eigen::Vector3d(x, lerp(-22, 28, v),
                               surfaceZ(x, 0) + 12.0 * (1.0 - std::abs(x) / 12.0));
    });
    addGrid(BrowLeft, 7, 2, [&](double u, double v) {
        return onSurface(lerp(12, kBrowOuterX, u), lerp(30, 38, v), 3);
    });
    addGrid(BrowRight, 7, 2, [&](double u, double v) {
        return onSurface(lerp(-kBrowOuterX, -12, u), lerp(30, 38, v), 3);
    });
    auto lid = [&](const Eigen::Vector3d& centre) {
        return [centre, lerp](double u, double v) {
            const double dx = lerp(-11, 11, u);
            const double radius = std::sqrt(13.0 * 13.0 - 0.8 * dx * dx);
            const double phi = lerp(15, 75, v) * kDegree;  // from +Z towards +Y
            return Eigen::Vector3d(centre.x() + dx, centre.y() + radius * std::sin(phi),
                                   centre.z() + radius * std::cos(phi));
        };
    };
    addGrid(LidLeft, 5, 4, lid(kEyeLeft));
    addGrid(LidRight, 5, 4, lid(kEyeRight));
    addGrid(Chin, 7, 4,
            [&](double u, double v) { return onSurface(lerp(-30, 30, u), lerp(-88, -60, v)); });
    const int upper = addGrid(UpperLip, 11, 2, [&](double u, double v) {
        return onSurface(lerp(-24, 24, u), lerp(-42, -38, v), 4);
    });
    const int lower = addGrid(LowerLip, 11, 2, [&](double u, double v) {
        return onSurface(lerp(-24, 24, u), lerp(-50, -46, v), 4);
    });
    const int cornerLeft =
        addGrid(CornerLeft, 1, 1, [&](double, double) { return onSurface(28, -44, 3); });
    const int cornerRight =
        addGrid(CornerRight, 1, 1, [&](double, double) { return onSurface(-28, -44, 3); });
    // Join the corners to the lip rows (rows: lower edge first, 11 columns).
    mesh_.triangles.push_back({upper + 10, cornerLeft, upper + 21});
    mesh_.triangles.push_back({lower + 21, cornerLeft, lower + 10});
    mesh_.triangles.push_back({upper, upper + 11, cornerRight});
    mesh_.triangles.push_back({lower + 11, lower, cornerRight});

    // Lip skin follows its side's lever more the closer it is to the corner.
    leverWeight_.assign(static_cast<std::size_t>(mesh_.vertexCount()), 0.0);
    for (int v = 0; v < mesh_.vertexCount(); ++v) {
        const int p = part_[static_cast<std::size_t>(v)];
        if (p == UpperLip || p == LowerLip) {
            leverWeight_[static_cast<std::size_t>(v)] =
                std::clamp((std::abs(mesh_.vertices(v, 0)) - 4.0) / 20.0, 0.0, 1.0);
        } else if (p == CornerLeft || p == CornerRight) {
            leverWeight_[static_cast<std::size_t>(v)] = 1.0;
        }
    }

    actual_.resize(static_cast<Eigen::Index>(actuators_.size()));
    for (std::size_t i = 0; i < actuators_.size(); ++i) {
        actual_[static_cast<Eigen::Index>(i)] = actuators_[i].neutral;
    }
    active_ = actual_;
}

Positions SimRobot::markersOf(const Eigen::VectorXd& a) const {
    Positions out = mesh_.vertices;
    const Eigen::Vector3d xAxis = Eigen::Vector3d::UnitX();
    const Eigen::Vector3d zAxis = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d browPivotLeft(kBrowOuterX, kBrowY, 0.0);
    const Eigen::Vector3d browPivotRight(-kBrowOuterX, kBrowY, 0.0);
    for (int v = 0; v < mesh_.vertexCount(); ++v) {
        const Eigen::Vector3d p = mesh_.vertices.row(v).transpose();
        const std::size_t i = static_cast<std::size_t>(v);
        Eigen::Vector3d q = p;
        const auto jaw = [&]() -> Eigen::Vector3d {
            return rotated(p, kJawPivot, xAxis, a[JawOpen] * kDegree) - p;
        };
        // Smiling (positive) swings each corner up and outwards.
        const auto lever = [&](bool left) -> Eigen::Vector3d {
            return left ? rotated(p, kLeverLeft, zAxis, -a[LipCornerLeft] * kDegree) - p
                        : rotated(p, kLeverRight, zAxis, a[LipCornerRight] * kDegree) - p;
        };
        switch (part_[i]) {
            case BrowLeft:  // tilting (positive) lowers the inner end, as a frown does
                q = rotated(p, browPivotLeft, zAxis, a[BrowTiltLeft] * kDegree);
                q.y() += a[BrowRaiseLeft];
                break;
            case BrowRight:
                q = rotated(p, browPivotRight, zAxis, -a[BrowTiltRight] * kDegree);
                q.y() += a[BrowRaiseRight];
                break;
            case LidLeft:  // closing (positive) swings the lid down over the eye
                q = rotated(p, kEyeLeft, xAxis, -a[LidLeftAngle] * kDegree);
                break;
            case LidRight:
                q = rotated(p, kEyeRight, xAxis, -a[LidRightAngle] * kDegree);
                break;
            case Chin:
                q = p + jaw();
                break;
            case UpperLip:
                q = p + leverWeight_[i] * lever(p.x() > 0);
                break;
            case LowerLip:
                q = p + (1.0 - 0.5 * leverWeight_[i]) * jaw() + leverWeight_[i] * lever(p.x() > 0);
                break;
            case CornerLeft:
            case CornerRight:
                q = p + lever(p.x() > 0) + 0.4 * jaw();
                break;
            default:
                break;
        }
        out.row(v) = q.transpose();
    }
    return out;
}

Positions SimRobot::markersAt(const Eigen::VectorXd& values) const {
    return markersOf(values);
}

Mesh SimRobot::markerMesh() const {
    return mesh_;
}

RegionSet SimRobot::regions() const {
    RegionSet set;
    set.faceName = "sim-robot";
    set.vertexCount = mesh_.vertexCount();
    const std::vector<std::pair<std::string, std::vector<int>>> parts{
        {"mouth", {UpperLip, LowerLip, CornerLeft, CornerRight}},
        {"jaw", {Chin}},
        {"left_eye", {LidLeft}},
        {"right_eye", {LidRight}},
        {"left_eyebrow", {BrowLeft}},
        {"right_eyebrow", {BrowRight}}};
    const std::vector<Region> templates = defaultRegionTemplates();
    for (const auto& [name, partIds] : parts) {
        Region region;
        region.name = name;
        for (const Region& t : templates) {
            if (t.name == name) {
                region.colour = t.colour;
            }
        }
        for (int v = 0; v < mesh_.vertexCount(); ++v) {
            if (std::find(partIds.begin(), partIds.end(), part_[static_cast<std::size_t>(v)]) !=
                partIds.end()) {
                region.vertices.push_back(v);
            }
        }
        set.regions.push_back(std::move(region));
    }
    return set;
}

void SimRobot::answerOrTimeOut(const char* what) {
    if (!connected_) {
        throw Error(std::string("sim-robot: not connected (") + what + ")");
    }
    const double now = clock_->now() - createdAt_;
    const bool silent = config_.silentFor > 0.0 && now >= config_.silentFrom &&
                        now < config_.silentFrom + config_.silentFor;
    if (!answering_ || silent) {
        clock_->sleepFor(config_.timeout);
        throw DriverTimeout("sim-robot: no answer to '" + std::string(what) + "' within " +
                            std::to_string(static_cast<int>(config_.timeout * 1000)) + " ms");
    }
    advance();
}

// Moves the servos from the last call to now: targets start acting `latency` after they were
// sent; each servo heads for its active target at its own speed.
void SimRobot::advance() {
    const double now = clock_->now();
    while (time_ < now) {
        double next = now;
        if (!pending_.empty()) {
            next = std::min(next, std::max(time_, pending_.front().time + config_.latency));
        }
        const double dt = next - time_;
        for (std::size_t i = 0; i < actuators_.size(); ++i) {
            const auto k = static_cast<Eigen::Index>(i);
            const double step = actuators_[i].maxSpeed * config_.servoSpeedFactor * dt;
            actual_[k] = std::clamp(active_[k], actual_[k] - step, actual_[k] + step);
        }
        time_ = next;
        while (!pending_.empty() && pending_.front().time + config_.latency <= time_) {
            active_ = pending_.front().target;
            pending_.pop_front();
        }
        if (dt == 0.0 && pending_.empty()) {
            break;
        }
    }
}

void SimRobot::connect() {
    connected_ = true;
    time_ = clock_->now();
}

void SimRobot::disconnect() {
    connected_ = false;
}

void SimRobot::sendTargets(const Eigen::VectorXd& targets) {
    answerOrTimeOut("set targets");
    if (targets.size() != static_cast<Eigen::Index>(actuators_.size())) {
        throw Error("sim-robot: expected " + std::to_string(actuators_.size()) + " targets");
    }
    // The hardware's own end stops: a servo cannot go past them whatever it is sent.
    Eigen::VectorXd stopped = targets;
    for (std::size_t i = 0; i < actuators_.size(); ++i) {
        const auto k = static_cast<Eigen::Index>(i);
        stopped[k] = std::clamp(targets[k], actuators_[i].minimum, actuators_[i].maximum);
    }
    sent_.push_back({clock_->now(), targets});
    pending_.push_back({clock_->now(), stopped});
}

Eigen::VectorXd SimRobot::readPositions() {
    answerOrTimeOut("get positions");
    return actual_;
}

bool SimRobot::moving() {
    answerOrTimeOut("get moving state");
    return !pending_.empty() || (actual_ - active_).cwiseAbs().maxCoeff() > 1e-12;
}

std::vector<std::string> SimRobot::readErrors() {
    answerOrTimeOut("get errors");
    return {};
}

Positions SimRobot::measureMarkers() {
    answerOrTimeOut("measure markers");
    Positions markers = markersOf(actual_);
    if (config_.noise > 0.0) {
        for (Eigen::Index r = 0; r < markers.rows(); ++r) {
            for (Eigen::Index c = 0; c < 3; ++c) {
                markers(r, c) += config_.noise * gauss_(random_);
            }
        }
    }
    return markers;
}

}  // namespace fm::robot
