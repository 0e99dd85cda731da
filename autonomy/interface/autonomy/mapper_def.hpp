#pragma once
// Parameters of the onboard map, plain data so scenarios can set them.
#include <string>

#include "autonomy/def_check.hpp"

namespace adit::autonomy {

struct MapperDef {
  bool enabled = true;  // build a map whenever depth frames arrive
  double resolution_m = 0.1;
  int every_nth_frame = 6;    // 30 Hz depth -> 5 Hz mapping (cruise is 0.3 m/s)
  int pixel_stride = 8;       // every 8th pixel both ways: 40 x 30 rays of a 320 x 240 frame
  double max_range_m = 8.0;   // returns beyond are cut to free space up to here
  double free_range_m = 4.0;  // pixels with no return carve free space this far
  bool discretize = true;     // OctoMap's voxel-level deduplication (3-10x faster)
};

// Throws InputError naming path.key for values the mapper cannot work with.
inline void validateMapper(const MapperDef& m, const std::string& path = "mapping") {
  const DefCheck c(path);
  c.within("resolution", m.resolution_m, 0.02, 1.0, "expected 0.02..1 m");
  if (m.every_nth_frame < 1) c.fail("every_nth_frame", "must be >= 1");
  // At most what a client may ask of the depth camera (ClientHello.depth_pixel_stride).
  if (m.pixel_stride < 1 || m.pixel_stride > 64) c.fail("pixel_stride", "expected 1..64 (1: every pixel)");
  c.positive("max_range", m.max_range_m);
  c.positive("free_range", m.free_range_m);
}

}  // namespace adit::autonomy
