#pragma once
// The rectangular cloth of a scene's {"grid": ...} mesh, in its local coordinates.
#include "weft/scene/triangle_mesh.hpp"

namespace weft::scene {

/// A grid in the local XZ plane from -size/2 to +size/2: vertex i + nx*j at (-sx/2 + i*sx/(nx-1), 0,
/// -sz/2 + j*sz/(nz-1)); cells in order of j then i, two triangles each, the diagonal alternating with the
/// parity of i + j, every triangle's normal (b-a)x(c-a) along +y; UV (i/(nx-1), j/(nz-1)). Requires nx, nz >= 2
/// and sx, sz > 0 (m).
TriangleMesh make_grid(double sx, double sz, int nx, int nz);

}  // namespace weft::scene
