// Parses the fault-injection JSON strictly, so a typo in a test fails loudly.
#include "ptzcov/camsim/faults.hpp"

#include "ptzcov/fields/reader.hpp"

namespace ptzcov::camsim {

namespace f = fields;

namespace {

constexpr SnapshotFault kSnapshotFaults[] = {SnapshotFault::kTruncated, SnapshotFault::kCorrupt,
                                             SnapshotFault::kHtml, SnapshotFault::kHuge,
                                             SnapshotFault::kWrongType};

SnapshotFault parse_snapshot_fault(const std::string& name, const std::string& path) {
  std::string names;
  for (const SnapshotFault s : kSnapshotFaults) {
    if (name == to_string(s)) return s;
    names += names.empty() ? "" : ", ";
    names += to_string(s);
  }
  throw FaultsError(path, "must be one of " + names);
}

}  // namespace

const char* to_string(SnapshotFault f) noexcept {
  switch (f) {
    case SnapshotFault::kNone:
      return "";
    case SnapshotFault::kTruncated:
      return "truncated";
    case SnapshotFault::kCorrupt:
      return "corrupt";
    case SnapshotFault::kHtml:
      return "html";
    case SnapshotFault::kHuge:
      return "huge";
    case SnapshotFault::kWrongType:
      return "wrong_type";
  }
  return "";
}

Faults parse_faults(const nlohmann::json& doc) {
  f::Object j(doc, "");
  Faults faults;
  j.read_boolean("silent", faults.silent);
  j.read_integer("latency_ms", faults.latency_ms, 0, 120000);
  j.read_boolean("stuck_moving", faults.stuck_moving);
  j.read_boolean("no_position", faults.no_position);
  j.read_integer("http_status", faults.http_status, 400, 599);
  if (j.has("snapshot"))
    faults.snapshot = parse_snapshot_fault(j.string("snapshot"), j.path_of("snapshot"));
  if (j.has("soap_fault")) {
    f::Object soap = j.object("soap_fault");
    faults.has_soap_fault = true;
    auto& s = faults.soap_fault;
    soap.read_string("code", s.code);
    if (s.code != "Sender" && s.code != "Receiver")
      throw FaultsError(soap.path_of("code"), "must be Sender or Receiver");
    soap.read_string("subcode", s.subcode);
    soap.read_string("reason", s.reason);
    if (const nlohmann::json* ops = soap.find("operations")) {
      const std::string w = soap.path_of("operations");
      f::array(*ops, w);
      for (std::size_t k = 0; k < ops->size(); ++k)
        s.operations.insert(f::string((*ops)[k], f::index(w, k)));
    }
    soap.finish();
  }
  j.finish();
  return faults;
}

nlohmann::json to_json(const Faults& f) {
  nlohmann::json j = nlohmann::json::object();
  if (f.silent) j["silent"] = true;
  if (f.latency_ms) j["latency_ms"] = f.latency_ms;
  if (f.stuck_moving) j["stuck_moving"] = true;
  if (f.no_position) j["no_position"] = true;
  if (f.http_status) j["http_status"] = f.http_status;
  if (f.snapshot != SnapshotFault::kNone) j["snapshot"] = to_string(f.snapshot);
  if (f.has_soap_fault) {
    j["soap_fault"] = {{"code", f.soap_fault.code},
                       {"subcode", f.soap_fault.subcode},
                       {"reason", f.soap_fault.reason},
                       {"operations", f.soap_fault.operations}};
  }
  return j;
}

}  // namespace ptzcov::camsim
