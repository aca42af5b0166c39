// Builds nested-subcode SOAP 1.2 faults in the soap library's envelope.
#include "ptzcov/camsim/soap_fault.hpp"

#include "ptzcov/soap/envelope.hpp"
#include "ptzcov/soap/xml_writer.hpp"

namespace ptzcov::camsim {

std::string onvif_fault(std::string_view code, const std::vector<std::string>& subcodes,
                        std::string_view reason) {
  soap::XmlWriter w;
  w.open("s:Fault").open("s:Code").leaf("s:Value", "s:" + std::string(code));
  for (const auto& sub : subcodes) w.open("s:Subcode").leaf("s:Value", sub);
  for (std::size_t i = 0; i < subcodes.size(); ++i) w.close();
  w.close();
  w.open("s:Reason").open("s:Text").attr("xml:lang", "en").text(reason).close().close();
  w.close();
  return soap::build_envelope(w.str());
}

}  // namespace ptzcov::camsim
