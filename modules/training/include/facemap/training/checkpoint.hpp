#pragma once
// The training checkpoint: a `facemap.training-checkpoint` JSON document with the complete
// TrainingState (options, bounds, positions, velocities, bests, random states, iteration,
// history) and an opaque `problem` object that says what was optimised (faces, region,
// mapping options), written by whoever sets up the objective. Doubles are written in their
// shortest exact form, so loading gives the same bits; non-finite values as "inf"/"nan".

#include <filesystem>
#include <nlohmann/json.hpp>

#include "facemap/io/json_document.hpp"
#include "facemap/training/pso.hpp"

namespace fm::training {

inline const io::DocumentType kCheckpointDocument{"facemap.training-checkpoint", 1};

struct Checkpoint {
    TrainingState state;
    nlohmann::json problem = nlohmann::json::object();
};

[[nodiscard]] nlohmann::json checkpointToJson(const Checkpoint& checkpoint);
// Errors name `origin` and the JSON pointer of the bad field.
[[nodiscard]] Checkpoint checkpointFromJson(const nlohmann::json& body, const std::string& origin);

// Written atomically: a crash leaves the previous checkpoint or this one.
void saveCheckpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);
[[nodiscard]] Checkpoint loadCheckpoint(const std::filesystem::path& path);

// Doubles as JSON that read back exactly, including the values JSON has no number for.
[[nodiscard]] nlohmann::json exactNumber(double value);
[[nodiscard]] double exactNumber(const io::JsonReader& value);

}  // namespace fm::training
