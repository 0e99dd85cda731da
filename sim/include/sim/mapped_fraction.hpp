#pragma once
// Ground truth for the mapping warm-up: how much of a box prop the final onboard map holds
// as occupied (`mapped_fraction("prop")`). The autonomy never sees this.
#include "autonomy/mapper.hpp"
#include "engine/world_def.hpp"

namespace adit {

// Share of the prop's mid-plane across its thinnest extent, sampled every 0.1 m (0.1 m in
// from the edges); a sample counts when a voxel of its 3 x 3 x 3 neighbourhood is occupied
// (rays at grazing angles nick single voxels).
double mappedFraction(const PropDef& p, const autonomy::Mapper& map);

}  // namespace adit
