#pragma once
// Integrators over tape states.
#include "smf/ode/integrate.hpp"
