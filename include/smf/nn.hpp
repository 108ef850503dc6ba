#pragma once
// The nn layer: modules with named parameters, attention and transformer blocks, PointNet,
// Adam/AdamW, learning-rate schedules, gradient utilities and checkpoints.
#include "smf/nn/module.hpp"
#include "smf/nn/init.hpp"
#include "smf/nn/activation.hpp"
#include "smf/nn/linear.hpp"
#include "smf/nn/mlp.hpp"
#include "smf/nn/layer_norm.hpp"
#include "smf/nn/positional_encoding.hpp"
#include "smf/nn/attention.hpp"
#include "smf/nn/multi_head_attention.hpp"
#include "smf/nn/transformer_encoder_layer.hpp"
#include "smf/nn/transformer_encoder.hpp"
#include "smf/nn/pointnet.hpp"
#include "smf/nn/gradients.hpp"
#include "smf/nn/lr_schedule.hpp"
#include "smf/nn/adam.hpp"
#include "smf/nn/checkpoint.hpp"
