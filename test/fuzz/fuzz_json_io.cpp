// Fuzz target: the JSON readers of points and polygons (pointsFromJson, polygonsFromJson) on arbitrary documents;
// the first byte picks the reader. Text that is not JSON is the parser's business (readJson refuses it).
// Promise checked: a document is read into finite values or refused with FileError, nothing else escapes.
#include <nlohmann/json.hpp>
#include <string>

#include "depth_polygon_nav/io/json_io.hpp"
#include "fuzz_input.hpp"

using namespace depth_polygon_nav;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const bool polygons = data[0] & 1;
  const nlohmann::json doc = nlohmann::json::parse(data + 1, data + size, nullptr, false);
  if (doc.is_discarded()) return 0;
  fuzz::allowRefusal([&] {
    if (polygons) {
      for (const Polygon& p : io::polygonsFromJson(doc))
        for (const Point2& v : p.vertices)
          if (!isFinite(v)) fuzz::fuzzFail("non-finite polygon vertex accepted");
    } else {
      for (const Point2& p : io::pointsFromJson(doc))
        if (!isFinite(p)) fuzz::fuzzFail("non-finite point accepted");
    }
  });
  return 0;
}
