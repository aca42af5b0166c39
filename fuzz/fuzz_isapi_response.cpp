// Fuzzes what an ISAPI camera's reply goes through: the size-limited XML parse and every ISAPI
// parser, checking that what a parser accepts is inside the ranges it promises.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "ptzcov/isapi/parsers.hpp"

using namespace ptzcov;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  std::string error;
  const soap::Document doc = isapi::parse_xml(bytes, error);
  if (!doc) return 0;
  const soap::Element root = doc.root();
  drivers::DeviceInfo info;
  if (isapi::parse_device_info(root, info, error) && info.model.empty()) __builtin_trap();
  isapi::Capabilities caps;
  if (isapi::parse_capabilities(root, caps, error)) {
    for (const auto* r : {&caps.azimuth, &caps.elevation, &caps.zoom}) {
      if (*r && !((*r)->min <= (*r)->max)) __builtin_trap();
    }
    if (caps.azimuth && (caps.azimuth->min < 0 || caps.azimuth->max > isapi::kTenthsPerTurn))
      __builtin_trap();
  }
  isapi::PtzStatus st;
  if (isapi::parse_status(root, st, error)) {
    if (st.azimuth && !(*st.azimuth >= 0 && *st.azimuth < isapi::kTenthsPerTurn)) __builtin_trap();
    if (st.elevation &&
        !(*st.elevation >= -isapi::kMaxElevation && *st.elevation <= isapi::kMaxElevation))
      __builtin_trap();
  }
  isapi::ResponseStatus rs;
  if (isapi::parse_response_status(root, rs, error)) (void)rs.describe();
  return 0;
}
