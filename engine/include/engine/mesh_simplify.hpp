#pragma once
// Coarser copies of a triangle mesh, for views in which it is small (the video's chase
// camera): vertex clustering (Rossignac and Borrel, 1993). Pure functions, no rendering.
#include <vector>

#include "engine/triangle_mesh.hpp"

namespace adit {

// Vertices in the same cube of side cell_m (a grid from the mesh's lowest corner) merge into
// their mean; a triangle whose corners fall in fewer than three cubes vanishes, and of
// triangles on the same three cubes the first is kept. No vertex moves farther than the
// cube's diagonal, cell_m * sqrt(3). Each kept triangle keeps its surface class.
TriangleMesh clusterVertices(const TriangleMesh& m, double cell_m);

struct MeshLevel {
  double cell_m = 0;  // 0: the mesh itself
  TriangleMesh mesh;
};

// Coarser copies of a mesh of at least kDetailMinTriangles triangles, finest first: cubes
// from its mean edge length, growing by sqrt 2, each level kept only if it has at most 60 %
// of the triangles of the last one kept; no cube over a quarter of the mesh's largest
// extent, no level under 200 triangles.
// Empty for smaller meshes (drawing them is cheap) or when clustering gains nothing.
inline constexpr std::size_t kDetailMinTriangles = 20000;
std::vector<MeshLevel> detailLevels(const TriangleMesh& m);

// Whether a mesh bounds solids, and which way its triangles face: Outward when every edge
// is shared by exactly two triangles that run it in opposite directions (closed surfaces,
// each piece wound one way throughout) and every piece encloses a positive volume taken
// counter-clockwise seen from outside; Inward when every one is negative; else Open (holes,
// edges of three triangles, a flat sheet, pieces wound opposite ways as around a cavity).
// From outside a solid only the triangles facing the viewer can be seen.
enum class Closure { Open, Outward, Inward };
Closure closure(const TriangleMesh& m);

}  // namespace adit
