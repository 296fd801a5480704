#pragma once
// What the mapping stages of the pipeline put on their ports.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "facemap/core/expression.hpp"
#include "facemap/core/region.hpp"
#include "facemap/fec/mapping_table.hpp"
#include "facemap/fec/region_problem.hpp"

namespace fm::pipeline {

// PortType::Analysis: the static stage of every chosen region, ready to be mapped.
struct Analysis {
    std::string sourceFace;
    std::string targetFace;
    std::vector<std::string> sourceParameters;
    std::vector<std::string> targetParameters;
    fec::MappingOptions options;
    std::vector<fec::RegionProblem> problems;  // one per region, in the order asked for
};

// One region's PSO run: the best swarm's best fitness so far and the swarms' median, per
// iteration (what the training chart of a report draws).
struct TrainingHistory {
    std::vector<double> iterations;
    std::vector<double> best;
    std::vector<double> median;
};

// PortType::Parameters: the 32 controlled parameters per region, and how they were found.
struct TrainedParameters {
    std::map<std::string, fec::MappingParameters> regions;
    std::map<std::string, double> bestFitness;       // per region, when trained
    std::map<std::string, TrainingHistory> history;  // per region, when trained
    std::string origin;                              // "manual defaults", "constrained PSO ..."
};

// PortType::Mapping and PortType::Review: the lookup tables (Review: after supervisor
// overrides, which are listed).
struct MappingResult {
    fec::MappingTable table;
    std::vector<std::string> overrides;  // "source label -> target values", as entered
};

// One supervisor override of a combined row, "SOURCE_LABEL -> PARAM=VALUE, PARAM=VALUE"
// (nothing after the arrow: map to neutral). The Review node's `overrides` setting and the
// studio's lookup-table editor read and write this one syntax through these functions.
struct Override {
    std::string label;
    std::vector<std::pair<std::string, double>> values;
};
// Values in the shortest text that reads back as the same number.
[[nodiscard]] std::string formatOverride(const Override& entry);
// The right side of the arrow. Throws fm::Error at (origin, field) for an item that is not
// name=number (a finite number).
[[nodiscard]] std::vector<std::pair<std::string, double>> parseOverrideValues(
    const std::string& text, const std::string& origin, const std::string& field);
// A whole line. Throws fm::Error at (origin, field) without an arrow or with a bad item.
[[nodiscard]] Override parseOverride(const std::string& line, const std::string& origin,
                                     const std::string& field);
// The label of a line (the text before the arrow, trimmed; the whole line without one).
[[nodiscard]] std::string overrideLabel(const std::string& line);

}  // namespace fm::pipeline
