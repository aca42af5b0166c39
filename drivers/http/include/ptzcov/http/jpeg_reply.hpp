// jpeg_problem: whether a snapshot GET's answer is a JPEG the drivers may hand on, the one check
// every driver applies to a snapshot before its bytes reach the decoder.
#pragma once

#include <string>

#include "ptzcov/http/http_client.hpp"

namespace ptzcov::http {

// Empty when the body starts with the JPEG magic (FF D8 FF) and the Content-Type, if any, is an
// image/* type; else one line saying why not ("body of 512 bytes (Content-Type text/html) is not
// a JPEG (no FF D8 FF magic)"). JPEG bytes labelled as something else are a misbehaving server,
// not a snapshot to trust; a missing Content-Type is let through, the magic is all there is to
// go by. A truncated or corrupt JPEG passes: judging its data is the decoder's job.
std::string jpeg_problem(const HttpResponse& response);

}  // namespace ptzcov::http
