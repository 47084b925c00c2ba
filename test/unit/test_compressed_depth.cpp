// compressedDepth codec: messages built by hand in the reference layout decode as the reference decodes
// them; our encoder round-trips (16UC1 exactly, 32FC1 within one quantisation step); RVL round-trips; every
// malformed, truncated or oversized input is an InputError.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "depth_polygon_nav/common/errors.hpp"
#include "depth_polygon_nav/perception/compressed_depth.hpp"

using namespace depth_polygon_nav;

namespace {

// A message the way image_transport_plugins lays it out, built without our encoder.
std::vector<uint8_t> referenceMessage(const cv::Mat& values16, float quant_a, float quant_b) {
  std::vector<uint8_t> msg(12, 0);
  std::memcpy(msg.data() + 4, &quant_a, 4);
  std::memcpy(msg.data() + 8, &quant_b, 4);
  std::vector<uint8_t> png;
  EXPECT_TRUE(cv::imencode(".png", values16, png));
  msg.insert(msg.end(), png.begin(), png.end());
  return msg;
}

cv::Mat randomMillimetres(int rows, int cols, unsigned seed, double zero_fraction = 0.2) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> mm(1, 9999);
  std::bernoulli_distribution zero(zero_fraction);
  cv::Mat m(rows, cols, CV_16UC1);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m.at<uint16_t>(r, c) = zero(rng) ? 0 : static_cast<uint16_t>(mm(rng));
  return m;
}

DepthView viewOf(const cv::Mat& m) {
  DepthView v;
  v.encoding = m.type() == CV_32FC1 ? DepthView::Encoding::kMetres32F : DepthView::Encoding::kMillimetres16U;
  v.width = m.cols;
  v.height = m.rows;
  v.data = m.data;
  v.step = m.step;
  return v;
}

void expectSameMillimetres(const DepthImage& img, const cv::Mat& expected) {
  ASSERT_EQ(img.width, static_cast<uint32_t>(expected.cols));
  ASSERT_EQ(img.height, static_cast<uint32_t>(expected.rows));
  ASSERT_EQ(img.data.size(), expected.total() * 2);
  const cv::Mat got(expected.rows, expected.cols, CV_16UC1, const_cast<uint8_t*>(img.data.data()));
  EXPECT_EQ(cv::countNonZero(got != expected), 0);
}

const float* floats(const DepthImage& img) { return reinterpret_cast<const float*>(img.data.data()); }

}  // namespace

TEST(CompressedDepth, ReferenceLayout16UC1DecodesExactlyUnderBothFormatStrings) {
  const cv::Mat mm = randomMillimetres(48, 64, 1);
  const auto msg = referenceMessage(mm, 0.0f, 0.0f);
  for (const char* format : {"16UC1; compressedDepth png", "16UC1; compressedDepth", "16UC1;compressedDepth png"}) {
    SCOPED_TRACE(format);
    const DepthImage img = decodeCompressedDepth(format, msg);
    EXPECT_EQ(img.encoding, "16UC1");
    EXPECT_FALSE(img.isFloat());
    EXPECT_EQ(img.step(), 128u);
    expectSameMillimetres(img, mm);
  }
  EXPECT_EQ(decodeCompressedDepth("mono16; compressedDepth", msg).encoding, "mono16");
}

TEST(CompressedDepth, ReferenceLayout32FC1FollowsTheInverseDepthFormula) {
  const float a = 100.0f * 101.0f, b = 1.0f - a / 10.0f;
  cv::Mat q(4, 5, CV_16UC1);
  for (int i = 0; i < 20; ++i) q.at<uint16_t>(i / 5, i % 5) = static_cast<uint16_t>(i == 3 ? 0 : 1000 + 977 * i);
  const DepthImage img = decodeCompressedDepth("32FC1; compressedDepth png", referenceMessage(q, a, b));
  ASSERT_TRUE(img.isFloat());
  ASSERT_EQ(img.data.size(), 20u * 4);
  for (int i = 0; i < 20; ++i) {
    const uint16_t v = q.at<uint16_t>(i / 5, i % 5);
    if (v == 0) {
      EXPECT_TRUE(std::isnan(floats(img)[i]));
    } else {
      const float expected = a / (static_cast<float>(v) - b);
      EXPECT_EQ(std::memcmp(&floats(img)[i], &expected, 4), 0) << i;  // bit-equal, not merely close
    }
  }
}

