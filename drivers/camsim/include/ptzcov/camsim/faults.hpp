// Faults: misbehaviour injected into one simulated camera at run time (POST /camsim/fault).
//
// JSON, every field optional (a POST replaces the whole set; DELETE clears it):
//   {"silent": true,                 read requests, never answer (the client's deadline fires)
//    "latency_ms": 800,              answer every ONVIF/snapshot request this much later
//    "soap_fault": {"code": "Receiver", "subcode": "ter:Action", "reason": "injected",
//                   "operations": ["AbsoluteMove"]},   answer these operations (all if omitted)
//                                                      with this fault, HTTP 500 (400 if Sender)
//    "stuck_moving": true,           GetStatus reports MOVING on every axis, forever
//    "no_position": true,            GetStatus answers without a Position (ONVIF allows it)
//    "http_status": 503,             answer every ONVIF request with a bare HTTP error
//    "snapshot": "truncated"}        the snapshot URI answers 200 with a bad image: truncated,
//                                    corrupt, html, huge or wrong_type (bad_snapshot.hpp)
#pragma once

#include <set>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "ptzcov/fields/field_error.hpp"

namespace ptzcov::camsim {

struct InjectedSoapFault {
  std::string code = "Receiver";  // env:Sender or env:Receiver, without prefix
  std::string subcode;            // e.g. "ter:Action"; empty for none
  std::string reason = "injected fault";
  std::set<std::string> operations;  // body element local names; empty = every operation
};

// What the snapshot URI serves instead of the current view's JPEG (Digest auth and 200 as usual).
enum class SnapshotFault { kNone, kTruncated, kCorrupt, kHtml, kHuge, kWrongType };

const char* to_string(SnapshotFault f) noexcept;  // "truncated", ...; "" for kNone

struct Faults {
  bool silent = false;
  int latency_ms = 0;
  bool stuck_moving = false;
  bool no_position = false;
  int http_status = 0;
  bool has_soap_fault = false;
  InjectedSoapFault soap_fault;
  SnapshotFault snapshot = SnapshotFault::kNone;

  bool applies_soap_fault(const std::string& operation) const {
    return has_soap_fault &&
           (soap_fault.operations.empty() || soap_fault.operations.count(operation) != 0);
  }
};

using FaultsError = fields::FieldError;

Faults parse_faults(const nlohmann::json& j);  // throws FaultsError naming the field
nlohmann::json to_json(const Faults& f);

}  // namespace ptzcov::camsim
