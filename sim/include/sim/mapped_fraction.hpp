#pragma once
// Ground truth for the mapping warm-up: how much of a box prop the final onboard map holds
// as occupied (`mapped_fraction("prop")`). The autonomy never sees this.
#include <string>

#include "autonomy/mapper.hpp"
#include "engine/world_def.hpp"

namespace adit {

// Share of the prop's mid-plane across its thinnest extent, sampled every 0.1 m (0.1 m in
// from the edges); a sample counts when a voxel of its 3 x 3 x 3 neighbourhood is occupied
// (rays at grazing angles nick single voxels).
double mappedFraction(const PropDef& p, const autonomy::Mapper& map);
// The same over a map a companion process wrote (OctoMap's .bt): NaN when there is none, so
// an expectation on it fails rather than reads an empty map.
double mappedFraction(const PropDef& p, const std::string& bt_path);

}  // namespace adit
