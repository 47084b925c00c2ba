#include "depth_polygon_nav/sim/fakenect_recording.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "depth_polygon_nav/common/errors.hpp"

namespace depth_polygon_nav::sim {

namespace {
// The depth header fakenect-record writes; fakenect skips everything up to the first newline.
const char* const kDepthHeader = "P5 640 480 65535\n";
// The device's frame counter advances at about 60 MHz, two million ticks per frame at 30 Hz.
constexpr uint32_t kTicksPerFrame = 2000000;

void putLittleEndian(std::vector<uint8_t>& out, uint32_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<uint8_t>((value >> (8 * i)) & 0xffu));
}
}  // namespace

FakenectRecorder::FakenectRecorder(const std::string& dir) : dir_(dir) {
  std::filesystem::create_directories(dir_);
  const std::string index = dir_ + "/INDEX.txt";
  if (std::filesystem::exists(index)) throw std::runtime_error("'" + index + "' exists: not overwriting a recording");
  index_ = std::fopen(index.c_str(), "w");
  if (!index_) throw std::runtime_error("cannot write '" + index + "'");
}

FakenectRecorder::~FakenectRecorder() {
  if (index_) std::fclose(index_);
}

std::string FakenectRecorder::dumpName(char type, double time, const char* extension) const {
  char name[96];
  std::snprintf(name, sizeof(name), "%c-%f-%u.%s", type, time, timestamp_, extension);
  return name;
}

void FakenectRecorder::writeFile(const std::string& name, const std::string& header,
                                 const std::vector<uint8_t>& bytes) {
  const std::string path = dir_ + "/" + name;
  std::ofstream out(path, std::ios::binary);
  out << header;
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  // Listed only once complete, so a reader of INDEX.txt never meets a partial file.
  std::fprintf(index_, "%s\n", name.c_str());
  std::fflush(index_);
}

void FakenectRecorder::depthMillimetres(double time, const std::vector<uint16_t>& mm) {
  if (mm.size() != static_cast<size_t>(kWidth) * kHeight)
    throw InputError("a fakenect depth frame is 640x480, got " + std::to_string(mm.size()) + " pixels");
  timestamp_ += kTicksPerFrame;
  std::vector<uint8_t> bytes;
  bytes.reserve(mm.size() * 2);
  for (uint16_t v : mm) putLittleEndian(bytes, model_.disparity(v), 2);
  writeFile(dumpName('d', time, "pgm"), kDepthHeader, bytes);
  ++frames_;
}

void FakenectRecorder::state(double time, const FakenectState& s) {
  std::vector<uint8_t> bytes;
  putLittleEndian(bytes, static_cast<uint16_t>(s.accel_x), 2);
  putLittleEndian(bytes, static_cast<uint16_t>(s.accel_y), 2);
  putLittleEndian(bytes, static_cast<uint16_t>(s.accel_z), 2);
  putLittleEndian(bytes, static_cast<uint8_t>(s.tilt_half_degrees), 1);
  bytes.push_back(0);  // alignment of the status enum
  putLittleEndian(bytes, static_cast<uint32_t>(s.tilt_status), 4);
  writeFile(dumpName('a', time, "dump"), "", bytes);
}

std::vector<uint16_t> readFakenectDepth(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read '" + path + "'");
  std::string header;
  std::getline(in, header);
  if (header.rfind("P5 640 480", 0) != 0) throw InputError("'" + path + "' is not a fakenect depth dump");
  const std::vector<char> raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t n = static_cast<size_t>(FakenectRecorder::kWidth) * FakenectRecorder::kHeight;
  if (raw.size() != 2 * n) throw InputError("'" + path + "' does not hold 640x480 16-bit pixels");
  std::vector<uint16_t> d(n);
  for (size_t i = 0; i < n; ++i)
    d[i] = static_cast<uint16_t>(static_cast<uint8_t>(raw[2 * i]) | (static_cast<uint8_t>(raw[2 * i + 1]) << 8));
  return d;
}

}  // namespace depth_polygon_nav::sim
