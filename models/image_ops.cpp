// Image conversion and crops: the random crop gathers rows then columns with per-image offsets.
#include "models/image_ops.h"

#include <vector>

#include "cec/core/error.h"
#include "models/script_writer.h"

namespace cec::models {

torch::Tensor to_unit_float(const torch::Tensor& x) {
  if (x.scalar_type() == torch::kUInt8) return x.to(torch::kFloat32).div_(255.0);
  return x.to(torch::kFloat32);
}

namespace {
void check_crop(const torch::Tensor& x, int64_t h, int64_t w, const char* what) {
  check(x.dim() == 4, std::string(what) + ": expected [N, C, H, W], got " + c10::str(x.sizes()));
  check(h >= 1 && w >= 1 && h <= x.size(2) && w <= x.size(3),
        std::string(what) + ": crop " + std::to_string(h) + "x" + std::to_string(w) + " does not fit images " +
            c10::str(x.sizes()));
}

// Rounded down, so an odd margin leaves the extra row/column at the bottom/right.
int64_t center_offset(int64_t side, int64_t crop) { return (side - crop) / 2; }
}  // namespace

torch::Tensor random_crop(const torch::Tensor& x_nchw, int64_t h, int64_t w, core::Rng& rng) {
  check_crop(x_nchw, h, w, "random_crop");
  const int64_t n = x_nchw.size(0), c = x_nchw.size(1), H = x_nchw.size(2), W = x_nchw.size(3);
  std::vector<int64_t> oy(static_cast<size_t>(n)), ox(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    oy[i] = rng.uniform_int(0, H - h);
    ox[i] = rng.uniform_int(0, W - w);
  }
  const auto dev = torch::TensorOptions().dtype(torch::kLong).device(x_nchw.device());
  const auto rows_nh = torch::tensor(oy, torch::kLong).to(x_nchw.device()).view({n, 1}) + torch::arange(h, dev);
  const auto cols_nw = torch::tensor(ox, torch::kLong).to(x_nchw.device()).view({n, 1}) + torch::arange(w, dev);
  const auto by_rows = x_nchw.gather(2, rows_nh.view({n, 1, h, 1}).expand({n, c, h, W}));
  return by_rows.gather(3, cols_nw.view({n, 1, 1, w}).expand({n, c, h, w}));
}

torch::Tensor center_crop(const torch::Tensor& x_nchw, int64_t h, int64_t w) {
  check_crop(x_nchw, h, w, "center_crop");
  const int64_t oy = center_offset(x_nchw.size(2), h), ox = center_offset(x_nchw.size(3), w);
  return x_nchw.narrow(2, oy, h).narrow(3, ox, w);
}

std::string to_unit_float_script(const std::string& x, bool uint8) {
  const std::string f = x + ".to(" + script::code(script::kFloat32) + ")";
  return uint8 ? f + " / 255.0" : f;
}

void center_crop_script(script::Writer& W, int indent, const std::string& x, int64_t in_h, int64_t in_w, int64_t h,
                        int64_t w) {
  W.line(indent, x + " = " + x + ".narrow(2, " + std::to_string(center_offset(in_h, h)) + ", " + std::to_string(h) +
                     ").narrow(3, " + std::to_string(center_offset(in_w, w)) + ", " + std::to_string(w) + ")");
}

}  // namespace cec::models
