// Image helpers shared by the encoders: uint8 -> [0, 1] float conversion and the random / centre
// crops of robomimic's crop randomizer (random offsets drawn from an explicit generator).
#pragma once
#include <torch/torch.h>

#include <string>

#include "cec/core/rng.h"

namespace cec::models {

namespace script {
class Writer;
}  // namespace script

// uint8 images are scaled by 1/255; floating-point images are taken as already in [0, 1].
torch::Tensor to_unit_float(const torch::Tensor& x);

// x_nchw [N, C, H, W] -> [N, C, h, w]; each image gets its own offset, uniform over all
// (H - h + 1) x (W - w + 1) placements, drawn from rng (rows first, then columns, image by image).
torch::Tensor random_crop(const torch::Tensor& x_nchw, int64_t h, int64_t w, core::Rng& rng);

// The crop whose offset is ((H - h) / 2, (W - w) / 2), rounded down.
torch::Tensor center_crop(const torch::Tensor& x_nchw, int64_t h, int64_t w);

// TorchScript twins (cec/export): the expression of to_unit_float applied to the expression x of
// dtype uint8 (else float), and the line `x = <x centre-cropped>` for [N, C, in_h, in_w] images.
std::string to_unit_float_script(const std::string& x, bool uint8);
void center_crop_script(script::Writer& W, int indent, const std::string& x, int64_t in_h, int64_t in_w, int64_t h,
                        int64_t w);

}  // namespace cec::models
