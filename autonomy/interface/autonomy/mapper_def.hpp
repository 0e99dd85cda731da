#pragma once
// Parameters of the onboard map, plain data so scenarios can set them.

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

}  // namespace adit::autonomy
