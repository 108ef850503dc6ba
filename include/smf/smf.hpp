#pragma once
// The umbrella header: every layer of smf.
#include "smf/io.hpp"
#include "smf/tensor.hpp"
#include "smf/ode.hpp"
#include "smf/nn.hpp"
#include "smf/data.hpp"
#include "smf/geom.hpp"
#include "smf/model.hpp"
#include "smf/eval.hpp"
