#pragma once
// The geom layer: meshes, OBJ I/O, validation, per-face frames, gradient operator, Jacobians,
// cotangent Laplacian and mass, Poisson solve, WKS, metrics.
#include "smf/geom/connected_components.hpp"
#include "smf/geom/cotangent_laplacian.hpp"
#include "smf/geom/face_areas.hpp"
#include "smf/geom/face_bases.hpp"
#include "smf/geom/face_centroids.hpp"
#include "smf/geom/face_normals.hpp"
#include "smf/geom/gradient_operator.hpp"
#include "smf/geom/jacobians.hpp"
#include "smf/geom/mass_matrix.hpp"
#include "smf/geom/mesh.hpp"
#include "smf/geom/orient_outward.hpp"
#include "smf/geom/primitives.hpp"
#include "smf/geom/read_obj.hpp"
#include "smf/geom/validate_mesh.hpp"
#include "smf/geom/write_obj.hpp"
