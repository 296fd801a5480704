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

// PortType::Parameters: the 32 controlled parameters per region, and how they were found.
struct TrainedParameters {
    std::map<std::string, fec::MappingParameters> regions;
    std::map<std::string, double> bestFitness;  // per region, when trained
    std::string origin;                         // "manual defaults", "constrained PSO ..."
};

// PortType::Mapping and PortType::Review: the lookup tables (Review: after supervisor
// overrides, which are listed).
struct MappingResult {
    fec::MappingTable table;
    std::vector<std::string> overrides;  // "source label -> target values", as entered
};

}  // namespace fm::pipeline