TEST(CompressedDepth, RealKinectFrameRoundTripsExactly) {
  const cv::Mat mm = cv::imread("data/kinect_frame/depth.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mm.type(), CV_16UC1);
  for (auto compression : {DepthCompression::kPng, DepthCompression::kRvl}) {
    CompressedDepthOptions options;
    options.compression = compression;
    const CompressedDepth msg = encodeCompressedDepth(viewOf(mm), options);
    EXPECT_EQ(msg.format,
              compression == DepthCompression::kPng ? "16UC1; compressedDepth png" : "16UC1; compressedDepth rvl");
    EXPECT_LT(msg.data.size(), mm.total() * 2);
    expectSameMillimetres(decodeCompressedDepth(msg.format, msg.data), mm);
  }
}

TEST(CompressedDepth, LegacyFormatStringRoundTrips) {
  const cv::Mat mm = randomMillimetres(30, 40, 2);
  CompressedDepthOptions options;
  options.legacy_format = true;
  const CompressedDepth msg = encodeCompressedDepth(viewOf(mm), options);
  EXPECT_EQ(msg.format, "16UC1; compressedDepth");
  expectSameMillimetres(decodeCompressedDepth(msg.format, msg.data), mm);
}

TEST(CompressedDepth, DepthsBeyondDepthMaxBecomeNoDepth) {
  cv::Mat mm(1, 3, CV_16UC1);
  mm.at<uint16_t>(0) = 1500;
  mm.at<uint16_t>(1) = 4000;
  mm.at<uint16_t>(2) = 4001;
  CompressedDepthOptions options;
  options.depth_max = 4.0;
  const CompressedDepth msg = encodeCompressedDepth(viewOf(mm), options);
  const DepthImage img = decodeCompressedDepth(msg.format, msg.data);
  const uint16_t* v = reinterpret_cast<const uint16_t*>(img.data.data());
  EXPECT_EQ(v[0], 1500);
  EXPECT_EQ(v[1], 4000);
  EXPECT_EQ(v[2], 0);
}

TEST(CompressedDepth, Float32RoundTripsWithinOneQuantisationStep) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> depth(0.3f, 9.9f);
  cv::Mat m(40, 50, CV_32FC1);
  for (int i = 0; i < 2000; ++i) m.at<float>(i / 50, i % 50) = depth(rng);
  m.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  m.at<float>(0, 1) = 0.0f;
  m.at<float>(0, 2) = 12.0f;  // beyond depth_max
  m.at<float>(0, 3) = -1.0f;
  for (auto compression : {DepthCompression::kPng, DepthCompression::kRvl}) {
    CompressedDepthOptions options;
    options.compression = compression;
    const CompressedDepth msg = encodeCompressedDepth(viewOf(m), options);
    const DepthImage img = decodeCompressedDepth(msg.format, msg.data);
    ASSERT_TRUE(img.isFloat());
    ASSERT_EQ(img.width, 50u);
    const float a = 100.0f * 101.0f;
    for (int i = 0; i < 2000; ++i) {
      const float d = m.at<float>(i / 50, i % 50), got = floats(img)[i];
      if (i < 4) {
        EXPECT_TRUE(std::isnan(got)) << i;
        continue;
      }
      // One step of q = a/d + b is a change of d^2/a in depth.
      EXPECT_NEAR(got, d, 1.01 * d * d / a) << i;
      EXPECT_GE(got, d * 0.999f) << "truncation rounds the inverse depth down, the depth up";
    }
  }
}

TEST(CompressedDepth, RvlStreamHasTheReferenceNibbleOrder) {
  // 2 zeros, 1 non-zero, zig-zag delta 10 = groups 2 (continued), 1 -> nibbles 2 1 A 1, padded, little-endian.
  const uint16_t values[3] = {0, 0, 5};
  const std::vector<uint8_t> expected{0x00, 0x00, 0xA1, 0x21};
  EXPECT_EQ(rvlCompress(values, 3), expected);
  uint16_t back[3] = {9, 9, 9};
  rvlDecompress(expected.data(), expected.size(), back, 3);
  EXPECT_EQ(back[0], 0);
  EXPECT_EQ(back[1], 0);
  EXPECT_EQ(back[2], 5);
}

TEST(CompressedDepth, RvlRoundTripsExtremes) {
  std::vector<uint16_t> v{65535, 1, 65535, 0, 0, 0, 7, 8, 9, 0};
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> any(0, 65535);
  for (int i = 0; i < 5000; ++i) v.push_back(static_cast<uint16_t>(i % 97 < 30 ? 0 : any(rng)));
  v.insert(v.end(), 100000, 0);  // a long zero run
  const auto stream = rvlCompress(v.data(), v.size());
  std::vector<uint16_t> back(v.size(), 1);
  rvlDecompress(stream.data(), stream.size(), back.data(), back.size());
  EXPECT_EQ(back, v);
}

