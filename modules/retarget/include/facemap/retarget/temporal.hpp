#pragma once
// Temporal quality of a retargeted clip: jitter, and sudden switches of target parameter
// between neighbouring intensities of a source parameter (the artifact of thesis Fig. 37: a
// source expression whose 0.5 maps to one muscle and 0.75 to another makes the target jump
// from one to the other while the source moves smoothly).
//
//  - jitter: the root mean square over interior frames and parameters of the second
//    difference x[f+1] - 2 x[f] + x[f-1], each parameter divided by its range width (1 where
//    the range is unbounded). Reported for the target and for the source, and their ratio: a
//    retargeting that only rescales a smooth clip keeps the ratio near the ratio of the
//    normalised amplitudes; switches raise it.
//  - switches: over consecutive frame pairs, regions and source parameters, the number of
//    times the target parameter that dominates the region's curve of that source parameter
//    (its largest |component|) changes while the source value stays on one side of neutral
//    and the curve moves the target at both frames.
//  - table switches: per region and source parameter, the neighbouring table intensities
//    (same side of neutral, both mapped) whose dominant target parameters differ: the places a
//    clip can switch at all.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "facemap/retarget/retargeter.hpp"

namespace fm::retarget {

struct TemporalQuality {
    int frames = 0;
    double duration = 0.0;  // seconds
    double sourceJitter = 0.0;
    double targetJitter = 0.0;
    int switches = 0;
    double switchesPerSecond = 0.0;
    int tableSwitches = 0;
    int tableSegments = 0;  // neighbouring mapped intensity pairs considered
};

// `source` and `target`: frames x parameters (the retargeter's order); ranges give the
// normalisation of the jitter (missing names: width 1).
[[nodiscard]] TemporalQuality measureClip(const Retargeter& retargeter,
                                          const std::vector<double>& times,
                                          const Eigen::MatrixXd& source,
                                          const Eigen::MatrixXd& target,
                                          const std::vector<ParameterRange>& sourceRanges,
                                          const std::vector<ParameterRange>& targetRanges);

// RMS of the normalised second differences of `values` (frames x parameters).
[[nodiscard]] double jitter(const Eigen::MatrixXd& values, const Eigen::VectorXd& widths);

// The table switches alone (no clip needed).
void countTableSwitches(const Retargeter& retargeter, int& switches, int& segments);

}  // namespace fm::retarget
