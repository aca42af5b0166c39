// Parses the fault-injection JSON strictly, so a typo in a test fails loudly.
#include "ptzcov/camsim/faults.hpp"

namespace ptzcov::camsim {

namespace {

[[noreturn]] void fail(const std::string& where, const std::string& why) {
  throw FaultsError(where + ": " + why);
}

bool boolean(const nlohmann::json& v, const std::string& where) {
  if (!v.is_boolean()) fail(where, "must be true or false");
  return v.get<bool>();
}

int integer(const nlohmann::json& v, const std::string& where, int lo, int hi) {
  if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi) {
    fail(where, "must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
  }
  return static_cast<int>(v.get<long long>());
}

std::string string(const nlohmann::json& v, const std::string& where) {
  if (!v.is_string()) fail(where, "must be a string");
  return v.get<std::string>();
}

}  // namespace

Faults parse_faults(const nlohmann::json& j) {
  if (!j.is_object()) fail("(body)", "must be a JSON object");
  Faults f;
  for (const auto& [key, v] : j.items()) {
    if (key == "silent") {
      f.silent = boolean(v, key);
    } else if (key == "latency_ms") {
      f.latency_ms = integer(v, key, 0, 120000);
    } else if (key == "stuck_moving") {
      f.stuck_moving = boolean(v, key);
    } else if (key == "no_position") {
      f.no_position = boolean(v, key);
    } else if (key == "http_status") {
      f.http_status = integer(v, key, 400, 599);
    } else if (key == "soap_fault") {
      if (!v.is_object()) fail(key, "must be an object");
      f.has_soap_fault = true;
      auto& s = f.soap_fault;
      for (const auto& [k, x] : v.items()) {
        const std::string w = "soap_fault." + k;
        if (k == "code") {
          s.code = string(x, w);
          if (s.code != "Sender" && s.code != "Receiver") fail(w, "must be Sender or Receiver");
        } else if (k == "subcode") {
          s.subcode = string(x, w);
        } else if (k == "reason") {
          s.reason = string(x, w);
        } else if (k == "operations") {
          if (!x.is_array()) fail(w, "must be an array of operation names");
          for (const auto& op : x) s.operations.insert(string(op, w));
        } else {
          fail(w, "unknown field");
        }
      }
    } else {
      fail(key, "unknown field");
    }
  }
  return f;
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
