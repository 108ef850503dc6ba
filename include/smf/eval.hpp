#pragma once
// Evaluation over the library (examples/evaluate): targets and predictors (models and baselines)
// made ready once, the data set's evaluation sets and what runs in them, the Kinetic Codes' error,
// the drift test's truth, the error heat-map sheet, the drift plot.
// The metrics themselves are model/evaluation.hpp.
#include "smf/eval/metric_text.hpp"
#include "smf/eval/evaluation_target.hpp"
#include "smf/eval/predictor.hpp"
#include "smf/eval/evaluation_sets.hpp"
#include "smf/eval/evaluation_plan.hpp"
#include "smf/eval/codes_error.hpp"
#include "smf/eval/drift_truth.hpp"
#include "smf/eval/error_sheet.hpp"
#include "smf/eval/drift_plot.hpp"
