// The JPEG magic and Content-Type check of a snapshot answer.
#include "ptzcov/http/jpeg_reply.hpp"

#include "ptzcov/soap/xml.hpp"

namespace ptzcov::http {
namespace {

// An image/* media type, parameters ignored ("image/jpeg; charset=binary"); names are
// case-insensitive (RFC 9110 8.3.1).
bool is_image_type(std::string_view type) {
  type = soap::trim(type.substr(0, type.find(';')));
  return type.size() > 6 && soap::iequals(type.substr(0, 6), "image/");
}

}  // namespace

std::string jpeg_problem(const HttpResponse& r) {
  const auto& b = r.body;
  const std::string type = r.header("Content-Type");
  const std::string labelled = type.empty() ? "no Content-Type" : "Content-Type " + type;
  if (b.size() < 3 || static_cast<unsigned char>(b[0]) != 0xFF ||
      static_cast<unsigned char>(b[1]) != 0xD8 || static_cast<unsigned char>(b[2]) != 0xFF) {
    return "body of " + std::to_string(b.size()) + " bytes (" + labelled +
           ") is not a JPEG (no FF D8 FF magic)";
  }
  if (!type.empty() && !is_image_type(type)) return labelled + " is not an image type";
  return {};
}

}  // namespace ptzcov::http
