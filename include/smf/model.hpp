#pragma once
// The SMF model: Kinetic Codes, per-face features, f_D, the temporal module, losses.
#include "smf/model/config.hpp"
#include "smf/model/kinetic_codes.hpp"
#include "smf/model/split_linear.hpp"
#include "smf/model/deformation_module.hpp"
#include "smf/model/temporal_module.hpp"
#include "smf/model/mesh_inputs.hpp"
#include "smf/model/losses.hpp"
#include "smf/model/smf_model.hpp"
