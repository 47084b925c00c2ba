#include "depth_polygon_nav/perception/compressed_depth.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "depth_polygon_nav/common/errors.hpp"

namespace depth_polygon_nav {
namespace {

constexpr size_t kHeaderBytes = 12;  // int32 format, float32 quant_a, float32 quant_b
constexpr int32_t kInverseDepthFormat = 0;
constexpr uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

// The hosts this package runs on are little-endian, as are the messages: plain copies, no swapping.
template <class T>
T readLittle(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

template <class T>
void appendLittle(std::vector<uint8_t>& out, T v) {
  const size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &v, sizeof(T));
}

uint32_t readBig32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

void checkSize(uint32_t width, uint32_t height, const char* what) {
  if (width == 0 || height == 0 || width > kMaxCompressedDepthSide || height > kMaxCompressedDepthSide) {
    std::ostringstream msg;
    msg << "compressedDepth " << what << " declares a " << width << "x" << height << " image (allowed: 1.."
        << kMaxCompressedDepthSide << " per side)";
    throw InputError(msg.str());
  }
}

struct Format {
  std::string encoding;
  DepthCompression compression = DepthCompression::kPng;
};

// "<encoding>; compressedDepth [png|rvl]"; a format without ';' is the oldest publishers' PNG.
Format parseFormat(const std::string& format) {
  Format f;
  const auto semicolon = format.find(';');
  f.encoding = trim(format.substr(0, semicolon));
  if (semicolon != std::string::npos) {
    std::istringstream rest(format.substr(semicolon + 1));
    std::string transport, method, extra;
    rest >> transport >> method >> extra;
    if (transport != "compressedDepth" || !extra.empty() || (method != "" && method != "png" && method != "rvl"))
      throw InputError("unsupported compressedDepth format '" + format + "'");
    if (method == "rvl") f.compression = DepthCompression::kRvl;
  }
  if (f.encoding != "16UC1" && f.encoding != "mono16" && f.encoding != "32FC1")
    throw InputError("compressedDepth encoding '" + f.encoding + "' is not a depth encoding (16UC1, mono16, 32FC1)");
  return f;
}

// A 16-bit grey PNG into `out` (width x height values); its header is checked before OpenCV allocates.
void decodePng(const uint8_t* data, size_t size, std::vector<uint16_t>& out, uint32_t& width, uint32_t& height) {
  // signature, then the IHDR chunk: length, "IHDR", width, height (big-endian), bit depth, colour type
  if (size < 33 || std::memcmp(data, kPngSignature, 8) != 0 || std::memcmp(data + 12, "IHDR", 4) != 0)
    throw InputError("compressedDepth png payload is not a PNG");
  width = readBig32(data + 16);
  height = readBig32(data + 20);
  checkSize(width, height, "png");
  if (data[24] != 16 || data[25] != 0)
    throw InputError("compressedDepth png is not 16-bit grey (bit depth " + std::to_string(data[24]) +
                     ", colour type " + std::to_string(data[25]) + ")");
  cv::Mat decoded;
  try {
    const cv::Mat encoded(1, static_cast<int>(size), CV_8UC1, const_cast<uint8_t*>(data));
    decoded = cv::imdecode(encoded, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(std::string("compressedDepth png does not decode: ") + e.what());
  }
  if (decoded.empty() || decoded.type() != CV_16UC1 || decoded.cols != static_cast<int>(width) ||
      decoded.rows != static_cast<int>(height))
    throw InputError("compressedDepth png does not decode to its declared 16-bit image");
  out.resize(static_cast<size_t>(width) * height);
  for (int r = 0; r < decoded.rows; ++r)
    std::memcpy(out.data() + static_cast<size_t>(r) * width, decoded.ptr<uint16_t>(r), width * sizeof(uint16_t));
}

void decodeRvl(const uint8_t* data, size_t size, std::vector<uint16_t>& out, uint32_t& width, uint32_t& height) {
  if (size < 8) throw InputError("compressedDepth rvl payload is shorter than its size fields");
  width = readLittle<uint32_t>(data);
  height = readLittle<uint32_t>(data + 4);
  checkSize(width, height, "rvl");
  out.resize(static_cast<size_t>(width) * height);
  rvlDecompress(data + 8, size - 8, out.data(), out.size());
}

// Nibbles of the RVL stream: eight to a 32-bit word, the most significant first.
class NibbleReader {
 public:
  NibbleReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  uint32_t next() {
    if (left_ == 0) {
      if (offset_ + 4 > size_) throw InputError("compressedDepth rvl stream ends early");
      word_ = readLittle<uint32_t>(data_ + offset_);
      offset_ += 4;
      left_ = 8;
    }
    const uint32_t nibble = word_ >> 28;
    word_ <<= 4;
    --left_;
    return nibble;
  }

  // A value of 3-bit groups, least significant first; the nibble's high bit says another group follows.
  uint32_t value() {
    uint32_t v = 0;
    for (int shift = 0;; shift += 3) {
      if (shift > 27) throw InputError("compressedDepth rvl value has too many nibbles");
      const uint32_t nibble = next();
      v |= (nibble & 0x7u) << shift;
      if (!(nibble & 0x8u)) return v;
    }
  }

 private:
  const uint8_t* data_;
  size_t size_, offset_ = 0;
  uint32_t word_ = 0;
  int left_ = 0;
};

class NibbleWriter {
 public:
  explicit NibbleWriter(std::vector<uint8_t>& out) : out_(out) {}

  void value(uint32_t v) {
    do {
      uint32_t nibble = v & 0x7u;
      v >>= 3;
      if (v) nibble |= 0x8u;
      put(nibble);
    } while (v);
  }

  void finish() {
    if (count_ == 0) return;
    appendLittle(out_, word_ << (4 * (8 - count_)));
    word_ = 0;
    count_ = 0;
  }

 private:
  void put(uint32_t nibble) {
    word_ = (word_ << 4) | nibble;
    if (++count_ == 8) {
      appendLittle(out_, word_);
      word_ = 0;
      count_ = 0;
    }
  }

  std::vector<uint8_t>& out_;
  uint32_t word_ = 0;
  int count_ = 0;
};

void checkView(const DepthView& depth) {
  if (depth.width <= 0 || depth.height <= 0 || !depth.data)
    throw InputError("compressedDepth encoder: empty depth image");
  checkSize(static_cast<uint32_t>(depth.width), static_cast<uint32_t>(depth.height), "encoder input");
  const size_t bytes = depth.encoding == DepthView::Encoding::kMetres32F ? 4 : 2;
  if (depth.step < static_cast<size_t>(depth.width) * bytes)
    throw InputError("compressedDepth encoder: row step shorter than the image width");
}

}  // namespace

DepthView DepthImage::view() const {
  DepthView v;
  v.encoding = isFloat() ? DepthView::Encoding::kMetres32F : DepthView::Encoding::kMillimetres16U;
  v.width = static_cast<int>(width);
  v.height = static_cast<int>(height);
  v.data = data.data();
  v.step = step();
  return v;
}

DepthImage decodeCompressedDepth(const std::string& format, const uint8_t* data, size_t size) {
  const Format f = parseFormat(format);
  if (!data || size <= kHeaderBytes)
    throw InputError("compressedDepth message of " + std::to_string(size) + " bytes has no image after its header");
  const float quant_a = readLittle<float>(data + 4);
  const float quant_b = readLittle<float>(data + 8);

  std::vector<uint16_t> values;
  DepthImage image;
  image.encoding = f.encoding;
  if (f.compression == DepthCompression::kPng)
    decodePng(data + kHeaderBytes, size - kHeaderBytes, values, image.width, image.height);
  else
    decodeRvl(data + kHeaderBytes, size - kHeaderBytes, values, image.width, image.height);

  if (!image.isFloat()) {
    image.data.resize(values.size() * sizeof(uint16_t));
    std::memcpy(image.data.data(), values.data(), image.data.size());
    return image;
  }
  // Inverse depth back to metres, in float as the reference decoder computes it (bit-equal results).
  if (!std::isfinite(quant_a) || !std::isfinite(quant_b))
    throw InputError("compressedDepth 32FC1 header has non-finite quantisation parameters");
  image.data.resize(values.size() * sizeof(float));
  float* out = reinterpret_cast<float*>(image.data.data());
  for (size_t i = 0; i < values.size(); ++i)
    out[i] = values[i] ? quant_a / (static_cast<float>(values[i]) - quant_b) : std::numeric_limits<float>::quiet_NaN();
  return image;
}

CompressedDepth encodeCompressedDepth(const DepthView& depth, const CompressedDepthOptions& options) {
  checkView(depth);
  if (!(options.depth_max > 0.0) || !(options.depth_quantization > 0.0))
    throw InputError("compressedDepth encoder: depth_max and depth_quantization must be > 0");
  if (options.png_level < 0 || options.png_level > 9)
    throw InputError("compressedDepth encoder: png_level must be in 0..9");
  if (options.legacy_format && options.compression != DepthCompression::kPng)
    throw InputError("compressedDepth encoder: the legacy format string implies png");

  const bool metres = depth.encoding == DepthView::Encoding::kMetres32F;
  const int w = depth.width, h = depth.height;
  cv::Mat values(h, w, CV_16UC1);
  float quant_a = 0.0f, quant_b = 0.0f;
  if (metres) {
    const float z0 = static_cast<float>(options.depth_quantization);
    const float d_max = static_cast<float>(options.depth_max);
    quant_a = z0 * (z0 + 1.0f);
    quant_b = 1.0f - quant_a / d_max;
    for (int r = 0; r < h; ++r) {
      const float* in = reinterpret_cast<const float*>(static_cast<const uint8_t*>(depth.data) + r * depth.step);
      uint16_t* q = values.ptr<uint16_t>(r);
      for (int c = 0; c < w; ++c) {
        const float d = in[c];
        // The reference leaves 0 and near-0 depths undefined; here they are "no depth" / the nearest step.
        q[c] = (d > 0.0f && d < d_max) ? static_cast<uint16_t>(std::min(quant_a / d + quant_b, 65535.0f)) : 0;
      }
    }
  } else {
    const auto limit = static_cast<uint16_t>(std::min(options.depth_max * 1000.0, 65535.0));
    for (int r = 0; r < h; ++r) {
      const uint16_t* in = reinterpret_cast<const uint16_t*>(static_cast<const uint8_t*>(depth.data) + r * depth.step);
      uint16_t* q = values.ptr<uint16_t>(r);
      for (int c = 0; c < w; ++c) q[c] = in[c] > limit ? 0 : in[c];
    }
  }

  CompressedDepth out;
  out.format = std::string(metres ? "32FC1" : "16UC1") + "; compressedDepth";
  if (!options.legacy_format) out.format += options.compression == DepthCompression::kPng ? " png" : " rvl";
  appendLittle(out.data, kInverseDepthFormat);
  appendLittle(out.data, quant_a);
  appendLittle(out.data, quant_b);
  if (options.compression == DepthCompression::kPng) {
    std::vector<uint8_t> png;
    if (!cv::imencode(".png", values, png, {cv::IMWRITE_PNG_COMPRESSION, options.png_level}))
      throw InputError("compressedDepth encoder: PNG encoding failed");
    out.data.insert(out.data.end(), png.begin(), png.end());
  } else {
    appendLittle(out.data, static_cast<uint32_t>(w));
    appendLittle(out.data, static_cast<uint32_t>(h));
    const std::vector<uint8_t> rvl = rvlCompress(values.ptr<uint16_t>(0), values.total());
    out.data.insert(out.data.end(), rvl.begin(), rvl.end());
  }
  return out;
}

std::vector<uint8_t> rvlCompress(const uint16_t* values, size_t count) {
  std::vector<uint8_t> out;
  NibbleWriter writer(out);
  const uint16_t* end = values + count;
  int32_t previous = 0;
  while (values != end) {
    const uint16_t* run = values;
    while (values != end && *values == 0) ++values;
    writer.value(static_cast<uint32_t>(values - run));
    run = values;
    while (values != end && *values != 0) ++values;
    writer.value(static_cast<uint32_t>(values - run));
    for (; run != values; ++run) {
      const int32_t delta = int32_t{*run} - previous;
      writer.value(delta >= 0 ? 2u * static_cast<uint32_t>(delta) : 2u * static_cast<uint32_t>(-delta) - 1u);
      previous = *run;
    }
  }
  writer.finish();
  return out;
}

void rvlDecompress(const uint8_t* data, size_t size, uint16_t* values, size_t count) {
  NibbleReader reader(data, size);
  size_t left = count;
  int32_t previous = 0;
  while (left > 0) {
    const uint32_t zeros = reader.value();
    if (zeros > left) throw InputError("compressedDepth rvl run overruns the image");
    std::fill(values, values + zeros, uint16_t{0});
    values += zeros;
    left -= zeros;
    if (left == 0) break;
    const uint32_t nonzeros = reader.value();
    if (nonzeros > left) throw InputError("compressedDepth rvl run overruns the image");
    if (zeros == 0 && nonzeros == 0) throw InputError("compressedDepth rvl stream makes no progress");
    for (uint32_t i = 0; i < nonzeros; ++i) {
      const uint32_t zigzag = reader.value();
      const int64_t delta = (zigzag & 1u) ? -static_cast<int64_t>(zigzag >> 1) - 1 : static_cast<int64_t>(zigzag >> 1);
      previous = static_cast<uint16_t>(previous + delta);  // 16-bit wrap-around, as the encoder's deltas assume
      *values++ = static_cast<uint16_t>(previous);
    }
    left -= nonzeros;
  }
}

}  // namespace depth_polygon_nav
