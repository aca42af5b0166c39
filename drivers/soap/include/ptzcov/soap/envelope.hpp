// SOAP 1.2 envelopes: building requests/responses and classifying what a peer sent back.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ptzcov/soap/xml.hpp"

namespace ptzcov::soap {

// Prefixes declared on every envelope we build, so bodies can use them without redeclaring:
// s (SOAP 1.2), tt, tds, trt, tptz, ter, plus any extra (prefix, uri) pairs.
std::string build_envelope(std::string_view body_xml, std::string_view header_xml = {},
                           const std::vector<std::pair<std::string, std::string>>& extra_ns = {});

struct SoapFault {
  std::string code;     // Code/Value, trimmed, as written ("s:Sender")
  std::string subcode;  // first Subcode/Value, when present ("ter:NotAuthorized")
  std::string reason;   // first Reason/Text (SOAP 1.1: faultstring)
};

// Builds a fault envelope (server side); subcode may be empty.
std::string build_fault(std::string_view code, std::string_view subcode, std::string_view reason);

enum class SoapKind {
  kBody,     // a SOAP envelope with a non-fault first Body child (possibly an empty Body)
  kFault,    // a SOAP envelope whose Body holds a Fault
  kNotSoap,  // not XML, or XML that is not a SOAP envelope (HTML error pages, empty bodies)
};

struct SoapMessage {
  SoapKind kind = SoapKind::kNotSoap;
  Document doc;
  Element envelope;
  Element header;      // may be empty
  Element body_first;  // first element inside Body (empty if the Body is empty)
  SoapFault fault;     // when kind == kFault
  std::string error;   // when kind == kNotSoap: why
};

// Accepts SOAP 1.2 and, for old firmware, SOAP 1.1 envelopes.
SoapMessage parse_envelope(std::string_view bytes, const ParseLimits& limits = {});

// The local part of a QName ("ter:NotAuthorized" -> "NotAuthorized").
std::string_view local_part(std::string_view qname) noexcept;

}  // namespace ptzcov::soap
