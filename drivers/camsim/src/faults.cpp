// Parses the fault-injection JSON strictly, so a typo in a test fails loudly.
#include "ptzcov/camsim/faults.hpp"

#include "ptzcov/fields/reader.hpp"

namespace ptzcov::camsim {

namespace f = fields;

Faults parse_faults(const nlohmann::json& doc) {
  f::Object j(doc, "");
  Faults faults;
  j.read_boolean("silent", faults.silent);
  j.read_integer("latency_ms", faults.latency_ms, 0, 120000);
  j.read_boolean("stuck_moving", faults.stuck_moving);
  j.read_boolean("no_position", faults.no_position);
  j.read_integer("http_status", faults.http_status, 400, 599);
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
  if (f.has_soap_fault) {
    j["soap_fault"] = {{"code", f.soap_fault.code},
                       {"subcode", f.soap_fault.subcode},
                       {"reason", f.soap_fault.reason},
                       {"operations", f.soap_fault.operations}};
  }
  return j;
}

}  // namespace ptzcov::camsim
