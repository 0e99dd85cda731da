#pragma once
// What the static world says about a mission step before it is flown: a go_to whose line
// runs through a wall, a take-off that climbs into the roof. Both are input errors (exit 2),
// found by `adit check` and at the run's start for the steps fixed at load time
// (ScenarioDef::mission_opening), and at each step's start for the rest.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "engine/world.hpp"
#include "scripting/scenario_def.hpp"

namespace adit {

// Room a take-off leaves between the vehicle's centre and whatever is above it (m): the
// frame and guards stand about 5 cm above the centre, and 5 cm is the margin.
constexpr double kTakeoffHeadroom_m = 0.10;

// Why step s cannot be flown from from_W (ground_z: the floor the take-off height counts
// from), or nothing: a go_to or take-off beyond the world's radius, or (unless it says
// through_walls = true) through the static world.
std::optional<std::string> blockedStep(const MissionStepDef& s, const Eigen::Vector3d& from_W, double ground_z,
                                       const World& world);

// Follows the mission's opening steps from the start and throws InputError ("file:line:
// go_to{...}: ...") for the first blocked one.
void checkMissionOpening(const ScenarioDef& def, const World& world);

}  // namespace adit
