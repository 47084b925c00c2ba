// The compressedDepth image format (sensor_msgs/CompressedImage from image_transport_plugins' compressed_depth
// transport), without ROS: bytes + format string <-> a depth image.
//   format  "<encoding>; compressedDepth png" | "<encoding>; compressedDepth rvl" | "<encoding>; compressedDepth"
//           (older publishers, PNG); <encoding> is 16UC1 / mono16 (millimetres) or 32FC1 (metres).
//   data    a 12-byte little-endian header {int32 format, float32 quant_a, float32 quant_b}, then the payload:
//           a 16-bit grey PNG, or RVL (uint32 width, uint32 height, then the run-length/varint word stream).
//   16UC1   the payload holds the millimetres themselves: decoding is exact.
//   32FC1   the payload holds quantised inverse depth q = quant_a / d + quant_b (0 = no depth); decoding gives
//           quant_a / (q - quant_b) in float, NaN for 0, as the reference decoder does.
// Every size read from the data is checked before anything is allocated; a malformed, truncated or
// oversized message is an InputError, never a crash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "depth_polygon_nav/perception/depth_projection.hpp"

namespace depth_polygon_nav {

/// Largest image side a compressedDepth message may declare (larger ones are refused before decoding).
constexpr uint32_t kMaxCompressedDepthSide = 8192;

/// A decoded depth image that owns its pixels (rows packed: step = width * bytes per pixel).
struct DepthImage {
  std::string encoding;  ///< "16UC1", "mono16" (millimetres, uint16) or "32FC1" (metres, float)
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> data;  ///< little-endian pixels

  bool isFloat() const { return encoding == "32FC1"; }
  size_t step() const { return static_cast<size_t>(width) * (isFloat() ? 4 : 2); }
  DepthView view() const;
};

enum class DepthCompression { kPng, kRvl };

struct CompressedDepthOptions {
  DepthCompression compression = DepthCompression::kPng;
  /// Writes the older format string "<encoding>; compressedDepth" (PNG only), as publishers before RVL did.
  bool legacy_format = false;
  /// m; depths at or beyond are sent as "no depth" (both encodings, as the reference publisher does).
  double depth_max = 10.0;
  /// m; the depth at which a 32FC1 quantisation step is 1 mm (the reference's depth_quantization).
  double depth_quantization = 100.0;
  int png_level = 1;  ///< zlib level 0-9
};

struct CompressedDepth {
  std::string format;
  std::vector<uint8_t> data;
};

/// Decodes one compressedDepth message; throws InputError naming what is wrong.
DepthImage decodeCompressedDepth(const std::string& format, const uint8_t* data, size_t size);
inline DepthImage decodeCompressedDepth(const std::string& format, const std::vector<uint8_t>& data) {
  return decodeCompressedDepth(format, data.data(), data.size());
}

/// Encodes a depth image the way the reference publisher does (tests, simulated bags); throws InputError.
CompressedDepth encodeCompressedDepth(const DepthView& depth, const CompressedDepthOptions& options = {});

/// RVL (Wilson 2017) of 16-bit values: run lengths of zeros and non-zeros, non-zeros as zig-zag deltas, all
/// as 3-bit-payload nibbles packed eight to a little-endian 32-bit word, most significant nibble first.
std::vector<uint8_t> rvlCompress(const uint16_t* values, size_t count);
/// Decodes exactly `count` values from `size` bytes; throws InputError when the stream is short or overruns.
void rvlDecompress(const uint8_t* data, size_t size, uint16_t* values, size_t count);

}  // namespace depth_polygon_nav