TEST(CompressedDepth, BadFormatStringsAreInputErrors) {
  const auto msg = referenceMessage(randomMillimetres(4, 4, 5), 0, 0);
  for (const char* format : {"rgb8; compressedDepth png", "16UC1; compressed png", "16UC1; compressedDepth jpeg",
                             "16UC1; compressedDepth png extra", "; compressedDepth png"}) {
    SCOPED_TRACE(format);
    EXPECT_THROW(decodeCompressedDepth(format, msg), InputError);
  }
}

TEST(CompressedDepth, CorruptShortAndHugeInputsAreInputErrors) {
  const cv::Mat mm = randomMillimetres(16, 16, 6);
  const CompressedDepth good = encodeCompressedDepth(viewOf(mm));
  const std::string png_format = "16UC1; compressedDepth png";
  auto expectRefused = [&](std::vector<uint8_t> data, const std::string& format, const char* what) {
    SCOPED_TRACE(what);
    EXPECT_THROW(decodeCompressedDepth(format, data), InputError);
  };
  expectRefused({}, png_format, "empty");
  expectRefused(std::vector<uint8_t>(good.data.begin(), good.data.begin() + 12), png_format, "header only");
  expectRefused(std::vector<uint8_t>(good.data.begin(), good.data.begin() + 40), png_format, "truncated png");
  std::vector<uint8_t> garbage(good.data.begin(), good.data.end());
  for (size_t i = 45; i < garbage.size(); ++i) garbage[i] = static_cast<uint8_t>(i * 31);
  expectRefused(garbage, png_format, "garbage after the png header");
  auto withSize = [&](uint32_t w, uint32_t h) {
    std::vector<uint8_t> d(good.data);
    for (int k = 0; k < 4; ++k) {
      d[12 + 16 + k] = static_cast<uint8_t>(w >> (24 - 8 * k));
      d[12 + 20 + k] = static_cast<uint8_t>(h >> (24 - 8 * k));
    }
    return d;
  };
  expectRefused(withSize(100000, 100000), png_format, "huge png");
  expectRefused(withSize(0, 16), png_format, "zero-width png");
  const cv::Mat eight_bit(4, 4, CV_8UC1, cv::Scalar(3));
  expectRefused(referenceMessage(eight_bit, 0, 0), png_format, "8-bit png");
  expectRefused(referenceMessage(mm, std::numeric_limits<float>::infinity(), 0), "32FC1; compressedDepth png",
                "non-finite quantisation");

  CompressedDepthOptions rvl;
  rvl.compression = DepthCompression::kRvl;
  const CompressedDepth good_rvl = encodeCompressedDepth(viewOf(mm), rvl);
  const std::string rvl_format = "16UC1; compressedDepth rvl";
  ASSERT_NO_THROW(decodeCompressedDepth(rvl_format, good_rvl.data));
  expectRefused(std::vector<uint8_t>(good_rvl.data.begin(), good_rvl.data.begin() + 18), rvl_format, "short rvl");
  expectRefused(std::vector<uint8_t>(good_rvl.data.begin(), good_rvl.data.end() - 8), rvl_format, "truncated rvl");
  std::vector<uint8_t> huge_rvl(good_rvl.data);
  const uint32_t big = 1u << 20;
  std::memcpy(huge_rvl.data() + 12, &big, 4);
  expectRefused(huge_rvl, rvl_format, "huge rvl");
  std::vector<uint8_t> stalled(good_rvl.data.begin(), good_rvl.data.begin() + 20);
  stalled.insert(stalled.end(), 64, 0);  // zero-length runs forever
  expectRefused(stalled, rvl_format, "rvl without progress");
  std::vector<uint8_t> overrun(good_rvl.data.begin(), good_rvl.data.begin() + 20);
  overrun.insert(overrun.end(), {0x00, 0x00, 0xF1, 0xFF});  // nibbles F F F 1: a zero run of 1023 > 256
  expectRefused(overrun, rvl_format, "rvl run longer than the image");

  // Random bytes after a valid header never crash.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<uint8_t> d(good_rvl.data.begin(), good_rvl.data.begin() + 20);
    for (int i = 0; i < 32; ++i) d.push_back(static_cast<uint8_t>(byte(rng)));
    try {
      decodeCompressedDepth(rvl_format, d);
    } catch (const InputError&) {
    }
  }
}

TEST(CompressedDepth, EncoderRefusesBadInput) {
  const cv::Mat mm = randomMillimetres(4, 4, 8);
  DepthView empty;
  EXPECT_THROW(encodeCompressedDepth(empty), InputError);
  CompressedDepthOptions bad;
  bad.png_level = 12;
  EXPECT_THROW(encodeCompressedDepth(viewOf(mm), bad), InputError);
  bad = {};
  bad.legacy_format = true;
  bad.compression = DepthCompression::kRvl;
  EXPECT_THROW(encodeCompressedDepth(viewOf(mm), bad), InputError);
}
