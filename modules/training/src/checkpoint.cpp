#include "facemap/training/checkpoint.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include "facemap/core/error.hpp"

namespace fm::training {

nlohmann::json exactNumber(double value) {
    if (std::isfinite(value)) {
        return value;  // nlohmann writes the shortest text that parses back to these bits
    }
    return formatExact(value);
}

double exactNumber(const io::JsonReader& value) {
    if (value.raw().is_string()) {
        const std::string text = value.string();
        if (text == "inf") {
            return std::numeric_limits<double>::infinity();
        }
        if (text == "-inf") {
            return -std::numeric_limits<double>::infinity();
        }
        if (text == "nan") {
            return std::numeric_limits<double>::quiet_NaN();
        }
        value.fail("expected a number, \"inf\", \"-inf\" or \"nan\"");
    }
    if (!value.raw().is_number()) {
        value.fail("expected a number");
    }
    return value.raw().get<double>();
}

namespace {

nlohmann::json vectorToJson(const std::vector<double>& values) {
    nlohmann::json array = nlohmann::json::array();
    for (double value : values) {
        array.push_back(exactNumber(value));
    }
    return array;
}

std::vector<double> vectorFromJson(const io::JsonReader& array, std::size_t expected) {
    if (array.size() != expected) {
        array.fail("has " + std::to_string(array.size()) + " values, expected " +
                   std::to_string(expected));
    }
    std::vector<double> values(expected);
    for (std::size_t i = 0; i < expected; ++i) {
        values[i] = exactNumber(array.at(i));
    }
    return values;
}

std::string hexWord(std::uint64_t word) {
    char buffer[17];
    const auto end = std::to_chars(buffer, buffer + 16, word, 16).ptr;
    return std::string(static_cast<std::size_t>(16 - (end - buffer)), '0') +
           std::string(buffer, end);
}

std::uint64_t hexWord(const io::JsonReader& value) {
    const std::string text = value.string();
    std::uint64_t word = 0;
    const auto result = std::from_chars(text.data(), text.data() + text.size(), word, 16);
    if (text.size() != 16 || result.ec != std::errc{} || result.ptr != text.data() + text.size()) {
        value.fail("expected 16 hexadecimal digits");
    }
    return word;
}

std::uint64_t seedFromJson(const io::JsonReader& value) {
    if (!value.raw().is_number_unsigned()) {
        value.fail("expected a non-negative integer");
    }
    return value.raw().get<std::uint64_t>();
}

}  // namespace

nlohmann::json checkpointToJson(const Checkpoint& checkpoint) {
    const TrainingState& state = checkpoint.state;
    nlohmann::json body;
    body["problem"] =
        checkpoint.problem.is_null() ? nlohmann::json::object() : checkpoint.problem;
    const TrainingOptions& options = state.options;
    body["options"] = {{"variant", std::string(toString(options.variant))},
                       {"particles", options.particles},
                       {"swarms", options.swarms},
                       {"iterations", options.iterations},
                       {"seed", options.seed},
                       {"targetFitness", options.targetFitness ? exactNumber(*options.targetFitness)
                                                               : nlohmann::json(nullptr)}};
    nlohmann::json bounds = nlohmann::json::array();
    for (const Interval& interval : state.bounds) {
        bounds.push_back({exactNumber(interval.lower), exactNumber(interval.upper)});
    }
    body["bounds"] = bounds;
    body["iteration"] = state.iteration;
    nlohmann::json history = nlohmann::json::array();
    for (const IterationRecord& record : state.history) {
        history.push_back({{"iteration", record.iteration},
                           {"swarmBest", vectorToJson(record.swarmBest)},
                           {"median", exactNumber(record.median)},
                           {"mappingRunsPerSwarm", record.mappingRunsPerSwarm},
                           {"mappingRunsTotal", record.mappingRunsTotal}});
    }
    body["history"] = history;
    nlohmann::json swarms = nlohmann::json::array();
    for (const Swarm& swarm : state.swarms) {
        nlohmann::json particles = nlohmann::json::array();
        for (const Particle& particle : swarm.particles) {
            nlohmann::json random = nlohmann::json::array();
            for (std::uint64_t word : particle.random.state()) {
                random.push_back(hexWord(word));
            }
            particles.push_back({{"position", vectorToJson(particle.position)},
                                 {"velocity", vectorToJson(particle.velocity)},
                                 {"fitness", exactNumber(particle.fitness)},
                                 {"bestPosition", vectorToJson(particle.bestPosition)},
                                 {"bestFitness", exactNumber(particle.bestFitness)},
                                 {"random", random}});
        }
        swarms.push_back({{"bestPosition", vectorToJson(swarm.bestPosition)},
                          {"bestFitness", exactNumber(swarm.bestFitness)},
                          {"particles", particles}});
    }
    body["swarms"] = swarms;
    return body;
}

Checkpoint checkpointFromJson(const nlohmann::json& body, const std::string& origin) {
    const io::JsonReader root(body, origin);
    Checkpoint checkpoint;
    if (!root.at("problem").raw().is_object()) {
        root.at("problem").fail("expected an object");
    }
    checkpoint.problem = root.at("problem").raw();
    TrainingState& state = checkpoint.state;

    const io::JsonReader options = root.at("options");
    try {
        state.options.variant = parsePsoVariant(options.at("variant").string());
    } catch (const Error& error) {
        options.at("variant").fail(error.message());
    }
    state.options.particles = options.at("particles").integer();
    state.options.swarms = options.at("swarms").integer();
    state.options.iterations = options.at("iterations").integer();
    state.options.seed = seedFromJson(options.at("seed"));
    if (!options.at("targetFitness").raw().is_null()) {
        state.options.targetFitness = exactNumber(options.at("targetFitness"));
    }
    try {
        state.options.validate();
    } catch (const Error& error) {
        options.at(error.where().field).fail(error.message());
    }

    const io::JsonReader bounds = root.at("bounds");
    for (std::size_t d = 0; d < bounds.size(); ++d) {
        const std::vector<double> pair = vectorFromJson(bounds.at(d), 2);
        state.bounds.push_back({pair[0], pair[1]});
    }
    const std::size_t dims = state.bounds.size();
    const std::size_t swarmCount = static_cast<std::size_t>(state.options.swarms);
    const std::size_t particleCount = static_cast<std::size_t>(state.options.particles);

    state.iteration = root.at("iteration").integer();
    const io::JsonReader history = root.at("history");
    if (state.iteration < 0 || history.size() != static_cast<std::size_t>(state.iteration)) {
        root.at("iteration")
            .fail("does not match the " + std::to_string(history.size()) + " history records");
    }
    for (std::size_t i = 0; i < history.size(); ++i) {
        const io::JsonReader entry = history.at(i);
        IterationRecord record;
        record.iteration = entry.at("iteration").integer();
        if (record.iteration != static_cast<int>(i) + 1) {
            entry.at("iteration").fail("expected " + std::to_string(i + 1));
        }
        record.swarmBest = vectorFromJson(entry.at("swarmBest"), swarmCount);
        record.median = exactNumber(entry.at("median"));
        record.mappingRunsPerSwarm = entry.at("mappingRunsPerSwarm").raw().get<std::int64_t>();
        record.mappingRunsTotal = entry.at("mappingRunsTotal").raw().get<std::int64_t>();
        state.history.push_back(std::move(record));
    }

    const io::JsonReader swarms = root.at("swarms");
    if (swarms.size() != swarmCount) {
        swarms.fail("has " + std::to_string(swarms.size()) + " swarms, the options say " +
                    std::to_string(swarmCount));
    }
    for (std::size_t s = 0; s < swarmCount; ++s) {
        const io::JsonReader entry = swarms.at(s);
        Swarm swarm;
        swarm.bestPosition = vectorFromJson(entry.at("bestPosition"), dims);
        swarm.bestFitness = exactNumber(entry.at("bestFitness"));
        const io::JsonReader particles = entry.at("particles");
        if (particles.size() != particleCount) {
            particles.fail("has " + std::to_string(particles.size()) +
                           " particles, the options say " + std::to_string(particleCount));
        }
        for (std::size_t p = 0; p < particleCount; ++p) {
            const io::JsonReader item = particles.at(p);
            Particle particle;
            particle.position = vectorFromJson(item.at("position"), dims);
            particle.velocity = vectorFromJson(item.at("velocity"), dims);
            particle.fitness = exactNumber(item.at("fitness"));
            particle.bestPosition = vectorFromJson(item.at("bestPosition"), dims);
            particle.bestFitness = exactNumber(item.at("bestFitness"));
            const io::JsonReader random = item.at("random");
            if (random.size() != 4) {
                random.fail("expected the 4 words of the generator state");
            }
            Random::State words{};
            for (std::size_t w = 0; w < 4; ++w) {
                words[w] = hexWord(random.at(w));
            }
            if (words == Random::State{}) {
                random.fail("an all-zero generator state is invalid");
            }
            particle.random = Random(words);
            swarm.particles.push_back(std::move(particle));
        }
        state.swarms.push_back(std::move(swarm));
    }
    return checkpoint;
}

void saveCheckpoint(const std::filesystem::path& path, const Checkpoint& checkpoint) {
    io::writeJsonDocument(path, kCheckpointDocument, checkpointToJson(checkpoint));
}

Checkpoint loadCheckpoint(const std::filesystem::path& path) {
    return checkpointFromJson(io::readJsonDocument(path, kCheckpointDocument), path.string());
}

}  // namespace fm::training
