// ONVIF SOAP 1.2 faults with nested subcodes (env:Sender / ter:InvalidArgVal / ter:NoProfile),
// which the soap library's single-subcode builder cannot express.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ptzcov::camsim {

// code: "Sender" or "Receiver"; subcodes outermost first, each a "ter:..." QName.
std::string onvif_fault(std::string_view code, const std::vector<std::string>& subcodes,
                        std::string_view reason);

// HTTP status per the SOAP 1.2 HTTP binding: 400 for Sender faults, 500 otherwise.
inline int fault_http_status(std::string_view code) {
  return code == "Sender" ? 400 : 500;
}

}  // namespace ptzcov::camsim
