// Integrity of the zip archives LibTorch writes (torch::save checkpoints, torch::jit::save
// policies), checked before LibTorch reads them. LibTorch's reader does not verify the zip's
// CRC-32s, so a bit flip in a tensor loads silently wrong weights, and damaged pickle bytes make
// its unpickler allocate sizes read from them (both found by the fuzz targets, docs/reliability.md).
// The check walks the central directory (zip64 included), bounds every offset and size by the
// file, and recomputes each entry's CRC-32 (stored entries directly, deflated ones inflated).
#pragma once
#include <torch/torch.h>

#include <string>

namespace cec::core {

// Checks archive bytes; throws cec::InputError naming `path`, the entry and what was wrong; `what`
// names the expected file in the message ("a checkpoint written by cec train").
void verify_zip_bytes(const std::string& bytes, const std::string& path, const std::string& what);
// The file's bytes, verified: what a reader hands to LibTorch (read once, so the bytes checked are
// the bytes loaded).
std::string read_verified_archive(const std::string& path, const std::string& what);
// The verified bytes loaded as a torch archive (checkpoints, PPO policies): a damaged or
// unreadable file is an InputError naming `path` and `what`.
torch::serialize::InputArchive load_verified_archive(const std::string& path, const std::string& what,
                                                     torch::Device device = torch::kCPU);
// Bytes read_verified_archive returned, loaded as a torch archive (errors as above).
torch::serialize::InputArchive load_archive_bytes(const std::string& bytes, const std::string& path,
                                                  const std::string& what, torch::Device device = torch::kCPU);

}  // namespace cec::core
