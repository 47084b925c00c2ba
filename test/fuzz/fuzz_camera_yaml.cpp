// Fuzz target: the camera_info YAML reader (readCameraInfoYaml) on arbitrary file contents.
// Promise checked: a file is read into a valid camera model or refused with FileError, nothing else escapes.
#include <unistd.h>

#include <fstream>
#include <string>

#include "depth_polygon_nav/io/camera_io.hpp"
#include "fuzz_input.hpp"

using namespace depth_polygon_nav;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The reader takes a path: one scratch file per process.
  static const std::string path = "/tmp/dpn_fuzz_camera_" + std::to_string(getpid()) + ".yaml";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  fuzz::allowRefusal([&] {
    const CameraModel camera = io::readCameraInfoYaml(path);
    camera.validate();  // an accepted file gives a model the projector accepts
  });
  return 0;
}
