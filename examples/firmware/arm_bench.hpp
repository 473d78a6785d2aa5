// The firmware's arm workload (arm_workload.hpp), in a translation unit of its own so that its
// code does not change how the planar workloads of main.cpp are compiled (inlining is decided
// per translation unit).
#ifndef ROAM_FIRMWARE_ARM_BENCH_HPP
#define ROAM_FIRMWARE_ARM_BENCH_HPP

#include <roam/roam.hpp>

#include "firmware_model.hpp"

namespace arm_bench {

using S = firmware_model::Scalar;

/// Builds the arm from the loaded obstacles, rolls it out from where the model's rollout starts
/// (arm_workload::farthest_center) to the model's attractor, then times arm_step and its parts;
/// prints everything. True when the rollout reached the attractor with every link clear of the
/// obstacles.
bool run(const roam::Scene<S, 2, 2>& obstacles);

}  // namespace arm_bench

#endif
