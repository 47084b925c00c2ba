// Fuzz target: the compressedDepth decoder (decodeCompressedDepth, both PNG and RVL payloads) and the RVL
// decompressor on its own. The first byte picks the format string.
// Promise checked: a decoded image has width * height pixels of its encoding; bad data is an InputError.
#include <string>
#include <vector>

#include "depth_polygon_nav/perception/compressed_depth.hpp"
#include "fuzz_input.hpp"

using namespace depth_polygon_nav;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* kFormats[] = {"16UC1; compressedDepth png", "16UC1; compressedDepth rvl",
                                   "32FC1; compressedDepth png", "32FC1; compressedDepth rvl",
                                   "16UC1; compressedDepth",     "mono16; compressedDepth rvl",
                                   "32FC1; compressedDepth",     "rgb8; compressedDepth png"};
  const uint8_t pick = data[0];
  ++data;
  --size;
  if (pick == 0xff) {  // the RVL stream alone, into a small image
    std::vector<uint16_t> values(size % 4096);
    fuzz::allowRefusal([&] { rvlDecompress(data, size, values.data(), values.size()); });
    return 0;
  }
  const std::string format = kFormats[pick % 8];
  fuzz::allowRefusal([&] {
    const DepthImage image = decodeCompressedDepth(format, data, size);
    if (image.data.size() != image.step() * image.height) fuzz::fuzzFail("decoded size is not step * height");
    if (image.width > kMaxCompressedDepthSide || image.height > kMaxCompressedDepthSide)
      fuzz::fuzzFail("decoded image larger than the limit");
  });
  return 0;
}
